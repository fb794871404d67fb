"""Every class of bad input gets one line naming what and where, exit code 2, no traceback, and
nothing written (issue classes: files that are not text, non-finite numbers, --set past a list's
end or through a scalar, shapes of the wrong length, inputs that are not complete runs, infinite
results, a component's type replaced by --set)."""

import gzip
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from inprocess import cli  # tests/support

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"
ARM = REPO / "recipes" / "ns-arm.yaml"


def qdframe(*args, cwd=None) -> subprocess.CompletedProcess:
    """``qdframe ARGS`` in this process (tests/support/inprocess.py); the tests of unwritable
    folders below start a real process, to drop its capabilities."""
    return cli(*args, cwd=cwd)


def error_line(r) -> str:
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(lines) == 1, r.stderr
    assert lines[0].startswith("qdframe: error: ")
    return lines[0][len("qdframe: error: "):]


@pytest.mark.parametrize("make", ["gzip", "npz", "empty", "folder"])
def test_a_recipe_file_that_is_not_yaml_text(tmp_path, make):
    path = tmp_path / f"recipe.{make}"
    if make == "gzip":
        path.write_bytes(gzip.compress(QUICK.read_bytes()))
    elif make == "npz":
        np.savez(path, a=np.arange(1000.0))
        path = path.with_suffix(".npz.npz") if not path.exists() else path
    elif make == "empty":
        path.write_text("")
    else:
        path.mkdir()
    expected = {"gzip": "not a text file", "npz": "not a text file", "empty": "the file is empty",
                "folder": "cannot read"}[make]
    for command in ("validate", "run"):
        line = error_line(qdframe(command, path, cwd=tmp_path))
        assert line.startswith(f"{path}: ") and expected in line, line
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize("value, shown", [(".nan", "nan"), (".inf", "inf"), ("-.inf", "-inf")])
def test_non_finite_numbers_are_refused_wherever_they_are(tmp_path, value, shown):
    recipe = tmp_path / "r.yaml"
    recipe.write_text(QUICK.read_text() + f"\noutputs: {{qd_offset: {value}}}\n")
    assert error_line(qdframe("validate", recipe)) == \
        f"{recipe}: outputs.qd_offset: expected a finite number, got {shown}"
    line = error_line(qdframe("validate", QUICK, "--set", f"container.bounds=[[-1, 1], [0, {value}]]"))
    assert line.endswith(f"container.bounds[1][1]: expected a finite number, got {shown}")
    line = error_line(qdframe("run", QUICK, "--set", f"task.shift={value}", "--out", tmp_path / "o"))
    assert "task.shift" in line and "finite" in line and not (tmp_path / "o").exists()


def test_set_through_lists_and_scalars(tmp_path):
    assert error_line(qdframe("validate", QUICK, "--set", "variation.3.rate=0.1")) == \
        "--set variation.3.rate: variation has 1 entries (indices 0 to 0), not 3"
    assert error_line(qdframe("validate", QUICK, "--set", "variation.-1.rate=0.1")).startswith(
        "--set variation.-1.rate: variation has 1 entries")
    assert error_line(qdframe("validate", QUICK, "--set", "variation.first.rate=0.1")) == \
        "--set variation.first.rate: variation is a list: 'first' must be an index"
    line = error_line(qdframe("validate", QUICK, "--set", "batch_size.x=1"))
    assert line.startswith("--set batch_size.x: batch_size is ") and line.endswith(", not a mapping")


def test_replacing_a_components_type_keeps_only_the_keys_it_takes(tmp_path):
    arm = tmp_path / "arm.yaml"
    arm.write_text((REPO / "recipes" / "map-elites-arm.yaml").read_text().replace(
        "executor: {type: process}", "executor: {type: process, workers: 2, chunk_size: 8}"))
    assert "workers: 2" in arm.read_text()
    r = qdframe("validate", arm, "--set", "executor.type=serial")
    assert r.returncode == 0 and r.stdout.strip() == f"{arm}: ok", r.stderr
    from qdframe.recipes.recipe import load_recipe

    recipe = load_recipe(arm, ["executor.type=serial"])
    assert recipe["executor"]["type"] == "serial" and recipe["executor"]["chunk_size"] == 8
    # the keys the new type takes are kept, and later --set entries apply to the new type
    recipe = load_recipe(QUICK, ["container.type=cvt", "container.cells=50"])
    assert recipe["container"]["type"] == "cvt" and recipe["container"]["cells"] == 50
    assert "shape" not in recipe["container"]
    line = error_line(qdframe("validate", QUICK, "--set", "executor.type=seriall"))
    assert "unknown executor 'seriall'" in line and "did you mean 'serial'" in line


