"""The studies behind the tables of docs/planning.md, rerunnable.

python plugins/planning/benchmarks/studies.py exploration   # C on known-answer rooms (~1 min)
python plugins/planning/benchmarks/studies.py bo            # BO hyperparameters on a step terrain (1 s)
python plugins/planning/benchmarks/studies.py mpc [--seeds 10]  # MPC on the wall and uneven arenas (~5 min)
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from qdframe_planning.maps.arena import arena_from_dict
from qdframe_planning.adapt.bo import GaussianProcess, SwingHeightBO
from qdframe_planning.search.guide import AStarGuide
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner
from qdframe_planning.mpc import run_mpc
from qdframe_planning.search.exhaustive import shortest_first_moves
from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire

ROOMS = [  # (wall box, start pose, goal) in a 3 x 3 m room
    ([1.4, 0.7, 1.6, 1.3], [1.0, 1.0, 0.0], [2.0, 1.0]),
    ([1.4, 0.5, 1.6, 2.0], [1.0, 1.0, 0.0], [2.0, 1.0]),
    ([1.4, 0.5, 1.6, 2.0], [1.0, 1.5, 0.0], [2.0, 1.5]),
    ([1.4, 0.0, 1.6, 1.6], [1.0, 1.0, 0.0], [2.0, 1.0]),
    ([1.2, 0.4, 1.8, 1.6], [0.7, 0.9, 0.0], [2.3, 0.9]),
]
WALL = {"size": [8, 8], "walls": [{"min": [3.8, 0.0], "max": [4.2, 5.5]}], "start": [1.0, 1.0, 0.0],
        "goals": [[7.0, 1.0]]}
UNEVEN = {"size": [8, 3], "terrain": [{"min": [2.5, 0.0], "max": [5.5, 3.0], "spacing": 0.1,
                                       "size": [0.04, 0.08], "height": [0.01, 0.07], "seed": 2}],
          "start": [0.6, 1.5, 0.0], "goals": [[7.4, 1.5]]}


def exploration(seeds: int) -> None:
    angles = np.arange(8) * np.pi / 4
    actions = np.column_stack([0.5 * np.cos(angles), 0.5 * np.sin(angles), np.zeros(8)])
    print("fraction of seeds whose first move starts a shortest path (8 moves of 0.5 m, 1000 iterations)")
    print(f"{'wall':>22} {'start':>12} {'moves':>5}  " + " ".join(f"{e[0]}{c:>5}" for e in ("uniform", "astar")
                                                               for c in (50, 200, 500)))
    for wall, start, goal in ROOMS:
        arena = arena_from_dict({"size": [3, 3], "walls": [{"min": wall[:2], "max": wall[2:]}],
                                 "start": start, "goals": [goal]})
        guide = AStarGuide(arena.occupancy((12, 12), robot_radius=0.1), goal)
        planner = MCTSPlanner(actions, arena.walls, arena.bounds, robot_radius=0.1)
        depth, best = shortest_first_moves(planner, start, goal, 0.25)
        rates = []
        for expansion in ("uniform", "astar"):
            for c in (50.0, 200.0, 500.0):
                planner.config = MCTSConfig(iterations=1000, expansion=expansion, exploration=c)
                hits = [planner.plan(start, goal, 0.25, rng=s, guide=guide).action in best for s in range(seeds)]
                rates.append(np.mean(hits))
        print(f"{str(wall):>22} {str(start[:2]):>12} {depth:>5}  " + " ".join(f"{r:6.1f}" for r in rates))


def bo() -> None:
    def collisions(x, t):
        return (4 if x > 0.25 else (1 if x > 0.15 else 0)) if 5 <= t < 15 else 0

    print("suggested x; terrain on steps 5-14 (4 collisions above x = 0.25, 1 in (0.15, 0.25])")
    for params in ((0.1, 0.04, 0.01), (0.1, 0.09, 0.01), (0.15, 0.09, 0.01), (0.05, 0.09, 0.01)):
        opt = SwingHeightBO(gp=GaussianProcess(*params))
        xs = []
        for t in range(25):
            x = opt.suggest()
            opt.observe(x, collisions(x, t))
            xs.append(x)
        fmt = " ".join(f"{x:.2f}" for x in xs)
        print(f"l, s2, n2 = {params}: {fmt}")


def mpc(seeds: int) -> None:
    actions = arc_repertoire(5000, seed=0)
    arena = arena_from_dict(WALL)
    grid = arena.occupancy()
    print(f"wall arena, 5000 arcs, 1000 iterations, cap 40, {seeds} seeds")
    for expansion, leaf in (("astar", "rollout"), ("uniform", "rollout"), ("astar", "astar"), ("uniform", "astar")):
        planner = MCTSPlanner(actions, arena.walls, arena.bounds, config=MCTSConfig(expansion=expansion, leaf=leaf))
        rows = []
        for s in range(seeds):
            executor = KinematicExecutor(actions, arena.walls, arena.start, bounds=arena.bounds, seed=s)
            c0 = time.process_time()
            ep = run_mpc(planner, grid, arena.start, arena.goals[0], arena.goal_radius, executor,
                         swing="max_swing", max_steps=40, seed=s)
            rows.append((ep.status == "reached", len(ep.steps), ep.collisions,
                         (time.process_time() - c0) / max(len(ep.steps), 1)))
        r = np.array(rows)
        ok = r[:, 0] == 1
        steps = f"{np.median(r[ok, 1]):.0f}" if ok.any() else "-"
        print(f"{expansion:>8} {leaf:>8}: reached {ok.sum()}/{seeds}, controllers {steps}, "
              f"collisions {r[:, 2].sum():.0f}, CPU s/step {np.median(r[:, 3]):.3f}")
    arena = arena_from_dict(UNEVEN)
    grid = arena.occupancy()
    print(f"uneven strip, 5000 arcs, 1000 iterations, cap 40, {seeds} seeds (medians)")
    for policy in ("bo", "min_swing", "max_swing"):
        planner = MCTSPlanner(actions, arena.walls, arena.bounds)
        rows = []
        for s in range(seeds):
            executor = KinematicExecutor(actions, arena.walls, arena.start, bounds=arena.bounds, seed=s,
                                         terrain=arena.terrain_obstacles())
            ep = run_mpc(planner, grid, arena.start, arena.goals[0], arena.goal_radius, executor,
                         swing=policy, max_steps=40, seed=s)
            rows.append((ep.status == "reached", len(ep.steps), ep.collisions, ep.energy, ep.swing.mean()))
        r = np.array(rows)
        print(f"{policy:>10}: reached {r[:, 0].sum():.0f}/{seeds}, controllers {np.median(r[:, 1]):.0f}, "
              f"collisions {np.median(r[:, 2]):.1f}, energy {np.median(r[:, 3]):.2f}, "
              f"energy/step {np.median(r[:, 3] / r[:, 1]):.3f}, mean x {np.median(r[:, 4]):.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", choices=("exploration", "bo", "mpc"))
    ap.add_argument("--seeds", type=int, default=10)
    args = ap.parse_args()
    if args.study == "exploration":
        exploration(args.seeds)
    elif args.study == "bo":
        bo()
    else:
        mpc(args.seeds)


if __name__ == "__main__":
    main()
