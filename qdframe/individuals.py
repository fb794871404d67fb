"""Batches of individuals as dicts of arrays, and the per-individual insertion status."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

NOT_ADDED, IMPROVED, NEW = 0, 1, 2
"""Insertion status codes (int8): not added, replaced/improved an existing entry, new entry."""


@dataclass
class Individuals:
    """n individuals, batch-first.

    genome: (n, genome_dim); descriptor: (n, descriptor_dim); fitness: (n,);
    id: (n,) int64 unique per individual; parent_id: (n,) int64, -1 for random ones;
    extras: name -> (n, ...) arrays stored with each individual.
    """

    genome: np.ndarray
    descriptor: np.ndarray
    fitness: np.ndarray
    id: np.ndarray
    parent_id: np.ndarray
    extras: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return self.fitness.shape[0]

    def take(self, index: np.ndarray) -> "Individuals":
        """The subset at index (bool mask or integer indices), as a new batch."""
        return Individuals(
            self.genome[index],
            self.descriptor[index],
            self.fitness[index],
            self.id[index],
            self.parent_id[index],
            {k: v[index] for k, v in self.extras.items()},
        )


@dataclass
class AddResult:
    """What an insertion did, per individual of the batch, in batch order.

    status: (n,) int8 in {NOT_ADDED, IMPROVED, NEW}; slot: (n,) int64 index of the entry the
    individual now occupies, -1 when not added; value: (n,) improvement values where the
    container gives them (cell containers: fitness minus the cell's threshold before the batch,
    nan for an individual no cell takes), else None; batch_status: (n,) int8 statuses against
    the container as it was before the batch (pyribs's semantics: every newcomer that beats its
    cell's threshold is added, NEW where the cell was empty), where the container gives them.
    """

    status: np.ndarray
    slot: np.ndarray
    value: np.ndarray | None = None
    batch_status: np.ndarray | None = None

    @property
    def added(self) -> np.ndarray:
        return self.status != NOT_ADDED


def find_ids(ids: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """(w,) position of each wanted id inside ids (n,), -1 when absent."""
    if ids.size == 0:
        return np.full(wanted.shape, -1, dtype=np.int64)
    order = np.argsort(ids, kind="stable")
    pos = np.clip(np.searchsorted(ids[order], wanted), 0, ids.size - 1)
    return np.where(ids[order][pos] == wanted, order[pos], -1)
