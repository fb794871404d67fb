"""The physics engines of the legged robots, behind one contract (engines.contract), chosen by name.

"pybullet" (the default, engines.pybullet_engine.PybulletSimulator) and "mujoco" (the fast one,
engines.mujoco_engine.MujocoSimulator). An engine's module is imported only when it is chosen: each
loads its physics library.
"""

from qdframe_hexapod.engines.contract import (ENGINES, MAX_TIMESTEP, Box, Engine, RunResult, RunRules, Simulator,
                                              check_timestep, in_frame, planar_pose, tilt)


def make_simulator(engine: str = "pybullet", **params) -> Simulator:
    """A simulator of ``engine`` (one of ENGINES); params are the engine class's keyword arguments:
    spec, timestep (s per step), servo_tau (s), settle_time (s), self_collision, obstacles, walls
    (sequences of Box), gui, spawn_clearance (m), launch_height (m), airborne_time (s),
    contact_check_every (steps)."""
    if engine == "pybullet":
        from qdframe_hexapod.engines.pybullet_engine import PybulletSimulator

        return PybulletSimulator(**params)
    if engine == "mujoco":
        from qdframe_hexapod.engines.mujoco_engine import MujocoSimulator

        return MujocoSimulator(**params)
    raise ValueError(f"engine must be one of {', '.join(map(repr, ENGINES))}, got {engine!r}")


__all__ = ["ENGINES", "MAX_TIMESTEP", "Box", "Engine", "RunResult", "RunRules", "Simulator", "check_timestep",
           "in_frame", "make_simulator", "planar_pose", "tilt"]
