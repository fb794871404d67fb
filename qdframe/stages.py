"""Core pipeline stages (kind ``stage``): ``compare``, groups of runs compared in a pipeline.

    - name: arms
      stage: compare
      inputs: {hierarchical: layer2, single_layer: single_layer}

Each input is a group labelled by its name: a recipe stage's run (a group of one) or a
``foreach`` stage's runs (its seeds, say). The stage folder gets what ``qdframe compare``
writes for groups (``groups.compare_groups``): comparison.md (final figures per group, median
[inter-quartile range] and mean (95 % t-interval); Mann-Whitney U, p and A12 between groups of
two runs or more), comparison.json (the same numbers, unrounded) and one figure per metric
(median and inter-quartile band, or mean and its 95 % interval, against evaluations).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from .errors import RecipeError


class Compare:
    """Pipeline stage: groups of runs (each input: a run, or a foreach stage's runs) compared as
    ``qdframe compare`` does: comparison.md, comparison.json, one figure per metric."""

    def __init__(self, *, statistic: Literal["median", "mean"] = "median", generation: int | None = None):
        """statistic: the curves' centre and band; generation: read every run there rather than
        at its end (a run's first G generations do not depend on its budget)."""
        if generation is not None and generation < 0:
            raise ValueError(f"generation must be >= 0, got {generation}")
        self.statistic = statistic
        self.generation = generation

    @staticmethod
    def check_inputs(names: list[str], where: str) -> None:
        """Before anything runs: a comparison needs at least one labelled input."""
        if not names:
            raise RecipeError(f"{where}: a compare stage needs inputs, LABEL: STAGE (one group each)")

    def run(self, inputs: dict, out: Path, progress: bool) -> None:
        from .groups import compare_groups

        self.check_inputs(list(inputs), "compare stage")
        groups = {label: [Path(v)] if isinstance(v, (str, Path)) else [Path(p) for p in v]
                  for label, v in inputs.items()}
        compare_groups(groups, out, self.statistic, self.generation)
