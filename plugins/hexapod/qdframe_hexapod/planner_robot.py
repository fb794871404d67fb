"""The hexapod as a qdframe robot (kind "robot", contract in qdframe.robot) for planners.

A planner builds the world once with walls and obstacles, then executes repertoire controllers one
after another, each from the world pose where the previous one ended.
"""

from __future__ import annotations

from typing import Literal, Optional, Sequence

import numpy as np
from qdframe.robot import BoxSpec, Robot, Step

from . import baseline, gait, primitives
from .robot import PEXOD
from .tasks import DEFAULT_TIMESTEP, load_repertoire


class HexapodRobot(Robot):
    """Runs stored genomes in a pybullet world with walls and obstacles.

    controller: "walk" (layer-2 genomes (12,), looked up in the 6 layer-1 ``repertoires`` as in
    hexapod_walk; None = exact inverse map) or "single_layer" (baseline genomes (18,), for which
    swing_height is ignored). The other parameters are those of hexapod_walk; use the values the
    repertoire was built with. radius: footprint radius with the yaw within +-pi/8, m.
    """

    def __init__(
        self,
        *,
        controller: Literal["walk", "single_layer"] = "walk",
        repertoires: Optional[list[str]] = None,
        timestep: float = DEFAULT_TIMESTEP,
        coupling: Literal["swing_only", "thesis"] = "swing_only",
        cycles: int = 5,
        self_collision: bool = False,
        servo_tau: float = 0.03,
    ) -> None:
        if controller not in ("walk", "single_layer"):
            raise ValueError(f"controller must be 'walk' or 'single_layer', got {controller!r}")
        primitives.steps_per(0.5, timestep)
        self.controller = controller
        self.repertoire_sources = repertoires
        self.timestep = timestep
        self.coupling = coupling
        self.cycles = cycles
        self.self_collision = self_collision
        self.servo_tau = servo_tau
        self.radius = PEXOD.footprint_radius(primitives.YAW_SCALE)
        self.simulator = None
        self.repertoires = None

    def build(self, walls: Sequence[BoxSpec], obstacles: Sequence[BoxSpec]) -> None:
        from .simulator import Box, Simulator

        def boxes(specs):
            return [Box(tuple(map(float, c)), tuple(map(float, h))) for c, h in specs]

        self.close()
        self.simulator = Simulator(timestep=self.timestep, self_collision=self.self_collision,
                                   servo_tau=self.servo_tau, walls=boxes(walls),
                                   obstacles=boxes(obstacles))
        if self.repertoire_sources is not None and self.repertoires is None:
            self.repertoires = [load_repertoire(s) for s in self.repertoire_sources]

    def trajectory(self, genome: np.ndarray, swing_height: float) -> np.ndarray:
        """Joint targets (steps, 18) rad of one stored genome."""
        g = np.asarray(genome, dtype=float)[None]
        if self.controller == "single_layer":
            return baseline.baseline_trajectories(g, self.timestep, float(self.cycles))[0]
        return gait.walk_trajectories(g, self.timestep, repertoires=self.repertoires,
                                      swing_height=swing_height, coupling=self.coupling,
                                      cycles=self.cycles)[0]

    def execute(self, genome: np.ndarray, pose: Sequence[float], swing_height: float) -> Step:
        if self.simulator is None:
            raise RuntimeError("call build(walls, obstacles) first")
        r = self.simulator.run(self.trajectory(genome, swing_height), start_pose=pose)
        return Step(pose=r.world_pose, collisions=r.collisions, wall_contacts=r.wall_contacts,
                    valid=r.valid)

    def close(self) -> None:
        if self.simulator is not None:
            self.simulator.close()
            self.simulator = None
