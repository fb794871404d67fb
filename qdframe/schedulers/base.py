"""Schedulers: how a generation's batch is shared among the emitters.

``counts(generation) -> (k,)`` genomes each emitter makes this generation (0: inactive);
``tell(counts, added)`` with how many of each one's genomes the result container (the
recipe's ``container``, whose metrics are reported) took as new or improved; ``nominal``
(k,) each emitter's usual batch (its CMA-ES population size, say). State: arrays only.
"""

from __future__ import annotations

import numpy as np


class Scheduler:
    context_params = ("batch_size", "shares", "batches")
    nominal: np.ndarray

    def counts(self, generation: int) -> np.ndarray:
        raise NotImplementedError

    def tell(self, counts: np.ndarray, added: np.ndarray) -> None:
        pass

    def chosen(self) -> np.ndarray:
        """(k,) generations each emitter was active in so far."""
        raise NotImplementedError

    def state(self) -> dict[str, np.ndarray]:
        return {}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        pass


def split(total: int, weights: np.ndarray, offset: int) -> np.ndarray:
    """total split in proportion to weights (k,): floors, the remainder one each to the
    emitters from ``offset`` on, round robin."""
    k = weights.size
    base = np.floor(total * weights / weights.sum()).astype(np.int64)
    extra = np.zeros(k, dtype=np.int64)
    extra[(offset + np.arange(total - base.sum())) % k] = 1
    return base + extra
