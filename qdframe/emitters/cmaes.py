"""A CMA-ES in numpy whose whole state is arrays (checkpoints without pickle, exact resume).

Hansen's tutorial algorithm ("The CMA Evolution Strategy: A Tutorial", 2016): positive
recombination weights over the ``mu`` best of a generation, cumulative step-size adaptation,
rank-one and rank-mu covariance updates, an eigendecomposition updated lazily (every
0.5 lambda / ((c1 + cmu) dim) evaluations, as Hansen's purecma) on one BLAS thread (at
100-D a threaded eigh is several times slower on a busy machine). ``mu`` may change
from one generation to the next (CMA-ME's filter selection: the parents are the solutions the
archive took), so the weights and learning rates are computed per ``tell`` from it and the
batch size. Why our own and not ``cma`` or ``cmaes``: benchmarks/bench_cmaes.py.
"""

from __future__ import annotations

from functools import cache

import numpy as np

STATE = ("mean", "sigma", "cov", "pc", "ps", "basis", "scales", "evals", "eigen_evals")


@cache
def _blas():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


class CMAES:
    """The distribution N(mean, sigma^2 cov) over R^dim, adapted from ranked samples.

    ``ask(n, rng) -> (n, dim)`` samples; ``tell(parents)`` moves it towards ``parents``
    ((mu, dim), best first, drawn from the last distribution); ``reset(x0)`` starts afresh.
    """

    def __init__(self, *, dim: int, sigma0: float, batch_size: int):
        if dim < 1 or sigma0 <= 0 or batch_size < 2:
            raise ValueError(f"cma-es: need dim >= 1, sigma0 > 0 and batch_size >= 2, got "
                             f"{dim}, {sigma0}, {batch_size}")
        self.dim, self.sigma0, self.batch_size = int(dim), float(sigma0), int(batch_size)
        n = self.dim
        self.chi_n = np.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))
        self.reset(np.zeros(n))

    def reset(self, x0: np.ndarray) -> None:
        """Mean x0 (dim,), step size sigma0, identity covariance, no evolution paths."""
        n = self.dim
        self.mean = np.array(x0, dtype=float)
        self.sigma = self.sigma0
        self.cov, self.basis = np.eye(n), np.eye(n)
        self.scales = np.ones(n)  # square roots of the eigenvalues of cov
        self.pc, self.ps = np.zeros(n), np.zeros(n)
        self.evals = self.eigen_evals = 0

    def ask(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """(n, dim) samples of N(mean, sigma^2 cov)."""
        z = rng.standard_normal((n, self.dim))
        return self.mean + self.sigma * ((z * self.scales) @ self.basis.T)

    def params(self, mu: int) -> tuple[np.ndarray, float, float, float, float, float, float]:
        """Weights (mu,), mueff, cc, cs, c1, cmu, damps for mu parents (Hansen's defaults)."""
        n = self.dim
        w = np.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
        w /= w.sum()
        mueff = 1.0 / np.sum(w * w)
        cc = (4 + mueff / n) / (n + 4 + 2 * mueff / n)
        cs = (mueff + 2) / (n + mueff + 5)
        c1 = 2 / ((n + 1.3) ** 2 + mueff)
        cmu = min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff))
        damps = 1 + 2 * max(0.0, np.sqrt((mueff - 1) / (n + 1)) - 1) + cs
        return w, mueff, cc, cs, c1, cmu, damps

    def tell(self, parents: np.ndarray, evaluated: int) -> None:
        """Update from ``parents`` (mu, dim), best first, out of ``evaluated`` samples; mu = 0
        only counts the evaluations."""
        self.evals += int(evaluated)
        mu = parents.shape[0]
        if mu == 0:
            return
        w, mueff, cc, cs, c1, cmu, damps = self.params(mu)
        y = (parents - self.mean) / self.sigma  # (mu, dim)
        yw = w @ y
        self.mean = self.mean + self.sigma * yw
        inv_sqrt_yw = self.basis @ ((self.basis.T @ yw) / self.scales)
        self.ps = (1 - cs) * self.ps + np.sqrt(cs * (2 - cs) * mueff) * inv_sqrt_yw
        generations = self.evals / self.batch_size
        norm_ps = np.linalg.norm(self.ps)
        hsig = norm_ps / np.sqrt(1 - (1 - cs) ** (2 * generations)) / self.chi_n < 1.4 + 2 / (self.dim + 1)
        self.pc = (1 - cc) * self.pc + hsig * np.sqrt(cc * (2 - cc) * mueff) * yw
        c1a = c1 * (1 - (1 - hsig) * cc * (2 - cc))
        self.cov *= 1 - c1a - cmu
        self.cov += c1 * np.outer(self.pc, self.pc) + cmu * ((y.T * w) @ y)
        self.sigma *= np.exp(min(1.0, (cs / damps) * (norm_ps / self.chi_n - 1)))
        if self.evals - self.eigen_evals > 0.5 * self.batch_size / (c1 + cmu) / self.dim:
            self.eigen_evals = self.evals
            self.cov = np.triu(self.cov) + np.triu(self.cov, 1).T  # exactly symmetric
            with _blas().limit(limits=1, user_api="blas"):
                values, self.basis = np.linalg.eigh(self.cov)
            self.scales = np.sqrt(np.maximum(values, 1e-300))

    def converged(self) -> bool:
        """CMA-ES's own stop rules: condition number of cov > 1e14 or the largest standard
        deviation sigma * max(scales) < 1e-11."""
        cond = (self.scales.max() / self.scales.min()) ** 2
        return bool(cond > 1e14 or self.sigma * self.scales.max() < 1e-11)

    def state(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(getattr(self, k)) for k in STATE}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        for k in STATE:
            v = np.asarray(state[k])
            setattr(self, k, v.copy() if v.ndim else v.item())
