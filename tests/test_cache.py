"""The evaluation cache (qdframe/executors/cache.py) against oracles that do not use it: the same recipe run
with the cache off (container arrays equal with numpy), the exact copies among the offspring counted
by np.unique and by a brute-force LRU written here, and a task that logs every genome it is given
(tests/support/qdtest_cache.py), so what the cache reused is seen not to be simulated."""

from __future__ import annotations

import json
from collections import OrderedDict
from pathlib import Path

import numpy as np
import pytest
import yaml

import qdtest_cache
from qdframe.executors.cache import EvaluationCache
from qdframe.errors import RecipeError
from qdframe.executors import SerialExecutor
from qdframe.executors.base import Executor
from qdframe.recipes.recipe import load_recipe, recipe_hash, resolve
from qdframe.storage.results import RunDir, read_metrics
from qdframe.runs.run import resume_run, start_run
from qdframe.task import Status, TaskSpec

REPO = Path(__file__).resolve().parents[1]
TIMING = ("evals_per_s", "elapsed_s", "checkpoint_s")


def counted_recipe(tmp_path: Path, name: str, **changes) -> dict:
    """A MAP-Elites recipe on the Counted task (73 % of its offspring are copies of the parent)."""
    log = tmp_path / f"log-{name}"
    log.mkdir()
    raw = {"seed": 3, "plugins": ["qdtest_cache"], "task": {"type": "counted", "log_dir": str(log)},
           "container": {"type": "grid", "shape": [8, 8]}, "selector": {"type": "uniform"},
           "variation": [{"type": "polynomial", "eta": 15, "rate": 0.1}], "batch_size": 40,
           "budget": {"generations": 30}, "outputs": {"progress": False}}
    for key, value in changes.items():
        section, _, field = key.partition("__")
        if field:
            raw.setdefault(section, {})[field] = value
        else:
            raw[section] = value
    return resolve(raw)


def container_arrays(run: Path) -> dict[str, np.ndarray]:
    with np.load(RunDir(run).final.with_suffix(".npz")) as data:
        return {k: data[k] for k in data.files if k.startswith("container/")}


def assert_same_containers(a: Path, b: Path) -> None:
    x, y = container_arrays(a), container_arrays(b)
    assert x.keys() == y.keys() and x
    for k in x:
        assert x[k].dtype == y[k].dtype and x[k].shape == y[k].shape, k
        assert np.array_equal(x[k], y[k], equal_nan=x[k].dtype.kind == "f"), k


def same_rows(a: Path, b: Path, skip=TIMING + ("simulated", "reused")) -> None:
    ra, rb = read_metrics(a), read_metrics(b)
    assert len(ra) == len(rb)
    for x, y in zip(ra, rb):
        assert {k: v for k, v in x.items() if k not in skip} == {k: v for k, v in y.items() if k not in skip}


def duplicates(genomes: np.ndarray) -> int:
    """Offspring that repeat an earlier genome, by np.unique."""
    return len(genomes) - len(np.unique(genomes, axis=0))


def brute_force_reuses(batches: list[np.ndarray], size: int) -> int:
    """Brute force: a list of remembered genomes, most recent last; a hit moves to the end; a
    batch's own earlier copies count; new genomes are remembered after their batch."""
    memory: list[tuple] = []  # oldest first
    reused = 0
    for batch in batches:
        new: list[tuple] = []
        for g in map(tuple, batch):
            if g in memory:
                memory.remove(g)
                memory.append(g)
                reused += 1
            elif g in new:
                reused += 1
            else:
                new.append(g)
        for g in new:
            memory.append(g)
            if len(memory) > size:
                memory.pop(0)
    return reused


# -- the cache on its own -------------------------------------------------------------------------

class Recording(Executor):
    """A serial executor that keeps every batch it is given."""

    def __init__(self, spec):
        self.inner, self.batches = SerialExecutor(), []
        self.inner.start(spec)
        self.last_failures = {}

    def evaluate(self, genomes, seeds):
        self.batches.append(np.array(genomes))
        out = self.inner.evaluate(genomes, seeds)
        self.last_failures = self.inner.last_failures
        return out


