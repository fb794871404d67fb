"""Variation operators: parents (n, genome_dim) -> offspring (n, genome_dim), within bounds.

Operators are applied in the order the recipe lists them. Binary operators (SBX, iso+line)
mate parent i with another parent of the same batch chosen at random. Offspring stay in
[low, high] without piling up on a bound: polynomial mutation and SBX use Deb's bounded forms
(their steps are drawn within the bounds), Gaussian and iso+line reflect a step that leaves the
bounds back into them (``bounds: reflect``). ``bounds: clip`` moves it onto the bound instead,
pyribs's convention (its GaussianEmitter and IsoLineEmitter clip), kept for like-for-like
comparisons: with it a share of the offspring sits exactly on a bound.
"""

from __future__ import annotations

from typing import Literal

import numpy as np


class Variation:
    # a parameter added after runs were made, hashed only when it differs from the value those
    # runs had (recipe.py), so a recipe that asks for the old behaviour keeps their hash
    hashed_unless: dict = {}

    def __call__(self, genomes: np.ndarray, rng: np.random.Generator, low: np.ndarray,
                 high: np.ndarray) -> np.ndarray:
        raise NotImplementedError


def into_bounds(x: np.ndarray, low: np.ndarray, high: np.ndarray, mode: str) -> np.ndarray:
    """x folded into [low, high]: mirrored at each bound as often as needed (``reflect``: a step
    of s past a bound lands s inside it), or moved onto the nearer bound (``clip``)."""
    if mode == "reflect":
        low, high = np.broadcast_to(low, x.shape), np.broadcast_to(high, x.shape)
        span = high - low
        period = np.where(span > 0, 2 * span, 1.0)
        t = np.mod(x - low, period)
        x = low + np.where(t > span, period - t, t)
    return np.clip(x, low, high)  # after reflection: only rounding


def _mates(n: int, rng: np.random.Generator) -> np.ndarray:
    """(n,) index of a random mate for each parent (itself only when n == 1)."""
    if n == 1:
        return np.zeros(1, dtype=np.int64)
    offset = rng.integers(1, n, size=n)
    return (np.arange(n) + offset) % n


class PolynomialMutation(Variation):
    """Deb's bounded polynomial mutation: each gene mutates with probability ``rate``;
    ``eta`` is the distribution index (larger: smaller steps).

    Parameters:
        eta: the distribution index: the larger, the smaller the steps (dimensionless, >= 0)
        rate: probability that each gene mutates (probability, 0 to 1)
    """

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
        return np.clip(x, low, high)  # delta lies in [-d1, d2]: this only catches rounding


class GaussianMutation(Variation):
    """Add N(0, sigma^2) to each gene with probability ``rate``; sigma is a share of each gene's
    range when ``relative``. A step past a bound is reflected back inside (``bounds: reflect``) or
    moved onto the bound (``clip``, pyribs's convention).

    Parameters:
        sigma: the step's standard deviation: a share of each gene's range (high - low) when
            relative, else in genome units (>= 0)
        rate: probability that each gene gets a step (probability, 0 to 1)
        relative: read sigma as a share of each gene's range (true) or in genome units (false)
        bounds: a step past a genome bound is mirrored back inside (``reflect``) or moved onto the
            bound (``clip``)
    """

    hashed_unless = {"bounds": "clip"}

    def __init__(self, *, sigma: float = 0.1, rate: float = 1.0, relative: bool = True,
                 bounds: Literal["reflect", "clip"] = "reflect"):
        if sigma < 0 or not 0 <= rate <= 1:
            raise ValueError(f"gaussian: need sigma >= 0 and 0 <= rate <= 1, got {sigma}, {rate}")
        self.sigma, self.rate, self.relative, self.bounds = float(sigma), float(rate), bool(relative), bounds

    def __call__(self, genomes, rng, low, high):
        scale = self.sigma * (high - low) if self.relative else self.sigma
        x = rng.standard_normal(genomes.shape)
        x *= scale
        if self.rate < 1.0:
            x[rng.random(genomes.shape) >= self.rate] = 0.0
        x += genomes
        return into_bounds(x, low, high, self.bounds)


