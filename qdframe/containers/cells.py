"""Containers with a fixed set of cells, one elite per cell (grid and CVT MAP-Elites), and the
per-cell acceptance thresholds of CMA-MAE's soft archive."""

from __future__ import annotations

import numpy as np

from qdframe.individuals import IMPROVED, NEW, NOT_ADDED, AddResult, Individuals
from qdframe.containers.base import Container, Store, sequential_winners


class CellContainer(Container):
    """One elite per cell; a newcomer takes a cell when it is empty or strictly fitter.

    With thresholds (``learning_rate`` < 1 or a ``threshold_min``; CMA-MAE, Fontaine &
    Nikolaidis 2023) each cell has an acceptance threshold t, ``threshold_min`` while the cell
    is empty: a newcomer with fitness f > t takes the cell (even from a fitter elite) and
    t <- (1 - learning_rate) t + learning_rate f, one by one in batch order. learning_rate 1
    and no threshold_min is plain MAP-Elites. Subclasses give ``n_cells`` and
    ``cell_index(descriptors) -> (n,) int, -1 = rejected``.
    """

    n_cells: int
    hashed_when_set = ("learning_rate", "threshold_min")  # added after runs were saved (recipe.py)

    def _init_store(self, genome_dim: int, learning_rate: float = 1.0,
                    threshold_min: float | None = None) -> None:
        self.store = Store(self.n_cells, genome_dim, self.descriptor_dim, growable=False)
        if not 0 < learning_rate <= 1:
            raise ValueError(f"learning_rate must be in (0, 1], got {learning_rate}")
        if learning_rate < 1 and threshold_min is None:
            raise ValueError("learning_rate < 1 needs a finite threshold_min (the threshold of "
                             "an empty cell)")
        if threshold_min is not None and not np.isfinite(threshold_min):
            raise ValueError(f"threshold_min must be finite, got {threshold_min}")
        self.learning_rate, self.threshold_min = float(learning_rate), threshold_min
        self.thresholds = None  # (n_cells,) when the container has thresholds
        if learning_rate < 1 or threshold_min is not None:
            self.thresholds = np.full(self.n_cells, float(threshold_min))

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
        value = np.full(n, np.nan)
        batch_status = np.zeros(n, dtype=np.int8)
        if self.thresholds is not None:
            value[rows] = fit - self.thresholds[cells_ok]
            beats = value[rows] > 0
            won, first, final = self._threshold_winners(cells_ok, fit)
        else:
            incumbent = self.store.arrays["fitness"][cells_ok]
            value[rows] = fit - np.where(occ, incumbent, 0.0)
            beats = ~occ | (fit > incumbent)
            won, first, final = sequential_winners(cells_ok, fit, incumbent, occ)
        batch_status[rows] = np.where(beats, np.where(occ, IMPROVED, NEW), NOT_ADDED)
        # NEW: the first winner of a cell empty before the batch.
        status[rows] = np.where(won, np.where(first & ~occ, NEW, IMPROVED), NOT_ADDED)
        slot[rows[won]] = cells_ok[won]
        if final.size:
            self.store.write(cells_ok[final], batch, rows[final])
        return AddResult(status, slot, value, batch_status)

    def _threshold_winners(self, cells: np.ndarray, fitness: np.ndarray):
        """(won, first winner of its cell, each cell's last winner) of newcomers into cells
        (n,) with fitness (n,) under the threshold rule, thresholds updated; one vectorised
        round per rank of a newcomer among those of its cell."""
        n = cells.size
        order = np.lexsort((np.arange(n), cells))
        start = np.r_[True, cells[order][1:] != cells[order][:-1]]
        rank = np.empty(n, dtype=np.int64)
        rank[order] = np.arange(n) - np.maximum.accumulate(np.where(start, np.arange(n), 0))
        won = np.zeros(n, dtype=bool)
        thr, rate = self.thresholds, self.learning_rate
        for r in range(int(rank.max()) + 1):
            at = np.flatnonzero(rank == r)
            t = thr[cells[at]]
            ok = fitness[at] > t
            won[at[ok]] = True
            thr[cells[at[ok]]] = t[ok] + rate * (fitness[at[ok]] - t[ok])
        w = np.flatnonzero(won[order])  # winners by cell, then batch order
        wc = cells[order][w]
        first = np.zeros(n, dtype=bool)
        if not w.size:  # no newcomer beat its cell's threshold
            return won, first, w
        first[order[w[np.r_[True, wc[1:] != wc[:-1]]]]] = True
        final = order[w[np.r_[wc[1:] != wc[:-1], True]]]
        return won, first, final

    def coverage(self) -> float:
        return len(self) / self.n_cells

    def state(self) -> dict[str, np.ndarray]:
        s = self.store.state()
        return s if self.thresholds is None else {**s, "_thresholds": self.thresholds}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        state = dict(state)
        if self.thresholds is not None:
            self.thresholds = np.asarray(state.pop("_thresholds"), dtype=float).copy()
        self.store.load_state(state)
