"""qdframe's CMA-ME and CMA-MAE against pyribs's, at equal budget, on pyribs's sphere benchmark.

Both sides: the 100-D sphere of qdframe.tasks.functions (pyribs's conventions), a 100x100 grid,
EMITTERS CMA-ES emitters of 36 from x0 = 0 with sigma0 0.5 and no random initial batch, GENERATIONS
generations (9,000 evaluations: small for CI, the shipped recipes run 10,000 generations of 15).
CMA-ME: pyribs's ``2imp`` ranker, ``filter`` selection, ``no_improvement`` restarts = the
``cma_me`` defaults; CMA-MAE: ``imp``, ``mu``, ``basic`` with a threshold archive (learning
rate 0.01, threshold_min 0) and a separate result archive = ``cma_mae`` with a soft_archive.
qdframe runs the shipped recipes (recipes/cma-me-sphere.yaml, recipes/cma-mae-sphere.yaml) with
EMITTERS of their 15 emitters.

The emitters read pyribs's statuses (``statuses: batch``: every sample against the archive as it
was before the batch); the two sides still differ in the threshold update (qdframe moves a
threshold one newcomer at a time, pyribs averages a batch), in which of several newcomers to a
cell the archive keeps, and in the CMA-ES (Hansen's tutorial step-size rule; pyribs's own
variant), so runs are compared in distribution, with the criterion of tests/test_reference.py:
|difference of means| <= Z_MAX standard errors over SEEDS seeds per side, for coverage and QD
score of the result archive. Measured at this budget over the 8 seeds (mean +- sd): CMA-ME
coverage 0.078 +- 0.006 (qdframe) vs 0.072 +- 0.011 (pyribs), QD score 73,900 +- 5,600 vs 68,500
+- 9,700 (z 1.26, 1.37); CMA-MAE 0.077 +- 0.007 vs 0.078 +- 0.005, 72,900 +- 6,100 vs 73,300 +-
4,700 (z 0.37, 0.14). Random search at the same budget (uniform genomes: coverage 0.053, QD
score 40,400) is rejected (z 5.2, 8.2). At the full emitter count (15 x 36) and 300 generations
(162,000 evaluations), 5 seeds: CMA-ME 0.406 +- 0.015 vs 0.406 +- 0.010, CMA-MAE 0.456 +- 0.011
vs 0.454 +- 0.020; CMA-ME with ``statuses: sequential`` (the container's one-by-one statuses,
fewer parents under filter selection) reached 0.388 +- 0.013.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

ribs = pytest.importorskip("ribs", reason="needs ribs (pyribs): the test or bench extra (pip install -e \".[test]\")")
from ribs.archives import GridArchive  # noqa: E402
from ribs.emitters import EvolutionStrategyEmitter  # noqa: E402
from ribs.schedulers import Scheduler  # noqa: E402

from qdframe.recipes.build import build  # noqa: E402
from qdframe.recipes.recipe import load_recipe  # noqa: E402
from qdframe.tasks.functions import Sphere  # noqa: E402
from test_reference import Z_MAX, describe, z_scores  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DIM, EMITTERS, BATCH, GENERATIONS = 100, 5, 36, 50
SEEDS = range(8)
TASK = Sphere(dim=DIM)
RANGES = list(zip(TASK.descriptor_low.tolist(), TASK.descriptor_high.tolist()))
RECIPES = {"cma_me": "cma-me-sphere.yaml", "cma_mae": "cma-mae-sphere.yaml"}


def run_qdframe(kind: str, seed: int, random_search: bool = False) -> tuple[float, float]:
    recipe = load_recipe(REPO / "recipes" / RECIPES[kind], [f"seed={seed}", f"batch_size={EMITTERS * BATCH}"])
    recipe["emitters"] = recipe["emitters"][:EMITTERS]
    if random_search:
        recipe["emitters"] = [{"type": "selection", "selector": {"type": "random"}, "variation": [],
                               "share": 1.0, "batch": None}]
    built = build(recipe)
    algo = built.algorithm
    for _ in range(GENERATIONS):
        genomes = algo.ask()
        algo.tell(TASK.evaluate(genomes, algo.seeds))
    return algo.container.coverage(), float(algo.container.members().fitness.sum())


def run_pyribs(kind: str, seed: int) -> tuple[float, float]:
    grid = dict(solution_dim=DIM, dims=[100, 100], ranges=RANGES, seed=seed)
    seeds = [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(EMITTERS)]
    common = dict(x0=np.zeros(DIM), sigma0=0.5, batch_size=BATCH)
    if kind == "cma_me":
        archive = result = GridArchive(**grid)
        emitters = [EvolutionStrategyEmitter(archive, ranker="2imp", selection_rule="filter",
                                             restart_rule="no_improvement", seed=s, **common) for s in seeds]
        scheduler = Scheduler(archive, emitters)
    else:
        archive = GridArchive(**grid, learning_rate=0.01, threshold_min=0.0)
        result = GridArchive(**grid)
        emitters = [EvolutionStrategyEmitter(archive, ranker="imp", selection_rule="mu",
                                             restart_rule="basic", seed=s, **common) for s in seeds]
        scheduler = Scheduler(archive, emitters, result_archive=result)
    for _ in range(GENERATIONS):
        genomes = scheduler.ask()
        ev = TASK.evaluate(genomes, None)
        scheduler.tell(ev.fitness, ev.descriptors)
    return float(result.stats.coverage), float(result.stats.qd_score)


@cache
def pyribs_runs(kind: str) -> np.ndarray:
    return np.array([run_pyribs(kind, s) for s in SEEDS])


@pytest.mark.parametrize("kind", ["cma_me", "cma_mae"])
def test_matches_pyribs(kind):
    q = np.array([run_qdframe(kind, s) for s in SEEDS])
    r = pyribs_runs(kind)
    assert np.all(z_scores(q, r) <= Z_MAX), describe(q, r)
    assert q[:, 0].min() > 0.05 and r[:, 0].min() > 0.05, describe(q, r)


def test_comparison_rejects_random_search():
    q = np.array([run_qdframe("cma_me", s, random_search=True) for s in SEEDS])
    r = pyribs_runs("cma_me")
    assert np.any(z_scores(q, r) > Z_MAX), describe(q, r)
