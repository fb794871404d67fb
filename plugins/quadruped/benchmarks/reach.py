"""Reach of the quadruped's walks and baseline in 5 cycles: the bounds of its 100 x 100 grid.

Evaluates (at 240 Hz, the exact inverse map as the repertoire) side strides from {0, 0.5, 1}^4
(left legs one stride, right legs another: the extremes of the genome box), uniform random walks
and uniform random baselines; prints the final-point ranges, the invalid share, the tilt and how
many points fall inside the tasks' descriptor box.
Usage: python plugins/quadruped/benchmarks/reach.py [n_random]
"""

import itertools
import sys
import time

import numpy as np

from qdframe_quadruped.tasks import REACH_HIGH, REACH_LOW, QuadrupedSingleLayerTask, QuadrupedWalkTask


def side_strides() -> np.ndarray:
    """(81, 8): left legs (0, 1) stride ls -> le, right legs (2, 3) rs -> re."""
    return np.array([[ls, ls, rs, rs, le, le, re, re]
                     for ls, le, rs, re in itertools.product([0.0, 0.5, 1.0], repeat=4)])


def report(name: str, ev, seconds: float) -> None:
    d, v = ev.descriptors, ev.valid
    dv = d[v]
    inside = np.all((dv >= REACH_LOW) & (dv <= REACH_HIGH), axis=1)
    print(f"{name}: n={len(d)}, invalid {np.mean(~v):.1%}, {seconds / len(d):.3f} s/eval, "
          f"max tilt median {np.degrees(np.median(ev.extras['max_tilt'])):.0f} deg")
    print(f"  x in [{dv[:, 0].min():+.3f}, {dv[:, 0].max():+.3f}] m, y in [{dv[:, 1].min():+.3f}, "
          f"{dv[:, 1].max():+.3f}] m; distance median {np.median(np.hypot(*dv.T)):.3f} m; "
          f"inside the box {inside.mean():.1%}")


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    rng = np.random.default_rng(7)
    walk = QuadrupedWalkTask()
    for name, genomes in [("walks, side strides", side_strides()), ("walks, uniform random", rng.random((n, 8)))]:
        t0 = time.perf_counter()
        report(name, walk.evaluate(genomes), time.perf_counter() - t0)
    walk.close()
    base = QuadrupedSingleLayerTask()
    t0 = time.perf_counter()
    report("single-layer baseline, uniform random", base.evaluate(rng.uniform(-1, 1, (n, 12))),
           time.perf_counter() - t0)
    base.close()


if __name__ == "__main__":
    main()