def test_copies_take_the_stored_result_and_are_not_simulated(tmp_path):
    spec = TaskSpec("counted", {"log_dir": str(tmp_path), "invalid_above": 0.7}, ("qdtest_cache",))
    ex, cache = Recording(spec), EvaluationCache(100)
    rng = np.random.default_rng(0)
    a = 0.6 * rng.random((6, 3))
    a[1, 1] = 0.9  # invalid: remembered too (the task's own answer)
    batch = np.concatenate([a, a[[0, 1, 0]]])  # three copies of earlier rows of the same batch
    ev, status, reused = cache.evaluate(ex, batch, np.arange(9, dtype=np.uint64))
    assert reused.tolist() == [False] * 6 + [True] * 3
    assert len(ex.batches) == 1 and np.array_equal(ex.batches[0], a)
    assert status.tolist() == [Status.OK, Status.INVALID] + [Status.OK] * 5 + [Status.INVALID, Status.OK]
    b = np.concatenate([a[[2, 1]], rng.random((2, 3)), a[[2]]])
    ev2, status2, reused2 = cache.evaluate(ex, b, np.arange(5, dtype=np.uint64) + 100)  # other seeds
    assert reused2.tolist() == [True, True, False, False, True]
    assert np.array_equal(ex.batches[1], b[2:4])
    alone = SerialExecutor()
    alone.start(spec)
    truth, truth_status = alone.evaluate(b, np.zeros(5, dtype=np.uint64))
    assert np.array_equal(status2, truth_status)
    for got, want in [(ev2.fitness, truth.fitness), (ev2.descriptors, truth.descriptors), (ev2.valid, truth.valid),
                      (ev2.extras["twice"], truth.extras["twice"]), (ev2.extras["high"], truth.extras["high"])]:
        assert got.dtype == want.dtype and got.tobytes() == want.tobytes()
    assert len(qdtest_cache.simulated(tmp_path)) == 8 + 5  # 6 + 2 here, 5 by the oracle executor


def test_keys_are_bitwise():
    assert EvaluationCache.keys(np.array([[0.0, 1.0]])) != EvaluationCache.keys(np.array([[-0.0, 1.0]]))
    g = np.array([[0.1, 0.2], [0.1, 0.2 + 2 ** -55]])
    assert g[1, 1] != g[0, 1] and len(set(EvaluationCache.keys(g))) == 2


def test_least_recently_used_is_forgotten_first(tmp_path):
    spec = TaskSpec("counted", {"log_dir": str(tmp_path)}, ("qdtest_cache",))
    ex, cache = Recording(spec), EvaluationCache(3)
    g = np.random.default_rng(1).random((5, 3))
    seeds = np.zeros(3, dtype=np.uint64)
    cache.evaluate(ex, g[[0, 1, 2]], seeds)  # memory 0 1 2
    assert cache.evaluate(ex, g[[0]], seeds[:1])[2].tolist() == [True]  # 1 2 0
    cache.evaluate(ex, g[[3]], seeds[:1])  # 2 0 3: 1 forgotten
    assert cache.evaluate(ex, g[[1, 0]], seeds[:2])[2].tolist() == [False, True]
    assert len(cache) == 3
    batches = [g[[0, 1, 2]], g[[0]], g[[3]], g[[1, 0]]]
    assert brute_force_reuses(batches, 3) == 2  # the oracle agrees on this hand-made case
    state = cache.state()
    # oldest first: 0 was used by the last batch before 1 was stored, which made 2 the one forgotten
    assert state["genome"].tolist() == g[[3, 0, 1]].tolist()
    again = EvaluationCache(3)
    again.load_state(state)
    assert again.state().keys() == state.keys()
    assert all(np.array_equal(again.state()[k], v) for k, v in state.items())
    smaller = EvaluationCache(2)
    smaller.load_state(state)
    assert smaller.state()["genome"].tolist() == g[[0, 1]].tolist()  # the newest two


