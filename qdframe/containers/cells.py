"""Containers with a fixed set of cells, one elite per cell (grid and CVT MAP-Elites)."""

from __future__ import annotations

import numpy as np

from ..individuals import IMPROVED, NEW, NOT_ADDED, AddResult, Individuals
from .base import Container, Store, sequential_winners


class CellContainer(Container):
    """One elite per cell; a newcomer takes a cell when it is empty or strictly fitter.

    Subclasses give ``n_cells`` and ``cell_index(descriptors) -> (n,) int, -1 = rejected``.
    """

    n_cells: int

    def _init_store(self, genome_dim: int) -> None:
        self.store = Store(self.n_cells, genome_dim, self.descriptor_dim, growable=False)

    def cell_index(self, descriptors: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def add(self, batch: Individuals) -> AddResult:
        n = len(batch)
        status = np.zeros(n, dtype=np.int8)
        slot = np.full(n, -1, dtype=np.int64)
        if n == 0:
            return AddResult(status, slot)
        cells = self.cell_index(batch.descriptor)
        ok = (cells >= 0) & np.isfinite(batch.fitness)
        rows = np.flatnonzero(ok)
        if rows.size == 0:
            return AddResult(status, slot)
        cells_ok = cells[rows]
        occ = self.store.occupied[cells_ok]
        won, first, final = sequential_winners(cells_ok, batch.fitness[rows],
                                               self.store.arrays["fitness"][cells_ok], occ)
        # NEW: the first newcomer of a cell empty before the batch (it always wins it).
        status[rows] = np.where(won, np.where(first & ~occ, NEW, IMPROVED), NOT_ADDED)
        slot[rows[won]] = cells_ok[won]
        if final.size:
            self.store.write(cells_ok[final], batch, rows[final])
        return AddResult(status, slot)

    def coverage(self) -> float:
        return len(self) / self.n_cells
