"""Evaluation speed on one core: evaluations/s of each task and the share of time in stepSimulation.

Profiles a batch of random walking genomes with cProfile (stepSimulation's own time against the
whole evaluate call), then times the variants (timestep, self-collision, obstacles) and layer 1.
Usage: python speed.py [n_evals]
"""

import cProfile
import os
import pstats
import sys
import time

import numpy as np

from qdframe_hexapod import primitives
from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.simulator import Box, Simulator
from qdframe_hexapod.tasks import HexapodPrimitiveTask, HexapodSingleLayerTask, HexapodWalkTask


def evals_per_s(task, genomes) -> float:
    task.setup()
    t0 = time.perf_counter()
    task.evaluate(genomes)
    rate = len(genomes) / (time.perf_counter() - t0)
    task.close()
    return rate


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    rng = np.random.default_rng(0)
    walk_genomes = rng.random((n, 12))
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")

    task = HexapodWalkTask()
    task.setup()
    profiler = cProfile.Profile()
    profiler.enable()
    task.evaluate(walk_genomes)
    profiler.disable()
    task.close()
    stats = pstats.Stats(profiler)
    total = stats.total_tt
    step = sum(v[2] for k, v in stats.stats.items() if "stepSimulation" in k[2])
    motor = sum(v[2] for k, v in stats.stats.items() if "setJointMotorControlArray" in k[2])
    print(f"hexapod_walk 240 Hz (profiled): stepSimulation {step / total:.1%}, "
          f"motor commands {motor / total:.1%} of {total:.2f} s for {n} evals")

    for name, t in [("hexapod_walk 240 Hz", HexapodWalkTask()),
                    ("hexapod_walk 120 Hz", HexapodWalkTask(timestep=1 / 120)),
                    ("hexapod_walk 240 Hz self-collision", HexapodWalkTask(self_collision=True)),
                    ("hexapod_single_layer 240 Hz", HexapodSingleLayerTask())]:
        genomes = rng.uniform(-1, 1, (n, 18)) if "single" in name else walk_genomes
        print(f"{name}: {evals_per_s(t, genomes):.2f} evals/s")

    boxes = [Box((float(x), float(y), 0.02), (0.02, 0.02, 0.02)) for x, y in rng.uniform(-3, 3, (200, 2))]
    trajs = walk_trajectories(walk_genomes[: n // 2], 1 / 240)
    for label, obstacles in [("no obstacles", []), ("200 boxes + contact counting", boxes)]:
        with Simulator(obstacles=obstacles) as sim:
            t0 = time.perf_counter()
            for tr in trajs:
                sim.run(tr)
            print(f"Simulator.run 240 Hz, {label}: {len(trajs) / (time.perf_counter() - t0):.2f} runs/s")

    with Simulator() as sim:
        t0 = time.perf_counter()
        for _ in range(100):
            sim._p.restoreState(sim._state)
        print(f"restoreState: {(time.perf_counter() - t0) / 100 * 1e6:.0f} us")

    g = rng.uniform(-1, 1, (2000, 3))
    prim = HexapodPrimitiveTask()
    t0 = time.perf_counter()
    for _ in range(100):
        prim.evaluate(g)
    print(f"hexapod_primitive: {(time.perf_counter() - t0) / 100 * 1e3:.3f} ms per 2000 genotypes "
          f"({primitives.is_valid(g).mean():.1%} valid)")


if __name__ == "__main__":
    main()
