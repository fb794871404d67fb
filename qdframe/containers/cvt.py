"""The centroidal Voronoi tessellation (CVT) of CVT-MAP-Elites."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from qdframe.containers.base import descriptor_bounds
from qdframe.containers.cells import CellContainer


class CVTGrid(CellContainer):
    """``cells`` Voronoi cells whose centroids come from k-means on uniform samples in bounds.

    The centroids are computed once from ``seed`` and stored with the container's state, so a
    resumed or reloaded archive uses exactly the same cells. ``learning_rate`` and
    ``threshold_min``: CMA-MAE's per-cell thresholds, as for the grid.

    Parameters:
        cells: Voronoi cells, each holding one elite (cells, 1 <= cells <= samples)
        bounds: (low, high) per descriptor dimension of the box the k-means samples are drawn
            from; a descriptor outside it still goes to its nearest centroid, never rejected
            (descriptor units, low < high; null: the task's descriptor range)
        samples: uniform random points in bounds that k-means clusters into the cells (points,
            >= cells)
        kmeans_iterations: most Lloyd iterations of k-means (iterations, >= 1, checked by
            scikit-learn)
        seed: seed of the samples and of k-means, the container's own (not the run's seed):
            equal cells, bounds, samples, kmeans_iterations and seed give equal centroids
            (integer, 0 to 2**32 - 1, checked by numpy and scikit-learn)
        learning_rate: CMA-MAE's threshold learning rate: a cell's acceptance threshold t moves
            to (1 - learning_rate) t + learning_rate f when fitness f > t takes it; 1 with no
            threshold_min is plain CVT-MAP-Elites (fraction, 0 < learning_rate <= 1; below 1 needs
            threshold_min)
        threshold_min: acceptance threshold of an empty cell (fitness units, finite; null: no
            thresholds, the elite's fitness decides)
    """

    context_params = ("genome_dim", "descriptor_low", "descriptor_high")

    def __init__(
        self,
        *,
        cells: int,
        bounds: list[tuple[float, float]] | None = None,
        samples: int = 25000,
        kmeans_iterations: int = 20,
        seed: int = 0,
        learning_rate: float = 1.0,
        threshold_min: float | None = None,
        genome_dim: int = 0,
        descriptor_low: list[float] | None = None,
        descriptor_high: list[float] | None = None,
    ):
        b = descriptor_bounds("cvt", bounds, descriptor_low, descriptor_high)
        if cells < 1 or samples < cells:
            raise ValueError(f"cvt: need 1 <= cells <= samples, got cells={cells}, samples={samples}")
        self.low, self.high = b[:, 0], b[:, 1]
        self.descriptor_dim = b.shape[0]
        self.n_cells = int(cells)
        self.centroids = self._kmeans(samples, kmeans_iterations, seed)
        self._tree = cKDTree(self.centroids)
        try:
            self._init_store(genome_dim, learning_rate, threshold_min)
        except ValueError as exc:
            raise ValueError(f"cvt: {exc}") from None

    def _kmeans(self, samples: int, iterations: int, seed: int) -> np.ndarray:
        from sklearn.cluster import KMeans

        rng = np.random.default_rng(seed)
        x = rng.uniform(self.low, self.high, size=(samples, self.descriptor_dim))
        km = KMeans(n_clusters=self.n_cells, init="random", n_init=1, max_iter=iterations,
                    random_state=seed)
        return km.fit(x).cluster_centers_

    def cell_index(self, descriptors: np.ndarray) -> np.ndarray:
        d = np.asarray(descriptors, dtype=float)
        finite = np.all(np.isfinite(d), axis=1)
        idx = np.full(d.shape[0], -1, dtype=np.int64)
        if finite.any():
            idx[finite] = self._tree.query(d[finite])[1]
        return idx

    def state(self) -> dict[str, np.ndarray]:
        return {**super().state(), "centroids": self.centroids.copy()}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        state = dict(state)
        self.centroids = np.asarray(state.pop("centroids"))
        self._tree = cKDTree(self.centroids)
        super().load_state(state)
