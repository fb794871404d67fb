"""Today's generator as an emitter: parents chosen by a selector, changed by variation operators."""

from __future__ import annotations

from typing import Any

import numpy as np

from qdframe.operators.selectors import Selector
from qdframe.operators.variation import Variation
from qdframe.emitters.base import Emitter


class Selection(Emitter):
    """Parents picked by ``selector`` (a selector mapping) from the container (or the
    population), offspring made by the ``variation`` operators (a list of variation mappings)
    in order, none: copies; fresh uniform random genomes when the selector is ``random`` or the
    source is empty. Stateless.

    Parameters:
        selector: the selector, a mapping with its ``type`` and parameters (the Selectors
            section), as the recipe's top-level ``selector``
        variation: the variation operators applied in order, a list of mappings with their
            ``type`` (the Variations section); empty: offspring are copies of their
            parents
    """

    component_params = {"selector": "selector", "variation": "variation"}

    def __init__(self, *, selector: dict[str, Any], variation: list[dict[str, Any]] = ()):
        # the builder passes the components built from these mappings
        self.selector: Selector = selector
        self.variation: list[Variation] = list(variation)

    def setup(self, batch_size: int, view) -> None:
        missing = [s for s in self.selector.needs if s not in view.scores]
        if missing:
            raise ValueError(f"selector needs score(s) {missing} that are not configured")
        if self.selector.source == "population" and view.population is None:
            raise ValueError("selector draws from the population, but none is configured")

    def source(self, view):
        return view.population if self.selector.source == "population" else view.container

    def ask(self, n: int, view) -> tuple[np.ndarray, np.ndarray]:
        source, rng = self.source(view), view.rng
        if self.selector.random_genomes or len(source) == 0:
            genomes = rng.uniform(view.low, view.high, size=(n, view.low.size))
            return genomes, np.full(n, -1, dtype=np.int64)
        slots = source.slots()
        values = {}
        if self.selector.needs:
            members = source.store.view(slots)
            containers = [c for c in (view.container, view.population) if c is not None]
            values = {name: view.scores[name].compute(members, source, containers)
                      for name in self.selector.needs}
        chosen = slots[self.selector.select(n, values, slots.size, rng)]
        genomes = source.store.arrays["genome"][chosen]
        for op in self.variation:
            genomes = op(genomes, rng, view.low, view.high)
        return genomes, source.store.arrays["id"][chosen]
