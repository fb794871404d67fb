"""Which CMA-ES for the emitters: qdframe's numpy one, pycma (``cma``) or ``cmaes``.

Speed: seconds per generation (ask 36 + tell) at 100-D with batches of 36, the CMA-ME set-up of
pyribs's sphere benchmark. Correctness: evaluations each needs to reach f < 1e-8 on the sphere
and on a rotated ellipsoid (condition 1e6) in 10-D from x0 = 1, sigma0 = 0.5, median over
seeds, pycma being the reference implementation (by the algorithm's author). The numpy one is
told with mu = lambda / 2 here, as the libraries use; ``cma`` and ``cmaes`` are installed only
for this script (``pip install cma cmaes``).

    python benchmarks/bench_cmaes.py [--seeds 5]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from qdframe.emitters.cmaes import CMAES


def sphere(x):
    return np.sum(x * x, axis=-1)


def rotated_ellipsoid(dim: int):
    q, _ = np.linalg.qr(np.random.default_rng(123).standard_normal((dim, dim)))
    scale = 1e6 ** (np.arange(dim) / (dim - 1))
    return lambda x: np.sum(scale * (x @ q.T) ** 2, axis=-1)


class Ours:
    name = "qdframe numpy"

    def __init__(self, dim, sigma0, lam, seed):
        self.es, self.rng, self.lam = CMAES(dim=dim, sigma0=sigma0, batch_size=lam), np.random.default_rng(seed), lam
        self.es.reset(np.ones(dim))

    def step(self, f):
        x = self.es.ask(self.lam, self.rng)
        v = f(x)
        self.es.tell(x[np.argsort(v)[: self.lam // 2]], self.lam)
        return v.min()


class PyCMA:
    name = "cma (pycma)"

    def __init__(self, dim, sigma0, lam, seed):
        import cma

        self.es = cma.CMAEvolutionStrategy(np.ones(dim), sigma0, {"popsize": lam, "seed": seed + 1,
                                                                  "verbose": -9, "tolx": 0,
                                                                  "tolfun": 0, "tolfunhist": 0})

    def step(self, f):
        x = np.asarray(self.es.ask())
        v = f(x)
        self.es.tell(list(x), list(v))
        return v.min()


class PyCMAPassive(PyCMA):
    """pycma without active (negative-weight) covariance updates: the same algorithm as ours."""

    name = "cma, CMA_active off"

    def __init__(self, dim, sigma0, lam, seed):
        import cma

        self.es = cma.CMAEvolutionStrategy(np.ones(dim), sigma0, {"popsize": lam, "seed": seed + 1,
                                                                  "verbose": -9, "tolx": 0,
                                                                  "tolfun": 0, "tolfunhist": 0,
                                                                  "CMA_active": False})


class CMAESLib:
    name = "cmaes"

    def __init__(self, dim, sigma0, lam, seed):
        import cmaes

        self.es = cmaes.CMA(mean=np.ones(dim), sigma=sigma0, population_size=lam, seed=seed)

    def step(self, f):
        x = np.array([self.es.ask() for _ in range(self.es.population_size)])
        v = f(x)
        self.es.tell(list(zip(x, v)))
        return v.min()


def speed(cls, generations: int = 300) -> float:
    es = cls(100, 0.5, 36, 0)
    f = sphere
    es.step(f)
    t0 = time.perf_counter()
    for _ in range(generations):
        es.step(f)
    return (time.perf_counter() - t0) / generations


def evals_to_target(cls, f, dim, lam, seed, target=1e-8, max_evals=200_000) -> float:
    es, evals = cls(dim, 0.5, lam, seed), 0
    while evals < max_evals:
        evals += lam
        if es.step(f) < target:
            return evals
    return float("inf")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    import os

    libs = [Ours, PyCMA, PyCMAPassive, CMAESLib]
    blas = {k: v for k, v in os.environ.items() if k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    print(f"BLAS threads: {blas or 'not limited'} (ours always eigendecomposes on one thread)\n")
    print("| CMA-ES | ms / generation, 100-D, lambda 36 | evals to 1e-8, sphere 10-D | "
          "evals to 1e-8, rotated ellipsoid 10-D |")
    print("|---|---|---|---|")
    ell = rotated_ellipsoid(10)
    for cls in libs:
        ms = 1e3 * speed(cls)
        s = [evals_to_target(cls, sphere, 10, 10, k) for k in range(args.seeds)]
        e = [evals_to_target(cls, ell, 10, 10, k) for k in range(args.seeds)]
        print(f"| {cls.name} | {ms:.2f} | {np.median(s):.0f} ({min(s):.0f}-{max(s):.0f}) | "
              f"{np.median(e):.0f} ({min(e):.0f}-{max(e):.0f}) |")


if __name__ == "__main__":
    main()
