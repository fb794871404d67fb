"""Scores: per-member values that selectors rank by (Cully & Demiris's score axis).

``compute(members, source, containers)`` returns one value per member of ``source``, the
container parents are drawn from, at selection time; novelty-like scores measure against
``source`` alone or every container of the loop (container plus population). Curiosity is the
one persistent score: it is credited after each insertion and stored beside the members.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from qdframe.containers.base import Container
from qdframe.individuals import Individuals, find_ids
from qdframe.neighbours import knn_union, mean_knn_distance


def _neighbours(name: str, k: int) -> int:
    """k checked: a neighbour count of at least 1."""
    if k < 1:
        raise ValueError(f"{name}: k must be >= 1, got {k}")
    return int(k)


class Score:
    def compute(self, members: Individuals, source: Container, containers: list[Container]) -> np.ndarray:
        """(m,) score of each of the m members of ``source``; ``containers`` are all the
        containers of the loop (the source among them)."""
        raise NotImplementedError

    def credit(self, source: Container, parent_id: np.ndarray, added: np.ndarray) -> None:
        """After each insertion: the (k,) parent ids of the batch's offspring that had a parent,
        and whether each was added (k,) bool. Default: nothing (curiosity keeps a count)."""


class Fitness(Score):
    """The task's fitness."""

    def compute(self, members, source, containers):
        return members.fitness.copy()


class Novelty(Score):
    """Mean descriptor distance to the k nearest other individuals (an individual never counts
    itself, so exact duplicates score 0). ``against``: ``all`` (container and population, as in
    classic NS) or ``members`` (the container alone).

    Parameters:
        k: neighbours whose mean distance is the score; fewer when fewer exist (neighbours, >= 1)
        against: whom a member is measured against: ``all`` (every container of the loop: the
            container and the population) or ``members`` (the container parents are drawn from)
    """

    def __init__(self, *, k: int = 15, against: Literal["all", "members"] = "all"):
        self.k, self.against = _neighbours("novelty", k), against

    def compute(self, members, source, containers):
        dist, _ = knn_union(members.descriptor, members.id,
                            containers if self.against == "all" else [source], self.k)
        return mean_knn_distance(dist)


class LocalCompetition(Score):
    """Share of the k nearest neighbours (in descriptor space) that the member outperforms
    (Lehman & Stanley's local competition), in [0, 1].

    Parameters:
        k: neighbours compared with (neighbours, >= 1); a member with none scores 0
        against: the neighbours' pool: ``all`` (the container and the population) or ``members``
            (the container parents are drawn from)
    """

    def __init__(self, *, k: int = 15, against: Literal["all", "members"] = "all"):
        self.k, self.against = _neighbours("local_competition", k), against

    def compute(self, members, source, containers):
        dist, fit = knn_union(members.descriptor, members.id,
                              containers if self.against == "all" else [source], self.k)
        present = np.isfinite(dist)
        beaten = present & (members.fitness[:, None] > fit)
        count = present.sum(axis=1)
        return np.divide(beaten.sum(axis=1), count, out=np.zeros(len(members)), where=count > 0)


class Curiosity(Score):
    """Cully & Demiris's curiosity: a parent gains ``reward`` each time one of its offspring is
    added and loses ``penalty`` each time one is not; a new member starts at 0. Credit goes to
    the parent by individual id, never by position, so shuffled offspring credit the right one.

    Parameters:
        reward: added to a parent's curiosity for each offspring the container takes (score
            units, unchecked: any finite number)
        penalty: taken from it for each offspring the container refuses (score units, unchecked:
            any finite number; a negative one rewards failures)
    """

    def __init__(self, *, reward: float = 1.0, penalty: float = 0.5):
        self.reward, self.penalty = float(reward), float(penalty)

    def credit(self, container: Container, parent_id: np.ndarray, added: np.ndarray) -> None:
        """parent_id (n,), added (n,) bool: update the parents still in ``container``."""
        values = container.store.score("curiosity")
        slots = container.slots()
        where = find_ids(container.store.arrays["id"][slots], parent_id)
        hit = where >= 0
        delta = np.where(added, self.reward, -self.penalty)
        np.add.at(values, slots[where[hit]], delta[hit])

    def compute(self, members, source, containers):
        return source.store.score("curiosity")[source.slots()].copy()
