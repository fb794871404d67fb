"""run.json's generation, and extending a complete run whose budget grew (issue 34, section 5).

run.json's ``generation`` is the last generation recorded, the one metrics.csv's last row and
``qdframe status`` give (the loop's own counter is the next generation to run). A complete run
whose recipe differs from the stored one only in a larger budget continues from its final
state; the oracle is a run made with the larger budget from the start: the same container
arrays, random state and metrics rows but for the wall-clock columns.
"""

from __future__ import annotations

import json

import pytest

from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import read_metrics
from qdframe.runs.run import start_run

QUICK = """\
seed: 4
task: {type: sphere, dim: 6}
container: {type: grid, shape: [8, 8]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 12
budget: {generations: 7}
outputs: {progress: false}
"""


def _recipe(tmp_path, text=QUICK, overrides=()):
    path = tmp_path / "r.yaml"
    path.write_text(text)
    return load_recipe(path, list(overrides))


@pytest.mark.parametrize("generations", [0, 1, 7])
def test_run_json_says_the_last_generation_recorded(tmp_path, generations):
    """Issue 34: run.json said generation 101 where the last metrics row was generation 100."""
    run = start_run(_recipe(tmp_path, overrides=[f"budget.generations={generations}"]), tmp_path / "out",
                    progress=False)
    doc = json.loads(run.status.read_text())
    rows = read_metrics(run.path)
    assert doc["status"] == "complete"
    assert doc["generation"] == generations == int(rows[-1]["generation"]) == len(rows) - 1
    assert doc["evaluations"] == int(rows[-1]["evaluations"]) == 12 * (generations + 1)
    # the final container keeps the loop's counter, the next generation (the checkpoint format)
    assert json.loads((run.path / "container.json").read_text())["generation"] == generations + 1


def test_status_says_what_run_json_and_the_metrics_say(tmp_path):
    from qdframe.runs.status import describe

    run = start_run(_recipe(tmp_path), tmp_path / "out", progress=False)
    assert describe(run.path).startswith("complete, generations 7/7 (100%), 96 evaluations")
    assert json.loads(run.status.read_text())["generation"] == 7


# --- extending a complete run whose budget grew ----------------------------------------------------
import subprocess  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from qdframe.storage import checkpoint  # noqa: E402
from qdframe.errors import CheckpointError, UserError  # noqa: E402
from qdframe.runs.run import Runner, resume_run  # noqa: E402

TIMING = ("evals_per_s", "elapsed_s", "checkpoint_s")  # wall-clock columns (tests/test_emitters.py)

SETUPS = {
    "map_elites": "",
    "bandit_cma_me": "emitters:\n  - {type: selection, selector: {type: uniform}, variation: [{type: gaussian, "
                     "sigma: 0.05}]}\n  - {type: cma_me, sigma0: 0.2}\n  - {type: cma_me, ranker: 2rd}\n"
                     "scheduler: {type: bandit, active: 2}\n",
    "cma_mae": "soft_archive: {type: grid, shape: [8, 8], learning_rate: 0.05, threshold_min: 0.0}\n"
               "emitters:\n  - {type: cma_mae, batch: 6}\n  - {type: cma_mae, batch: 6}\ninit_size: 0\n",
    "novelty_search": "container: {type: archive, threshold: 0.05, k: 3, coverage_shape: [8, 8]}\n"
                      "population: {type: population, size: 12, replacement: generational, k: 3}\n"
                      "scores: {novelty: {k: 3, against: all}}\n"
                      "selector: {type: from_population, score: novelty}\n",
    "recheck": "plugins: [qdtest_tasks]\ntask: {type: slow_sphere, sleep: 0.0}\n"
               "recheck: {task: {shift: 0.05}}\n",
}


