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

A group pools seeds of one setting: runs of a group that differ in task, container or budget
(the budget only without ``generation``), or groups that differ in container or budget, are
refused with one line naming the two runs and what differs; ``params: {allow_mismatch: true}``
compares them anyway, with a warning line in comparison.md (and ``mismatch`` in
comparison.json). A run given twice is always refused.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from qdframe.errors import RecipeError


class Compare:
    """Pipeline stage: groups of runs (each input: a run, or a foreach stage's runs) compared as
    ``qdframe compare`` does: comparison.md, comparison.json, one figure per metric. Runs of a
    group that differ in task, container or budget, or groups that differ in container or
    budget (the budget only without ``generation``), are refused unless ``allow_mismatch``; a
    run given twice always is.

    Inputs:
        LABEL: one group, labelled LABEL in the table and figures: a recipe stage's run (a group
            of one) or a ``foreach`` stage's runs; at least one, and no stage twice
    """

    def __init__(self, *, statistic: Literal["median", "mean"] = "median", generation: int | None = None,
                 allow_mismatch: bool = False):
        """Parameters:
            statistic: the curves' centre and band: ``median`` (and the inter-quartile band) or
                ``mean`` (and its 95 % t-interval)
            generation: read every run at this generation rather than at its end; a run's first
                G generations do not depend on its budget (generations, >= 0; null: each run's
                end)
            allow_mismatch: compare runs that differ in task, container or budget within a group,
                or in container or budget across groups (refused otherwise), with a warning line
                saying what differs
        """
        if generation is not None and generation < 0:
            raise ValueError(f"generation must be >= 0, got {generation}")
        self.statistic = statistic
        self.generation = generation
        self.allow_mismatch = allow_mismatch

    @staticmethod
    def check_inputs(inputs: dict[str, str], where: str) -> None:
        """Before anything runs (inputs: label -> source stage): a comparison needs at least one
        labelled input, and no stage twice (a run counts once over all groups)."""
        if not inputs:
            raise RecipeError(f"{where}: a compare stage needs inputs, LABEL: STAGE (one group each)")
        seen: dict = {}
        for label, source in inputs.items():
            if source in seen:
                raise RecipeError(f"{where}: {seen[source]} and {label} both name {source!r}; a run "
                                  f"counts once over all groups")
            seen[source] = label

    def run(self, inputs: dict, out: Path, progress: bool) -> None:
        from qdframe.analysis.groups import compare_groups

        self.check_inputs({label: str(v) for label, v in inputs.items()}, "compare stage")
        groups = {label: [Path(v)] if isinstance(v, (str, Path)) else [Path(p) for p in v]
                  for label, v in inputs.items()}
        compare_groups(groups, out, self.statistic, self.generation, self.allow_mismatch,
                       flags=("params: {allow_mismatch: true}", "params: {generation: G}"))
