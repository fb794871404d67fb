"""The emitter contract: a generator of genomes that learns from how its genomes fared.

A generation's batch is shared among emitters by a scheduler (qdframe.schedulers.base).
Each emitter is told, for its own genomes, the insertion results of the *feedback container*:
the run's container, or its ``soft_archive`` (CMA-MAE's threshold archive) when there is one.
An emitter sees the loop through an :class:`EmitterView`, the parts it may read (the
containers, the scores, the genome bounds) and the one generator it draws from (``view.rng``,
the loop's, so a run stays one random stream, checkpointed once); never the loop itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from qdframe.individuals import AddResult, Individuals

# the per-emitter metric columns (NAME_evaluations, ...; qdframe.runs.metrics says what each counts)
EMITTER_METRICS = ("evaluations", "new", "improved", "restarts", "chosen")


@dataclass(frozen=True)
class EmitterView:
    """What an emitter may read of the loop, the same objects for the whole run.

    rng: the loop's generator, the only one an emitter draws from; low, high: (genome_dim,) the
    genome bounds; container: the result container; population: the NS population or None;
    soft_archive: CMA-MAE's threshold archive or None; feedback: the container whose insertion
    results the emitter is told (the soft archive if any, else the container); scores: name ->
    score (read-only), ``fitness`` among them.
    """

    rng: np.random.Generator
    low: np.ndarray
    high: np.ndarray
    container: object
    population: object | None
    soft_archive: object | None
    scores: MappingProxyType

    @property
    def feedback(self):
        return self.soft_archive if self.soft_archive is not None else self.container


class Emitter:
    """Base of every emitter.

    ``setup(batch_size, view)`` once, with the emitter's nominal batch (ValueError if the
    emitter does not fit the loop); ``ask(n, view) -> (genomes (n, genome_dim), parents (n,)
    int64 parent ids, -1 for none)``; ``tell(batch, result, view)`` with the n evaluated
    individuals of its last ask (``batch``: their genomes, descriptors, fitness; nan where
    invalid or failed) and the feedback container's AddResult for them (``status`` (n,),
    ``value`` (n,) improvement values or None). ``state()`` / ``load_state()``: arrays only.
    ``restarts`` counts restarts (stateful emitters). ``component_params`` names constructor
    parameters that are components themselves (param -> registry kind), built by the builder.
    """

    context_params: tuple[str, ...] = ()
    component_params: dict[str, str] = {}
    restarts = 0

    def setup(self, batch_size: int, view: EmitterView) -> None:
        pass

    def ask(self, n: int, view: EmitterView) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def tell(self, batch: Individuals, result: AddResult, view: EmitterView) -> None:
        pass

    def state(self) -> dict[str, np.ndarray]:
        return {}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        pass