def test_failed_results_are_not_remembered_and_their_copies_are_evaluated(tmp_path):
    spec = TaskSpec("counted", {"log_dir": str(tmp_path), "fail_above": 0.8}, ("qdtest_cache",))
    ex = SerialExecutor(retries=0)
    ex.start(spec)
    cache = EvaluationCache(10)
    g = np.array([[0.9, 0.5, 0.5], [0.1, 0.5, 0.5], [0.9, 0.5, 0.5]])
    ev, status, reused = cache.evaluate(ex, g, np.zeros(3, dtype=np.uint64))
    assert status.tolist() == [Status.FAILED, Status.OK, Status.FAILED]
    assert not reused.any() and len(cache) == 1
    assert set(ex.last_failures) == {0, 2}  # batch indices of this batch
    logged = qdtest_cache.simulated(tmp_path)
    # the job of rows 0, 1 raised, then each alone (0 raised, 1 done), then row 2 alone
    assert (logged[:, 0] == 0.9).sum() == 3 and (logged[:, 0] == 0.1).sum() == 2
    _, status, reused = cache.evaluate(ex, g, np.zeros(3, dtype=np.uint64))
    assert reused.tolist() == [False, True, False] and status[1] == Status.OK


# -- runs: the archive is the same, the copies are counted and not simulated ----------------------

def test_a_run_with_the_cache_is_the_run_without_it(tmp_path):
    on = start_run(counted_recipe(tmp_path, "on"), tmp_path / "on", progress=False).path
    off = start_run(counted_recipe(tmp_path, "off", evaluation__cache=False), tmp_path / "off", progress=False).path
    assert_same_containers(on, off)
    same_rows(on, off)
    every = qdtest_cache.simulated(tmp_path / "log-off")  # without the cache: every offspring, in order
    assert len(every) == 40 + 30 * 40 and read_metrics(off)[-1]["reused"] == 0
    last = read_metrics(on)[-1]
    assert last["reused"] == duplicates(every) > 0.5 * len(every)  # np.unique's count
    assert last["simulated"] == len(qdtest_cache.simulated(tmp_path / "log-on")) == len(every) - last["reused"]
    assert last["simulated"] + last["reused"] == last["evaluations"] == len(every)
    ran = qdtest_cache.simulated(tmp_path / "log-on")
    assert duplicates(ran) == 0  # nothing simulated twice
    assert np.array_equal(np.unique(ran, axis=0), np.unique(every, axis=0))
    status = json.loads(RunDir(on).status.read_text())
    assert status["evaluations"] == len(every)


def test_a_small_cache_reuses_what_a_brute_force_lru_reuses(tmp_path):
    on = start_run(counted_recipe(tmp_path, "on", evaluation__cache_size=25), tmp_path / "on", progress=False).path
    off = start_run(counted_recipe(tmp_path, "off", evaluation__cache=False), tmp_path / "off", progress=False).path
    assert_same_containers(on, off)
    every = qdtest_cache.simulated(tmp_path / "log-off")
    batches = [every[40 * i:40 * i + 40] for i in range(31)]  # the initial batch, 30 generations
    expected = brute_force_reuses(batches, 25)
    assert 0 < expected < duplicates(every)  # the bound bites
    assert read_metrics(on)[-1]["reused"] == expected


def test_a_task_that_is_not_deterministic_gets_no_cache(tmp_path):
    recipe = counted_recipe(tmp_path, "on", task={"type": "counted", "log_dir": str(tmp_path / "log-on"),
                                                   "declare": False})
    run = start_run(recipe, tmp_path / "on", progress=False).path
    last = read_metrics(run)[-1]
    assert last["reused"] == 0 and last["simulated"] == last["evaluations"] == 1240
    assert len(qdtest_cache.simulated(tmp_path / "log-on")) == 1240
    with np.load(RunDir(run).final.with_suffix(".npz")) as data:
        assert not [k for k in data.files if k.startswith("cache/")]


