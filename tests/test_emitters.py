"""Emitters and schedulers against one-by-one oracles and formulas written out here; recipes,
resume and executors end to end.

The pyribs comparisons at equal budget are in tests/test_reference_emitters.py.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from qdframe.containers import CVTGrid, Grid
from qdframe.emitters import CMAES
from qdframe.schedulers import Bandit, Fixed
from qdframe.emitters.cma import CMAME
from qdframe.errors import RecipeError
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED, AddResult, Individuals
from qdframe.plugins import load_registry
from qdframe.recipes.recipe import load_recipe, recipe_hash, resolve
from qdframe.storage.results import load_archive, read_metrics
from qdframe.runs.run import Runner, resume_run, start_run

REPO = Path(__file__).resolve().parents[1]


def batch(genomes, descriptors, fitness):
    n = len(fitness)
    return Individuals(np.asarray(genomes, float), np.asarray(descriptors, float),
                       np.asarray(fitness, float), np.arange(n), np.full(n, -1))


# --- CMA-MAE thresholds: the one-by-one rule -------------------------------------------------
def threshold_oracle(cells, fitness, thresholds, elite, rate):
    """The rule of Fontaine & Nikolaidis 2023, one newcomer at a time: it takes its cell when
    f > t, and t <- (1 - rate) t + rate f. Returns statuses and improvement values (f minus the
    threshold before the batch); updates thresholds (cells,) and elite (cells,) in place."""
    before = thresholds.copy()
    had = elite >= 0
    status, value = [], []
    for i, (c, f) in enumerate(zip(cells, fitness)):
        value.append(f - before[c])
        if f > thresholds[c]:
            status.append(NEW if not had[c] and elite[c] < 0 else IMPROVED)
            thresholds[c] = (1 - rate) * thresholds[c] + rate * f
            elite[c] = i
        else:
            status.append(NOT_ADDED)
    return np.array(status), np.array(value)


@pytest.mark.parametrize("rate", [0.01, 0.5, 1.0])
def test_threshold_update_is_the_one_by_one_rule(rate):
    rng = np.random.default_rng(3)
    grid = Grid(shape=[4, 3], bounds=[(0, 1), (0, 1)], learning_rate=rate, threshold_min=0.0, genome_dim=2)
    thresholds, ids = np.zeros(12), np.full(12, -1)
    for b in range(6):
        n = 40
        d = rng.uniform(0, 1, size=(n, 2))
        f = np.round(rng.uniform(-1, 3, size=n), 1)  # ties and values below threshold_min
        cells = grid.cell_index(d)
        elite = np.where(ids >= 0, 0, -1)  # occupied before the batch: any index >= 0
        status, value = threshold_oracle(cells, f, thresholds, elite, rate)
        won_cells = np.flatnonzero(elite >= 0)
        res = grid.add(Individuals(d.copy(), d, f, np.arange(n) + 100 * b, np.full(n, -1)))
        np.testing.assert_array_equal(res.status, status)
        # against the grid before the batch (pyribs's statuses): beats the old threshold
        beats = value > 0
        np.testing.assert_array_equal(res.batch_status, np.where(beats, np.where(ids[cells] >= 0, IMPROVED, NEW),
                                                                 NOT_ADDED))
        np.testing.assert_allclose(res.value, value, rtol=0, atol=1e-12)
        np.testing.assert_allclose(grid.thresholds, thresholds, rtol=0, atol=1e-12)
        # the elite of a cell is its last accepted newcomer (or the one before the batch)
        last = {c: i for i, (c, s) in enumerate(zip(cells, status)) if s != NOT_ADDED}
        for c, i in last.items():
            assert grid.store.arrays["id"][c] == 100 * b + i
        ids[list(last)] = 1
        assert set(grid.slots()) == set(np.flatnonzero(ids >= 0)) and set(won_cells) == set(grid.slots())


def test_plain_grid_value_is_improvement_over_the_cell_before_the_batch():
    grid = Grid(shape=[2], bounds=[(0, 2)], genome_dim=1)
    grid.add(batch([[0.5]], [[0.5]], [3.0]))
    res = grid.add(batch([[0.5], [0.6], [1.5], [9.0]], [[0.5], [0.6], [1.5], [np.nan]], [4.0, 3.5, 2.0, 1.0]))
    np.testing.assert_array_equal(res.status, [IMPROVED, NOT_ADDED, NEW, NOT_ADDED])
    np.testing.assert_array_equal(res.value, [1.0, 0.5, 2.0, np.nan])
    np.testing.assert_array_equal(res.batch_status, [IMPROVED, IMPROVED, NEW, NOT_ADDED])
    empty = Grid(shape=[2], bounds=[(0, 2)], genome_dim=1)
    res = empty.add(batch([[0.2], [0.3]], [[0.2], [0.3]], [-5.0, -6.0]))
    np.testing.assert_array_equal(res.status, [NEW, NOT_ADDED])
    np.testing.assert_array_equal(res.batch_status, [NEW, NEW])


def test_thresholds_checkpoint_and_cvt_has_them_too():
    cvt = CVTGrid(cells=5, bounds=[(0, 1), (0, 1)], samples=500, learning_rate=0.1, threshold_min=-1.0,
                  genome_dim=2)
    cvt.add(batch(np.ones((3, 2)) * 0.5, np.ones((3, 2)) * 0.5, [1.0, 2.0, 0.0]))
    c = cvt.cell_index(np.array([[0.5, 0.5]]))[0]
    # -1 -> -1 + 0.1 * 2 = -0.8 -> -0.8 + 0.1 * 2.8 = -0.52 -> 0 > -0.52: -0.52 + 0.052
    assert cvt.thresholds[c] == pytest.approx(-0.468)
    other = CVTGrid(cells=5, bounds=[(0, 1), (0, 1)], samples=500, learning_rate=0.1, threshold_min=-1.0,
                    genome_dim=2)
    other.load_state(cvt.state())
    np.testing.assert_array_equal(other.thresholds, cvt.thresholds)


def test_threshold_options_are_validated():
    with pytest.raises(ValueError, match="threshold_min"):
        Grid(shape=[2], bounds=[(0, 1)], learning_rate=0.5)
    with pytest.raises(ValueError, match="learning_rate"):
        Grid(shape=[2], bounds=[(0, 1)], learning_rate=0.0, threshold_min=0.0)


# --- CMA-ES -----------------------------------------------------------------------------------
def test_cmaes_mean_moves_to_the_weighted_parents_and_converges():
    es = CMAES(dim=4, sigma0=0.3, batch_size=8)
    es.reset(np.ones(4))
    rng = np.random.default_rng(0)
    x = es.ask(8, rng)
    parents = x[np.argsort(np.sum(x * x, axis=1))[:4]]
    w = np.log(4.5) - np.log([1, 2, 3, 4])  # Hansen's positive weights, written out
    es.tell(parents, 8)
    np.testing.assert_allclose(es.mean, (w / w.sum()) @ parents)
    assert np.allclose(es.cov, es.cov.T) and np.all(np.linalg.eigvalsh(es.cov) > 0)
    # 10-D rotated ellipsoid, condition 1e6: pycma without active updates needs a median of
    # 5,660 evaluations to 1e-8 at lambda 10 (benchmarks/bench_cmaes.py); allow 20 % more
    q, _ = np.linalg.qr(np.random.default_rng(123).standard_normal((10, 10)))
    scale = 1e6 ** (np.arange(10) / 9)
    f = lambda x: np.sum(scale * (x @ q.T) ** 2, axis=-1)  # noqa: E731
    es = CMAES(dim=10, sigma0=0.5, batch_size=10)
    es.reset(np.ones(10))
    for evals in range(10, 6800, 10):
        x = es.ask(10, rng)
        v = f(x)
        es.tell(x[np.argsort(v)[:5]], 10)
        if v.min() < 1e-8:
            break
    assert v.min() < 1e-8, evals


def test_cmaes_state_round_trip_is_exact():
    a, b = CMAES(dim=5, sigma0=0.5, batch_size=6), CMAES(dim=5, sigma0=0.5, batch_size=6)
    ra = np.random.default_rng(1)
    for _ in range(7):
        x = a.ask(6, ra)
        a.tell(x[:3], 6)
    b.load_state(a.state())
    rb = np.random.default_rng(2)
    rb.bit_generator.state = ra.bit_generator.state
    for _ in range(5):
        xa, xb = a.ask(6, ra), b.ask(6, rb)
        np.testing.assert_array_equal(xa, xb)
        a.tell(xa[:2], 6)
        b.tell(xb[:2], 6)


# --- rankers against pyribs's ------------------------------------------------------------------
@pytest.mark.parametrize("ranker", ["imp", "2imp", "obj", "2obj", "rd", "2rd"])
def test_rankers_order_as_pyribs(ranker):
    rankers = pytest.importorskip("ribs.emitters.rankers", reason="needs ribs (pyribs): the test or bench extra (pip install -e \".[test]\")")
    rng = np.random.default_rng(0)
    n = 30
    fit = rng.uniform(0, 1, n)
    desc = rng.uniform(-1, 1, (n, 2))
    status = rng.integers(0, 3, n).astype(np.int8)
    value = rng.uniform(-1, 1, n)
    em = CMAME(genome_dim=2, genome_low=[-1, -1], genome_high=[1, 1], descriptor_low=[-1, -1],
               descriptor_high=[1, 1], ranker=ranker)
    em.direction = np.array([0.3, -0.7])
    order, _ = em.ranking(batch(desc, desc, fit), AddResult(status, np.zeros(n, int), value))
    ref = rankers._get_ranker(ranker, 0)
    if ranker.endswith("rd"):
        ref.target_measure_dir = em.direction
    ref_order, _ = ref.rank(None, None, {"objective": fit, "measures": desc}, {"status": status, "value": value})
    np.testing.assert_array_equal(order, ref_order)  # continuous values: no ties


# --- schedulers ---------------------------------------------------------------------------------
def test_bandit_tries_every_emitter_then_follows_ucb1():
    b = Bandit(active=2, zeta=0.7, batch_size=9, shares=[1.0] * 4)
    assert b.counts(0).tolist() == [5, 4, 0, 0]
    b.tell(np.array([5, 4, 0, 0]), np.array([5, 0, 0, 0]))
    assert b.counts(1).tolist() == [0, 0, 5, 4]
    b.tell(np.array([0, 0, 5, 4]), np.array([0, 0, 1, 2]))
    rng = np.random.default_rng(5)
    for _ in range(30):
        counts = b.counts(0)
        chosen = np.flatnonzero(counts)
        n, r = b.selections.astype(float), b.rewards
        ucb = r / n + 0.7 * np.sqrt(2 * np.log(n.sum()) / n)  # UCB1, Auer et al. 2002
        assert set(chosen) == set(np.argsort(-ucb, kind="stable")[:2])
        assert counts.sum() == 9
        added = np.minimum(counts, rng.integers(0, 6, 4))
        b.tell(counts, added)
        np.testing.assert_array_equal(b.chosen(), b.selections)


def test_fixed_shares_split_and_round_robin():
    f = Fixed(batch_size=10, shares=[1.0, 1.0, 1.0])
    assert [f.counts(g).tolist() for g in range(3)] == [[4, 3, 3], [3, 4, 3], [3, 3, 4]]
    assert Fixed(batch_size=10, shares=[3.0, 1.0]).counts(0).tolist() == [8, 2]
    assert Fixed(batch_size=10, shares=[1.0, 1.0], batches=[7, 3]).counts(5).tolist() == [7, 3]
    with pytest.raises(ValueError, match="add up"):
        Fixed(batch_size=10, shares=[1.0, 1.0], batches=[7, 4])


# --- recipes, resume, executors ---------------------------------------------------------------------
SMALL = """
seed: 3
task: {type: sphere, dim: 10}
container: {type: grid, shape: [20, 20]}
%(extra)s
batch_size: 24
init_size: %(init)d
budget: {generations: 14}
checkpoint: {every: 4}
executor: {type: %(executor)s}
"""
SETUPS = {
    "cma_me": "emitters:\n  - {type: cma_me, ranker: 2imp}\n  - {type: cma_me, ranker: 2rd}\n"
              "  - {type: cma_me, ranker: obj, restart_after: 2}",
    "cma_mae": "soft_archive: {type: grid, shape: [20, 20], learning_rate: 0.05, threshold_min: 0.0}\n"
               "emitters:\n  - {type: cma_mae, batch: 12}\n  - {type: cma_mae, batch: 12}",
    "bandit": "emitters:\n  - {type: selection, selector: {type: uniform}, variation: [{type: gaussian, sigma: 0.05}]}\n"
              "  - {type: cma_me, sigma0: 0.2}\n  - {type: cma_me, ranker: 2rd}\n"
              "scheduler: {type: bandit, active: 2}",
}


def small(tmp_path, kind, executor="serial", init=0):
    p = tmp_path / f"{kind}-{executor}.yaml"
    p.write_text(SMALL % {"extra": SETUPS[kind], "executor": executor, "init": init})
    return p


def final_state(run):
    from qdframe.storage import checkpoint

    return checkpoint.load(run.final)


def assert_same_run(a, b):
    (ma, xa), (mb, xb) = final_state(a), final_state(b)
    assert xa.keys() == xb.keys()
    for k in xa:
        np.testing.assert_array_equal(xa[k], xb[k], err_msg=k)
    assert ma["rng"] == mb["rng"]
    timing = ("evals_per_s", "elapsed_s", "checkpoint_s")  # wall-clock columns, checkpoint_s too
    keep = lambda rows: [{k: v for k, v in r.items() if k not in timing} for r in rows]  # noqa: E731
    assert keep(read_metrics(a.path)) == keep(read_metrics(b.path))


@pytest.mark.parametrize("kind", ["cma_me", "cma_mae", "bandit"])
def test_interrupted_and_resumed_equals_uninterrupted(tmp_path, kind, monkeypatch):
    recipe = load_recipe(small(tmp_path, kind))
    whole = start_run(recipe, tmp_path / "whole", progress=False)
    rows = read_metrics(whole.path)
    assert any(k.endswith("_restarts") for k in rows[0]) and rows[-1]["evaluations"] == 15 * 24

    original = Runner.metrics_row

    def crash(self, *args):
        if self.algo.generation == 10:
            raise KeyboardInterrupt
        return original(self, *args)

    monkeypatch.setattr(Runner, "metrics_row", crash)
    with pytest.raises(KeyboardInterrupt):
        start_run(recipe, tmp_path / "cut", progress=False)
    monkeypatch.setattr(Runner, "metrics_row", original)
    resumed = resume_run(tmp_path / "cut", progress=False)
    assert_same_run(whole, resumed)


@pytest.mark.parametrize("kind", ["cma_me", "cma_mae", "bandit"])
def test_process_executor_gives_the_serial_result(tmp_path, kind):
    a = start_run(load_recipe(small(tmp_path, kind)), tmp_path / "a", progress=False)
    b = start_run(load_recipe(small(tmp_path, kind, "process"), ["executor.workers=2"]), tmp_path / "b",
                  progress=False)
    assert_same_run(a, b)


def test_per_emitter_metrics_add_up(tmp_path):
    run = start_run(load_recipe(small(tmp_path, "bandit", init=24)), tmp_path / "r", progress=False)
    rows = read_metrics(run.path)
    names = ["e0_selection", "e1_cma_me", "e2_cma_me"]
    assert all(rows[0][f"{n}_evaluations"] == 0 for n in names)  # the random initial batch
    for r in rows[1:]:
        assert sum(r[f"{n}_evaluations"] for n in names) == 24
        assert sum(r[f"{n}_new"] for n in names) == r["new"]
        assert sum(r[f"{n}_improved"] for n in names) == r["improved"]
        assert sum(r[f"{n}_evaluations"] > 0 for n in names) == 2
    assert sum(rows[-1][f"{n}_chosen"] for n in names) == 2 * 14


def test_shipped_emitter_recipes_run(tmp_path):
    for name in ("cma-me-sphere", "cma-mae-sphere", "me-map-elites-arm"):
        recipe = load_recipe(REPO / "recipes" / f"{name}.yaml", ["budget.generations=2", "checkpoint.every=0"])
        run = start_run(recipe, tmp_path / name, progress=False)
        assert len(load_archive(run.path)["fitness"]) > 0


def test_selection_emitter_entry_is_todays_selector_and_variation(tmp_path):
    """The same selector and variation, given as one emitter, give the same container."""
    old = load_recipe(REPO / "recipes" / "quick-sphere.yaml", ["budget.generations=5"])
    raw = yaml.safe_load((REPO / "recipes" / "quick-sphere.yaml").read_text())
    raw["emitters"] = [{"type": "selection", "selector": raw.pop("selector"), "variation": raw.pop("variation")}]
    raw["budget"] = {"generations": 5}
    new = resolve(raw)
    new["name"] = old["name"]
    assert recipe_hash(new) != recipe_hash(old)  # a different recipe, the same algorithm
    a, b = start_run(old, tmp_path / "a", progress=False), start_run(new, tmp_path / "b", progress=False)
    ea, eb = load_archive(a.path), load_archive(b.path)
    assert all(np.array_equal(ea[k], eb[k]) for k in ea)


def test_defaults_of_new_container_options_stay_out_of_the_recipe_hash():
    from qdframe.recipes.recipe import recipe_hash

    r = load_recipe(REPO / "recipes" / "map-elites-sphere.yaml")
    assert r["container"]["learning_rate"] == 1.0 and r["emitters"] is None
    saved_before = {**r, "container": {k: v for k, v in r["container"].items()
                                       if k not in ("learning_rate", "threshold_min")}}
    assert recipe_hash(r) == recipe_hash(saved_before)  # a run saved before they existed
    soft = {**r, "container": {**r["container"], "learning_rate": 0.5, "threshold_min": 0.0}}
    assert recipe_hash(soft) != recipe_hash(r)
    r = load_recipe(REPO / "recipes" / "cma-mae-sphere.yaml")
    assert r["soft_archive"]["learning_rate"] == 0.01 and r["scheduler"] == {"type": "fixed"}


@pytest.mark.parametrize("change, message", [
    ({"selector": {"type": "uniform"}}, "either 'selector'"),
    ({"emitters": []}, "at least one"),
    ({"emitters": [{"type": "cma_mee"}]}, "did you mean 'cma_me'"),
    ({"emitters": [{"type": "cma_me", "ranker": "best"}]}, r"emitters\[0\].ranker"),
    ({"emitters": [{"type": "cma_me", "share": 0}]}, r"emitters\[0\]\.share: must be > 0"),
    ({"emitters": [{"type": "cma_mae"}]}, "cma_mae needs a soft_archive"),
    ({"emitters": [{"type": "selection", "selector": {"type": "tournament", "score": "novelty"}}]},
     "novelty"),
    ({"emitters": [{"type": "cma_me"}] * 2, "scheduler": {"type": "bandit", "active": 3}}, "active"),
    ({"emitters": [{"type": "cma_me", "share": 2}] * 2, "scheduler": {"type": "bandit"}}, "no share"),
    ({"emitters": None, "selector": {"type": "uniform"}, "scheduler": {"type": "fixed"}}, "only with"),
    ({"emitters": None, "selector": {"type": "uniform"},
      "soft_archive": {"type": "grid", "shape": [5, 5], "learning_rate": 0.1, "threshold_min": 0}}, "only with"),
    ({"emitters": [{"type": "cma_me"}], "soft_archive": {"type": "grid", "shape": [5, 5],
                                                         "learning_rate": 0.1}}, "threshold_min"),
])
def test_bad_emitter_recipes_get_one_clear_error(tmp_path, change, message):
    from qdframe.recipes.build import build

    raw = {"task": {"type": "sphere", "dim": 4}, "container": {"type": "grid", "shape": [5, 5]},
           "emitters": [{"type": "cma_me"}], "batch_size": 8, "budget": {"generations": 1}, **change}
    with pytest.raises(RecipeError, match=message):
        build(resolve(raw))


def test_registry_lists_emitters_and_schedulers():
    reg = load_registry()
    assert reg.names("emitter") == ["cma_mae", "cma_me", "selection"]
    assert reg.names("scheduler") == ["bandit", "fixed"]


def test_report_draws_the_emitters(tmp_path):
    from qdframe.analysis import report as rp

    run = start_run(load_recipe(small(tmp_path, "bandit")), tmp_path / "r", progress=False)
    paths = rp.report(run.path)
    assert [p.name for p in paths] == ["archive.png", "metrics.png", "emitters.png"]
    assert rp.emitter_names(read_metrics(run.path)) == ["e0_selection", "e1_cma_me", "e2_cma_me"]
    plain = start_run(load_recipe(REPO / "recipes" / "quick-sphere.yaml", ["budget.generations=2"]),
                      tmp_path / "q", progress=False)
    assert [p.name for p in rp.report(plain.path)] == ["archive.png", "metrics.png"]


def test_qdframe_plugins_lists_the_groups():
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "qdframe.cli", "plugins"], capture_output=True, text=True).stdout
    emitters = out.split("emitters:")[1].split("schedulers:")
    assert all(n in emitters[0] for n in ("selection", "cma_me", "cma_mae"))
    assert "bandit" in emitters[1] and "fixed" in emitters[1]
