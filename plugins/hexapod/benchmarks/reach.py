"""Reach of layer 2 (and the single-layer baseline) in 5 cycles: bounds for the 100 x 100 grid.

Evaluates uniform random walking genomes, a structured family (left / right tripod-side strides
from {0, 0.5, 1}^4, the extremes of the genome box) and uniform random baseline genomes. Prints
final-point ranges, flip rates and how many points / cells fall in the task's descriptor box.
Usage: python reach.py [n_random]
"""

import itertools
import sys
import time

import numpy as np

from qdframe_hexapod.tasks import (WALK_DESCRIPTOR_HIGH, WALK_DESCRIPTOR_LOW, HexapodSingleLayerTask,
                                   HexapodWalkTask)


def structured() -> np.ndarray:
    rows = []
    for ls, le, rs, re in itertools.product([0.0, 0.5, 1.0], repeat=4):
        rows.append(np.r_[[ls] * 3, [rs] * 3, [le] * 3, [re] * 3])
    return np.array(rows)


def report(name: str, ev, seconds: float) -> None:
    d, v = ev.descriptors, ev.valid
    dv = d[v]
    lo, hi = WALK_DESCRIPTOR_LOW, WALK_DESCRIPTOR_HIGH
    inside = np.all((dv >= lo) & (dv <= hi), axis=1)
    cells = np.floor((dv[inside] - lo) / (hi - lo) * 100).clip(0, 99).astype(int)
    n_cells = len({tuple(c) for c in cells})
    print(f"{name}: n={len(d)} invalid={np.mean(~v):.3%} (flipped {np.mean(ev.extras['flipped']):.3%}) "
          f"{seconds / len(d):.3f} s/eval")
    print(f"  x in [{dv[:, 0].min():+.3f}, {dv[:, 0].max():+.3f}] m, y in [{dv[:, 1].min():+.3f}, "
          f"{dv[:, 1].max():+.3f}] m; |y| p99 {np.percentile(np.abs(dv[:, 1]), 99):.3f} m")
    dist = np.hypot(dv[:, 0], dv[:, 1])
    print(f"  distance median {np.median(dist):.3f} m; within 0.1 m of start {np.mean(dist < 0.1):.1%}; "
          f"|theta| median {np.median(np.abs(ev.extras['orientation_error'][v])):.3f} rad")
    print(f"  inside the box x[{lo[0]}, {hi[0]}] y[{lo[1]}, {hi[1]}]: {inside.mean():.2%}, "
          f"{n_cells} of 10^4 cells of the 100 x 100 grid")


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    rng = np.random.default_rng(7)
    walk = HexapodWalkTask()
    walk.setup()
    for name, genomes in [("layer 2, structured extremes", structured()),
                          ("layer 2, uniform random", rng.random((n, 12)))]:
        t0 = time.perf_counter()
        ev = walk.evaluate(genomes)
        report(name, ev, time.perf_counter() - t0)
    walk.close()
    base = HexapodSingleLayerTask()
    base.setup()
    t0 = time.perf_counter()
    ev = base.evaluate(rng.uniform(-1, 1, (n, 18)))
    report("single-layer baseline, uniform random", ev, time.perf_counter() - t0)
    base.close()


if __name__ == "__main__":
    main()
