"""Scores: per-member values that selectors rank by (Cully & Demiris's score axis).

``compute(members, reference)`` returns one value per member of the container parents are
drawn from, at selection time: ``members`` is that container's content and ``reference`` every
individual the loop knows (container plus population), which novelty-like scores measure
against. Curiosity is the one persistent score: it is credited after each insertion.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from .containers.base import Container
from .individuals import Individuals
from .neighbours import knn, mean_knn_distance


class Score:
    persistent = False

    def compute(self, members: Individuals, reference: Individuals, container: Container) -> np.ndarray:
        """(m,) score of each member."""
        raise NotImplementedError


class Fitness(Score):
    """The task's fitness."""

    def compute(self, members, reference, container):
        return members.fitness.copy()


def find_ids(ids: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """(w,) position of each wanted id inside ids (n,), -1 when absent."""
    if ids.size == 0:
        return np.full(wanted.shape, -1, dtype=np.int64)
    order = np.argsort(ids, kind="stable")
    pos = np.clip(np.searchsorted(ids[order], wanted), 0, ids.size - 1)
    return np.where(ids[order][pos] == wanted, order[pos], -1)


def _neighbours(members, reference, k, against):
    ref = reference if against == "all" else members
    return knn(members.descriptor, ref.descriptor, k, self_index=find_ids(ref.id, members.id)), ref


class Novelty(Score):
    """Mean descriptor distance to the k nearest other individuals (an individual never counts
    itself, so exact duplicates score 0). ``against``: ``all`` (container and population, as in
    classic NS) or ``members`` (the container alone)."""

    def __init__(self, *, k: int = 15, against: Literal["all", "members"] = "all"):
        self.k, self.against = int(k), against

    def compute(self, members, reference, container):
        (dist, _), _ = _neighbours(members, reference, self.k, self.against)
        return mean_knn_distance(dist)


class LocalCompetition(Score):
    """Share of the k nearest neighbours (in descriptor space) that the member outperforms
    (Lehman & Stanley's local competition), in [0, 1]."""

    def __init__(self, *, k: int = 15, against: Literal["all", "members"] = "all"):
        self.k, self.against = int(k), against

    def compute(self, members, reference, container):
        (dist, idx), ref = _neighbours(members, reference, self.k, self.against)
        present = idx >= 0
        beaten = present & (members.fitness[:, None] > ref.fitness[np.where(present, idx, 0)])
        count = present.sum(axis=1)
        return np.divide(beaten.sum(axis=1), count, out=np.zeros(len(members)), where=count > 0)


class Curiosity(Score):
    """Cully & Demiris's curiosity: a parent gains ``reward`` each time one of its offspring is
    added and loses ``penalty`` each time one is not; a new member starts at 0. Credit goes to
    the parent by individual id, never by position, so shuffled offspring credit the right one."""

    persistent = True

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

    def compute(self, members, reference, container):
        return container.store.score("curiosity")[container.slots()].copy()