def setup_text(kind, checkpoints="checkpoint: {every: 2, min_seconds: 0, keep: 2}\n"):
    """QUICK with SETUPS[kind]'s keys in place of its own."""
    extra = yaml.safe_load(SETUPS[kind]) or {}
    base = yaml.safe_load(QUICK)
    if "emitters" in extra:
        base.pop("selector"), base.pop("variation")
    if "selector" in extra:
        base.pop("selector")
    base.update(extra)
    return yaml.safe_dump(base, sort_keys=False) + checkpoints


def same_run(a, b):
    """The same final state (every array, the random generator) and the same metrics rows but
    for the wall-clock columns."""
    for stem in ("container", "container-unchecked"):
        if (a / f"{stem}.json").exists() or (b / f"{stem}.json").exists():
            (ma, xa), (mb, xb) = checkpoint.load(a / stem), checkpoint.load(b / stem)
            assert xa.keys() == xb.keys()
            for k in xa:
                np.testing.assert_array_equal(xa[k], xb[k], err_msg=f"{stem}: {k}")
            assert ma["rng"] == mb["rng"] and ma["generation"] == mb["generation"]
    keep = lambda rows: [{k: v for k, v in r.items() if k not in TIMING} for r in rows]  # noqa: E731
    assert keep(read_metrics(a)) == keep(read_metrics(b))


def set_budget(run, **budget):
    recipe = yaml.safe_load((run / "recipe.yaml").read_text())
    recipe["budget"] = {"generations": None, "evaluations": None, **budget}
    (run / "recipe.yaml").write_text(yaml.safe_dump(recipe, sort_keys=False))


