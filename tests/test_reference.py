"""qdframe's MAP-Elites and CVT-MAP-Elites against pyribs, the reference implementation.

Same problem on both sides: the 10-D sphere and Rastrigin of qdframe.tasks.functions (pyribs's
conventions), a 20x20 grid or a 200-cell CVT (pyribs is given qdframe's centroids, so only the
algorithm is compared, not the k-means), 100 uniform random initial genomes then 30 generations
of 100 offspring (3,100 evaluations), uniform parent selection, and the same operator: Gaussian
sigma 0.5 (pyribs GaussianEmitter) or iso+line 0.1 / 0.2 (pyribs IsoLineEmitter), clipped to
the genome bounds (``bounds="clip"``, pyribs's convention; qdframe's default reflects). pyribs runs 4 emitters x 25 through its Scheduler.

The two libraries draw different random numbers, so runs are compared in distribution: final
coverage and QD score (offset 0, fitness in [0, 100]) over SEEDS seeds per side.

Tolerance (Z_MAX): |mean_qdframe - mean_pyribs| <= Z_MAX * SE, SE = sqrt(sd_q^2/n + sd_r^2/n)
from the runs themselves (floored at 0.5 % of the mean). Measured beforehand over 20-200 seeds:
per-run sd is 0.03-0.055 in coverage and 3-7 % in QD score, so with n = 10 SE is about 2 % of
the mean and Z_MAX = 4 flags any change of the mean larger than ~8-10 %, while two samplers of
the same distribution exceed it with probability ~1e-3 per comparison (t, ~18 df), ~1-2 % over
the 16 comparisons here. Every run is seeded, so the outcome is deterministic for given numpy /
pyribs versions; the margin only matters when their random streams change. Over 200 fresh seeds
(CVT, Gaussian) the two sides differed by |z| < 1.3. ``test_comparison_has_power`` shows the same
criterion rejects plausible bugs (parents not used: random search; sigma taken relative to the
genome range instead of absolute).
"""

from __future__ import annotations

import copy
from functools import cache

import numpy as np
import pytest

ribs = pytest.importorskip("ribs", reason="needs ribs (pyribs): the test or bench extra (pip install -e \".[test]\")")
from ribs.archives import CVTArchive, GridArchive  # noqa: E402
from ribs.emitters import GaussianEmitter, IsoLineEmitter  # noqa: E402
from ribs.schedulers import Scheduler  # noqa: E402

from qdframe.algorithm import QDAlgorithm  # noqa: E402
from qdframe.containers import CVTGrid, Grid  # noqa: E402
from qdframe.operators.selectors import Random, Uniform  # noqa: E402
from qdframe.tasks.functions import Rastrigin, Sphere  # noqa: E402
from qdframe.operators.variation import GaussianMutation, IsoLine  # noqa: E402

DIM, BATCH, GENERATIONS = 10, 100, 30
EMITTERS = 4  # x 25 = BATCH
GRID, CVT_CELLS = (20, 20), 200
SEEDS = range(10)
Z_MAX = 4.0
TASKS = {"sphere": Sphere(dim=DIM), "rastrigin": Rastrigin(dim=DIM)}
BOUND = TASKS["sphere"].bound
LOW, HIGH = TASKS["sphere"].descriptor_low, TASKS["sphere"].descriptor_high  # same for both tasks
RANGES = list(zip(LOW.tolist(), HIGH.tolist()))


@cache
def cvt_template() -> CVTGrid:
    return CVTGrid(cells=CVT_CELLS, genome_dim=DIM, descriptor_low=LOW.tolist(),
                   descriptor_high=HIGH.tolist(), seed=0)


def qd_container(kind: str):
    if kind == "grid":
        return Grid(shape=list(GRID), genome_dim=DIM, descriptor_low=LOW.tolist(),
                    descriptor_high=HIGH.tolist())
    return copy.deepcopy(cvt_template())


def rb_archive(kind: str, seed: int):
    if kind == "grid":
        return GridArchive(solution_dim=DIM, dims=list(GRID), ranges=RANGES, seed=seed)
    return CVTArchive(solution_dim=DIM, centroids=cvt_template().centroids, ranges=RANGES, seed=seed)


def qd_operator(name: str):
    if name == "gaussian":
        return GaussianMutation(sigma=0.5, relative=False, bounds="clip")  # pyribs clips
    if name == "gaussian_relative_bug":  # sigma 0.5 read as a share of the range: 5.12
        return GaussianMutation(sigma=0.5, relative=True, bounds="clip")
    return IsoLine(iso_sigma=0.1, line_sigma=0.2, bounds="clip")


def run_qdframe(task: str, kind: str, operator: str, seed: int, selector=None) -> tuple[float, float]:
    t = TASKS[task]
    container = qd_container(kind)
    algo = QDAlgorithm(container=container, selector=selector or Uniform(),
                       variation=[qd_operator(operator)], genome_low=t.genome_low,
                       genome_high=t.genome_high, batch_size=BATCH, init_size=BATCH, seed=seed)
    for _ in range(GENERATIONS + 1):
        genomes = algo.ask()
        algo.tell(t.evaluate(genomes, algo.seeds))
    return container.coverage(), float(container.members().fitness.sum())


