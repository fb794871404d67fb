"""The container contract and the per-slot storage every container uses.

A container holds individuals in slots. ``add(batch)`` inserts a batch and reports per
individual whether it was new, improved an existing entry or was not added; scores (fitness,
novelty, curiosity...) live beside the members and are refreshed by the loop each generation.
"""

from __future__ import annotations

import numpy as np

from qdframe.individuals import AddResult, Individuals, find_ids
from qdframe.neighbours import build_tree, knn

CORE_FIELDS = ("genome", "descriptor", "fitness", "id", "parent_id")


def descriptor_bounds(name: str, bounds, low, high) -> np.ndarray:
    """(d, 2) bounds given by the recipe, else the task's descriptor range (low, high);
    ValueError naming the container when there are none or a low is not below its high."""
    if bounds is None:
        if low is None or high is None:
            raise ValueError(f"{name}: bounds are required (the task gives no descriptor range)")
        bounds = list(zip(low, high))
    b = np.asarray(bounds, dtype=float)
    if b.ndim != 2 or b.shape[1] != 2:
        raise ValueError(f"{name}: bounds must be a (low, high) pair per dimension, got {bounds}")
    if np.any(b[:, 1] <= b[:, 0]):
        raise ValueError(f"{name}: every bound needs low < high, got {b.tolist()}")
    return b


