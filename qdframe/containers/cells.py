"""Containers with a fixed set of cells, one elite per cell (grid and CVT MAP-Elites)."""

from __future__ import annotations

import numpy as np

from ..individuals import IMPROVED, NEW, NOT_ADDED, AddResult, Individuals
from .base import Container, Store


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
        fit = batch.fitness[rows]
        inc_fit = self.store.arrays["fitness"][cells_ok[occ]]
        # Sequential semantics, vectorised: within each cell (in batch order) an individual is
        # added when it strictly beats the incumbent and every earlier batch member of that cell.
        # Dense ranks (>= 1; 0 = empty cell) make a segmented running maximum exact.
        ranks = np.unique(np.concatenate([fit, inc_fit]), return_inverse=True)[1].astype(np.int64) + 1
        r_new = ranks[: rows.size]
        r_inc = np.zeros(rows.size, dtype=np.int64)
        r_inc[occ] = ranks[rows.size:]
        order = np.lexsort((rows, cells_ok))  # by cell, then batch order
        c = cells_ok[order]
        r, inc = r_new[order], r_inc[order]
        start = np.r_[True, c[1:] != c[:-1]]
        base = (np.cumsum(start) - 1) * (int(ranks.max()) + 1)
        prefix = np.maximum.accumulate(base + r)
        earlier = np.maximum(np.r_[0, prefix[:-1]] - base, 0)  # best rank earlier in the cell
        won = r > np.maximum(earlier, inc)
        is_new = won & (inc == 0) & (earlier == 0)
        status[rows[order]] = np.where(won, np.where(is_new, NEW, IMPROVED), NOT_ADDED)
        slot[rows[order][won]] = c[won]
        winners = np.flatnonzero(won)
        if winners.size:  # the last winner of each cell is its final elite
            wc = c[winners]
            final = winners[np.r_[wc[1:] != wc[:-1], True]]
            self.store.write(c[final], batch, rows[order][final])
        return AddResult(status, slot)

    def coverage(self) -> float:
        return len(self) / self.n_cells
