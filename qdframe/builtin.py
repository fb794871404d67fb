"""Registers qdframe's built-in components through the same plugin hook as any third party."""

from qdframe import containers, emitters, executors, schedulers
from qdframe.operators import scores
from qdframe.operators import selectors
from qdframe.analysis import compare as stages
from qdframe.operators import variation
from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Built-in containers, scores, selectors, variation operators, emitters, schedulers,
    executors, the compare stage and commands."""
    from qdframe.cli import commands

    for name, cls in {"grid": containers.Grid, "cvt": containers.CVTGrid,
                      "archive": containers.Archive, "population": containers.Population}.items():
        registry.add("container", name, cls)
    for name, cls in {"fitness": scores.Fitness, "novelty": scores.Novelty,
                      "local_competition": scores.LocalCompetition,
                      "curiosity": scores.Curiosity}.items():
        registry.add("score", name, cls)
    for name, cls in {"uniform": selectors.Uniform, "score_proportionate": selectors.ScoreProportionate,
                      "tournament": selectors.Tournament, "pareto": selectors.Pareto,
                      "from_population": selectors.FromPopulation, "random": selectors.Random}.items():
        registry.add("selector", name, cls)
    for name, cls in {"polynomial": variation.PolynomialMutation, "gaussian": variation.GaussianMutation,
                      "iso_line": variation.IsoLine, "sbx": variation.SBX}.items():
        registry.add("variation", name, cls)
    for name, cls in {"selection": emitters.Selection, "cma_me": emitters.CMAME,
                      "cma_mae": emitters.CMAMAE}.items():
        registry.add("emitter", name, cls)
    for name, cls in {"fixed": schedulers.Fixed, "bandit": schedulers.Bandit}.items():
        registry.add("scheduler", name, cls)
    for name, cls in {"serial": executors.SerialExecutor, "process": executors.ProcessExecutor,
                      "dask": executors.DaskExecutor}.items():
        registry.add("executor", name, cls)
    registry.add("stage", "compare", stages.Compare)
    for command in commands.BUILTIN:
        registry.add("command", command.name, command)