def sequential_winners(target: np.ndarray, fitness: np.ndarray, incumbent: np.ndarray,
                       occupied: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which newcomers win their slot when inserted one by one, vectorised.

    target: (n,) slot of each newcomer, in batch order; fitness: (n,) theirs; incumbent: (n,)
    the fitness the target slot holds now, counted where occupied (n,) is True. A newcomer wins
    when it is strictly fitter than the incumbent and than every earlier newcomer of its slot.
    Returns (won (n,) bool, first (n,) bool: the slot's first newcomer, final: indices of each
    slot's last winner, the entries to write). Dense ranks make a segmented running maximum exact.
    """
    n = target.size
    ranks = np.unique(np.concatenate([fitness, incumbent[occupied]]),
                      return_inverse=True)[1].astype(np.int64) + 1
    r_new = ranks[:n]
    r_inc = np.zeros(n, dtype=np.int64)
    r_inc[occupied] = ranks[n:]
    order = np.lexsort((np.arange(n), target))  # by slot, then batch order
    t, r, inc = target[order], r_new[order], r_inc[order]
    start = np.r_[True, t[1:] != t[:-1]]
    base = (np.cumsum(start) - 1) * (int(ranks.max()) + 1)
    prefix = np.maximum.accumulate(base + r)
    earlier = np.maximum(np.r_[0, prefix[:-1]] - base, 0)  # best rank earlier in the slot
    won_sorted = r > np.maximum(earlier, inc)
    won, first = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    won[order], first[order] = won_sorted, start
    winners = np.flatnonzero(won_sorted)  # by slot, then batch order: the last of a slot is final
    final = order[winners[np.r_[t[winners][1:] != t[winners][:-1], True]]] if winners.size else winners
    return won, first, final

class Store:
    """Column arrays indexed by slot: core fields, extras ("extra/NAME") and scores ("score/NAME").

    capacity grows by doubling (to at least 16 slots, or what is needed) when ``growable``;
    ``occupied`` (capacity,) marks used slots.
    """

    def __init__(self, capacity: int, genome_dim: int, descriptor_dim: int, growable: bool):
        self.growable = growable
        self.arrays: dict[str, np.ndarray] = {
            "genome": np.zeros((capacity, genome_dim)),
            "descriptor": np.zeros((capacity, descriptor_dim)),
            "fitness": np.full(capacity, np.nan),
            "id": np.full(capacity, -1, dtype=np.int64),
            "parent_id": np.full(capacity, -1, dtype=np.int64),
        }
        self.occupied = np.zeros(capacity, dtype=bool)
        self.version = 0  # bumped on every change, to invalidate cached neighbour indexes

    @property
    def capacity(self) -> int:
        return self.occupied.shape[0]

    def ensure_capacity(self, needed: int) -> None:
        if needed <= self.capacity:
            return
        if not self.growable:
            raise ValueError(f"store of fixed capacity {self.capacity} cannot hold {needed}")
        new = max(needed, 2 * self.capacity, 16)
        for key, arr in self.arrays.items():
            grown = np.zeros((new,) + arr.shape[1:], dtype=arr.dtype)
            grown[: arr.shape[0]] = arr
            self.arrays[key] = grown
        occ = np.zeros(new, dtype=bool)
        occ[: self.occupied.shape[0]] = self.occupied
        self.occupied = occ

    def write(self, slots: np.ndarray, batch: Individuals, rows: np.ndarray) -> None:
        """Put batch[rows] into slots; scores of those slots restart at 0."""
        a = self.arrays
        for name in CORE_FIELDS:
            a[name][slots] = getattr(batch, name)[rows]
        for name, values in batch.extras.items():
            key = "extra/" + name
            if key not in a:
                a[key] = np.zeros((self.capacity,) + values.shape[1:], dtype=values.dtype)
            a[key][slots] = values[rows]
        for key in a:
            if key.startswith("score/"):
                a[key][slots] = 0.0
        self.occupied[slots] = True
        self.version += 1

    def clear(self) -> None:
        self.occupied[:] = False
        self.version += 1

    def view(self, slots: np.ndarray) -> Individuals:
        a = self.arrays
        extras = {k[6:]: a[k][slots] for k in a if k.startswith("extra/")}
        return Individuals(a["genome"][slots], a["descriptor"][slots], a["fitness"][slots],
                           a["id"][slots], a["parent_id"][slots], extras)

    def score(self, name: str) -> np.ndarray:
        """The (capacity,) array of score NAME, created at 0."""
        key = "score/" + name
        if key not in self.arrays:
            self.arrays[key] = np.zeros(self.capacity)
        return self.arrays[key]

    def state(self) -> dict[str, np.ndarray]:
        """The arrays themselves (not copies): save them before the store changes again."""
        return {"occupied": self.occupied, **self.arrays}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        self.occupied = np.asarray(state["occupied"], dtype=bool).copy()
        self.arrays = {k: np.asarray(v).copy() for k, v in state.items() if k != "occupied"}
        self.version += 1


class Container:
    """Base of every container. Subclasses implement ``add`` and set ``self.store``."""

    store: Store
    descriptor_dim: int

    def add(self, batch: Individuals) -> AddResult:
        """Insert batch (n individuals); statuses in batch order, as if inserted one by one."""
        raise NotImplementedError

    def slots(self) -> np.ndarray:
        """(m,) indices of the occupied slots, ascending."""
        return np.flatnonzero(self.store.occupied)

    def members(self) -> Individuals:
        """The m current members, in slot order."""
        return self.store.view(self.slots())

    def __len__(self) -> int:
        return int(self.store.occupied.sum())

    def knn(self, queries: np.ndarray, k: int, query_ids: np.ndarray | None = None):
        """(dist, slot), each (q, k): the k nearest members of each query (q, d), padded with
        inf / -1; the member with the query's own id, if any, is skipped. The k-d tree is
        cached until the container changes."""
        cached = getattr(self, "_knn_cache", None)
        if cached is None or cached[0] != self.store.version:
            slots = self.slots()
            tree = build_tree(self.store.arrays["descriptor"][slots]) if slots.size else None
            cached = self._knn_cache = (self.store.version, tree, slots)
        _, tree, slots = cached
        if tree is None:
            q = queries.shape[0]
            return np.full((q, k), np.inf), np.full((q, k), -1, dtype=np.int64)
        self_index = None
        if query_ids is not None:
            self_index = find_ids(self.store.arrays["id"][slots], query_ids)
        dist, idx = knn(queries, tree, k, self_index=self_index)
        return dist, np.where(idx >= 0, slots[np.maximum(idx, 0)], -1)

    def coverage(self) -> float:
        """Share of the descriptor space covered, in [0, 1]."""
        raise NotImplementedError

    def state(self) -> dict[str, np.ndarray]:
        """Everything needed to restore the container exactly (arrays only, no pickle)."""
        return self.store.state()

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        self.store.load_state(state)
