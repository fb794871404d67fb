"""The unstructured archive of Novelty Search and of Cully & Demiris's framework."""

from __future__ import annotations

from typing import Literal

import numpy as np
from scipy.spatial import cKDTree

from qdframe.individuals import IMPROVED, NEW, AddResult, Individuals
from qdframe.neighbours import knn, mean_knn_distance
from qdframe.containers.base import Container, Store, descriptor_bounds, sequential_winners


class Archive(Container):
    """A growing set of individuals kept apart by a novelty threshold.

    mode ``novelty`` (plain NS): a newcomer is added when its novelty, the mean distance to its
    k nearest neighbours, exceeds ``threshold``. mode ``replace`` (Cully & Demiris 2017): added
    when the distance to its nearest neighbour exceeds ``threshold``; otherwise it replaces that
    neighbour when strictly fitter. Neighbours are the archive's members and, as insertion is
    sequential, the newcomers of the same batch added before it; with ``include_batch`` every
    other member of the batch counts as a neighbour too (added or not). A newcomer facing an
    empty archive is infinitely novel. Coverage is measured on a passive grid
    (``coverage_shape`` cells over ``coverage_bounds``, default: the task's descriptor range).
    With ``adapt_threshold`` the threshold grows by 5 % after a batch that added more than
    ``adapt_high`` and shrinks by 5 % after ``adapt_stall`` batches that added none.

    Parameters:
        threshold: the distance a newcomer must exceed to be added: its novelty (mean distance
            to its k nearest neighbours) in mode novelty, the distance to its nearest neighbour in
            mode replace; Euclidean, in the task's descriptor units, not normalised (descriptor
            units, >= 0); with adapt_threshold, the starting value
        k: neighbours whose mean distance is a newcomer's novelty, in mode novelty (replace mode
            uses the nearest one only) (neighbours, >= 1)
        mode: ``novelty`` (plain NS) or ``replace`` (Cully & Demiris), the admission rule above
        include_batch: count every other newcomer of the batch as a neighbour, added or not
            (else only the archive and the newcomers added before it)
        coverage_shape: cells per descriptor dimension of the passive grid that measures
            coverage; it decides nothing about admission (cells, one entry per descriptor
            dimension, each >= 1; null: 10 each)
        coverage_bounds: (low, high) per descriptor dimension of that grid (descriptor units,
            low < high; null: the task's descriptor range)
        adapt_threshold: adapt the threshold: 5 % up after a batch that added more than
            adapt_high, 5 % down after adapt_stall batches in a row that added none
        adapt_high: a batch that adds more than this many newcomers raises the threshold
            (individuals, >= 0)
        adapt_stall: batches in a row adding nothing before the threshold is lowered (batches,
            >= 1)
    """

    context_params = ("genome_dim", "descriptor_low", "descriptor_high")

    def __init__(
        self,
        *,
        threshold: float,
        k: int = 15,
        mode: Literal["novelty", "replace"] = "novelty",
        include_batch: bool = False,
        coverage_shape: list[int] | None = None,
        coverage_bounds: list[tuple[float, float]] | None = None,
        adapt_threshold: bool = False,
        adapt_high: int = 4,
        adapt_stall: int = 10,
        genome_dim: int = 0,
        descriptor_low: list[float] | None = None,
        descriptor_high: list[float] | None = None,
    ):
        if threshold < 0 or k < 1:
            raise ValueError(f"archive: need threshold >= 0 and k >= 1, got {threshold}, {k}")
        coverage_bounds = descriptor_bounds("archive", coverage_bounds, descriptor_low,
                                            descriptor_high).tolist()
        self.descriptor_dim = len(coverage_bounds)
        if coverage_shape is not None and len(coverage_shape) != self.descriptor_dim:
            given = "the task's descriptors have" if descriptor_low is not None else "coverage_bounds has"
            raise ValueError(f"archive: coverage_shape has {len(coverage_shape)} entries but {given} "
                             f"{self.descriptor_dim} dimensions (one entry per descriptor dimension)")
        from qdframe.containers.grid import Grid

        self.coverage_grid = Grid(
            shape=coverage_shape or [10] * self.descriptor_dim, bounds=coverage_bounds
        )
        self.threshold = float(threshold)
        self.k, self.mode, self.include_batch = int(k), mode, bool(include_batch)
        if adapt_high < 0:
            raise ValueError(f"archive: adapt_high must be >= 0, got {adapt_high}")
        if adapt_stall < 1:
            raise ValueError(f"archive: adapt_stall must be >= 1, got {adapt_stall}")
        self.adapt, self.adapt_high, self.adapt_stall = adapt_threshold, adapt_high, adapt_stall
        self._stalled = 0
        self.store = Store(0, genome_dim, self.descriptor_dim, growable=True)
        self._size = 0

    def __len__(self) -> int:
        return self._size

    def slots(self) -> np.ndarray:
        return np.arange(self._size)

    def add(self, batch: Individuals) -> AddResult:
        n = len(batch)
        status = np.zeros(n, dtype=np.int8)
        slot = np.full(n, -1, dtype=np.int64)
        ok = np.flatnonzero(np.all(np.isfinite(batch.descriptor), axis=1) & np.isfinite(batch.fitness))
        if ok.size:
            if self.mode == "novelty":
                self._add_novel(batch, ok, status, slot)
            else:
                self._add_replace(batch, ok, status, slot)
        self._adapt(int((status != 0).sum()))
        return AddResult(status, slot)

    def _reference_knn(self, desc: np.ndarray, k: int):
        """kNN distances (q, k) of desc to the archive, merged with the batch if include_batch."""
        dist, _ = self.knn(desc, k)
        if self.include_batch and desc.shape[0] > 1:
            dist_b, _ = knn(desc, desc, k, self_index=np.arange(desc.shape[0]))
            dist = np.sort(np.hstack([dist, dist_b]), axis=1)[:, :k]
        return dist

    def _add_novel(self, batch, ok, status, slot) -> None:
        desc = batch.descriptor[ok]
        dist = self._reference_knn(desc, self.k)
        novelty = mean_knn_distance(dist, empty=np.inf)
        cand = np.flatnonzero(novelty > self.threshold)
        accepted = np.zeros(ok.size, dtype=bool)
        accepted[cand] = True
        if cand.size > 1 and not self.include_batch:
            # An earlier accepted newcomer changes a candidate's novelty only when it is closer
            # than the candidate's k-th neighbour: resolve those few conflicts in batch order.
            radius = dist[cand, -1]
            tree = cKDTree(desc[cand])
            finite_r = np.where(np.isfinite(radius), radius, np.inf)
            for j, i in enumerate(cand):
                near = tree.query_ball_point(desc[i], finite_r[j]) if np.isfinite(finite_r[j]) \
                    else range(cand.size)
                earlier = [cand[m] for m in near if m < j and accepted[cand[m]]]
                if not earlier:
                    continue
                extra = np.linalg.norm(desc[earlier] - desc[i], axis=1)
                d = np.sort(np.concatenate([dist[i][np.isfinite(dist[i])], extra]))[: self.k]
                accepted[i] = d.mean() > self.threshold
        rows = ok[accepted]
        slots = np.arange(self._size, self._size + rows.size)
        self.store.ensure_capacity(self._size + rows.size)
        self.store.write(slots, batch, rows)
        self._size += rows.size
        status[rows] = NEW
        slot[rows] = slots

    def _add_replace(self, batch, ok, status, slot) -> None:
        """Replace mode with sequential semantics, vectorised. Newcomer j (in batch order) sees
        the archive as it was before the batch and the earlier newcomers added as new entries
        (at their own descriptors). It is new when the nearest of those is farther than the
        threshold (and, with include_batch, no other newcomer is that close); otherwise it
        replaces that nearest entry when strictly fitter than it and every earlier replacer."""
        desc = batch.descriptor[ok]
        n, thr = desc.shape[0], self.threshold
        d_arch, i_arch = (a[:, 0] for a in self.knn(desc, 1))
        # Pairs (i < j) of newcomers within the threshold: the only ones that change a decision.
        pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1e-12, output_type="ndarray").reshape(-1, 2)
        dist = np.linalg.norm(desc[pairs[:, 0]] - desc[pairs[:, 1]], axis=1)
        pairs, dist = pairs[dist <= thr], dist[dist <= thr]
        blocked = np.zeros(n, dtype=bool)
        if self.include_batch:
            blocked[pairs.ravel()] = True
        is_new = (d_arch > thr) & ~blocked
        # A candidate stays new unless an earlier candidate within the threshold was added.
        conflict = pairs[is_new[pairs[:, 0]] & is_new[pairs[:, 1]]]
        if conflict.size:  # in batch order of the later one: earlier decisions are final
            conflict = conflict[np.argsort(conflict[:, 1], kind="stable")]
            later, first = np.unique(conflict[:, 1], return_index=True)
            for j, a, b in zip(later, first, np.r_[first[1:], conflict.shape[0]]):
                is_new[j] = not is_new[conflict[a:b, 0]].any()
        new_pos = np.flatnonzero(is_new)
        new_slot = np.full(n, -1, dtype=np.int64)
        new_slot[new_pos] = self._size + np.arange(new_pos.size)
        self.store.ensure_capacity(self._size + new_pos.size)
        self.store.write(new_slot[new_pos], batch, ok[new_pos])
        self._size += new_pos.size
        status[ok[new_pos]], slot[ok[new_pos]] = NEW, new_slot[new_pos]
        # The others target their nearest entry: the archive's, or an earlier new one strictly
        # closer (the nearest such, the earliest on a tie).
        target = np.where(~is_new & (d_arch <= thr), i_arch, -1)
        to_new = is_new[pairs[:, 0]] & ~is_new[pairs[:, 1]]
        if to_new.any():
            p, d = pairs[to_new], dist[to_new]
            order = np.lexsort((p[:, 0], d, p[:, 1]))
            p, d = p[order], d[order]
            nearest = np.r_[True, p[1:, 1] != p[:-1, 1]]
            j, i, d = p[nearest, 1], p[nearest, 0], d[nearest]
            closer = d < d_arch[j]
            target[j[closer]] = new_slot[i[closer]]
        rep = np.flatnonzero(target >= 0)
        if rep.size:
            t = target[rep]
            won, _, final = sequential_winners(t, batch.fitness[ok[rep]], self.store.arrays["fitness"][t],
                                               np.ones(rep.size, dtype=bool))
            status[ok[rep[won]]], slot[ok[rep[won]]] = IMPROVED, t[won]
            if final.size:
                self.store.write(t[final], batch, ok[rep[final]])

    def _adapt(self, added: int) -> None:
        if not self.adapt:
            return
        self._stalled = 0 if added else self._stalled + 1
        if added > self.adapt_high:
            self.threshold *= 1.05
        elif self._stalled >= self.adapt_stall:
            self.threshold *= 0.95
            self._stalled = 0

    def coverage(self) -> float:
        cells = self.coverage_grid.cell_index(self.store.arrays["descriptor"][: self._size])
        return np.unique(cells[cells >= 0]).size / self.coverage_grid.n_cells

    def state(self) -> dict[str, np.ndarray]:
        s = self.store.state()
        s = {k: v[: self._size] for k, v in s.items()}
        s["_size"] = np.array(self._size)
        s["_threshold"] = np.array(self.threshold)
        s["_stalled"] = np.array(self._stalled)
        return s

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        state = dict(state)
        self._size = int(state.pop("_size"))
        self.threshold = float(state.pop("_threshold"))
        self._stalled = int(state.pop("_stalled"))
        self.store.load_state(state)
