"""CMA-ES emitters: CMA-ME (Fontaine et al., GECCO 2020) and CMA-MAE (Fontaine & Nikolaidis,
GECCO 2023)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from qdframe.containers.cells import CellContainer
from qdframe.individuals import NOT_ADDED, AddResult, Individuals
from qdframe.emitters.base import Emitter
from qdframe.emitters.cmaes import CMAES

Ranker = Literal["imp", "2imp", "rd", "2rd", "obj", "2obj"]


class CMAME(Emitter):
    """A CMA-ES whose samples are ranked by what they did to the feedback container.

    ``ranker``: ``imp`` the improvement value (fitness minus the cell's threshold before the
    batch), ``rd`` the projection of the descriptor on a random direction of descriptor space
    (drawn again at each restart), ``obj`` the fitness; the ``2`` forms rank first by status
    (new, improved, not added), then by that value: ``2imp`` is the paper's improvement emitter,
    ``2rd`` its random direction emitter, ``2obj`` its optimizing emitter. ``selection``:
    ``filter`` takes as parents the top as many as were added, ``mu`` the top half.
    ``statuses``: ``batch`` judges each sample against the container as it was before the
    batch (pyribs's semantics: several samples into one empty cell are all new), ``sequential``
    by the container's own one-by-one statuses (fewer parents; 4 % less coverage on pyribs's
    sphere benchmark, tests/test_reference_emitters.py).
    Restarts, from a uniformly drawn elite of the feedback container (x0 while it is empty):
    when CMA-ES converges (condition number > 1e14, step < 1e-11, best and worst ranked values
    equal), or after ``restart_after`` generations in a row that added nothing (1: the paper's
    rule; null: convergence only). ``x0`` defaults to the centre of the genome bounds; ``bounds``:
    ``resample`` draws again samples outside the genome bounds (clipped after 100 draws),
    ``clip`` clips them, ``ignore`` evaluates them as they are.

    Parameters:
        sigma0: the CMA-ES's initial step size, again at each restart, the same for every gene
            (genome units, > 0)
        x0: the CMA-ES's first mean (genome units, one value per gene; null: the centre of the
            genome bounds, which must then be finite); later restarts start from an elite
        ranker: how samples are ranked: ``imp``, ``rd`` or ``obj`` (improvement value, random
            direction, fitness), ``2imp``, ``2rd``, ``2obj`` (by status first, then that value);
            ``imp`` and ``2imp`` need a grid or cvt feedback container, ``rd`` and ``2rd`` the
            task's descriptor range
        selection: the parents of the CMA-ES update: ``filter`` (the top as many as the container
            took) or ``mu`` (the top half)
        restart_after: generations in a row that add nothing before a restart (generations, >= 1;
            null: restart on convergence only)
        statuses: which statuses rank and filter: ``batch`` (against the container before the
            batch) or ``sequential`` (the container's one-by-one ones)
        bounds: samples outside the genome bounds are drawn again (``resample``, clipped after 100
            draws), clipped (``clip``) or evaluated as they are (``ignore``)
    """

    context_params = ("genome_dim", "genome_low", "genome_high", "descriptor_low", "descriptor_high")

    def __init__(
        self,
        *,
        sigma0: float = 0.5,
        x0: list[float] | None = None,
        ranker: Ranker = "2imp",
        selection: Literal["filter", "mu"] = "filter",
        restart_after: int | None = 1,
        statuses: Literal["batch", "sequential"] = "batch",
        bounds: Literal["resample", "clip", "ignore"] = "resample",
        genome_dim: int = 0,
        genome_low: list[float] | None = None,
        genome_high: list[float] | None = None,
        descriptor_low: list[float] | None = None,
        descriptor_high: list[float] | None = None,
    ):
        if sigma0 <= 0:
            raise ValueError(f"sigma0 must be > 0, got {sigma0}")
        if restart_after is not None and restart_after < 1:
            raise ValueError(f"restart_after must be >= 1 or null, got {restart_after}")
        low = np.asarray(genome_low if genome_low is not None else [-np.inf] * genome_dim, dtype=float)
        high = np.asarray(genome_high if genome_high is not None else [np.inf] * genome_dim, dtype=float)
        if x0 is None:
            if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
                raise ValueError("x0 is required when the genome has no finite bounds")
            x0 = (low + high) / 2
        self.x0 = np.asarray(x0, dtype=float)
        if self.x0.shape != (genome_dim,):
            raise ValueError(f"x0 must have {genome_dim} values (the genome), got {self.x0.size}")
        if ranker in ("rd", "2rd") and (descriptor_low is None or descriptor_high is None):
            raise ValueError(f"ranker {ranker!r} needs the task's descriptor range")
        self.sigma0, self.ranker, self.selection = float(sigma0), ranker, selection
        self.restart_after, self.statuses, self.bounds = restart_after, statuses, bounds
        self.low, self.high = low, high
        self.span = None if descriptor_low is None else np.asarray(descriptor_high) - np.asarray(descriptor_low)
        self.es: CMAES | None = None
        self.restarts = 0
        self.stall = 0
        self.direction = np.full(0 if self.span is None else self.span.size, np.nan)

    def setup(self, batch_size: int, view) -> None:
        if self.ranker in ("imp", "2imp") and not isinstance(view.feedback, CellContainer):
            raise ValueError(f"ranker {self.ranker!r} needs improvement values, which only cell "
                             f"containers (grid, cvt) report")
        self.es = CMAES(dim=self.x0.size, sigma0=self.sigma0, batch_size=max(2, batch_size))
        self.es.reset(self.x0)

    def ask(self, n: int, view) -> tuple[np.ndarray, np.ndarray]:
        rng = view.rng
        if self.ranker in ("rd", "2rd") and np.isnan(self.direction).any():
            self.direction = rng.standard_normal(self.span.size) * self.span
        x = self.es.ask(n, rng)
        if self.bounds == "resample":
            for _ in range(100):
                out = np.flatnonzero(np.any((x < self.low) | (x > self.high), axis=1))
                if out.size == 0:
                    break
                x[out] = self.es.ask(out.size, rng)
        if self.bounds != "ignore":
            x = np.clip(x, self.low, self.high)
        return x, np.full(n, -1, dtype=np.int64)

    def status(self, result: AddResult) -> np.ndarray:
        """(n,) the statuses this emitter reads (``statuses``; the container's own where it
        gives no batch statuses)."""
        if self.statuses == "batch" and result.batch_status is not None:
            return result.batch_status
        return result.status

    def ranking(self, batch: Individuals, result: AddResult) -> tuple[np.ndarray, np.ndarray]:
        """(order (n,) best first, the ranked values: (n,) or, two-stage, (n, 2) status and
        value) of the last batch."""
        kind = self.ranker.lstrip("2")
        if kind == "imp":
            key = result.value
        elif kind == "obj":
            key = batch.fitness
        else:
            key = batch.descriptor @ self.direction
        key = np.nan_to_num(np.asarray(key, dtype=float), nan=-np.inf)
        if self.ranker.startswith("2"):
            status = self.status(result).astype(float)
            order = np.lexsort((-key, -status))
            return order, np.column_stack([status, key])[order]
        order = np.argsort(-key, kind="stable")
        return order, key[order]

    def tell(self, batch: Individuals, result: AddResult, view) -> None:
        n = len(batch)
        if n == 0:
            return
        order, ranked = self.ranking(batch, result)
        added = int(np.count_nonzero(self.status(result) != NOT_ADDED))
        mu = added if self.selection == "filter" else n // 2
        self.es.tell(batch.genome[order[:mu]], n)
        self.stall = 0 if added else self.stall + 1
        ends = ranked[[0, -1]]
        flat = n >= 2 and np.all(np.isfinite(ends)) and np.linalg.norm(ends[0] - ends[1]) < 1e-12
        if self.es.converged() or flat or (self.restart_after is not None and self.stall >= self.restart_after):
            self.restart(view)

    def restart(self, view) -> None:
        source = view.feedback
        slots = source.slots()
        x0 = self.x0 if slots.size == 0 else source.store.arrays["genome"][slots[view.rng.integers(slots.size)]]
        self.es.reset(x0)
        self.direction[:] = np.nan
        self.restarts += 1
        self.stall = 0

    def state(self) -> dict[str, np.ndarray]:
        return {**{f"es/{k}": v for k, v in self.es.state().items()}, "restarts": np.array(self.restarts),
                "stall": np.array(self.stall), "direction": self.direction}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        self.es.load_state({k[3:]: v for k, v in state.items() if k.startswith("es/")})
        self.restarts, self.stall = int(state["restarts"]), int(state["stall"])
        self.direction = np.array(state["direction"], dtype=float)


class CMAMAE(CMAME):
    """CMA-MAE's emitter: CMA-ME ranking by improvement over the soft archive's per-cell
    thresholds (``imp``), ``mu`` selection, restarts on convergence only. It needs the recipe's
    ``soft_archive``: a grid or CVT with ``learning_rate`` < 1 and a ``threshold_min``; the
    run's ``container`` stays the result archive (plain MAP-Elites, what is reported)."""

    def __init__(
        self,
        *,
        sigma0: float = 0.5,
        x0: list[float] | None = None,
        ranker: Ranker = "imp",
        selection: Literal["filter", "mu"] = "mu",
        restart_after: int | None = None,
        statuses: Literal["batch", "sequential"] = "batch",
        bounds: Literal["resample", "clip", "ignore"] = "resample",
        genome_dim: int = 0,
        genome_low: list[float] | None = None,
        genome_high: list[float] | None = None,
        descriptor_low: list[float] | None = None,
        descriptor_high: list[float] | None = None,
    ):
        super().__init__(sigma0=sigma0, x0=x0, ranker=ranker, selection=selection,
                         restart_after=restart_after, statuses=statuses, bounds=bounds,
                         genome_dim=genome_dim,
                         genome_low=genome_low, genome_high=genome_high,
                         descriptor_low=descriptor_low, descriptor_high=descriptor_high)

    def setup(self, batch_size: int, view) -> None:
        if getattr(view.soft_archive, "thresholds", None) is None:
            raise ValueError("cma_mae needs a soft_archive with thresholds (a grid or cvt with "
                             "learning_rate < 1 and threshold_min)")
        super().setup(batch_size, view)
