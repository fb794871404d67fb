"""The one QD loop of Cully & Demiris: select, vary, evaluate, add; with an ask/tell interface.

NS, MAP-Elites, NSLC and curiosity variants are all this loop with different parts::

    algo = QDAlgorithm(container=..., selector=..., variation=[...], scores={...}, ...)
    while ...:
        genomes = algo.ask()                  # (n, genome_dim)
        algo.tell(task.evaluate(genomes, algo.seeds))

A selector and variation are one selection emitter; ``emitters=[...]`` with a ``scheduler``
shares each batch among several (CMA-ME, CMA-MAE, ...; qdframe.emitters).
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from qdframe.containers.base import Container
from qdframe.emitters import Emitter, Selection
from qdframe.emitters.base import EMITTER_METRICS, EmitterView
from qdframe.schedulers import Fixed, Scheduler
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED, AddResult, Individuals
from qdframe.operators.scores import Fitness, Score
from qdframe.operators.selectors import Selector
from qdframe.task import Evaluation, Status
from qdframe.operators.variation import Variation


class QDAlgorithm:
    """The loop's state: containers, operators, RNG, generation and id counters.

    The first ``ask()`` returns ``init_genomes`` if set ((n, genome_dim), e.g. an earlier run's
    members), else ``init_size`` uniform random genomes (none when 0: the emitters start at
    once); later ones ``batch_size`` genomes from the emitters, shared by the scheduler (a
    ``selector`` and ``variation`` are one selection emitter). ``tell(evaluation, status)``
    inserts the valid, successfully evaluated ones into the container (and the population and
    the soft archive, if any), credits curiosity and tells each emitter the results of its
    genomes in the feedback container (the soft archive if any, else the container).
    ``seeds`` (n,) uint64 are the per-individual seeds of the last ask, for stochastic tasks.
    """

    def __init__(
        self,
        *,
        container: Container,
        genome_low: np.ndarray,
        genome_high: np.ndarray,
        batch_size: int,
        init_size: int,
        seed: int,
        selector: Selector | None = None,
        variation: list[Variation] = (),
        emitters: list[Emitter] | None = None,
        scheduler: Scheduler | None = None,
        scores: dict[str, Score] | None = None,
        population: Container | None = None,
        soft_archive: Container | None = None,
        emitter_names: list[str] | None = None,
    ):
        if (selector is None) == (emitters is None):
            raise ValueError("give either a selector (and variation) or a list of emitters")
        self.container, self.population, self.soft_archive = container, population, soft_archive
        self.selector, self.variation = selector, list(variation)
        self.scores = {"fitness": Fitness(), **(scores or {})}
        self.low = np.asarray(genome_low, dtype=float)
        self.high = np.asarray(genome_high, dtype=float)
        self.batch_size, self.init_size = int(batch_size), int(init_size)
        self.rng = np.random.default_rng(seed)
        self.generation = 0
        self.evaluations = 0
        self.next_id = 0
        self.cache = None  # an EvaluationCache (qdframe/executors/cache.py) for a deterministic task, or None
        self.reused = 0  # evaluations that took a cached result instead of running the task
        self.init_genomes: np.ndarray | None = None
        self._pending: tuple[np.ndarray, np.ndarray, np.ndarray | None] | None = None
        self.seeds = np.zeros(0, dtype=np.uint64)
        # a selector and variation: one selection emitter, no per-emitter metrics
        self.emitters = list(emitters) if emitters is not None else \
            [Selection(selector=selector, variation=self.variation)]
        self.emitter_names = list(emitter_names or [f"e{i}" for i in range(len(self.emitters))])
        self.scheduler = scheduler or Fixed(batch_size=self.batch_size, shares=[1.0] * len(self.emitters))
        if len(self.scheduler.nominal) != len(self.emitters):
            raise ValueError(f"the scheduler shares {len(self.scheduler.nominal)} ways, there are "
                             f"{len(self.emitters)} emitters")
        self.view = EmitterView(rng=self.rng, low=self.low, high=self.high, container=container,
                                population=population, soft_archive=soft_archive,
                                scores=MappingProxyType(self.scores))
        for i, (emitter, n) in enumerate(zip(self.emitters, self.scheduler.nominal)):
            try:
                emitter.setup(int(n), self.view)
            except ValueError as exc:
                if self.selector is not None:
                    raise
                raise ValueError(f"emitters[{i}]: {exc}") from None
        self.emitter_stats: dict[str, float] = {}

    @property
    def feedback(self) -> Container:
        """The container whose insertion results the emitters are told: the soft archive if any."""
        return self.view.feedback

    # -- ask ---------------------------------------------------------------------------------
    def initial(self) -> bool:
        """True when the next ask is the initial batch (seeded or random)."""
        return self.generation == 0 and (self.init_genomes is not None or self.init_size > 0)

    def ask(self, limit: int | None = None) -> np.ndarray:
        """Genomes to evaluate next, (n, genome_dim); at most ``limit`` of them if given."""
        seeded = self.generation == 0 and self.init_genomes is not None
        counts = None
        if self.initial():
            n = len(self.init_genomes) if seeded else self.init_size
            if limit is not None:
                n = min(n, limit)
            if seeded:
                genomes = np.array(self.init_genomes[:n], dtype=float)
            else:
                genomes = self.rng.uniform(self.low, self.high, size=(n, self.low.size))
            parents = np.full(n, -1, dtype=np.int64)
        else:
            counts = self.scheduler.counts(self.generation)
            if limit is not None:  # the last batch of an evaluation budget: cut from the end
                counts = np.diff(np.minimum(np.r_[0, np.cumsum(counts)], limit))
            parts = [self.emitters[i].ask(int(c), self.view) for i, c in enumerate(counts) if c > 0]
            if parts:
                genomes = np.concatenate([g for g, _ in parts])
                parents = np.concatenate([p for _, p in parts])
            else:
                genomes, parents = np.zeros((0, self.low.size)), np.zeros(0, dtype=np.int64)
        self.seeds = self.rng.integers(0, 2**63, size=genomes.shape[0], dtype=np.uint64)
        self._pending = (genomes, parents, counts)
        return genomes

    # -- tell --------------------------------------------------------------------------------
    def tell(self, evaluation: Evaluation, status: np.ndarray | None = None) -> AddResult:
        """Insert the evaluated batch of the last ask; returns the container's AddResult
        (NOT_ADDED for invalid and failed individuals)."""
        if self._pending is None:
            raise RuntimeError("tell() without a matching ask()")
        genomes, parents, counts = self._pending
        self.emitter_stats = {}
        n = genomes.shape[0]
        if len(evaluation) != n:
            raise ValueError(f"tell() got {len(evaluation)} results for {n} asked genomes")
        if status is None:
            status = np.where(evaluation.valid, Status.OK, Status.INVALID).astype(np.int8)
        ids = np.arange(self.next_id, self.next_id + n, dtype=np.int64)
        self.next_id += n
        self.evaluations += n
        batch = Individuals(genomes, evaluation.descriptors, evaluation.fitness, ids, parents,
                            dict(evaluation.extras))
        usable = (status == Status.OK) & evaluation.valid
        rows = np.flatnonzero(usable)
        sub = batch.take(rows)
        result = _expand(self.container.add(sub), rows, n)
        if self.population is not None:
            self.population.add(sub)
        feedback = result if self.soft_archive is None else _expand(self.soft_archive.add(sub), rows, n)
        source = self.population if self.selector is not None and self.selector.source == "population" \
            else self.container
        has_parent = parents >= 0
        for score in self.scores.values():  # curiosity credits the parents of what was added
            score.credit(source, parents[has_parent], result.added[has_parent])
        if counts is not None and self.selector is None:
            self._tell_emitters(counts, batch, result, feedback)
        self._pending = None
        self.generation += 1
        return result

    def _tell_emitters(self, counts: np.ndarray, batch: Individuals, result: AddResult,
                       feedback: AddResult) -> None:
        """Tell each emitter its slice of the batch (the feedback container's results); the
        scheduler how many of each one's genomes the result container took as new or improved
        (its ``eN_new + eN_improved``: what the run gains, Multi-Emitter MAP-Elites's reward,
        where a soft archive takes nearly every genome); record the per-emitter metrics."""
        ends = np.cumsum(counts)
        added = np.zeros(len(counts), dtype=np.int64)
        stats = {}
        for i, (emitter, name) in enumerate(zip(self.emitters, self.emitter_names)):
            rows = np.arange(ends[i] - counts[i], ends[i])
            if rows.size:
                part = AddResult(feedback.status[rows], feedback.slot[rows],
                                 *(None if a is None else a[rows] for a in (feedback.value, feedback.batch_status)))
                emitter.tell(batch.take(rows), part, self.view)
            status = result.status[rows]
            added[i] = int(np.count_nonzero(status != NOT_ADDED))
            stats.update({f"{name}_evaluations": int(rows.size),
                          f"{name}_new": int(np.count_nonzero(status == NEW)),
                          f"{name}_improved": int(np.count_nonzero(status == IMPROVED)),
                          f"{name}_restarts": int(emitter.restarts)})
        self.scheduler.tell(counts, added)
        for name, c in zip(self.emitter_names, self.scheduler.chosen()):
            stats[f"{name}_chosen"] = int(c)
        self.emitter_stats = stats

    def metric_columns(self) -> list[str]:
        """The per-emitter metric names (empty for a selector-and-variation loop)."""
        if self.selector is not None:
            return []
        return [f"{name}_{m}" for name in self.emitter_names for m in EMITTER_METRICS]

    @property
    def simulated(self) -> int:
        """Evaluations that ran the task (the others took a cached result)."""
        return self.evaluations - self.reused

    # -- state -------------------------------------------------------------------------------
    def state(self) -> tuple[dict, dict[str, np.ndarray]]:
        """(JSON-able scalars, arrays) that restore the loop exactly."""
        meta = {
            "generation": self.generation,
            "evaluations": self.evaluations,
            "next_id": self.next_id,
            "rng": self.rng.bit_generator.state,
            "reused": self.reused,
        }
        arrays = {f"container/{k}": v for k, v in self.container.state().items()}
        if self.cache is not None:
            arrays.update({f"cache/{k}": v for k, v in self.cache.state().items()})
        if self.population is not None:
            arrays.update({f"population/{k}": v for k, v in self.population.state().items()})
        if self.soft_archive is not None:
            arrays.update({f"soft_archive/{k}": v for k, v in self.soft_archive.state().items()})
        if self.selector is None:  # emitters given: their state and the scheduler's
            for i, emitter in enumerate(self.emitters):
                arrays.update({f"emitters/{i}/{k}": v for k, v in emitter.state().items()})
            arrays.update({f"scheduler/{k}": v for k, v in self.scheduler.state().items()})
            meta["emitter_stats"] = self.emitter_stats
        return meta, arrays

    def load_state(self, meta: dict, arrays: dict[str, np.ndarray]) -> None:
        self.generation = int(meta["generation"])
        self.evaluations = int(meta["evaluations"])
        self.next_id = int(meta["next_id"])
        self.reused = int(meta.get("reused", 0))  # 0 in a checkpoint from before the cache
        self.rng.bit_generator.state = meta["rng"]
        if self.cache is not None:
            self.cache.load_state(_strip(arrays, "cache/"))
        self.container.load_state(_strip(arrays, "container/"))
        if self.population is not None:
            self.population.load_state(_strip(arrays, "population/"))
        if self.soft_archive is not None:
            self.soft_archive.load_state(_strip(arrays, "soft_archive/"))
        if self.selector is None:
            for i, emitter in enumerate(self.emitters):
                emitter.load_state(_strip(arrays, f"emitters/{i}/"))
            self.scheduler.load_state(_strip(arrays, "scheduler/"))
            self.emitter_stats = dict(meta.get("emitter_stats", {}))
        self._pending = None


def _expand(added: AddResult, rows: np.ndarray, n: int) -> AddResult:
    """The AddResult of the batch's rows (m,) as one for all n (NOT_ADDED, value nan elsewhere)."""
    out = AddResult(np.full(n, NOT_ADDED, dtype=np.int8), np.full(n, -1, dtype=np.int64))
    out.status[rows], out.slot[rows] = added.status, added.slot
    if added.value is not None:
        out.value = np.full(n, np.nan)
        out.value[rows] = added.value
    if added.batch_status is not None:
        out.batch_status = np.full(n, NOT_ADDED, dtype=np.int8)
        out.batch_status[rows] = added.batch_status
    return out


def _strip(arrays: dict[str, np.ndarray], prefix: str) -> dict[str, np.ndarray]:
    return {k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)}