def test_shapes_of_the_wrong_length_name_shape_and_the_task(tmp_path):
    line = error_line(qdframe("validate", QUICK, "--set", "container.shape=[5, 5, 5]"))
    assert "container (grid)" in line and "shape has 3 entries" in line and "bounds must" not in line
    assert "task sphere, descriptor dimension 2" in line
    line = error_line(qdframe("validate", ARM, "--set", "container.coverage_shape=[5, 5, 5]"))
    assert "archive: coverage_shape has 3 entries" in line and "task arm, descriptor dimension 2" in line
    line = error_line(qdframe("validate", QUICK, "--set", "container.shape=[2, 2, 2]",
                              "--set", "container.bounds=[[0, 1], [0, 1], [0, 1]]"))
    assert "container (grid): is 3-dimensional but task sphere has 2-dimensional descriptors" in line


def test_an_input_run_without_its_final_container(tmp_path):
    assert qdframe("run", QUICK, "--out", tmp_path / "a", "--quiet").returncode == 0
    (tmp_path / "a" / "container.npz").unlink()
    line = error_line(qdframe("run", QUICK, "--set", f"init_from={tmp_path / 'a'}", "--out", tmp_path / "b"))
    assert "says it is complete but its final container" in line and "resume" not in line
    assert not (tmp_path / "b").exists()
    assert error_line(qdframe("resume", tmp_path / "a")) == (
        f"{tmp_path / 'a'}: run is already complete, and its final state (container.npz + .json) is missing, "
        f"so it cannot be extended: start it again (--overwrite)")


def test_infinite_results_are_failures_and_counted(tmp_path):
    from qdframe.storage.results import load_archive, read_metrics

    recipe = tmp_path / "r.yaml"
    recipe.write_text("seed: 1\nplugins: [qdtest_tasks]\ntask: {type: faulty, infinite: 2}\n"
                      "container: {type: grid, shape: [5, 5]}\nselector: {type: uniform}\n"
                      "variation: [{type: gaussian, sigma: 0.1}]\nbatch_size: 10\n"
                      "budget: {generations: 3}\nexecutor: {type: serial, retries: 0}\n")
    assert qdframe("run", recipe, "--out", tmp_path / "o", "--quiet").returncode == 0
    rows = read_metrics(tmp_path / "o")
    assert [r["failed"] for r in rows] == [2, 2, 2, 2]
    assert json.loads((tmp_path / "o" / "run.json").read_text())["failed"] == 8
    assert np.isfinite(load_archive(tmp_path / "o")["fitness"]).all()


