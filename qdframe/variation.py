"""Variation operators: parents (n, genome_dim) -> offspring (n, genome_dim), within bounds.

Operators are applied in the order the recipe lists them. Binary operators (SBX, iso+line)
mate parent i with another parent of the same batch chosen at random. Every operator clips
its result into [low, high].
"""

from __future__ import annotations

import numpy as np


class Variation:
    def __call__(self, genomes: np.ndarray, rng: np.random.Generator, low: np.ndarray,
                 high: np.ndarray) -> np.ndarray:
        raise NotImplementedError


def _mates(n: int, rng: np.random.Generator) -> np.ndarray:
    """(n,) index of a random mate for each parent (itself only when n == 1)."""
    if n == 1:
        return np.zeros(1, dtype=np.int64)
    offset = rng.integers(1, n, size=n)
    return (np.arange(n) + offset) % n


class PolynomialMutation(Variation):
    """Deb's bounded polynomial mutation: each gene mutates with probability ``rate``;
    ``eta`` is the distribution index (larger: smaller steps)."""

    def __init__(self, *, eta: float = 20.0, rate: float = 0.03):
        if eta < 0 or not 0 <= rate <= 1:
            raise ValueError(f"polynomial: need eta >= 0 and 0 <= rate <= 1, got {eta}, {rate}")
        self.eta, self.rate = float(eta), float(rate)

    def __call__(self, genomes, rng, low, high):
        x = genomes.copy()
        span = high - low
        mutate = rng.random(x.shape) < self.rate
        u = rng.random(x.shape)
        d1 = (x - low) / span
        d2 = (high - x) / span
        p = 1.0 / (self.eta + 1.0)
        lo_side = u < 0.5
        xy1 = np.power(np.clip(1.0 - d1, 0, None), self.eta + 1.0)
        xy2 = np.power(np.clip(1.0 - d2, 0, None), self.eta + 1.0)
        val_lo = 2.0 * u + (1.0 - 2.0 * u) * xy1
        val_hi = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy2
        delta = np.where(lo_side, np.power(val_lo, p) - 1.0, 1.0 - np.power(np.abs(val_hi), p))
        x = np.where(mutate, x + delta * span, x)
        return np.clip(x, low, high)


class GaussianMutation(Variation):
    """Add N(0, sigma^2) to each gene with probability ``rate``; sigma is a share of each gene's
    range when ``relative``."""

    def __init__(self, *, sigma: float = 0.1, rate: float = 1.0, relative: bool = True):
        if sigma < 0 or not 0 <= rate <= 1:
            raise ValueError(f"gaussian: need sigma >= 0 and 0 <= rate <= 1, got {sigma}, {rate}")
        self.sigma, self.rate, self.relative = float(sigma), float(rate), bool(relative)

    def __call__(self, genomes, rng, low, high):
        scale = self.sigma * (high - low) if self.relative else self.sigma
        x = rng.standard_normal(genomes.shape)
        x *= scale
        if self.rate < 1.0:
            x[rng.random(genomes.shape) >= self.rate] = 0.0
        x += genomes
        return np.clip(x, low, high, out=x)


class IsoLine(Variation):
    """Vassiliades & Mouret's iso+line: x + iso_sigma N(0, I) + line_sigma N(0, 1) (y - x),
    y a random mate (sigmas absolute, as in pyribs's IsoLineEmitter)."""

    def __init__(self, *, iso_sigma: float = 0.01, line_sigma: float = 0.2):
        self.iso_sigma, self.line_sigma = float(iso_sigma), float(line_sigma)

    def __call__(self, genomes, rng, low, high):
        n = genomes.shape[0]
        y = genomes[_mates(n, rng)]
        iso = rng.normal(0.0, self.iso_sigma, genomes.shape)
        line = rng.normal(0.0, self.line_sigma, (n, 1))
        return np.clip(genomes + iso + line * (y - genomes), low, high)


class SBX(Variation):
    """Simulated binary crossover (Deb & Agrawal): with probability ``rate`` a parent is crossed
    with a random mate, gene by gene with probability 0.5, spread ``eta``; one child per parent.
    ``rate: 0`` disables it."""

    def __init__(self, *, eta: float = 15.0, rate: float = 0.9):
        if eta < 0 or not 0 <= rate <= 1:
            raise ValueError(f"sbx: need eta >= 0 and 0 <= rate <= 1, got {eta}, {rate}")
        self.eta, self.rate = float(eta), float(rate)

    def __call__(self, genomes, rng, low, high):
        n = genomes.shape[0]
        x, y = genomes, genomes[_mates(n, rng)]
        u = rng.random(x.shape)
        beta = np.where(u <= 0.5, (2 * u) ** (1 / (self.eta + 1)),
                        (1 / (2 * (1 - u))) ** (1 / (self.eta + 1)))
        child = 0.5 * ((1 + beta) * x + (1 - beta) * y)
        gene = rng.random(x.shape) < 0.5
        cross = (rng.random((n, 1)) < self.rate) & gene
        return np.clip(np.where(cross, child, x), low, high)