def run_pyribs(task: str, kind: str, operator: str, seed: int) -> tuple[float, float]:
    t = TASKS[task]
    archive = rb_archive(kind, seed)
    init = np.random.default_rng([seed, 1]).uniform(-BOUND, BOUND, size=(BATCH, DIM))
    k = BATCH // EMITTERS
    bounds = [(-BOUND, BOUND)] * DIM
    emitters = []
    for i, ss in enumerate(np.random.SeedSequence(seed).spawn(EMITTERS)):
        common = dict(initial_solutions=init[i * k:(i + 1) * k], bounds=bounds, batch_size=k,
                      seed=int(ss.generate_state(1)[0]))
        if operator == "gaussian":
            emitters.append(GaussianEmitter(archive, sigma=0.5, **common))
        else:
            emitters.append(IsoLineEmitter(archive, iso_sigma=0.1, line_sigma=0.2, **common))
    scheduler = Scheduler(archive, emitters)
    for _ in range(GENERATIONS + 1):
        genomes = scheduler.ask()
        ev = t.evaluate(genomes, None)
        scheduler.tell(ev.fitness, ev.descriptors)
    return float(archive.stats.coverage), float(archive.stats.qd_score)


@cache
def pyribs_runs(task: str, kind: str, operator: str) -> np.ndarray:
    return np.array([run_pyribs(task, kind, operator, s) for s in SEEDS])


def z_scores(q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(2,) |difference of means| / SE for coverage and QD score."""
    n_q, n_r = len(q), len(r)
    se = np.sqrt(q.var(axis=0, ddof=1) / n_q + r.var(axis=0, ddof=1) / n_r)
    se = np.maximum(se, 0.005 * np.abs(r.mean(axis=0)))
    return np.abs(q.mean(axis=0) - r.mean(axis=0)) / se


def describe(q: np.ndarray, r: np.ndarray) -> str:
    z = z_scores(q, r)
    return (f"coverage qdframe {q[:, 0].mean():.3f}+-{q[:, 0].std(ddof=1):.3f} vs pyribs "
            f"{r[:, 0].mean():.3f}+-{r[:, 0].std(ddof=1):.3f} (z {z[0]:.2f}); QD score qdframe "
            f"{q[:, 1].mean():.0f}+-{q[:, 1].std(ddof=1):.0f} vs pyribs {r[:, 1].mean():.0f}"
            f"+-{r[:, 1].std(ddof=1):.0f} (z {z[1]:.2f}); limit z <= {Z_MAX}")


@pytest.mark.parametrize("kind", ["grid", "cvt"])
def test_same_cells_as_pyribs(kind):
    """Descriptors (inside and outside the bounds) map to the same flat cell index.

    Points lying exactly on a cell boundary (to ~1e-6) are left out: pyribs adds an epsilon of
    1e-6 before truncating, qdframe floors (d - low) / (high - low) * n without one."""
    rng = np.random.default_rng(0)
    d = rng.uniform(1.2 * LOW, 1.2 * HIGH, size=(20_000, 2))
    container, archive = qd_container(kind), rb_archive(kind, 0)
    if kind == "grid":
        frac = (d - LOW) / (HIGH - LOW) * np.array(GRID)
        d = d[np.all(np.abs(frac - np.round(frac)) > 1e-4, axis=1)]
    np.testing.assert_array_equal(container.cell_index(d), archive.index_of(d))


@pytest.mark.parametrize("operator", ["gaussian", "iso_line"])
@pytest.mark.parametrize("kind", ["grid", "cvt"])
@pytest.mark.parametrize("task", ["sphere", "rastrigin"])
def test_matches_pyribs(task, kind, operator):
    q = np.array([run_qdframe(task, kind, operator, s) for s in SEEDS])
    r = pyribs_runs(task, kind, operator)
    assert np.all(z_scores(q, r) <= Z_MAX), describe(q, r)
    # MAP-Elites adds to an empty container on the first batch: a sanity floor on both sides
    assert q[:, 0].min() > 0.2 and r[:, 0].min() > 0.2, describe(q, r)


@pytest.mark.parametrize("bug", ["random_search", "gaussian_relative_bug"])
def test_comparison_has_power(bug):
    """The criterion of test_matches_pyribs rejects a qdframe run that is not pyribs's algorithm."""
    if bug == "random_search":  # parents ignored: fresh uniform genomes every generation
        operator = "iso_line"
        q = np.array([run_qdframe("sphere", "grid", operator, s, selector=Random()) for s in SEEDS])
    else:
        operator = "gaussian"
        q = np.array([run_qdframe("sphere", "grid", bug, s) for s in SEEDS])
    r = pyribs_runs("sphere", "grid", operator)
    assert np.any(z_scores(q, r) > Z_MAX), describe(q, r)
