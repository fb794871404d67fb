"""Insertion cost of the unstructured archive (NS's ``novelty`` mode, NSLC's ``replace`` mode).

    python benchmarks/bench_archive.py           # archives of 1,000 / 10,000 / 60,000, batches of 200 and 2,000
    python benchmarks/bench_archive.py --quick   # 1,000 / 10,000 members, batches of 200

Each row: an archive pre-filled with N members (uniform 3-D descriptors, the layer-1 primitive
space, threshold 0.01), then ``add`` of a batch whose descriptors are members' descriptors
perturbed by N(0, 0.02) (offspring near their parents: most land within the threshold, so
replace mode has conflicts to resolve). Median ms per ``add`` over repeats, a fresh copy of the
pre-filled archive each time.
"""

from __future__ import annotations

import argparse
import copy
import time

import numpy as np

from qdframe.containers import Archive
from qdframe.individuals import Individuals


def batch(rng: np.random.Generator, desc: np.ndarray, start_id: int) -> Individuals:
    n = desc.shape[0]
    return Individuals(rng.random((n, 3)), desc, rng.random(n), np.arange(start_id, start_id + n),
                       -np.ones(n, dtype=np.int64))


def prefilled(mode: str, size: int, rng: np.random.Generator) -> Archive:
    a = Archive(threshold=0.0, k=15, mode=mode, genome_dim=3, descriptor_low=[0] * 3, descriptor_high=[1] * 3)
    for start in range(0, size, 1_000):  # in chunks: the first batch into an empty archive is O(n^2)
        a.add(batch(rng, rng.random((min(1_000, size - start), 3)), start))
    a.threshold = 0.01
    return a


def time_add(mode: str, size: int, batch_size: int, repeats: int) -> float:
    rng = np.random.default_rng(0)
    base = prefilled(mode, size, rng)
    members = base.members().descriptor
    times = []
    for r in range(repeats):
        a = copy.deepcopy(base)
        parents = members[rng.integers(0, size, batch_size)]
        b = batch(rng, np.clip(parents + rng.normal(0, 0.02, parents.shape), 0, 1), size + r * batch_size)
        t = time.perf_counter()
        a.add(b)
        times.append(time.perf_counter() - t)
    return 1e3 * float(np.median(times))


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="smaller archives, batches of 200, 5 repeats")
    args = p.parse_args(argv)
    sizes = [1_000, 10_000] if args.quick else [1_000, 10_000, 60_000]
    batches = [200] if args.quick else [200, 2_000]
    repeats = 5 if args.quick else 15
    print("| mode | archive size | batch | ms per add |")
    print("|---|---|---|---|")
    for mode in ("novelty", "replace"):
        for size in sizes:
            for b in batches:
                print(f"| {mode} | {size:,} | {b:,} | {time_add(mode, size, b, repeats):.2f} |")


if __name__ == "__main__":
    main()