@pytest.mark.parametrize("executor", [{"type": "process", "workers": 2, "chunk_size": 3},
                                      {"type": "dask", "workers": 2}], ids=["process", "dask"])
def test_every_executor_gives_the_serial_run(tmp_path, executor):
    if executor["type"] == "dask":
        pytest.importorskip("distributed", reason="needs dask.distributed (the test extra)")
    ref = start_run(counted_recipe(tmp_path, "serial", budget={"generations": 12}), tmp_path / "serial",
                    progress=False).path
    off = start_run(counted_recipe(tmp_path, "off", budget={"generations": 12}, evaluation__cache=False),
                    tmp_path / "off", progress=False).path
    run = start_run(counted_recipe(tmp_path, "other", budget={"generations": 12}, executor=executor),
                    tmp_path / "other", progress=False).path
    assert_same_containers(run, ref)
    assert_same_containers(run, off)
    same_rows(run, ref, skip=TIMING)  # simulated and reused too
    assert read_metrics(run)[-1]["reused"] == duplicates(qdtest_cache.simulated(tmp_path / "log-off")) > 0
    assert duplicates(qdtest_cache.simulated(tmp_path / "log-other")) == 0  # no worker walked a copy


def interrupted_copy(run: Path, out: Path, generation: int) -> Path:
    """A copy of a finished run as a killed one would have left it after checkpoint ``generation``."""
    import shutil

    shutil.copytree(run, out)
    d = RunDir(out)
    for stem in d.checkpoint_stems():
        if int(stem.name.removeprefix("checkpoint-")) > generation:
            stem.with_suffix(".json").unlink()
            stem.with_suffix(".npz").unlink()
    d.final.with_suffix(".npz").unlink()
    d.final.with_suffix(".json").unlink()
    status = json.loads(d.status.read_text())
    status["status"] = "interrupted"
    d.status.write_text(json.dumps(status))
    return out


@pytest.mark.parametrize("counts", ["offspring", "simulated"])
def test_a_resumed_run_ends_as_the_uninterrupted_one(tmp_path, counts):
    budget = {"generations": 30} if counts == "offspring" else {"evaluations": 500}
    common = dict(budget=budget, evaluation__budget_counts=counts, checkpoint={"every": 4, "min_seconds": 0, "keep": 100})
    ref = start_run(counted_recipe(tmp_path, "ref", **common), tmp_path / "ref", progress=False).path
    whole = read_metrics(ref)
    if counts == "simulated":
        assert whole[-1]["simulated"] == 500 < whole[-1]["evaluations"]  # copies are free
    cut = interrupted_copy(ref, tmp_path / "cut", 12)
    with np.load(RunDir(cut).checkpoint_stems()[-1].with_suffix(".npz")) as data:
        assert len(data["cache/genome"]) > 0  # the checkpoint holds the cache
    resume_run(cut, progress=False)
    assert_same_containers(cut, ref)
    same_rows(cut, ref, skip=TIMING)  # simulated and reused too


def test_a_resume_without_the_saved_cache_would_count_otherwise(tmp_path):
    """The negative control of the resume test: the saved cache is what keeps the counts."""
    common = dict(checkpoint={"every": 4, "min_seconds": 0, "keep": 100})
    ref = start_run(counted_recipe(tmp_path, "ref", **common), tmp_path / "ref", progress=False).path
    cut = interrupted_copy(ref, tmp_path / "cut", 12)
    stem = RunDir(cut).checkpoint_stems()[-1]
    from qdframe.storage import checkpoint

    meta, arrays = checkpoint.load(stem)
    checkpoint.save(stem, {k: v for k, v in meta.items() if k not in ("format", "version", "npz_sha256", "meta_sha256")},
                    {k: v for k, v in arrays.items() if not k.startswith("cache/")})
    resume_run(cut, progress=False)
    assert_same_containers(cut, ref)  # the results do not depend on it
    assert read_metrics(cut)[-1]["reused"] < read_metrics(ref)[-1]["reused"]  # the counts do


