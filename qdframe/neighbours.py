"""k-nearest-neighbour distances in descriptor space, the basis of novelty and local competition."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def knn(queries: np.ndarray, reference: np.ndarray, k: int, self_index: np.ndarray | None = None):
    """Distances and indices of the k nearest reference points of each query.

    queries: (q, d); reference: (r, d). self_index: (q,) index of each query inside reference
    (or -1): that one entry is excluded, so a query is never its own neighbour while a true
    duplicate still is. Returns (dist, idx), each (q, k'), k' = min(k, available), sorted by
    distance; missing neighbours are padded with dist inf and idx -1.
    """
    q = queries.shape[0]
    r = reference.shape[0]
    if r == 0 or q == 0 or k == 0:
        return np.full((q, k), np.inf), np.full((q, k), -1, dtype=np.int64)
    extra = 0 if self_index is None else 1
    kk = min(k + extra, r)
    dist, idx = cKDTree(reference).query(queries, k=kk)
    dist = np.asarray(dist, dtype=float).reshape(q, kk)
    idx = np.asarray(idx, dtype=np.int64).reshape(q, kk)
    if self_index is not None:
        is_self = idx == np.asarray(self_index).reshape(q, 1)
        # drop the self match if present, else the farthest column
        drop = np.where(is_self.any(axis=1), is_self.argmax(axis=1), kk - 1)
        keep = np.ones((q, kk), dtype=bool)
        keep[np.arange(q), drop] = False
        dist = dist[keep].reshape(q, kk - 1)
        idx = idx[keep].reshape(q, kk - 1)
    if dist.shape[1] < k:
        pad = k - dist.shape[1]
        dist = np.hstack([dist, np.full((q, pad), np.inf)])
        idx = np.hstack([idx, np.full((q, pad), -1, dtype=np.int64)])
    return dist, idx


def mean_knn_distance(dist: np.ndarray, empty: float = 0.0) -> np.ndarray:
    """Novelty: mean of the finite distances per row of dist (q, k); ``empty`` where there are none.

    With fewer than k neighbours available the mean is over those there are.
    """
    finite = np.isfinite(dist)
    count = finite.sum(axis=1)
    total = np.where(finite, dist, 0.0).sum(axis=1)
    out = np.full(total.shape, float(empty))
    np.divide(total, count, out=out, where=count > 0)
    return out