def test_the_qd_score_offset_is_the_tasks_lowest_fitness_and_is_checked(tmp_path):
    """The arm's fitness is -variance of angles in [-pi, pi], so at least -pi^2: with the
    default offset the QD score of MAP-Elites never falls; an offset above that is refused."""
    from qdframe.storage.results import read_metrics

    arm = REPO / "recipes" / "map-elites-arm.yaml"
    r = qdframe("run", arm, "--set", "budget.generations=15", "--set", "executor.type=serial",
                "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 0, r.stderr
    rows = read_metrics(tmp_path / "o")
    qd = np.array([row["qd_score"] for row in rows])
    assert np.all(np.diff(qd) >= 0) and qd[-1] > qd[0] > 0
    from qdframe.storage.results import load_archive

    fitness = load_archive(tmp_path / "o")["fitness"]
    assert qd[-1] == pytest.approx(np.sum(fitness + np.pi ** 2))  # the offset is -pi^2
    line = error_line(qdframe("validate", arm, "--set", "outputs.qd_offset=0"))
    assert line.startswith(f"{arm}: outputs.qd_offset: 0.0 is above task arm's lowest fitness -9.8696")
    recipe = tmp_path / "r.yaml"  # a task that declares no lowest fitness needs the offset set
    recipe.write_text("plugins: [qdtest_tasks]\ntask: {type: unbounded}\ncontainer: {type: grid, shape: [4, 4]}\n"
                      "selector: {type: uniform}\nbatch_size: 4\nbudget: {generations: 1}\n")
    line = error_line(qdframe("run", recipe, "--out", tmp_path / "u", "--quiet"))
    assert "outputs.qd_offset: task unbounded declares no lowest fitness" in line
    assert not (tmp_path / "u").exists()
    r = qdframe("run", recipe, "--set", "outputs.qd_offset=-2", "--out", tmp_path / "u", "--quiet")
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("override, message", [
    ("seed=-1", "seed: must be >= 0, got -1"),
    ("checkpoint.every=-1", "checkpoint.every: must be >= 0, got -1"),
    ("checkpoint.keep=0", "checkpoint.keep: must be >= 1, got 0"),
    ("checkpoint.min_seconds=-1", "checkpoint.min_seconds: must be >= 0, got -1.0"),
    ("outputs.progress_every=-5", "outputs.progress_every: must be >= 0, got -5.0"),
    ("name=../elsewhere", "name: '../elsewhere' cannot name a folder"),
    ("name=a/b", "name: 'a/b' cannot name a folder"),
    ("container.shape=[100000, 100000]", "container (grid): too large to hold in this machine's memory"),
])
def test_values_out_of_range_name_their_key(tmp_path, override, message):
    line = error_line(qdframe("run", QUICK, "--set", override, cwd=tmp_path))
    assert line == f"{QUICK}: {message}" or line.startswith(f"{QUICK}: {message}"), line
    assert not (tmp_path / "runs").exists() and not (tmp_path.parent / "elsewhere").exists()


def test_a_damaged_run_folder_is_one_line(tmp_path):
    assert qdframe("run", QUICK, "--out", tmp_path / "r", "--quiet").returncode == 0
    (tmp_path / "r" / "recipe.yaml").write_text("task: [\n")
    for command in ("status", "report", "resume"):
        line = error_line(qdframe(command, tmp_path / "r"))
        assert "recipe.yaml: corrupt, not valid YAML at line 2" in line or "already complete" in line, line
    (tmp_path / "r" / "run.json").write_text("{")
    assert "run.json: unreadable or corrupt" in error_line(qdframe("status", tmp_path / "r"))
    assert error_line(qdframe("status", QUICK)) == f"{QUICK}: not a folder"


def test_a_first_batch_with_no_usable_result_stops_the_run_and_keeps_nothing(tmp_path):
    """A task whose settings cannot give a result (every walk falls over, say) stops after its first
    batch with one line saying how many and the commonest reason, rather than running its budget
    to an empty archive; the new folder is not kept, so the same command can be tried again."""
    recipe = tmp_path / "r.yaml"
    recipe.write_text("plugins: [qdtest_tasks]\ntask: {type: fragile, stands_below: -2}\n"
                      "container: {type: grid, shape: [4, 4]}\nselector: {type: uniform}\n"
                      "variation: [{type: gaussian, sigma: 0.1}]\nbatch_size: 10\nbudget: {generations: 50}\n")
    line = error_line(qdframe("run", recipe, "--out", tmp_path / "o", "--quiet", "--set", "init_size=40"))
    # flipped is true for all 40, slipped for those with x1 > 0: the commonest reason is flipped
    assert line == (f"{tmp_path / 'o'}: none of the 40 individuals of the first batch gave a usable result "
                    f"(the commonest reason: flipped, 40 of 40); the task's settings (fragile) cannot give "
                    f"one, so the run stops here and keeps nothing"), line
    assert not (tmp_path / "o").exists()
    r = qdframe("run", recipe, "--out", tmp_path / "o", "--quiet", "--set", "task.stands_below=0.5")
    assert r.returncode == 0, r.stderr  # some stand: the run goes on, the fallen ones counted invalid
    from qdframe.storage.results import read_metrics

    assert read_metrics(tmp_path / "o")[0]["invalid"] > 0
    line = error_line(qdframe("run", recipe, "--out", tmp_path / "f", "--quiet", "--set", "task.type=faulty",
                              "--set", "task.infinite=10", "--set", "executor={type: serial, retries: 0}"))
    assert "none of the 10 individuals of the first batch gave a usable result (10 failed, the commonest " \
           "error: " in line and not (tmp_path / "f").exists()


def test_numbers_with_an_exponent_and_no_dot_are_numbers(tmp_path):
    """YAML 1.1 reads 1e-3 as a string; users write numbers that way, in files and in --set."""
    recipe = tmp_path / "r.yaml"
    recipe.write_text(QUICK.read_text().replace("sigma: 0.05", "sigma: 5e-2"))
    assert qdframe("validate", recipe).returncode == 0
    from qdframe.recipes.recipe import load_recipe

    assert load_recipe(recipe)["variation"][0]["sigma"] == 0.05
    assert load_recipe(QUICK, ["variation.0.sigma=1E-3", "outputs.qd_offset=-1e+2"])["variation"][0]["sigma"] == 0.001
    assert load_recipe(QUICK, ["outputs.qd_offset=-1e+2"])["outputs"]["qd_offset"] == -100.0
    assert error_line(qdframe("validate", QUICK, "--set", "batch_size=1e2")) == \
        f"{QUICK}: batch_size: expected an integer, got 100.0"  # a number now, if not a whole one


def test_an_unwritable_destination_is_one_line_before_any_work(tmp_path):
    """--out in (or at) a folder that cannot be written: refused in one line, nothing run. Root may
    write anywhere, so as root the commands run with the file-permission capabilities dropped."""
    import shutil

    drop = []
    if os.geteuid() == 0:
        if shutil.which("capsh") is None:
            pytest.skip("running as root without capsh: permissions cannot be made to bind")
        drop = ["capsh", "--drop=cap_dac_override,cap_dac_read_search,cap_fowner", "--", "-c", 'exec "$@"', "sh"]
    locked = tmp_path / "locked"
    locked.mkdir()
    os.chmod(locked, 0o555)
    try:
        for out in (locked / "new", locked):
            r = subprocess.run(drop + [sys.executable, "-m", "qdframe.cli", "run", str(QUICK), "--quiet", "--out",
                                       str(out)], capture_output=True, text=True, cwd=tmp_path)
            line = error_line(r)
            assert line.startswith(f"{out}: cannot ") and "choose" in line, line
        run = tmp_path / "run"
        assert qdframe("run", QUICK, "--set", "budget.generations=1", "--out", run, "--quiet").returncode == 0
        r = subprocess.run(drop + [sys.executable, "-m", "qdframe.cli", "compare", str(run), "--out",
                                   str(locked / "cmp")], capture_output=True, text=True, cwd=tmp_path)
        assert error_line(r).startswith(f"{locked / 'cmp'}: cannot "), r.stderr
        assert list(locked.iterdir()) == []
    finally:
        os.chmod(locked, 0o755)


@pytest.mark.parametrize("recipe, override, message", [
    (ARM, "scores.novelty.k=0", "novelty: k must be >= 1, got 0"),
    (REPO / "recipes" / "nslc-arm.yaml", "scores.local_competition.k=0", "local_competition: k must be >= 1, got 0"),
    (ARM, "population.k=0", "population: k must be >= 1, got 0"),
    (ARM, "container.adapt_high=-1", "archive: adapt_high must be >= 0, got -1"),
    (ARM, "container.adapt_stall=0", "archive: adapt_stall must be >= 1, got 0"),
    (QUICK, "variation=[{type: iso_line, iso_sigma: -0.1}]", "iso_line: iso_sigma must be >= 0, got -0.1"),
    (QUICK, "variation=[{type: iso_line, line_sigma: -1}]", "iso_line: line_sigma must be >= 0, got -1"),
    (QUICK, "task.bound=0", "bound must be > 0, got 0"),
])
def test_parameters_that_would_fail_later_are_refused_at_validate(tmp_path, recipe, override, message):
    line = error_line(qdframe("validate", recipe, "--set", override))
    assert line.startswith(f"{recipe}: ") and message in line, line
