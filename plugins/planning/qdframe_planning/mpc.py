"""Model-predictive control: plan, execute the first controller, read the real pose, re-plan.

The planner is any run planner of planners.py (mcts.MCTSPlanner, or a plugin's).

The robot is an abstract callable execute(action_index, swing_x) -> (new_pose (3,), collisions)
or (new_pose, collisions, energy): a physics plugin's robot (the hexapod) or
synthetic.KinematicExecutor; without an energy (or with None) a controller costs 1 - x, the
thesis's model. Every step builds a fresh tree
from the pose the executor reports; a swing policy picks x for every executed controller and learns
from the collisions, and a planner with ``observe(action, pose_before, pose_after)`` (rte.py) learns
from each controller's real move. An episode ends "reached" within goal_radius of the goal, "step_cap" after
max_steps controllers, or "unreachable" when A* finds no grid path (checked before the first step
and from every pose reached). run_goals visits an arena's goals in order, each from where the
previous episode ended, with one swing policy throughout.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from qdframe_planning.adapt.adaptations import SwingPolicy, make_swing_policy
from qdframe_planning.search.astar import astar
from qdframe_planning.adapt.bo import energy_per_step
from qdframe_planning.maps.grid import OccupancyGrid
from qdframe_planning.search.guide import AStarGuide
from qdframe_planning.search.planners import RunPlanner

Execute = Callable[[int, float], tuple]  # execute(action, x) -> (pose (3,), collisions[, energy])


@dataclass(frozen=True)
class Step:
    """One executed controller: pose after it (3,), the prediction (3,), swing x, collisions, energy."""

    action: int
    swing_x: float
    pose: np.ndarray
    predicted_pose: np.ndarray
    collisions: int
    energy: float
    plan_seconds: float


@dataclass
class Episode:
    """status: "reached" | "step_cap" | "unreachable"; astar_path: (k, 2) m at the start, or None."""

    status: str
    message: str
    start: np.ndarray
    goal: np.ndarray
    astar_path: np.ndarray | None
    steps: list[Step] = field(default_factory=list)

    @property
    def poses(self) -> np.ndarray:
        """(n + 1, 3) the start and the pose after each controller."""
        return np.vstack([self.start] + [s.pose for s in self.steps])

    @property
    def swing(self) -> np.ndarray:
        return np.array([s.swing_x for s in self.steps])

    @property
    def collisions(self) -> int:
        return int(sum(s.collisions for s in self.steps))

    @property
    def energy(self) -> float:
        return float(sum(s.energy for s in self.steps))


def run_mpc(planner: RunPlanner, grid: OccupancyGrid, start, goal, goal_radius: float, execute: Execute,
            *, swing: str | SwingPolicy = "bo", max_steps: int = 50, seed=0) -> Episode:
    """Drive from start (x, y, yaw) to goal (x, y) with planner on grid; seed: int or numpy Generator."""
    start = np.asarray(start, dtype=float).reshape(3)
    goal = np.asarray(goal, dtype=float).reshape(2)
    policy = make_swing_policy(swing) if isinstance(swing, str) else swing
    rng = np.random.default_rng(seed)
    rows, cols = grid.shape

    goal_cell = grid.cell_of(goal)
    if grid.blocked[goal_cell]:
        return Episode("unreachable", f"goal ({goal[0]:g}, {goal[1]:g}) lies in a blocked cell of the "
                       f"{cols}x{rows} grid: it is closer than the robot radius to a wall, or the grid is too "
                       "coarse", start, goal, None)
    start_cell = grid.nearest_free(grid.cell_of(start[:2]))
    path = astar(grid.blocked, start_cell, goal_cell, grid.cell_size)
    if path is None:
        return Episode("unreachable", f"no path from ({start[0]:g}, {start[1]:g}) to goal "
                       f"({goal[0]:g}, {goal[1]:g}): A* found none on the {cols}x{rows} grid", start, goal, None)
    centres = grid.centres()
    episode = Episode("step_cap", f"goal not reached in {max_steps} controllers", start, goal,
                      centres[path.cells[:, 0], path.cells[:, 1]])
    guide = AStarGuide(grid, goal)
    observe = getattr(planner, "observe", None)  # a planner that learns from what the robot did
    pose = start
    for _ in range(max_steps):
        if np.hypot(*(pose[:2] - goal)) <= goal_radius:
            break
        if not guide.reachable(pose[:2]):
            episode.status = "unreachable"
            episode.message = f"no grid path to the goal from ({pose[0]:g}, {pose[1]:g}) where the robot ended"
            return episode
        t0 = time.perf_counter()
        plan = planner.plan(pose, goal, goal_radius, rng, guide)
        seconds = time.perf_counter() - t0
        x = policy.suggest()
        pose_before = pose
        new_pose, collisions, *energy = execute(plan.action, x)
        pose = np.asarray(new_pose, dtype=float).reshape(3)
        energy = energy[0] if energy and energy[0] is not None else energy_per_step(x)
        if not np.isfinite(pose).all():
            raise ValueError(f"the executor returned a non-finite pose {pose.tolist()} for action {plan.action}")
        policy.observe(x, collisions)
        if observe is not None:
            observe(plan.action, pose_before, pose)
        episode.steps.append(Step(plan.action, x, pose, plan.predicted_pose, int(collisions),
                                  float(energy), seconds))
    if np.hypot(*(pose[:2] - goal)) <= goal_radius:
        episode.status = "reached"
        episode.message = f"goal reached in {len(episode.steps)} controllers"
    return episode


def run_goals(planner: RunPlanner, grid: OccupancyGrid, start, goals, goal_radius: float, execute: Execute,
              *, swing: str | SwingPolicy = "bo", max_steps: int = 50, seed=0) -> list[Episode]:
    """One Episode per goal (g, 2), in order; each starts at the pose where the previous one ended."""
    policy = make_swing_policy(swing) if isinstance(swing, str) else swing
    rng = np.random.default_rng(seed)
    pose = np.asarray(start, dtype=float).reshape(3)
    episodes = []
    for goal in np.asarray(goals, dtype=float).reshape(-1, 2):
        episode = run_mpc(planner, grid, pose, goal, goal_radius, execute, swing=policy, max_steps=max_steps,
                          seed=rng)
        episodes.append(episode)
        pose = episode.poses[-1]
    return episodes