def tree(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("kind", list(SETUPS))
def test_a_complete_run_extended_equals_one_run_with_the_larger_budget(tmp_path, kind):
    text = setup_text(kind)
    whole = start_run(_recipe(tmp_path, text, ["budget.generations=15"]), tmp_path / "whole", progress=False)
    short = start_run(_recipe(tmp_path, text), tmp_path / "short", progress=False)
    # run.json: the last metrics row, a re-check's one more
    assert json.loads(short.status.read_text())["generation"] == 7 + (kind == "recheck")
    set_budget(short.path, generations=15)
    rows_before = (short.path / "metrics.csv").read_text().splitlines()[:9]  # header, generations 0-7
    told = []
    resume_run(short.path, progress=False, on_extend=told.append)
    assert told == ["extended from generation 7 to 15"]
    same_run(whole.path, short.path)
    # from its final state: generations 0-7 kept as written (their wall times too), not run again
    assert (short.path / "metrics.csv").read_text().splitlines()[:9] == rows_before
    doc = json.loads(short.status.read_text())
    assert (doc["status"], doc["generation"]) == ("complete", 15 + (kind == "recheck"))
    if kind == "recheck":  # re-checked once, at the new end: its report describes that container
        report = json.loads((short.path / "recheck.json").read_text())
        assert report == json.loads((whole.path / "recheck.json").read_text())


def test_an_evaluation_budget_extends_and_a_cut_last_batch_is_refused(tmp_path):
    text = QUICK.replace("budget: {generations: 7}", "budget: {evaluations: 96}")  # 8 batches of 12
    whole = start_run(_recipe(tmp_path, text, ["budget.evaluations=180"]), tmp_path / "whole", progress=False)
    short = start_run(_recipe(tmp_path, text), tmp_path / "short", progress=False)
    set_budget(short.path, evaluations=180)
    told = []
    resume_run(short.path, progress=False, on_extend=told.append)
    assert told == ["extended from 96 to 180 evaluations"]
    same_run(whole.path, short.path)
    # 100 evaluations: the 9th batch was cut to 4 genomes; a run to 180 makes 12 there
    cut = start_run(_recipe(tmp_path, text, ["budget.evaluations=100"]), tmp_path / "cut", progress=False)
    assert read_metrics(cut.path)[-1]["evaluations"] == 100
    set_budget(cut.path, evaluations=180)
    before = tree(cut.path)
    with pytest.raises(UserError) as err:
        resume_run(cut.path, progress=False)
    assert str(err.value) == (f"{cut.path}: its last batch was cut to 4 of 12 genomes to end at its budget, "
                              f"so it cannot be extended as a run made with the larger budget would go on: "
                              f"start it again (--overwrite)")
    assert tree(cut.path) == before


def test_an_extension_interrupted_resumes_to_the_same_end(tmp_path, monkeypatch):
    """Stopped twice: before any checkpoint of the extension (from the final state again), then
    after one (from it); and the status while it extends says running, to the new budget."""
    from qdframe.runs.status import describe

    text = setup_text("bandit_cma_me", "checkpoint: {every: 4, min_seconds: 0, keep: 1}\n")
    whole = start_run(_recipe(tmp_path, text, ["budget.generations=20"]), tmp_path / "whole", progress=False)
    run = start_run(_recipe(tmp_path, text), tmp_path / "run", progress=False).path
    set_budget(run, generations=20)
    original = Runner.metrics_row
    seen = []

    def stop_at(generation):
        def row(self, *args):
            if self.algo.generation == generation + 1:  # told, before its row
                seen.append((json.loads(self.run.status.read_text()), describe(self.run.path)))
                raise KeyboardInterrupt
            return original(self, *args)
        return row

    for stop in (10, 14):  # no checkpoint of the extension yet (12 comes after 10), then one at 12
        monkeypatch.setattr(Runner, "metrics_row", stop_at(stop))
        with pytest.raises(KeyboardInterrupt):
            resume_run(run, progress=False)
        doc = json.loads((run / "run.json").read_text())
        assert (doc["status"], doc["generation"]) == ("interrupted", stop - 1)
    monkeypatch.setattr(Runner, "metrics_row", original)
    status, line = seen[0]
    assert status["status"] == "running" and "generations 9/20 (45%)" in line
    told = []
    resume_run(run, progress=False, on_extend=told.append)
    assert told == []  # an interrupted run is resumed, not extended
    same_run(whole.path, run)


def test_refusals_smaller_or_equal_budget_or_no_final_state(tmp_path):
    run = start_run(_recipe(tmp_path), tmp_path / "run", progress=False).path
    before = tree(run)
    with pytest.raises(UserError) as err:
        resume_run(run, progress=False)
    assert str(err.value) == (f"{run}: run is already complete; to extend it, raise budget.generations in "
                              f"{run / 'recipe.yaml'} above 7 and resume it")
    set_budget(run, generations=5)
    with pytest.raises(CheckpointError) as err:
        resume_run(run, progress=False)
    assert str(err.value).startswith(f"{run / 'container'}.json: holds generation 7, past the budget of 5 "
                                     f"generations in {run / 'recipe.yaml'}")
    set_budget(run, generations=9)
    (run / "container.npz").rename(tmp_path / "aside.npz")
    with pytest.raises(UserError) as err:
        resume_run(run, progress=False)
    assert str(err.value) == (f"{run}: run is already complete, and its final state (container.npz + .json) "
                              f"is missing, so it cannot be extended: start it again (--overwrite)")
    (tmp_path / "aside.npz").rename(run / "container.npz")
    set_budget(run, generations=7)
    assert tree(run) == before  # nothing written by a refusal


def test_qdframe_resume_says_it_extends(tmp_path):
    """docs/tutorials/resuming.md's command for extending, on the command line."""
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "tutorials" / "resuming.md").read_text()
    section = doc.split("## Extending a complete run", 1)[1].split("\n## ", 1)[0]
    assert re.findall(r"```bash\n(.*?)```", section, re.S) == ["qdframe resume runs/my-run\n"]
    run = start_run(_recipe(tmp_path), tmp_path / "run", progress=False).path
    set_budget(run, generations=12)
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "resume", str(run), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == f"run complete: {run} (extended from generation 7 to 12)"
    assert f"{run}: extending from generation 7 to 12 (its budget was raised)" in r.stderr
    assert int(read_metrics(run)[-1]["generation"]) == 12


