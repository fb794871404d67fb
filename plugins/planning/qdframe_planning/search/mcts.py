"""Monte Carlo tree search over a repertoire of controllers, with simple progressive widening.

State: pose (x, y, yaw) in metres and radians in the world frame. Action i of the repertoire,
actions[i] = (dx, dy, dyaw), moves the robot by (dx, dy) in its own frame (x forward) and turns it by
dyaw; the predicted next pose rotates (dx, dy) by the current yaw.

Rewards: r_goal when the predicted landing point is within goal_radius of the goal, r_collision when
the straight segment from the current to the predicted position crosses a wall inflated by the robot
radius or leaves the arena (shrunk by the radius). Both end the episode (collision first when both
happen on one move), in the tree and in rollouts; every other move earns 0. Returns are discounted.

Leaf evaluation: one rollout of uniformly random actions (thesis; vectorised with numpy), or, with
leaf="astar", the A* estimate r_goal * discount ** (max(moves, 1) - 1) where moves is the guide's
path length to the goal (minus goal_radius) divided by the repertoire's stride (90th percentile of the
actions' displacement lengths): a value function that sees goals beyond the rollout horizon.

Selection (UCT, the thesis's form): argmax over children of v + C sqrt(ln N / n), where v is the child's
mean discounted return, n its visit count and N its parent's. Simple progressive widening: a node with
N visits gets a new child when N == 0 or N ** alpha > #children. Expansion picks the new action
uniformly at random among the actions not yet tried at that node (expansion="uniform"), or
(expansion="astar") samples `candidates` actions and keeps the untried one whose predicted landing
point is nearest the next A* waypoint, skipping landings inside inflated walls.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Literal

import numpy as np

from qdframe_planning.maps.geometry import border_boxes, inflate, points_in_boxes, segment_box_entry
from qdframe_planning.search.guide import AStarGuide

@dataclass(frozen=True)
class MCTSConfig:
    """MCTS + UCT with simple progressive widening, A*-guided or uniform expansion (the thesis's planner).

    The planner component ``mcts`` (planners.py): build() gives the MCTSPlanner of a run (the
    module docstring gives the rules these parameters enter).

    Parameters:
        iterations: tree iterations per plan, one plan per executed controller (iterations, >= 1)
        exploration: UCT's exploration constant C in v + C sqrt(ln N / n); ``C`` is accepted for
            it in plan files (reward units, unchecked)
        alpha: progressive widening's exponent: a node of N visits gets a new child while
            N ** alpha > its children (exponent, 0 < alpha <= 1)
        discount: the return's discount per move (factor, 0 < discount <= 1)
        rollout_depth: random moves per rollout at a leaf (moves, >= 0)
        r_goal: reward of a move landing within the goal radius; ends the episode (reward units,
            unchecked)
        r_collision: reward of a move crossing an inflated wall or leaving the arena; ends the
            episode (reward units, unchecked)
        candidates: actions sampled per A*-guided expansion, the untried one landing nearest the
            next A* waypoint kept (actions, >= 1)
        expansion: the new child's action: ``astar`` (guided by the A* path) or ``uniform``
            (random among the untried); astar needs a guide in the plan
        leaf: a leaf's value: ``rollout`` (one random rollout, the thesis's) or ``astar`` (the
            A* distance's estimate); astar needs a guide in the plan
    """

    iterations: int = 1000
    exploration: float = 200.0
    alpha: float = 0.5
    discount: float = 0.9
    rollout_depth: int = 20
    r_goal: float = 1000.0
    r_collision: float = -1.0
    candidates: int = 100
    expansion: Literal["astar", "uniform"] = "astar"
    leaf: Literal["rollout", "astar"] = "rollout"

    aliases = {"C": "exploration"}  # the thesis's name of the exploration constant (not a field)

    def __post_init__(self):
        if self.iterations < 1 or self.rollout_depth < 0 or self.candidates < 1:
            raise ValueError("iterations and candidates must be >= 1, rollout_depth >= 0")
        if not (0 < self.discount <= 1 and 0 < self.alpha <= 1):
            raise ValueError("discount and alpha must be in (0, 1]")
        if self.expansion not in ("astar", "uniform") or self.leaf not in ("rollout", "astar"):
            raise ValueError(f"expansion must be astar|uniform, leaf rollout|astar: {self.expansion}, {self.leaf}")

    @property
    def needs_guide(self) -> bool:
        return self.expansion == "astar" or self.leaf == "astar"

    def build(self, actions, walls, bounds, robot_radius: float) -> "MCTSPlanner":
        """The planner of one run: actions (n, 3), walls (w, 4), bounds (4,), robot_radius (m)."""
        return MCTSPlanner(actions, walls, bounds, robot_radius, self)


@dataclass(frozen=True)
class SearchResult:
    """Result of one search. root_actions/visits/values: (k,) per root child, in expansion order."""

    action: int
    predicted_pose: np.ndarray
    root_actions: np.ndarray
    root_visits: np.ndarray
    root_values: np.ndarray
    nodes: int
    max_depth: int
    seconds: float


def wrap_angle(a):
    """Angle(s) wrapped to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


class MCTSPlanner:
    """Plans with a repertoire actions (n, 3) = (dx m, dy m, dyaw rad) in an arena.

    walls: (w, 4) boxes (xmin, ymin, xmax, ymax); bounds: (xmin, ymin, xmax, ymax) of the arena;
    robot_radius (m) inflates the walls and shrinks the arena for collision checks.
    """

    def __init__(self, actions, walls, bounds, robot_radius: float = 0.2, config: MCTSConfig = MCTSConfig()):
        self.actions = np.asarray(actions, dtype=float).reshape(-1, 3)
        if len(self.actions) == 0:
            raise ValueError("the repertoire has no actions")
        self.config = config
        self.raw_boxes = np.vstack([np.asarray(walls, dtype=float).reshape(-1, 4), border_boxes(bounds)])
        self.boxes = inflate(self.raw_boxes, robot_radius)
        self._both = np.vstack([self.boxes, self.raw_boxes])  # one slab test for both kinds
        self.set_actions(self.actions)

    def set_actions(self, actions) -> None:
        """Plan with these predicted displacements (n, 3) of the same n controllers from now on."""
        self.actions = np.asarray(actions, dtype=float).reshape(-1, 3)
        self.stride = float(np.quantile(np.hypot(self.actions[:, 0], self.actions[:, 1]), 0.9))
        # complex forms for the vectorised paths: a move rotates by multiplication with exp(i yaw)
        self._move = self.actions[:, 0] + 1j * self.actions[:, 1]  # (n,) displacement, robot frame
        self._turn = np.exp(1j * self.actions[:, 2])  # (n,) heading change

    def predict(self, pose, action: int) -> np.ndarray:
        """(3,) pose after executing action from pose, as the repertoire predicts it."""
        x, y, yaw = pose
        dx, dy, dyaw = self.actions[action]
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([x + c * dx - s * dy, y + s * dx + c * dy, float(wrap_angle(yaw + dyaw))])

    def collides(self, p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
        """(m,) bool for segments p0 (m, 2) -> p1 (m, 2).

        A segment collides when it enters an inflated box from outside, or touches a raw wall. A segment
        that starts inside an inflated box (a robot already too close to a wall) may thus move away.
        """
        t = segment_box_entry(p0, p1, self._both)
        b = len(self.boxes)
        entering = (t[:, :b] > 0.0) & (t[:, :b] <= 1.0)  # t = 0: starts inside or on the border
        return entering.any(axis=1) | (t[:, b:] <= 1.0).any(axis=1)

    def plan(self, pose, goal, goal_radius: float, rng, guide: AStarGuide | None = None) -> SearchResult:
        """Search from pose (3,) towards goal (2,); rng: numpy Generator or seed. Most visited root action."""
        t_start = time.perf_counter()
        rng = np.random.default_rng(rng)
        cfg = self.config
        if cfg.needs_guide and guide is None:
            raise ValueError(f"expansion={cfg.expansion!r}, leaf={cfg.leaf!r} need an AStarGuide")
        expand_guide = guide if cfg.expansion == "astar" else None
        goal = np.asarray(goal, dtype=float).reshape(2)
        n_actions = len(self.actions)
        cap = cfg.iterations + 1
        poses = np.zeros((cap, 3))
        visits = np.zeros(cap)
        value_sum = np.zeros(cap)
        reward = np.zeros(cap)
        terminal = np.zeros(cap, dtype=bool)
        action_of = np.full(cap, -1)
        children: list[list[int]] = [[]]
        depth = [0]
        poses[0] = pose
        n_nodes = 1

        for _ in range(cfg.iterations):
            node, path = 0, [0]
            while True:
                kids = children[node]
                if (visits[node] == 0 or visits[node] ** cfg.alpha > len(kids)) and len(kids) < n_actions:
                    a = self._expand(poses[node], kids, action_of, expand_guide, rng)
                    child = n_nodes
                    n_nodes += 1
                    new = self.predict(poses[node], a)
                    if self.collides(poses[node, None, :2], new[None, :2])[0]:
                        poses[child], reward[child], terminal[child] = poses[node], cfg.r_collision, True
                    else:
                        poses[child] = new
                        if math.hypot(new[0] - goal[0], new[1] - goal[1]) <= goal_radius:
                            reward[child], terminal[child] = cfg.r_goal, True
                    action_of[child] = a
                    kids.append(child)
                    children.append([])
                    depth.append(depth[node] + 1)
                    path.append(child)
                    ret = reward[child]
                    if not terminal[child]:
                        ret += cfg.discount * self._leaf_value(poses[child], goal, goal_radius, rng, guide)
                    break
                kid = np.array(kids)
                n = visits[kid]
                uct = value_sum[kid] / n + cfg.exploration * np.sqrt(math.log(visits[node]) / n)
                node = kids[int(np.argmax(uct))]
                path.append(node)
                if terminal[node]:
                    ret = reward[node]
                    break
            for k, i in enumerate(reversed(path)):  # ret: discounted return from the edge into i
                if k:
                    ret = reward[i] + cfg.discount * ret
                visits[i] += 1
                value_sum[i] += ret

        kids = np.array(children[0])
        mean = value_sum[kids] / visits[kids]
        best = kids[np.lexsort((-mean, -visits[kids]))[0]]
        return SearchResult(
            action=int(action_of[best]),
            predicted_pose=self.predict(pose, int(action_of[best])),
            root_actions=action_of[kids].copy(),
            root_visits=visits[kids].astype(int),
            root_values=mean,
            nodes=n_nodes,
            max_depth=max(depth),
            seconds=time.perf_counter() - t_start,
        )

    def _expand(self, pose, kids, action_of, guide, rng) -> int:
        """A new action for a node at pose whose children are kids (node ids)."""
        tried = action_of[kids] if kids else np.zeros(0, dtype=int)
        if guide is None:
            while True:
                a = int(rng.integers(len(self.actions)))
                if a not in tried:
                    return a
        cand = rng.integers(len(self.actions), size=self.config.candidates)
        cand = cand[(cand[:, None] != tried[None, :]).all(axis=1)]
        if len(cand) == 0:
            cand = np.setdiff1d(np.arange(len(self.actions)), tried)
        x, y, yaw = pose
        land = complex(x, y) + complex(math.cos(yaw), math.sin(yaw)) * self._move[cand]
        w = guide.waypoint(pose[:2])
        dist = np.abs(land - complex(w[0], w[1]))
        clear = ~points_in_boxes(np.stack([land.real, land.imag], axis=-1), self.boxes).any(axis=1)
        if clear.any():  # when every candidate lands in a wall, take the nearest anyway
            dist = np.where(clear, dist, np.inf)
        return int(cand[int(np.argmin(dist))])

    def _leaf_value(self, pose, goal, goal_radius, rng, guide) -> float:
        """Estimated discounted return from a new node at pose: a rollout or the A* estimate."""
        cfg = self.config
        if cfg.leaf == "astar":
            moves = max(guide.distance(pose[:2]) - goal_radius, 0.0) / self.stride
            return cfg.r_goal * cfg.discount ** (max(moves, 1.0) - 1.0) if math.isfinite(moves) else 0.0
        return self._rollout(pose, goal, goal_radius, rng)

    def _rollout(self, pose, goal, goal_radius, rng) -> float:
        """Discounted return of rollout_depth uniformly random moves from pose (vectorised)."""
        cfg = self.config
        depth = cfg.rollout_depth
        idx = rng.integers(len(self.actions), size=depth)
        heading = np.empty(depth, dtype=complex)  # exp(i yaw) before each move
        heading[0] = complex(math.cos(pose[2]), math.sin(pose[2]))
        heading[1:] = self._turn[idx[:-1]]
        np.cumprod(heading, out=heading)
        pts = np.empty(depth + 1, dtype=complex)  # positions x + iy before and after each move
        pts[0] = complex(pose[0], pose[1])
        pts[1:] = heading * self._move[idx]
        np.cumsum(pts, out=pts)
        xy = np.stack([pts.real, pts.imag], axis=-1)
        hit = self.collides(xy[:-1], xy[1:])
        done = np.abs(pts[1:] - complex(goal[0], goal[1])) <= goal_radius
        event = hit | done
        if not event.any():
            return 0.0
        t = int(np.argmax(event))
        r = cfg.r_collision if hit[t] else cfg.r_goal
        return r * cfg.discount ** t
