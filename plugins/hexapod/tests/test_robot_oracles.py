"""robot.py's URDF number text against strings written here: positional notation, trailing
zeros and a bare point dropped (what the engines' URDF parsers read without an exponent)."""

from qdframe_hexapod.robot import _num


def test_urdf_numbers_in_positional_notation():
    assert _num(1.0) == "1" and _num(10.0) == "10" and _num(0.0) == "0"
    assert _num(0.12) == "0.12" and _num(2.5e-6) == "0.0000025" and _num(1e-16) == "0"
    assert _num(0.000133333333333) == "0.000133333333333"


def test_the_urdf_cache_is_a_folder_of_the_temp_dir_keyed_by_the_spec(tmp_path, monkeypatch):
    """urdf_path writes into <temp dir>/qdframe_hexapod (made with its parents if missing) a file
    named <robot name>_<12 hex digits of the spec's hash>.urdf."""
    import re
    import tempfile
    from dataclasses import replace

    from qdframe_hexapod.robot import PEXOD, urdf_path, urdf_text

    base = tmp_path / "not" / "yet"
    monkeypatch.setattr(tempfile, "tempdir", str(base))
    spec = replace(PEXOD, name="crab", body_mass=1.5)
    path = urdf_path(spec)
    assert path.parent == base / "qdframe_hexapod"
    assert re.fullmatch(r"crab_[0-9a-f]{12}\.urdf", path.name), path.name
    assert path.read_text() == urdf_text(spec)
    assert urdf_path(replace(spec, body_mass=1.6)).name != path.name


def test_a_hip_on_the_body_axis_is_a_right_leg():
    """'a leg with hip y > 0 is a left leg': y = 0 is not, and points to -y."""
    import math

    from qdframe_hexapod.robot import LeggedSpec

    spec = LeggedSpec(hips=((0.1, 0.0), (0.0, 1e-9)), splays=(0.0, 0.0))
    assert not spec.is_left(0) and spec.is_left(1)
    assert spec.leg_direction(0) == -math.pi / 2 and spec.leg_direction(1) == math.pi / 2