# --- in a pipeline: the stage's hash decides -------------------------------------------------------
PIPELINE = """\
name: grow
stages:
  - name: runs
    recipe: r.yaml
    set: [%s]
    foreach: {seed: [1, 2]}
  - name: arms
    stage: compare
    inputs: {runs: runs}
"""


def test_a_pipeline_extends_a_stage_whose_budget_grew_and_reruns_any_other_change(tmp_path):
    from qdframe.runs.pipeline import run_pipeline

    (tmp_path / "r.yaml").write_text(QUICK)
    p = tmp_path / "p.yaml"

    def run(sets, out):
        p.write_text(PIPELINE % ", ".join(json.dumps(s) for s in sets))
        log = []
        run_pipeline(p, tmp_path / out, progress=False, log=log.append)
        return log

    assert run(["budget.generations=7"], "out") == ["grow: stage runs: runs/seed1 ran, runs/seed2 ran",
                                                    "grow: stage arms: arms ran"]
    seen = []
    original = Runner.metrics_row

    def look(self, *args):  # as `qdframe status` would read the stage mid-extension
        seen.append(json.loads(self.run.status.read_text())["status"])
        return original(self, *args)

    Runner.metrics_row = look
    try:
        log = run(["budget.generations=12"], "out")
    finally:
        Runner.metrics_row = original
    assert log == ["grow: stage runs: runs/seed1 extended from generation 7 to 12, "
                   "runs/seed2 extended from generation 7 to 12", "grow: stage arms: arms ran"]
    assert seen and set(seen) == {"running"}
    assert run(["budget.generations=12"], "out") == ["grow: stage runs: runs/seed1 reused, runs/seed2 reused",
                                                     "grow: stage arms: arms reused"]
    assert run(["budget.generations=12"], "oracle")[0] == "grow: stage runs: runs/seed1 ran, runs/seed2 ran"
    for seed in ("seed1", "seed2"):
        same_run(tmp_path / "oracle" / "runs" / seed, tmp_path / "out" / "runs" / seed)
        assert yaml.safe_load((tmp_path / "out" / "runs" / seed / "recipe.yaml").read_text())["budget"] == {
            "generations": 12, "evaluations": None}
    # a smaller budget runs again from generation 0 (as any other change), saying why
    log = run(["budget.generations=5"], "out")
    assert log[0] == ("grow: stage runs: runs/seed1 ran (not extended: its budget was lowered from 12 to 5 "
                      "generations), runs/seed2 ran (not extended: its budget was lowered from 12 to 5 generations)")
    same_run(tmp_path / "out" / "runs" / "seed1", start_run(
        _recipe(tmp_path, QUICK, ["budget.generations=5", "seed=1", "name=runs-1"]), tmp_path / "five",
        progress=False).path)
    # a change besides the budget: run again, as before
    assert run(["budget.generations=8", "variation=[{type: gaussian, sigma: 0.2}]"], "out")[0] == \
        "grow: stage runs: runs/seed1 ran, runs/seed2 ran"


def test_a_pipeline_runs_again_a_stage_whose_last_batch_was_cut_to_its_old_budget(tmp_path):
    from qdframe.runs.pipeline import run_pipeline

    (tmp_path / "r.yaml").write_text(QUICK.replace("budget: {generations: 7}", "budget: {evaluations: 100}"))
    p = tmp_path / "p.yaml"
    p.write_text("name: cut\nstages:\n  - {name: a, recipe: r.yaml}\n")
    log = []
    run_pipeline(p, tmp_path / "out", progress=False, log=log.append)
    run_pipeline(p, tmp_path / "out", progress=False, overrides=["budget.evaluations=180"], log=log.append)
    assert log == ["cut: stage a: a ran",
                   "cut: stage a: a ran (not extended: its last batch was cut to 4 genomes to end at its old budget)"]
    oracle = start_run(_recipe(tmp_path, QUICK, ["budget.generations=null", "budget.evaluations=180", "name=a"]),
                       tmp_path / "oracle", progress=False)
    same_run(oracle.path, tmp_path / "out" / "a")
