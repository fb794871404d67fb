"""A synthetic robot for tests, benchmarks and demos, until the hexapod plugin provides the real one.

arc_repertoire: controllers that walk arcs, like the thesis's layer-2 walks: final point (dx, dy) in the
robot frame, final yaw tangent to the arc through the start (tangent to +x there), dyaw = 2 atan2(dy, dx).
Reach defaults to the hexapod's layer-2 descriptor box (x in [-1.25, 1.25] m, y in [-0.8, 0.8] m).

KinematicExecutor: executes the repertoire's prediction plus Gaussian noise; a move that collides by the
planner's rule (enters a wall inflated by the robot radius, or touches the wall itself, or leaves the
arena when bounds are given) is blocked (the robot stays) and counts one collision;
terrain obstacles taller than the foot clearance within foot_reach of the path count one collision
each and shorten the move (the robot stumbles).
"""

from __future__ import annotations

import math

import numpy as np

from qdframe_planning.maps.geometry import border_boxes, inflate, point_box_distance, segment_box_entry
from qdframe_planning.search.mcts import wrap_angle


def arc_repertoire(n: int, seed: int = 0, reach=(1.25, 0.8), min_distance: float = 0.1) -> np.ndarray:
    """(n, 3) actions (dx m, dy m, dyaw rad): arc end points uniform in the reach box, at least min_distance."""
    rng = np.random.default_rng(seed)
    out = np.empty((0, 2))
    while len(out) < n:
        p = rng.uniform(-1.0, 1.0, size=(2 * n, 2)) * np.asarray(reach)
        out = np.vstack([out, p[np.hypot(p[:, 0], p[:, 1]) >= min_distance]])
    d = out[:n]
    return np.column_stack([d, wrap_angle(2 * np.arctan2(d[:, 1], d[:, 0]))])


class KinematicExecutor:
    """execute(action, swing_x) -> (pose (3,), collisions) for a robot that does what actions predicts.

    actions: (n, 3) repertoire; walls: (w, 4) boxes; bounds: the arena (xmin, ymin, xmax, ymax) or None
    for no border; noise: (position m, yaw rad) standard deviations;
    terrain: (centres (m, 3), half_extents (m, 3)) boxes; clearance(x) = max_clearance * (1 - x) m is the
    foot lift at swing parameter x; a terrain box within foot_reach (m) of the path and taller than the
    clearance is one collision; each collision removes `stumble` of the move's length.
    """

    def __init__(self, actions, walls, pose, *, bounds=None, robot_radius=0.2, noise=(0.02, 0.02), terrain=None,
                 max_clearance=0.08, foot_reach=0.05, stumble=0.15, seed=0):
        self.actions = np.asarray(actions, dtype=float)
        raw = np.asarray(walls, dtype=float).reshape(-1, 4)
        if bounds is not None:
            raw = np.vstack([raw, border_boxes(bounds)])
        self.raw_boxes = raw
        self.boxes = inflate(raw, robot_radius)
        self.pose = np.asarray(pose, dtype=float).copy()
        self.foot_reach = foot_reach
        self.noise = noise
        self.max_clearance = max_clearance
        self.stumble = stumble
        centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((0, 3)))
        self.terrain_boxes = np.hstack([centres[:, :2] - half[:, :2], centres[:, :2] + half[:, :2]])
        self.terrain_heights = 2 * half[:, 2]
        self.rng = np.random.default_rng(seed)

    def __call__(self, action: int, swing_x: float):
        x, y, yaw = self.pose
        dx, dy, dyaw = self.actions[action]
        c, s = math.cos(yaw), math.sin(yaw)
        move = np.array([c * dx - s * dy, s * dx + c * dy]) + self.rng.normal(0.0, self.noise[0], 2)
        turn = dyaw + self.rng.normal(0.0, self.noise[1])
        start = self.pose[:2]
        collisions = self._terrain_hits(start, start + move, swing_x)
        move *= max(0.0, 1.0 - self.stumble * collisions)
        end = start + move
        t = segment_box_entry(start[None], end[None], self.boxes)
        hit = ((t > 0) & (t <= 1)).any() or (segment_box_entry(start[None], end[None], self.raw_boxes) <= 1).any()
        if hit:
            collisions += 1
            end, turn = start, 0.0
        self.pose = np.array([end[0], end[1], float(wrap_angle(yaw + turn))])
        return self.pose.copy(), collisions

    def _terrain_hits(self, p0, p1, swing_x) -> int:
        """Number of terrain boxes taller than the clearance within foot_reach of segment p0 -> p1."""
        if len(self.terrain_boxes) == 0:
            return 0
        tall = self.terrain_heights > self.max_clearance * (1.0 - swing_x)
        if not tall.any():
            return 0
        boxes = self.terrain_boxes[tall]
        samples = p0 + np.linspace(0.0, 1.0, 20)[:, None] * (p1 - p0)  # (20, 2) points along the move
        near = (point_box_distance(samples, boxes) < self.foot_reach).any(axis=0)
        return int(near.sum())
