"""The fixed scheduler [fixed]: every emitter every generation, in fixed shares."""

from __future__ import annotations

import numpy as np

from qdframe.schedulers.base import Scheduler, split


class Fixed(Scheduler):
    """Every emitter every generation: its ``batch`` if the entries give them (they must add
    up to batch_size), else batch_size split in proportion to the entries' ``share`` (default
    1), the rounding remainder going round robin from generation to generation."""

    def __init__(self, *, batch_size: int = 1, shares: list[float] | None = None,
                 batches: list[int | None] | None = None):
        k = len(shares or batches or [1])
        shares = np.asarray(shares if shares is not None else [1.0] * k, dtype=float)
        if np.any(shares <= 0):
            raise ValueError(f"every emitter share must be > 0, got {shares.tolist()}")
        self.batch_size, self.shares = int(batch_size), shares
        given = [b for b in (batches or []) if b is not None]
        if given and len(given) != k:
            raise ValueError("give a batch to every emitter or to none (then shares split batch_size)")
        self.fixed = np.asarray(given, dtype=np.int64) if given else None
        if self.fixed is not None and (np.any(self.fixed < 1) or self.fixed.sum() != batch_size):
            raise ValueError(f"the emitters' batches {self.fixed.tolist()} must be >= 1 and add "
                             f"up to batch_size {batch_size}")
        self.nominal = self.fixed if self.fixed is not None else split(batch_size, shares, 0)
        if np.any(self.nominal < 1):
            raise ValueError(f"batch_size {batch_size} leaves an emitter no genome at shares "
                             f"{shares.tolist()}")
        self._generations = 0

    def counts(self, generation: int) -> np.ndarray:
        if self.fixed is not None:
            return self.fixed.copy()
        return split(self.batch_size, self.shares, generation)

    def tell(self, counts, added) -> None:
        self._generations += 1

    def chosen(self) -> np.ndarray:
        return np.full(self.shares.size, self._generations, dtype=np.int64)

    def state(self):
        return {"generations": np.array(self._generations)}

    def load_state(self, state):
        self._generations = int(state["generations"])
