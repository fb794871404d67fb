"""MCTS alone (uniform expansion, random rollouts, no A*) on the thesis's wall task, against the
arena's size in strides: when does it reach the goal behind the wall, as the thesis says it does?

The wall arena of docs/planning.md (8 x 8 m, a wall from the floor to 5.5 m at x = 4 m, start
(1, 1), goal (7, 1)) scaled by each factor (walls, start, goal and size alike; the goal radius
and the robot stay), driven by model-predictive control with the kinematic robot and an arc
repertoire of the hexapod's reach (strides up to 1.5 m). Every variant gets the same seeds.

Prints per scale and rollout depth: reached / seeds, controllers (median of the reached),
path length over the A* optimum, and the share of rollouts from the start pose that earn the
goal reward (the only signal MCTS alone has), then the A*-guided planner as the reference.
With ``--repertoire RUN`` the actions are a layer-2 run's controllers (descriptor and yaw extra)
instead of the arcs, executed by the same kinematic robot.
Usage: python mcts_alone.py [--seeds 5] [--scales 0.4 0.6 0.8 1.0] [--depths 20 50] [--iterations 10000]
       [--repertoire RUN]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from qdframe_planning.maps.arena import arena_from_dict
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner
from qdframe_planning.mpc import run_mpc
from qdframe_planning.outputs import astar_optimum, path_length
from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire

RADIUS = 0.2  # m, the robot
GOAL_RADIUS = 0.25  # m
MAX_STEPS = 40


def wall_arena(scale: float):
    """The docs' wall arena scaled by scale (the goal radius is not scaled)."""
    s = float(scale)
    return arena_from_dict({"size": [8 * s, 8 * s], "walls": [{"min": [3.8 * s, 0.0], "max": [4.2 * s, 5.5 * s]}],
                            "start": [1.0 * s, 1.0 * s, 0.0], "goals": [[7.0 * s, 1.0 * s]],
                            "goal_radius": GOAL_RADIUS}, source=f"wall x{s:g}")


def rollout_hit_rate(actions: np.ndarray, arena, depth: int, n: int, seed: int) -> float:
    """Share of n uniformly random rollouts of depth moves from the start that end within the goal
    radius before any collision: the chance that one MCTS-alone rollout sees the goal reward."""
    planner = MCTSPlanner(actions, arena.walls, arena.bounds, RADIUS,
                          MCTSConfig(iterations=1, rollout_depth=depth, expansion="uniform"))
    rng = np.random.default_rng(seed)
    hits = [planner._rollout(arena.start, arena.goals[0], GOAL_RADIUS, rng) > 0 for _ in range(n)]
    return float(np.mean(hits))


def episode(actions, arena, config: MCTSConfig, seed: int):
    grid = arena.occupancy((10, 10), RADIUS)
    planner = MCTSPlanner(actions, arena.walls, arena.bounds, RADIUS, config)
    robot = KinematicExecutor(actions, arena.walls, arena.start, bounds=arena.bounds, robot_radius=RADIUS, seed=seed)
    return run_mpc(planner, grid, arena.start, arena.goals[0], GOAL_RADIUS, robot, swing="max_swing",
                   max_steps=MAX_STEPS, seed=seed)


def report(label: str, episodes: list) -> str:
    reached = [ep for ep in episodes if ep.status == "reached"]
    steps = f"{np.median([len(ep.steps) for ep in reached]):.0f}" if reached else "-"
    ratio = (f"{np.median([path_length(ep.poses) / astar_optimum(ep) for ep in reached]):.2f}"
             if reached else "-")
    return f"{label} | {len(reached)}/{len(episodes)} | {steps} | {ratio}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--scales", type=float, nargs="+", default=[0.4, 0.6, 0.8, 1.0])
    ap.add_argument("--depths", type=int, nargs="+", default=[20, 50])
    ap.add_argument("--iterations", type=int, default=10000)
    ap.add_argument("--actions", type=int, default=2000, help="arcs in the synthetic repertoire")
    ap.add_argument("--repertoire", help="a layer-2 run folder: its controllers instead of arcs")
    args = ap.parse_args()
    if args.repertoire:
        from qdframe.storage.results import load_archive

        archive = load_archive(args.repertoire)
        actions = np.column_stack([archive["descriptor"], archive["yaw"]])
        source = f"{len(actions)} controllers of {args.repertoire}"
    else:
        actions, source = arc_repertoire(args.actions, seed=0), f"{args.actions} arcs (hexapod reach)"
    stride = np.hypot(actions[:, 0], actions[:, 1])
    print(f"MCTS alone on the wall arena: {source}, stride median {np.median(stride):.2f} m, 90th percentile "
          f"{np.quantile(stride, 0.9):.2f} m; {args.iterations} iterations, cap {MAX_STEPS} controllers, "
          f"{args.seeds} seeds, goal radius {GOAL_RADIUS} m, robot radius {RADIUS} m")
    print("planner | scale (arena m) | reached | controllers | path / A* | rollouts hitting the goal from the start | s")
    print("---|---|---|---|---|---|---")
    for scale in args.scales:
        arena = wall_arena(scale)
        variants = [(f"MCTS alone, rollout depth {d}", MCTSConfig(iterations=args.iterations, expansion="uniform",
                                                                   rollout_depth=d), d) for d in args.depths]
        variants.append(("MCTS + A* (1,000 iterations)", MCTSConfig(iterations=1000), None))
        for label, config, depth in variants:
            t0 = time.perf_counter()
            eps = [episode(actions, arena, config, seed) for seed in range(args.seeds)]
            hit = f"{rollout_hit_rate(actions, arena, depth, 20000, 0):.2%}" if depth is not None else "-"
            name, rest = report(label, eps).split(" | ", 1)
            print(f"{name} | x{scale:g} ({8 * scale:g} m) | {rest} | {hit} | {time.perf_counter() - t0:.0f}", flush=True)


if __name__ == "__main__":
    main()