class IsoLine(Variation):
    """Vassiliades & Mouret's iso+line: x + iso_sigma N(0, I) + line_sigma N(0, 1) (y - x),
    y a random mate (sigmas absolute, as in pyribs's IsoLineEmitter). ``bounds`` as for gaussian
    (pyribs clips).

    Parameters:
        iso_sigma: standard deviation of the isotropic Gaussian step, the same for every gene
            (genome units, >= 0)
        line_sigma: standard deviation of the step along the line to the mate, as a multiple of
            y - x (dimensionless, >= 0)
        bounds: a step past a genome bound is mirrored back inside (``reflect``) or moved onto the
            bound (``clip``)
    """

    hashed_unless = {"bounds": "clip"}

    def __init__(self, *, iso_sigma: float = 0.01, line_sigma: float = 0.2,
                 bounds: Literal["reflect", "clip"] = "reflect"):
        for key, value in (("iso_sigma", iso_sigma), ("line_sigma", line_sigma)):
            if not value >= 0:
                raise ValueError(f"iso_line: {key} must be >= 0, got {value}")
        self.iso_sigma, self.line_sigma, self.bounds = float(iso_sigma), float(line_sigma), bounds

    def __call__(self, genomes, rng, low, high):
        n = genomes.shape[0]
        y = genomes[_mates(n, rng)]
        iso = rng.normal(0.0, self.iso_sigma, genomes.shape)
        line = rng.normal(0.0, self.line_sigma, (n, 1))
        return into_bounds(genomes + iso + line * (y - genomes), low, high, self.bounds)


class SBX(Variation):
    """Simulated binary crossover (Deb & Agrawal): with probability ``rate`` a parent is crossed
    with a random mate, gene by gene with probability 0.5, spread ``eta``; one child per parent,
    on its parent's side of the pair's midpoint. ``rate: 0`` disables it. ``bounds: deb``: Deb's
    bounded SBX (NSGA-II's code): the spread factor's law is cut at the bound on the child's side
    and renormalised, so children never leave the bounds; ``clip``: the unbounded law, clipped.

    Parameters:
        eta: the spread's distribution index: the larger, the closer children stay to their
            parents (dimensionless, >= 0)
        rate: probability that a parent is crossed with a mate (probability, 0 to 1; 0: no
            crossover)
        bounds: ``deb`` (children drawn within the genome bounds) or ``clip`` (the unbounded law,
            clipped onto them)
    """

    hashed_unless = {"bounds": "clip"}

    def __init__(self, *, eta: float = 15.0, rate: float = 0.9, bounds: Literal["deb", "clip"] = "deb"):
        if eta < 0 or not 0 <= rate <= 1:
            raise ValueError(f"sbx: need eta >= 0 and 0 <= rate <= 1, got {eta}, {rate}")
        self.eta, self.rate, self.bounds = float(eta), float(rate), bounds

    def __call__(self, genomes, rng, low, high):
        n = genomes.shape[0]
        x, y = genomes, genomes[_mates(n, rng)]
        u = rng.random(x.shape)
        e = self.eta + 1
        if self.bounds == "deb":
            # the largest spread keeping the child in bounds: beta_max = 1 + 2 room / |x - y|
            gap = np.abs(x - y)
            room = np.where(x < y, x - low, high - x)
            with np.errstate(divide="ignore", invalid="ignore"):
                beta_max = 1 + 2 * np.maximum(room, 0) / gap
            alpha = 2 - np.where(gap > 0, beta_max, np.inf) ** -e  # twice the law's mass below beta_max
        else:
            alpha = np.full(x.shape, 2.0)
        au = alpha * u
        with np.errstate(divide="ignore"):
            beta = np.where(au <= 1, au ** (1 / e), (1 / (2 - au)) ** (1 / e))
        child = 0.5 * ((1 + beta) * x + (1 - beta) * y)
        gene = rng.random(x.shape) < 0.5
        cross = (rng.random((n, 1)) < self.rate) & gene
        return np.clip(np.where(cross, child, x), low, high)
