"""A plugin of the planning plugin, outside its package: a planner and an adaptation of its own.

Planner ``astar_follow``: plain A* path following. From the pose, every action's landing point is
predicted (the repertoire's displacement rotated by the yaw); among the actions whose straight
segment neither enters a wall inflated by the robot radius nor leaves the arena shrunk by it, the one
landing nearest the next A* waypoint is taken (a segment starting inside an inflated wall may move
away from it, never touch the wall itself) (``lookahead`` waypoints ahead). No search, no
randomness. Adaptation ``collision_step``: x starts at 0.4 (the lowest swing), drops by ``step``
after a controller with collisions and rises by ``step`` after one without, within [0, 0.4].

Loaded by a plan file's ``plugins: [astar_follower]`` with this folder on the Python path.
"""

from dataclasses import dataclass

import numpy as np

from qdframe.plugins import hookimpl
from qdframe_planning.maps.geometry import border_boxes, inflate, segment_box_entry


@dataclass(frozen=True)
class Decision:
    action: int
    predicted_pose: np.ndarray


class FollowRun:
    """The follower of one run: actions (n, 3), walls (w, 4), bounds (4,), robot_radius (m)."""

    def __init__(self, actions, walls, bounds, robot_radius, lookahead):
        self.actions = np.asarray(actions, dtype=float)
        raw = np.vstack([np.asarray(walls, dtype=float).reshape(-1, 4), border_boxes(bounds)])
        self.boxes = np.vstack([inflate(raw, robot_radius), raw])
        self.n = len(raw)
        self.lookahead = lookahead

    def plan(self, pose, goal, goal_radius, rng, guide):
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        dx, dy, dyaw = self.actions.T
        land = np.column_stack([x + c * dx - s * dy, y + s * dx + c * dy])
        grid = guide.grid
        target = np.asarray(pose[:2], dtype=float)
        for _ in range(self.lookahead):
            cell = grid.nearest_free(grid.cell_of(target))
            target = guide.waypoints[cell] if cell is not None else guide.goal
        t = segment_box_entry(np.repeat([[x, y]], len(land), axis=0), land, self.boxes)
        # entering an inflated box, or touching a wall itself (a start too close to one may move away)
        clear = ~(((t[:, :self.n] > 0.0) & (t[:, :self.n] <= 1.0)).any(axis=1) | (t[:, self.n:] <= 1.0).any(axis=1))
        dist = np.hypot(*(land - target).T)
        if not clear.any():
            raise RuntimeError(f"every action from {np.round(pose, 3).tolist()} crosses a wall")
        a = int(np.argmin(np.where(clear, dist, np.inf)))
        turn = (yaw + dyaw[a] + np.pi) % (2 * np.pi) - np.pi
        return Decision(a, np.array([land[a, 0], land[a, 1], turn]))


class AStarFollow:
    """Plain A* path following: the clear action landing nearest the next A* waypoint."""

    def __init__(self, *, lookahead: int = 1):
        if lookahead < 1:
            raise ValueError(f"lookahead must be >= 1, got {lookahead}")
        self.lookahead = lookahead

    def build(self, actions, walls, bounds, robot_radius):
        return FollowRun(actions, walls, bounds, robot_radius, self.lookahead)


class CollisionStep:
    """x starts at 0.4, drops by step after a controller with collisions, rises by step after one without."""

    def __init__(self, *, step: float = 0.1):
        if not 0 < step <= 0.4:
            raise ValueError(f"step must be in (0, 0.4], got {step}")
        self.step, self.x = step, 0.4

    def suggest(self) -> float:
        return self.x

    def observe(self, x, collisions):
        self.x = float(np.clip(x - self.step if collisions else x + self.step, 0.0, 0.4))


@hookimpl
def qdframe_register(registry):
    registry.add("planner", "astar_follow", AStarFollow)
    registry.add("adaptation", "collision_step", CollisionStep)
