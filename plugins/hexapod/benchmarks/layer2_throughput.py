"""Layer-2 throughput through qdframe's own executors, and what it means for paper scale.

Prints evaluations/s of hexapod_walk on 1 worker and on all cores (serial and process
executors, the path a run takes), the parallel efficiency, and the projected wall time of the
paper-scale recipes (initial 100 + 2000 generations of their batch size). Run on an idle
machine: `python plugins/hexapod/benchmarks/layer2_throughput.py [--evals 96]`.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from qdframe.executors import ProcessExecutor, SerialExecutor
from qdframe.task import TaskSpec


def rate(executor, spec: TaskSpec, genomes: np.ndarray) -> float:
    with executor:
        executor.start(spec)
        executor.evaluate(genomes[:4], np.zeros(4, dtype=np.uint64))  # warm up every worker path
        t0 = time.perf_counter()
        executor.evaluate(genomes, np.zeros(len(genomes), dtype=np.uint64))
        return len(genomes) / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evals", type=int, default=96)
    ap.add_argument("--chunk", type=int, default=None, help="individuals per job (default: auto)")
    ap.add_argument("--hz", type=int, nargs="+", default=[240, 120, 100])
    args = ap.parse_args()
    genomes = np.random.default_rng(0).random((args.evals, 12))
    cores = os.cpu_count() or 1
    print(f"hexapod_walk (exact-inverse repertoire), {args.evals} evaluations, {cores} cores, "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'timestep':>10} {'1 worker /s':>12} {f'{cores} workers /s':>13} {'efficiency':>11} "
          f"{'paper layer 2 (100 + 2000 x 100)':>34}")
    for hz in args.hz:
        spec = TaskSpec("hexapod_walk", {"timestep": 1.0 / hz})
        one = rate(SerialExecutor(), spec, genomes)
        many = rate(ProcessExecutor(workers=cores, chunk_size=args.chunk), spec, genomes)
        hours = (100 + 2000 * 100) / many / 3600
        print(f"{hz:>8} Hz {one:>12.2f} {many:>13.2f} {many / (cores * one):>10.0%} {hours:>32.2f} h")


if __name__ == "__main__":
    main()
