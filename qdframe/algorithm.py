"""The one QD loop of Cully & Demiris: select, vary, evaluate, add; with an ask/tell interface.

NS, MAP-Elites, NSLC and curiosity variants are all this loop with different parts::

    algo = QDAlgorithm(container=..., selector=..., variation=[...], scores={...}, ...)
    while ...:
        genomes = algo.ask()                  # (n, genome_dim)
        algo.tell(task.evaluate(genomes, algo.seeds))
"""

from __future__ import annotations

import numpy as np

from .containers.base import Container
from .individuals import NOT_ADDED, AddResult, Individuals
from .scores import Curiosity, Fitness, Score
from .selectors import Selector
from .task import Evaluation, Status
from .variation import Variation


class QDAlgorithm:
    """The loop's state: containers, operators, RNG, generation and id counters.

    The first ``ask()`` returns ``init_genomes`` if set ((n, genome_dim), e.g. an earlier run's
    members), else ``init_size`` uniform random genomes; later ones ``batch_size`` offspring of
    selected parents. ``tell(evaluation, status)`` inserts the valid, successfully
    evaluated ones into the container (and the population, if any) and credits curiosity.
    ``seeds`` (n,) uint64 are the per-individual seeds of the last ask, for stochastic tasks.
    """

    def __init__(
        self,
        *,
        container: Container,
        selector: Selector,
        variation: list[Variation],
        genome_low: np.ndarray,
        genome_high: np.ndarray,
        batch_size: int,
        init_size: int,
        seed: int,
        scores: dict[str, Score] | None = None,
        population: Container | None = None,
    ):
        self.container, self.population = container, population
        self.selector, self.variation = selector, list(variation)
        self.scores = {"fitness": Fitness(), **(scores or {})}
        missing = [s for s in selector.needs if s not in self.scores]
        if missing:
            raise ValueError(f"selector needs score(s) {missing} that are not configured")
        if selector.source == "population" and population is None:
            raise ValueError("selector draws from the population, but none is configured")
        self.low = np.asarray(genome_low, dtype=float)
        self.high = np.asarray(genome_high, dtype=float)
        self.batch_size, self.init_size = int(batch_size), int(init_size)
        self.rng = np.random.default_rng(seed)
        self.generation = 0
        self.evaluations = 0
        self.next_id = 0
        self.init_genomes: np.ndarray | None = None
        self._pending: tuple[np.ndarray, np.ndarray] | None = None
        self.seeds = np.zeros(0, dtype=np.uint64)

    # -- ask ---------------------------------------------------------------------------------
    def ask(self, limit: int | None = None) -> np.ndarray:
        """Genomes to evaluate next, (n, genome_dim); at most ``limit`` of them if given."""
        source = self.population if self.selector.source == "population" else self.container
        seeded = self.generation == 0 and self.init_genomes is not None
        if self.generation > 0:
            n = self.batch_size
        else:
            n = len(self.init_genomes) if seeded else self.init_size
        if limit is not None:
            n = min(n, limit)
        if seeded:
            genomes = np.array(self.init_genomes[:n], dtype=float)
            parents = np.full(n, -1, dtype=np.int64)
        elif self.generation == 0 or self.selector.random_genomes or len(source) == 0:
            genomes = self.rng.uniform(self.low, self.high, size=(n, self.low.size))
            parents = np.full(n, -1, dtype=np.int64)
        else:
            slots = source.slots()
            values = {}
            if self.selector.needs:
                members = source.store.view(slots)
                containers = [c for c in (self.container, self.population) if c is not None]
                values = {name: self.scores[name].compute(members, source, containers)
                          for name in self.selector.needs}
            chosen = slots[self.selector.select(n, values, slots.size, self.rng)]
            genomes = source.store.arrays["genome"][chosen]
            for op in self.variation:
                genomes = op(genomes, self.rng, self.low, self.high)
            parents = source.store.arrays["id"][chosen]
        self.seeds = self.rng.integers(0, 2**63, size=genomes.shape[0], dtype=np.uint64)
        self._pending = (genomes, parents)
        return genomes

    # -- tell --------------------------------------------------------------------------------
    def tell(self, evaluation: Evaluation, status: np.ndarray | None = None) -> AddResult:
        """Insert the evaluated batch of the last ask; returns the container's AddResult
        (NOT_ADDED for invalid and failed individuals)."""
        if self._pending is None:
            raise RuntimeError("tell() without a matching ask()")
        genomes, parents = self._pending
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
        result = AddResult(np.full(n, NOT_ADDED, dtype=np.int8), np.full(n, -1, dtype=np.int64))
        rows = np.flatnonzero(usable)
        sub = batch.take(rows)
        added = self.container.add(sub)
        result.status[rows], result.slot[rows] = added.status, added.slot
        if self.population is not None:
            self.population.add(sub)
        for score in self.scores.values():
            if isinstance(score, Curiosity):
                source = self.population if self.selector.source == "population" else self.container
                has_parent = parents >= 0
                score.credit(source, parents[has_parent], result.added[has_parent])
        self._pending = None
        self.generation += 1
        return result

    # -- state -------------------------------------------------------------------------------
    def state(self) -> tuple[dict, dict[str, np.ndarray]]:
        """(JSON-able scalars, arrays) that restore the loop exactly."""
        meta = {
            "generation": self.generation,
            "evaluations": self.evaluations,
            "next_id": self.next_id,
            "rng": self.rng.bit_generator.state,
        }
        arrays = {f"container/{k}": v for k, v in self.container.state().items()}
        if self.population is not None:
            arrays.update({f"population/{k}": v for k, v in self.population.state().items()})
        return meta, arrays

    def load_state(self, meta: dict, arrays: dict[str, np.ndarray]) -> None:
        self.generation = int(meta["generation"])
        self.evaluations = int(meta["evaluations"])
        self.next_id = int(meta["next_id"])
        self.rng.bit_generator.state = meta["rng"]
        self.container.load_state(_strip(arrays, "container/"))
        if self.population is not None:
            self.population.load_state(_strip(arrays, "population/"))
        self._pending = None


def _strip(arrays: dict[str, np.ndarray], prefix: str) -> dict[str, np.ndarray]:
    return {k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)}
