"""Exhaustive breadth-first search over action sequences: the reference answer for small problems.

Uses the planner's own model (predict and collides, yaw ignored: for repertoires whose actions do
not turn). Positions equal to 1 mm are merged, so the frontier stays small for lattice-like moves.
"""

from __future__ import annotations

import numpy as np

from qdframe_planning.search.mcts import MCTSPlanner


def shortest_first_moves(planner: MCTSPlanner, start, goal, radius: float, max_depth: int = 8):
    """(depth, set of first actions) of the shortest collision-free sequences landing within radius of goal.

    Raises ValueError when no sequence of at most max_depth moves reaches the goal, or an action turns.
    """
    if np.any(planner.actions[:, 2] != 0):
        raise ValueError("the reference search handles only actions that do not turn (dyaw = 0)")
    n = len(planner.actions)
    goal = np.asarray(goal, dtype=float)
    poses, firsts = np.asarray(start, dtype=float)[None, :2], np.array([-1])
    for depth in range(1, max_depth + 1):
        nxt = (poses[:, None, :] + planner.actions[None, :, :2]).reshape(-1, 2)
        src = np.repeat(poses, n, axis=0)
        first = np.repeat(firsts, n) if depth > 1 else np.arange(n)
        ok = ~planner.collides(src, nxt)
        done = ok & (np.hypot(*(nxt - goal).T) <= radius)
        if done.any():
            return depth, set(first[done].tolist())
        uniq, inv = np.unique(np.round(nxt[ok], 3), axis=0, return_inverse=True)
        pairs = sorted({(int(i), int(f)) for i, f in zip(inv.ravel(), first[ok])})
        poses = uniq[[i for i, _ in pairs]]
        firsts = np.array([f for _, f in pairs])
    raise ValueError(f"no sequence of at most {max_depth} moves reaches the goal")
