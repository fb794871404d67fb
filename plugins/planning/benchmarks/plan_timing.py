"""Planning time per MPC step on a real repertoire: MCTS from 20 random free poses of an arena.

python plugins/planning/benchmarks/plan_timing.py RUN_DIR [--arena recipes/arenas/wall.yaml]
    [--iterations 1000] [--radius 0.309]
Prints median wall and CPU seconds per plan for A*-guided and uniform expansion (rollout leaves).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from qdframe_planning import AStarGuide, MCTSConfig, MCTSPlanner, load_arena
from qdframe_planning.repertoire import load_actions


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--arena", default="recipes/arenas/wall.yaml")
    ap.add_argument("--iterations", type=int, default=1000)
    ap.add_argument("--radius", type=float, default=0.309)
    ap.add_argument("--poses", type=int, default=20)
    args = ap.parse_args()
    actions, _ = load_actions(args.run_dir)
    arena = load_arena(args.arena)
    grid = arena.occupancy((10, 10), args.radius)
    guide = AStarGuide(grid, arena.goals[0])
    rng = np.random.default_rng(0)
    poses = []
    x0, y0, x1, y1 = arena.bounds
    while len(poses) < args.poses:
        p = np.array([rng.uniform(x0 + 0.5, x1 - 0.5), rng.uniform(y0 + 0.5, y1 - 0.5), rng.uniform(-np.pi, np.pi)])
        if not grid.blocked[grid.cell_of(p[:2])]:
            poses.append(p)
    print(f"{len(actions)} actions, {args.iterations} iterations, {args.poses} poses, arena {args.arena}")
    for expansion in ("astar", "uniform"):
        planner = MCTSPlanner(actions, arena.walls, arena.bounds, args.radius,
                              MCTSConfig(iterations=args.iterations, expansion=expansion))
        wall, cpu = [], []
        for i, p in enumerate(poses):
            t0, c0 = time.perf_counter(), time.process_time()
            planner.plan(p, arena.goals[0], arena.goal_radius, i, guide)
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        print(f"{expansion}: median {np.median(wall):.3f} s wall, {np.median(cpu):.3f} s CPU per plan")


if __name__ == "__main__":
    main()
