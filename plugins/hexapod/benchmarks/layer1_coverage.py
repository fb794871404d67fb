"""Layer-1 baseline coverage: share of a grid over [0, 1]^3 filled by uniform random valid genotypes.

The reference against which a novelty-search repertoire's coverage should be read (thesis 4.1.2
compares its NS population with a random collection of the same size). Usage: python layer1_coverage.py
"""

import numpy as np

from qdframe_hexapod import primitives


def coverage(desc: np.ndarray, cells: int) -> float:
    idx = np.clip(np.floor(desc * cells), 0, cells - 1).astype(int)
    return len(np.unique(idx[:, 0] * cells * cells + idx[:, 1] * cells + idx[:, 2])) / cells**3


def main() -> None:
    rng = np.random.default_rng(0)
    print("valid samples  10^3 grid  20^3 grid  (uniform genotypes in [-1, 1]^3, invalid ones dropped)")
    for n in (2000, 10000, 70000):
        g = rng.uniform(-1, 1, (3 * n, 3))
        g = g[primitives.is_valid(g)][:n]
        d = primitives.descriptors(g)
        print(f"{n:13d}  {coverage(d, 10):9.1%}  {coverage(d, 20):9.1%}")


if __name__ == "__main__":
    main()
