"""Integration check of the MPC seam with the hexapod plugin's pybullet simulator (about 1-2 min).

A stand-in repertoire of random layer-2 genomes (not a MAP-Elites archive: its strides are short) is
evaluated once from the origin; its (x, y, yaw) become the actions; then run_mpc drives the robot in
arenas/wall.yaml, each controller executed by Simulator.run from the pose the last one ended at.
Written against qdframe_hexapod as of 2026-12-13 (HexapodWalkTask, Simulator, Box, gait); it prints
the prediction error of every executed controller, the check that the frames agree.

python plugins/planning/benchmarks/hexapod_seam.py [--genomes 150] [--steps 30]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from qdframe_hexapod import gait
from qdframe_hexapod.simulator import Box, Simulator
from qdframe_hexapod.tasks import HexapodWalkTask

from qdframe_planning import MCTSPlanner, load_arena, run_mpc

ARENA = Path(__file__).resolve().parents[1] / "arenas" / "wall.yaml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--genomes", type=int, default=150)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--swing", default="max_swing")
    args = ap.parse_args()

    genomes = np.random.default_rng(0).random((args.genomes, 12))
    t0 = time.time()
    task = HexapodWalkTask()
    ev = task.evaluate(genomes)
    task.close()
    actions = np.column_stack([ev.descriptors, ev.extras["yaw"]])[ev.valid]
    genomes = genomes[ev.valid]
    stride = np.hypot(actions[:, 0], actions[:, 1])
    print(f"repertoire: {len(actions)}/{args.genomes} valid walks in {time.time() - t0:.1f} s, "
          f"stride median {np.median(stride):.2f} m, max {stride.max():.2f} m")

    arena = load_arena(ARENA)
    boxes = [Box(tuple(c), tuple(h)) for c, h in zip(*arena.wall_solids())]
    boxes += [Box(tuple(c), tuple(h)) for c, h in zip(*arena.terrain_obstacles())]
    sim = Simulator(obstacles=boxes)
    state = {"pose": arena.start.copy()}

    def execute(i: int, x: float):
        traj = gait.walk_trajectories(genomes[i:i + 1], sim.timestep, swing_height=x)[0]
        result = sim.run(traj, start_pose=state["pose"])
        state["pose"] = result.world_pose
        return result.world_pose, result.collisions

    planner = MCTSPlanner(actions, arena.walls, arena.bounds)
    t0 = time.time()
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, execute,
                 swing=args.swing, max_steps=args.steps)
    err = np.array([np.hypot(*(s.pose[:2] - s.predicted_pose[:2])) for s in ep.steps])
    print(f"{ep.status}: {ep.message}; {ep.collisions} collisions; {time.time() - t0:.1f} s")
    print(f"prediction error per controller: median {np.median(err):.3f} m, max {err.max():.3f} m")
    print("poses:", np.round(ep.poses[:, :2], 2).tolist())
    sim.close()


if __name__ == "__main__":
    main()
