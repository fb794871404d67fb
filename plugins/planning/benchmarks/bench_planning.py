"""Planning time per MCTS call: 1000 iterations, a synthetic arc repertoire, with and without A* guidance.

Run: python plugins/planning/benchmarks/bench_planning.py [--actions 5000] [--calls 20] [--iterations 1000]
The arena is the thesis's obstacle-avoidance layout scaled to 8 x 8 m (a wall from y = 0 to 5.5 m);
each call plans from a different random free pose towards the goal behind the wall. One core.
Wall-clock and CPU (process) seconds per call are printed: on a loaded machine trust the CPU column.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from qdframe_planning.maps.arena import arena_from_dict
from qdframe_planning.search.astar import astar
from qdframe_planning.search.guide import AStarGuide
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner
from qdframe_planning.synthetic import arc_repertoire

ARENA = {"size": [8, 8], "walls": [{"min": [3.8, 0.0], "max": [4.2, 5.5]}], "start": [1.0, 1.0, 0.0],
         "goals": [[7.0, 1.0]]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--actions", type=int, default=5000)
    ap.add_argument("--calls", type=int, default=20)
    ap.add_argument("--iterations", type=int, default=1000)
    args = ap.parse_args()

    arena = arena_from_dict(ARENA)
    grid = arena.occupancy()
    goal = arena.goals[0]
    actions = arc_repertoire(args.actions, seed=0)
    rng = np.random.default_rng(0)
    poses = []
    while len(poses) < args.calls:
        p = np.array([rng.uniform(0.3, 7.7), rng.uniform(0.3, 7.7), rng.uniform(-np.pi, np.pi)])
        if not grid.blocked[grid.cell_of(p[:2])] and np.hypot(*(p[:2] - goal)) > 1.5:
            poses.append(p)

    t0 = time.perf_counter()
    guide = AStarGuide(grid, goal)
    t_guide = time.perf_counter() - t0
    t0 = time.perf_counter()
    astar(grid.blocked, grid.cell_of(arena.start[:2]), grid.cell_of(goal), grid.cell_size)
    t_astar = time.perf_counter() - t0

    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    print(f"repertoire {args.actions} actions, {args.iterations} iterations, {args.calls} calls, 10x10 grid")
    print(f"A* on the grid: {t_astar * 1e3:.2f} ms; guide (cost-to-go + waypoints): {t_guide * 1e3:.2f} ms")
    print(f"{'expansion':>10} {'leaf':>8} {'median s':>9} {'max s':>7} {'cpu median s':>13} {'nodes':>6} {'depth':>5}")
    for expansion, leaf in (("astar", "rollout"), ("uniform", "rollout"), ("astar", "astar"), ("uniform", "astar")):
        cfg = MCTSConfig(iterations=args.iterations, expansion=expansion, leaf=leaf)
        planner = MCTSPlanner(actions, arena.walls, arena.bounds, robot_radius=0.2, config=cfg)
        planner.plan(poses[0], goal, arena.goal_radius, rng=0, guide=guide)  # warm up
        wall, cpu, nodes, depth = [], [], [], []
        for i, pose in enumerate(poses):
            t0, c0 = time.perf_counter(), time.process_time()
            plan = planner.plan(pose, goal, arena.goal_radius, rng=i, guide=guide)
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            nodes.append(plan.nodes)
            depth.append(plan.max_depth)
        print(f"{expansion:>10} {leaf:>8} {np.median(wall):9.3f} {np.max(wall):7.3f} {np.median(cpu):13.3f} "
              f"{np.mean(nodes):6.0f} {np.mean(depth):5.1f}")


if __name__ == "__main__":
    main()
