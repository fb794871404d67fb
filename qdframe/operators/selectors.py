"""Selectors: which members become parents (Cully & Demiris's selection axis).

``select(n, scores, rng) -> (n,) indices`` into the members of ``source`` (``container`` or
``population``); ``scores`` maps score names to (m,) arrays computed for those members.
``needs`` names the scores a selector reads. The ``random`` selector picks no parent: the loop
samples fresh random genomes instead (random initialisation, or random search).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

Source = Literal["container", "population"]


class Selector:
    needs: tuple[str, ...] = ()
    source: str = "container"
    random_genomes = False

    def select(self, n: int, scores: dict[str, np.ndarray], m: int, rng: np.random.Generator) -> np.ndarray:
        raise NotImplementedError


class Uniform(Selector):
    """Every member equally likely (MAP-Elites).

    Parameters:
        source: the members parents are drawn from: ``container`` or ``population`` (which the
            recipe must then have)
    """

    def __init__(self, *, source: Source = "container"):
        self.source = source

    def select(self, n, scores, m, rng):
        return rng.integers(0, m, size=n)


class ScoreProportionate(Selector):
    """Probability proportional to score - min(score) (roulette wheel); uniform when all equal.

    Parameters:
        score: the name of the score ranked by: ``fitness`` or a key of the recipe's ``scores``
            (checked when the run starts)
        source: the members parents are drawn from: ``container`` or ``population`` (which the
            recipe must then have)
    """

    def __init__(self, *, score: str = "fitness", source: Source = "container"):
        self.score, self.source, self.needs = score, source, (score,)

    def select(self, n, scores, m, rng):
        s = scores[self.score]
        w = np.where(np.isfinite(s), s, np.nanmin(s) if np.isfinite(s).any() else 0.0)
        w = w - w.min()
        total = w.sum()
        if not total > 0:
            return rng.integers(0, m, size=n)
        return rng.choice(m, size=n, p=w / total)


class Tournament(Selector):
    """The best of ``size`` members drawn uniformly (with replacement); ties go to the first drawn.

    Parameters:
        score: the name of the score ranked by: ``fitness`` or a key of the recipe's ``scores``
            (checked when the run starts)
        size: members drawn per tournament; 1 is uniform selection (members, >= 1)
        source: the members parents are drawn from: ``container`` or ``population`` (which the
            recipe must then have)
    """

    def __init__(self, *, score: str = "fitness", size: int = 2, source: Source = "container"):
        if size < 1:
            raise ValueError(f"tournament: size must be >= 1, got {size}")
        self.score, self.size, self.source, self.needs = score, int(size), source, (score,)

    def select(self, n, scores, m, rng):
        draws = rng.integers(0, m, size=(n, self.size))
        s = np.nan_to_num(scores[self.score][draws], nan=-np.inf)
        return draws[np.arange(n), np.argmax(s, axis=1)]


class FromPopulation(Tournament):
    """Classic Novelty Search: tournament on novelty among the NS population.

    Parameters:
        score: the name of the score ranked by: ``fitness`` or a key of the recipe's ``scores``
            (checked when the run starts)
        size: members of the population drawn per tournament (members, >= 1)
    """

    def __init__(self, *, score: str = "novelty", size: int = 2):
        super().__init__(score=score, size=size, source="population")


def pareto_ranks(objectives: np.ndarray) -> np.ndarray:
    """(m,) non-domination rank (0 = Pareto front) of m points under 2 objectives, maximised.

    objectives: (m, 2). Fronts are peeled with a sort-and-sweep, O(m log m) per front.
    """
    m = objectives.shape[0]
    ranks = np.full(m, -1, dtype=np.int64)
    remaining = np.arange(m)
    r = 0
    while remaining.size:
        o = objectives[remaining]
        order = np.lexsort((-o[:, 1], -o[:, 0]))  # by obj0 desc, then obj1 desc
        best1 = np.maximum.accumulate(o[order, 1])
        prev = np.r_[-np.inf, best1[:-1]]
        # on the front when it beats every earlier point on obj1, earlier meaning before its
        # run of identical points (duplicates share a front)
        run_start = np.r_[True, np.any(o[order][1:] != o[order][:-1], axis=1)]
        first = np.maximum.accumulate(np.where(run_start, np.arange(order.size), 0))
        front = o[order, 1] > prev[first]
        chosen = remaining[order[front]]
        ranks[chosen] = r
        remaining = np.setdiff1d(remaining, chosen, assume_unique=True)
        r += 1
    return ranks


class Pareto(Selector):
    """NSLC's selection: binary tournament on the Pareto rank of two scores (default novelty and
    local competition); ties broken at random.

    Parameters:
        scores: the two score names whose Pareto ranks are compared, each ``fitness`` or a key of
            the recipe's ``scores`` (checked when the run starts); both maximised
        source: the members parents are drawn from: ``container`` or ``population`` (which the
            recipe must then have)
    """

    def __init__(self, *, scores: tuple[str, str] = ("novelty", "local_competition"),
                 source: Source = "container"):
        self.scores, self.source, self.needs = tuple(scores), source, tuple(scores)

    def select(self, n, scores, m, rng):
        obj = np.column_stack([np.nan_to_num(scores[s], nan=-np.inf) for s in self.scores])
        ranks = pareto_ranks(obj)
        a, b = rng.integers(0, m, size=n), rng.integers(0, m, size=n)
        coin = rng.random(n) < 0.5
        better_a = (ranks[a] < ranks[b]) | ((ranks[a] == ranks[b]) & coin)
        return np.where(better_a, a, b)


class Random(Selector):
    """No parents: every batch is fresh uniform random genomes (random search / initialisation)."""

    random_genomes = True

    def select(self, n, scores, m, rng):
        raise RuntimeError("the random selector draws genomes, not parents")
