"""The robot contract: what downstream plugins (planners) may ask of a robot plugin.

A robot plugin registers, under kind ``robot``, a class with keyword-only, annotated parameters
(like every component) implementing:

    radius: float                       the robot's footprint radius, m (planners inflate walls)
    adaptable: dict[str, (low, high)]   the parameters an adaptation may set per controller (a
                                        legged robot's swing height, a rover's speed), with their
                                        ranges; {} for none
    build(walls, obstacles) -> None     the world, once: walls and obstacles are lists of boxes,
                                        each (centre (3,), half_extents (3,)) in m
    execute(genome, pose, **params) -> Step
                                        run one repertoire controller (genome as stored in the
                                        repertoire) from world pose (x, y, yaw) in m, m, rad, with
                                        values for some of ``adaptable`` (the others at defaults)
    close() -> None

A planner also needs each controller's predicted displacement: the repertoire's descriptor
(final x, y in the start frame, m) and an extra named ``yaw`` (final heading in the start frame,
rad) that the task returns. A robot that executes a run's controllers usually takes that run's
folder as a parameter (``walks: RUN``) and reads the task it was evolved with: ``run_task``.

The core knows nothing more about robots; a planner knows a robot only through this contract
and a repertoire's run folder.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from qdframe.errors import UserError
from qdframe.storage.results import RunDir, check_complete

BoxSpec = tuple[Sequence[float], Sequence[float]]


@dataclass(frozen=True)
class Step:
    """The outcome of one executed controller.

    pose: (3,) world (x, y, yaw) after it, m, m, rad; collisions: contacts with obstacles
    during it (count); wall_contacts: contacts with walls (count); valid: False when the robot
    flipped or left the ground; energy: what the controller cost, in the robot's own units
    (None: the robot does not say); seconds: the simulated time it took, s (None: not said).
    """

    pose: np.ndarray
    collisions: int
    wall_contacts: int
    valid: bool
    energy: float | None = None
    seconds: float | None = None


class Robot:
    radius: float
    adaptable: dict[str, tuple[float, float]] = {}

    def build(self, walls: Sequence[BoxSpec], obstacles: Sequence[BoxSpec]) -> None:
        raise NotImplementedError

    def execute(self, genome: np.ndarray, pose: Sequence[float], **params: float) -> Step:
        raise NotImplementedError

    def close(self) -> None:
        """Release the world. Default: nothing."""


def run_task(run_dir: str | Path, types: Sequence[str] = ()) -> dict:
    """The task section (``type`` and parameters) of the recipe a complete run folder was made
    with: what a robot needs to execute that run's controllers as they were evolved. ``types``:
    the task types the robot can execute (UserError naming the run otherwise)."""
    run = RunDir(check_complete(Path(run_dir), "walks"))
    recipe = run.read_recipe()
    task = recipe.get("task") if isinstance(recipe, dict) else None
    if not isinstance(task, dict) or "type" not in task:
        raise UserError(f"{run_dir}: recipe.yaml has no task section")
    if types and task["type"] not in types:
        raise UserError(f"{run_dir}: a run of task {task['type']}; this robot executes "
                        f"{' or '.join(types)} controllers")
    return task
