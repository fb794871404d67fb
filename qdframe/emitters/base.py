"""The emitter contract: a generator of genomes that learns from how its genomes fared.

A generation's batch is shared among emitters by a scheduler (qdframe.schedulers.base).
Each emitter is told, for its own genomes, the insertion results of the *feedback container*:
the run's container, or its ``soft_archive`` (CMA-MAE's threshold archive) when there is one.
Randomness comes from the loop's one generator (``loop.rng``), so a run stays one random
stream, checkpointed once.
"""

from __future__ import annotations

import numpy as np

from qdframe.individuals import AddResult, Individuals

# the per-emitter metric columns (NAME_evaluations, ...; qdframe.runs.metrics says what each counts)
EMITTER_METRICS = ("evaluations", "new", "improved", "restarts", "chosen")


class Emitter:
    """Base of every emitter.

    ``setup(batch_size, loop)`` once, with the emitter's nominal batch (ValueError if the
    emitter does not fit the loop); ``ask(n, loop) -> (genomes (n, genome_dim), parents (n,)
    int64 parent ids, -1 for none)``; ``tell(batch, result, loop)`` with the n evaluated
    individuals of its last ask (``batch``: their genomes, descriptors, fitness; nan where
    invalid or failed) and the feedback container's AddResult for them (``status`` (n,),
    ``value`` (n,) improvement values or None). ``state()`` / ``load_state()``: arrays only.
    ``restarts`` counts restarts (stateful emitters). ``component_params`` names constructor
    parameters that are components themselves (param -> registry kind), built by the builder.
    """

    context_params: tuple[str, ...] = ()
    component_params: dict[str, str] = {}
    restarts = 0

    def setup(self, batch_size: int, loop) -> None:
        pass

    def ask(self, n: int, loop) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def tell(self, batch: Individuals, result: AddResult, loop) -> None:
        pass

    def state(self) -> dict[str, np.ndarray]:
        return {}

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        pass
