"""The robot contract: what downstream plugins (planners) may ask of a robot plugin.

A robot plugin registers, under kind ``robot``, a class with keyword-only, annotated parameters
(like every component) implementing:

    radius: float                       the robot's footprint radius, m (planners inflate walls)
    build(walls, obstacles) -> None     the world, once: walls and obstacles are lists of boxes,
                                        each (centre (3,), half_extents (3,)) in m
    execute(genome, pose, swing_height) -> Step
                                        run one repertoire controller (genome as stored in the
                                        repertoire) from world pose (x, y, yaw) in m, m, rad
    close() -> None

The core knows nothing more about robots; a planner knows a robot only through this contract
and a repertoire's run folder.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

BoxSpec = tuple[Sequence[float], Sequence[float]]


@dataclass(frozen=True)
class Step:
    """The outcome of one executed controller.

    pose: (3,) world (x, y, yaw) after it, m, m, rad; collisions: contacts with obstacles
    during it (count); wall_contacts: contacts with walls (count); valid: False when the robot
    flipped or left the ground.
    """

    pose: np.ndarray
    collisions: int
    wall_contacts: int
    valid: bool


class Robot:
    radius: float

    def build(self, walls: Sequence[BoxSpec], obstacles: Sequence[BoxSpec]) -> None:
        raise NotImplementedError

    def execute(self, genome: np.ndarray, pose: Sequence[float], swing_height: float) -> Step:
        raise NotImplementedError

    def close(self) -> None:
        """Release the world. Default: nothing."""
