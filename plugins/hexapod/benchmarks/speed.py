"""Evaluation speed on one core: evaluations/s of each task and the share of time in stepSimulation.

Times a batch of random walking genomes with timers around the simulator's per-step calls
(stepSimulation, motor commands) against the whole evaluate call, then times the variants
(timestep, self-collision, obstacles) and layer 1.
Usage: python speed.py [n_evals]
"""

import os
import sys
import time

import numpy as np

from qdframe_hexapod import primitives
from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.engines.pybullet_engine import PybulletSimulator as Simulator
from qdframe_hexapod.engines.contract import Box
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
    sim = task.simulator
    spent = {"_step": 0.0, "_motors": 0.0}
    for name in spent:  # wrap the simulator's bound per-step calls with timers
        raw = getattr(sim, name)

        def timed(*args, _raw=raw, _name=name, **kwargs):
            t0 = time.perf_counter()
            _raw(*args, **kwargs)
            spent[_name] += time.perf_counter() - t0

        setattr(sim, name, timed)
    t0 = time.perf_counter()
    task.evaluate(walk_genomes)
    total = time.perf_counter() - t0
    task.close()
    print(f"hexapod_walk 240 Hz: stepSimulation {spent['_step'] / total:.1%}, motor commands "
          f"{spent['_motors'] / total:.1%} of {total:.2f} s for {n} evals "
          f"({n / total:.2f} evals/s with timers)")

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