def test_simulated_budget_stops_at_that_many_simulations(tmp_path):
    run = start_run(counted_recipe(tmp_path, "on", budget={"evaluations": 700},
                                   evaluation__budget_counts="simulated"), tmp_path / "on", progress=False).path
    last = read_metrics(run)[-1]
    assert last["simulated"] == 700 == len(qdtest_cache.simulated(tmp_path / "log-on"))
    assert last["evaluations"] > 1500
    plain = start_run(counted_recipe(tmp_path, "off", budget={"evaluations": 700}), tmp_path / "off",
                      progress=False).path
    assert read_metrics(plain)[-1]["evaluations"] == 700


# -- the recipe keys ------------------------------------------------------------------------------

def test_recipe_keys_defaults_checks_and_hash(tmp_path):
    recipe = load_recipe(REPO / "recipes" / "quick-sphere.yaml")
    assert recipe["evaluation"] == {"cache": True, "cache_size": 20_000, "budget_counts": "offspring"}
    raw = yaml.safe_load((REPO / "recipes" / "quick-sphere.yaml").read_text())
    off = resolve({**raw, "evaluation": {"cache": False, "cache_size": 5}})
    assert recipe_hash(off) == recipe_hash(resolve(raw))  # the results do not depend on it
    by_evals = {**raw, "budget": {"evaluations": 1000}}
    simulated = resolve({**by_evals, "evaluation": {"budget_counts": "simulated"}})
    assert recipe_hash(simulated) != recipe_hash(resolve(by_evals))  # where the run ends does
    with pytest.raises(RecipeError, match="evaluation.cache_size: must be >= 1"):
        resolve({**raw, "evaluation": {"cache_size": 0}})
    with pytest.raises(RecipeError, match="budget_counts: 'simulated' counts toward budget.evaluations"):
        resolve({**raw, "evaluation": {"budget_counts": "simulated"}})
    with pytest.raises(RecipeError, match="evaluation"):
        resolve({**raw, "evaluation": {"cache": "sometimes"}})


def test_the_shipped_tasks_declare_what_they_are():
    from qdframe.plugins import load_registry

    registry = load_registry(("qdtest_tasks",))
    for name in ("sphere", "rastrigin", "arm"):
        assert registry.get("task", name).deterministic is True, name
    for name in ("slow_sphere", "scripted"):  # their results draw on the seed
        assert registry.get("task", name).deterministic is False, name


@pytest.mark.parametrize("name,params", [("sphere", {"dim": 6}), ("rastrigin", {"dim": 6}), ("arm", {"dof": 6})])
def test_a_deterministic_builtin_ignores_the_seed(name, params):
    task = TaskSpec(name, params).build()
    g = np.random.default_rng(2).uniform(task.genome_low, task.genome_high, size=(20, task.genome_dim))
    a = task.evaluate(g, np.arange(20, dtype=np.uint64))
    b = task.evaluate(g[::-1], np.arange(20, dtype=np.uint64) * 7919 + 3)
    assert a.fitness.tobytes() == b.fitness[::-1].tobytes()
    assert a.descriptors.tobytes() == b.descriptors[::-1].tobytes()


def test_status_counts_a_simulated_budget_in_simulated_evaluations(tmp_path):
    from qdframe.runs.status import describe

    run = start_run(counted_recipe(tmp_path, "on", budget={"evaluations": 300},
                                   evaluation__budget_counts="simulated"), tmp_path / "on", progress=False).path
    line = describe(run)
    assert "simulated evaluations 300/300 (100%)" in line, line


def test_a_simulated_budget_that_only_copies_stops_with_one_line(tmp_path):
    from qdframe.executors import cache
    from qdframe.errors import UserError

    recipe = counted_recipe(tmp_path, "on", budget={"evaluations": 10_000}, variation=[],
                            evaluation__budget_counts="simulated")
    with pytest.raises(UserError, match=r"1,000 generations in a row simulated nothing .* stopped at 40$"):
        start_run(recipe, tmp_path / "on", progress=False)
    assert cache.STALL == 1_000
