"""The N-dimensional grid of MAP-Elites."""

from __future__ import annotations

from typing import Literal

import numpy as np

from qdframe.containers.base import descriptor_bounds
from qdframe.containers.cells import CellContainer


class Grid(CellContainer):
    """A grid over the descriptor space: ``shape[i]`` cells of equal width on dimension i.

    Cell i of a dimension covers [low + i w, low + (i + 1) w), the last one also includes high;
    descriptors outside ``bounds`` are clipped into the edge cells on both sides
    (``out_of_bounds: clip``) or not added (``reject``). bounds default to the task's range.
    ``learning_rate`` < 1 with a ``threshold_min`` makes it CMA-MAE's soft archive: per-cell
    acceptance thresholds (qdframe.containers.cells.CellContainer).

    Parameters:
        shape: cells per descriptor dimension, of equal width (cells, one entry per descriptor
            dimension, each >= 1)
        bounds: (low, high) per descriptor dimension of the grid (descriptor units, low < high;
            null: the task's descriptor range)
        out_of_bounds: a descriptor outside bounds goes to the edge cell (``clip``) or is not
            added (``reject``)
        learning_rate: CMA-MAE's threshold learning rate: a cell's acceptance threshold t moves
            to (1 - learning_rate) t + learning_rate f when fitness f > t takes it; 1 with no
            threshold_min is plain MAP-Elites (fraction, 0 < learning_rate <= 1; below 1 needs
            threshold_min)
        threshold_min: acceptance threshold of an empty cell (fitness units, finite; null: no
            thresholds, the elite's fitness decides)
    """

    context_params = ("genome_dim", "descriptor_low", "descriptor_high")

    def __init__(
        self,
        *,
        shape: list[int],
        bounds: list[tuple[float, float]] | None = None,
        out_of_bounds: Literal["clip", "reject"] = "clip",
        learning_rate: float = 1.0,
        threshold_min: float | None = None,
        genome_dim: int = 0,
        descriptor_low: list[float] | None = None,
        descriptor_high: list[float] | None = None,
    ):
        b = descriptor_bounds("grid", bounds, descriptor_low, descriptor_high)
        self.shape = tuple(int(s) for s in shape)
        if any(s < 1 for s in self.shape):
            raise ValueError(f"grid: every entry of shape must be >= 1, got {list(self.shape)}")
        if b.shape != (len(self.shape), 2):
            given = ("the task's descriptors have" if bounds is None else "bounds has") + f" {len(b)}"
            raise ValueError(f"grid: shape has {len(self.shape)} entries but {given} dimensions "
                             f"(shape and bounds need one entry per descriptor dimension)")
        self.low, self.high = b[:, 0], b[:, 1]
        self.out_of_bounds = out_of_bounds
        self.descriptor_dim = len(self.shape)
        self.n_cells = int(np.prod(self.shape))
        try:
            self._init_store(genome_dim, learning_rate, threshold_min)
        except ValueError as exc:
            raise ValueError(f"grid: {exc}") from None

    def cell_coords(self, descriptors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(n, dim) integer cell coordinates and an (n,) mask of descriptors inside bounds."""
        d = np.asarray(descriptors, dtype=float)
        inside = np.all((d >= self.low) & (d <= self.high), axis=1) & np.all(np.isfinite(d), axis=1)
        frac = (d - self.low) / (self.high - self.low)
        dims = np.asarray(self.shape)
        # non-finite and far-out descriptors are clamped before the cast (their cell is decided by
        # ``inside``); a tiny epsilon keeps descriptors exactly on a boundary in the upper cell
        frac = np.clip(np.nan_to_num(frac, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
        coords = np.floor(frac * dims + 1e-9).astype(np.int64)
        return np.clip(coords, 0, dims - 1), inside

    def cell_index(self, descriptors: np.ndarray) -> np.ndarray:
        coords, inside = self.cell_coords(descriptors)
        flat = np.ravel_multi_index(coords.T, self.shape).astype(np.int64)
        if self.out_of_bounds == "reject":
            flat[~inside] = -1
        else:
            flat[~np.all(np.isfinite(descriptors), axis=1)] = -1
        return flat

    def cell_centres(self) -> np.ndarray:
        """(n_cells, dim) centre of every cell, in flat-index order."""
        axes = [self.low[i] + (np.arange(s) + 0.5) * (self.high[i] - self.low[i]) / s
                for i, s in enumerate(self.shape)]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(self.shape))
