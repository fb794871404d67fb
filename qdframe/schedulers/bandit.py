"""The bandit scheduler [bandit]: UCB1 over the emitters (ME-MAP-Elites)."""

from __future__ import annotations

import numpy as np

from qdframe.schedulers.base import Scheduler


class Bandit(Scheduler):
    """Multi-Emitter MAP-Elites's scheduler (Cully, GECCO 2021): each generation the ``active``
    emitters of highest UCB1 score share batch_size equally (remainder to the first chosen),
    every emitter being tried once first, in order. Score of emitter i:
    r_i / n_i + zeta * sqrt(2 ln N / n_i), n_i the generations it was active, r_i the sum of its
    rewards, N = sum of n_i; ties go to the lower index. An emitter's reward for a generation is
    the share of its genomes (in [0, 1]) that were new or improved in the result container (its
    ``eN_new + eN_improved`` over ``eN_evaluations``), what the run gains, as in Cully 2021
    (arXiv:2007.05352), which rewards an emitter by the solutions it added to the archive; not
    what a CMA-MAE soft archive took, which is nearly every genome and made the emitters take
    turns whatever they added (issue 34). Without a soft archive the two are the same.

    Parameters:
        active: emitters chosen each generation, sharing batch_size equally (emitters, 1 to the
            number of emitters, and at most batch_size)
        zeta: weight of UCB1's exploration term (dimensionless, >= 0; 0: always the best mean
            reward so far)
    """

    def __init__(self, *, active: int = 1, zeta: float = 1.0, batch_size: int = 1,
                 shares: list[float] | None = None, batches: list[int | None] | None = None):
        k = len(shares or batches or [1])
        if not 1 <= active <= k:
            raise ValueError(f"bandit: active must be between 1 and the {k} emitters, got {active}")
        if zeta < 0:
            raise ValueError(f"bandit: zeta must be >= 0, got {zeta}")
        if batches and any(b is not None for b in batches) or shares and any(s != 1 for s in shares):
            raise ValueError("bandit: emitters get equal parts of batch_size; give no share or batch")
        if batch_size < active:
            raise ValueError(f"bandit: batch_size {batch_size} is smaller than active {active}")
        self.active, self.zeta, self.batch_size = int(active), float(zeta), int(batch_size)
        self.selections = np.zeros(k, dtype=np.int64)
        self.rewards = np.zeros(k)
        self.nominal = np.full(k, batch_size // active, dtype=np.int64)

    def scores(self) -> np.ndarray:
        """(k,) UCB1 scores; inf for emitters never tried."""
        n = self.selections
        with np.errstate(divide="ignore", invalid="ignore"):
            s = self.rewards / n + self.zeta * np.sqrt(2 * np.log(max(n.sum(), 1)) / n)
        return np.where(n > 0, s, np.inf)

    def counts(self, generation: int) -> np.ndarray:
        chosen = np.argsort(-self.scores(), kind="stable")[: self.active]
        out = np.zeros(self.selections.size, dtype=np.int64)
        out[chosen] = self.batch_size // self.active
        out[chosen[: self.batch_size % self.active]] += 1
        return out

    def tell(self, counts, added) -> None:
        on = counts > 0
        self.selections[on] += 1
        self.rewards[on] += added[on] / counts[on]

    def chosen(self) -> np.ndarray:
        return self.selections.copy()

    def state(self):
        return {"selections": self.selections, "rewards": self.rewards}

    def load_state(self, state):
        self.selections = np.array(state["selections"], dtype=np.int64)
        self.rewards = np.array(state["rewards"], dtype=float)
