
import numpy as np
import pytest

from qdframe_hexapod import primitives as P


def test_known_genotypes():
    g = np.array([[0.5, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 1.0, -1.0], [0.25, 0.5, 0.5]])
    expected = np.array([[0.5, 1.0, 1.0], [0.0, 0.0, 0.5], [1.0, 0.0, 0.0], [0.25, 0.5, 0.25]])
    np.testing.assert_allclose(P.descriptors(g), expected)
    assert P.is_valid(g).all()


def test_inverse_map_round_trip():
    d = np.random.default_rng(0).random((1000, 3))
    g = P.genotypes_from_descriptors(d)
    assert P.is_valid(g).all()
    np.testing.assert_allclose(P.descriptors(g), d, atol=1e-12)
    np.testing.assert_allclose(P.genotypes_from_descriptors(P.descriptors(g)), g, atol=1e-12)


def test_descriptor_matches_commanded_angles():
    g = np.random.default_rng(1).uniform(-1, 1, (200, 3))
    g = g[P.is_valid(g)]
    a = P.joint_angles(g, np.array([0.0, 0.25, 0.5]))
    d = P.descriptors(g)
    p = 0.5 + a[:, :, 0] / (2 * P.YAW_SCALE)
    np.testing.assert_allclose(p[:, 0], d[:, 0], atol=1e-12)
    np.testing.assert_allclose(p[:, 2], d[:, 1], atol=1e-12)
    np.testing.assert_allclose(a[:, 1, 1], P.LIFT_SCALE * g[:, 1])  # peak elevation = pi/4 a2
    np.testing.assert_allclose(a[:, :, 2], -a[:, :, 1])  # tibia kept vertical
    assert np.abs(a[:, :, 0]).max() <= P.YAW_SCALE + 1e-12


def test_out_of_range_is_invalid():
    g = np.array([[1.0, 0.0, 0.0], [-0.6, 0.0, 0.0], [0.0, 1.5, 0.0], [0.5, 0.0, 0.0]])
    assert P.is_valid(g).tolist() == [False, False, False, True]
    assert P.descriptors(g)[0, 1] == pytest.approx(1.5)


def test_half_cycle_and_timestep_checks():
    assert len(P.half_cycle_times(1 / 240)) == 120
    assert P.half_cycle_times(0.01)[-1] == pytest.approx(0.49)
    with pytest.raises(ValueError):
        P.steps_per(0.5, 1 / 7)


def test_joint_angles_are_the_thesis_servo_signals():
    """servo1 = pi/8 (a1 (cos 2 pi t - 1) + phi), servo2 = pi/4 a2 sin 2 pi t, servo3 = -servo2;
    yaw = -servo1, elevation = servo2, extension = servo3 (module docstring), element by element."""
    import math

    rng = np.random.default_rng(2)
    g = rng.uniform(-1, 1, (7, 3))
    t = rng.uniform(0, 0.5, 5)
    a = P.joint_angles(g, t)
    assert a.shape == (7, 5, 3)
    for i, (a1, a2, phi) in enumerate(g):
        for j, tj in enumerate(t):
            s1 = math.pi / 8 * (a1 * (math.cos(2 * math.pi * tj) - 1) + phi)
            s2 = math.pi / 4 * a2 * math.sin(2 * math.pi * tj)
            assert a[i, j].tolist() == pytest.approx([-s1, s2, -s2], abs=1e-12)


def test_descriptor_and_inverse_formulas():
    """p_s = (1 - phi) / 2, p_e = p_s + a1, h = (1 - a2) / 2, and back, on one genotype."""
    g = np.array([[0.3, -0.4, 0.2]])
    assert P.descriptors(g)[0].tolist() == pytest.approx([0.4, 0.7, 0.7])
    assert P.genotypes_from_descriptors([[0.4, 0.7, 0.7]])[0].tolist() == pytest.approx([0.3, -0.4, 0.2])


def test_validity_edges():
    """The genome box and p_e in [0, 1] are closed; a hair beyond either is invalid."""
    valid = [[1.0, 1.0, 1.0], [-1.0, -1.0, -1.0], [0.0, 1.0, -1.0], [0.0, -1.0, 1.0],
             [1.0, 0.0, 1.0], [-1.0, 0.0, -1.0]]  # p_e = 1, 0, 1, 0 (the last two: p_s 0 + 1, 1 - 1)
    assert P.is_valid(np.array(valid)).all()
    bad = [[0.0, 1.0 + 1e-9, 0.0], [0.0, -1.0 - 1e-9, 0.0], [0.0, 0.0, 1.0 + 1e-9], [0.0, 0.0, -1.0 - 1e-9],
           [1e-6, 0.0, -1.0], [-1e-6, 0.0, 1.0], [1.0 + 1e-9, 0.0, 1.0]]
    assert not P.is_valid(np.array(bad)).any()
    assert P.is_valid(np.array([[0.5, 0.0, 0.0]])).shape == (1,)


def test_steps_per_divides_exactly():
    assert P.steps_per(0.5, 0.01) == 50 and P.steps_per(1.0, 1.0) == 1
    assert P.steps_per(0.5, 0.5 / 3) == 3  # 1/3 of 0.5 is not exact in binary: within 1e-9
    with pytest.raises(ValueError, match=r"^timestep 0.3 s must divide 0.5 s$"):
        P.steps_per(0.5, 0.3)
    with pytest.raises(ValueError, match="must divide"):
        P.steps_per(0.5, 2.0)  # fewer than one step
    np.testing.assert_allclose(P.half_cycle_times(0.125), [0.0, 0.125, 0.25, 0.375])
