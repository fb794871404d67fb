"""The population of Novelty Search: the individuals parents are drawn from in classic NS."""

from __future__ import annotations

from typing import Literal

import numpy as np

from qdframe.individuals import NEW, AddResult, Individuals
from qdframe.neighbours import knn, mean_knn_distance
from qdframe.containers.base import Container, Store


class Population(Container):
    """A fixed-size population beside the main container.

    ``generational`` (the thesis's NS): each batch of offspring becomes the population (its
    first ``size`` members). ``plus``: the ``size`` most novel of population and offspring
    survive, novelty being the mean distance to the k nearest among them. Coverage is not
    defined for a population (reported as the share of ``size`` filled).

    Parameters:
        size: members kept (individuals, >= 1)
        replacement: ``generational`` (the offspring replace the population) or ``plus`` (the
            most novel of both survive)
        k: neighbours whose mean distance is a member's novelty, in mode plus (neighbours, >= 1)
    """

    context_params = ("genome_dim", "descriptor_dim")

    def __init__(
        self,
        *,
        size: int,
        replacement: Literal["generational", "plus"] = "generational",
        k: int = 15,
        genome_dim: int = 0,
        descriptor_dim: int = 0,
    ):
        if size < 1:
            raise ValueError(f"population: size must be >= 1, got {size}")
        if k < 1:
            raise ValueError(f"population: k must be >= 1, got {k}")
        self.size, self.replacement, self.k = int(size), replacement, int(k)
        self.descriptor_dim = descriptor_dim
        self.store = Store(self.size, genome_dim, descriptor_dim, growable=False)

    def add(self, batch: Individuals) -> AddResult:
        n = len(batch)
        status = np.zeros(n, dtype=np.int8)
        slot = np.full(n, -1, dtype=np.int64)
        valid = np.flatnonzero(np.all(np.isfinite(batch.descriptor), axis=1))
        if self.replacement == "generational":
            keep = valid[: self.size]
            self.store.clear()
            self.store.write(np.arange(keep.size), batch, keep)
            status[keep], slot[keep] = NEW, np.arange(keep.size)
            return AddResult(status, slot)
        old = self.slots()
        pool_desc = np.vstack([self.store.arrays["descriptor"][old], batch.descriptor[valid]])
        dist, _ = knn(pool_desc, pool_desc, self.k, self_index=np.arange(pool_desc.shape[0]))
        novelty = mean_knn_distance(dist)
        survivors = np.sort(np.argsort(-novelty, kind="stable")[: self.size])
        old_kept = survivors[survivors < old.size]
        new_kept = valid[survivors[survivors >= old.size] - old.size]
        kept = self.store.view(old[old_kept])
        self.store.clear()
        self.store.write(np.arange(old_kept.size), kept, np.arange(old_kept.size))
        new_slots = np.arange(old_kept.size, old_kept.size + new_kept.size)
        self.store.write(new_slots, batch, new_kept)
        status[new_kept], slot[new_kept] = NEW, new_slots
        return AddResult(status, slot)

    def coverage(self) -> float:
        return len(self) / self.size
