"""The simulator contract's small rules against values written here: the timestep bound takes
its own tolerance edge (bound x (1 + 1e-9)) and refuses the next float above it, and the
default engine is pybullet. No walks: the file runs in about a second."""

import math

import pytest

from qdframe_hexapod.engines import MAX_TIMESTEP, check_timestep, make_simulator


def test_the_timestep_bound_takes_the_bound_and_refuses_its_tolerance_edge():
    """check_timestep allows 1e-9 relative slack over MAX_TIMESTEP (1/80 typed as 0.0125 passes),
    up to and including bound x (1 + 1e-9), and nothing above."""
    bound = MAX_TIMESTEP["mujoco"]
    assert check_timestep(0.0125, "mujoco") == 0.0125
    edge = bound * (1 + 1e-9)
    assert check_timestep(edge, "mujoco") == edge
    with pytest.raises(ValueError, match=r"^timestep 0\.0125 s is above the 0\.0125 s \(80 Hz\)"):
        check_timestep(math.nextafter(edge, 1.0), "mujoco")


def test_the_default_engine_is_pybullet():
    with make_simulator() as s:
        assert type(s).__name__ == "PybulletSimulator" and hasattr(s, "client")
