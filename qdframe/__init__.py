"""qdframe: a modular Quality-Diversity framework following Cully & Demiris's unifying framework.

The public API, by concept (each name is imported on first use, so ``import qdframe`` stays
light; the folders and what goes where: docs/architecture.md):

- the loop and its contracts: QDAlgorithm, Task, Evaluation, Status, Individuals, AddResult, Robot, Step
- containers: Container, Grid, CVTGrid, Archive, Population
- operators: Selector, Uniform, ScoreProportionate, Tournament, Pareto, FromPopulation, Random;
  Score, Fitness, Novelty, LocalCompetition, Curiosity; Variation, PolynomialMutation,
  GaussianMutation, IsoLine, SBX
- emitters and schedulers: Emitter, EmitterView, Selection, CMAME, CMAMAE, CMAES; Scheduler, Fixed, Bandit
- executors: Executor, SerialExecutor, ProcessExecutor, DaskExecutor
- plugins: hookimpl, load_registry, Registry
- recipes: load_recipe, resolve, recipe_hash, build
- runs and their folders: start_run, resume_run, run_pipeline, RunDir, load_archive, read_metrics, run_task
- errors: UserError, RecipeError, CheckpointError
"""

from __future__ import annotations

import importlib

from qdframe import legacy as _legacy  # noqa: F401  (the moved modules' old import paths)

__version__ = "0.1.0"

# public name -> the module that defines it
_WHERE = {
    **dict.fromkeys(("QDAlgorithm",), "qdframe.algorithm"),
    **dict.fromkeys(("Task", "Evaluation", "Status"), "qdframe.task"),
    **dict.fromkeys(("Individuals", "AddResult"), "qdframe.individuals"),
    **dict.fromkeys(("Robot", "Step"), "qdframe.robot"),
    **dict.fromkeys(("Container", "Grid", "CVTGrid", "Archive", "Population"), "qdframe.containers"),
    **dict.fromkeys(("Selector", "Uniform", "ScoreProportionate", "Tournament", "Pareto", "FromPopulation",
                     "Random"), "qdframe.operators.selectors"),
    **dict.fromkeys(("Score", "Fitness", "Novelty", "LocalCompetition", "Curiosity"), "qdframe.operators.scores"),
    **dict.fromkeys(("Variation", "PolynomialMutation", "GaussianMutation", "IsoLine", "SBX"),
                    "qdframe.operators.variation"),
    **dict.fromkeys(("Emitter", "Selection", "CMAME", "CMAMAE", "CMAES"), "qdframe.emitters"),
    **dict.fromkeys(("EmitterView",), "qdframe.emitters.base"),
    **dict.fromkeys(("Scheduler", "Fixed", "Bandit"), "qdframe.schedulers"),
    **dict.fromkeys(("Executor", "SerialExecutor", "ProcessExecutor", "DaskExecutor"), "qdframe.executors"),
    **dict.fromkeys(("hookimpl", "load_registry", "Registry"), "qdframe.plugins"),
    **dict.fromkeys(("load_recipe", "resolve", "recipe_hash"), "qdframe.recipes.recipe"),
    **dict.fromkeys(("build",), "qdframe.recipes.build"),
    **dict.fromkeys(("start_run", "resume_run"), "qdframe.runs.run"),
    **dict.fromkeys(("run_pipeline",), "qdframe.runs.pipeline"),
    **dict.fromkeys(("RunDir", "load_archive", "read_metrics"), "qdframe.storage.results"),
    **dict.fromkeys(("run_task",), "qdframe.robot"),
    **dict.fromkeys(("UserError", "RecipeError", "CheckpointError"), "qdframe.errors"),
}

__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'qdframe' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_WHERE))
