import json

import pytest

from qdframe.errors import RecipeError
from qdframe.runs.pipeline import load_pipeline, run_pipeline, validate_pipeline
from qdframe.storage.results import RunDir

FIRST = """
plugins: [qdtest_tasks]
seed: 1
task: {type: slow_sphere, sleep: 0.0}
container: {type: grid, shape: [6, 6]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 10
budget: {generations: 4}
checkpoint: {every: 2, min_seconds: 0}
"""

SECOND = """
plugins: [qdtest_tasks]
task: {type: cube, sources: "${inputs.firsts}"}
container: {type: archive, threshold: 0.1}
selector: {type: uniform}
batch_size: 10
budget: {generations: 2}
"""

PIPE = """
name: demo
description: a tiny demo
stages:
  - name: first
    recipe: first.yaml
    foreach: {seed: [1, 2]}
  - name: second
    recipe: second.yaml
    inputs: {firsts: first}
"""


@pytest.fixture
def pipe(tmp_path):
    (tmp_path / "first.yaml").write_text(FIRST)
    (tmp_path / "second.yaml").write_text(SECOND)
    (tmp_path / "pipe.yaml").write_text(PIPE)
    return tmp_path / "pipe.yaml"


def test_stages_chain_and_are_reused(pipe, tmp_path):
    logs = []
    out = run_pipeline(pipe, tmp_path / "out", progress=False, log=logs.append)
    second = RunDir(out / "second").read_recipe()
    assert second["task"]["sources"] == [str((out / "first" / "seed1").resolve()),
                                         str((out / "first" / "seed2").resolve())]
    assert all(RunDir(out / p).read_status()["status"] == "complete"
               for p in ("first/seed1", "first/seed2", "second"))
    assert logs[0] == "demo: a tiny demo"
    logs.pop(0)
    assert "ran" in logs[0] and "ran" in logs[1]
    logs.clear()
    run_pipeline(pipe, tmp_path / "out", progress=False, log=logs.append)
    logs.pop(0)
    assert logs[0].count("reused") == 2 and "reused" in logs[1]
    # a larger budget extends an early stage's runs, and runs everything downstream of it again
    (tmp_path / "first.yaml").write_text(FIRST.replace("generations: 4", "generations: 5"))
    logs.clear()
    run_pipeline(pipe, tmp_path / "out", progress=False, log=logs.append)
    logs.pop(0)
    assert logs == ["demo: stage first: first/seed1 extended from generation 4 to 5, first/seed2 extended "
                    "from generation 4 to 5", "demo: stage second: second ran"]
    # any other change to an early stage reruns it and everything downstream of it
    (tmp_path / "first.yaml").write_text(FIRST.replace("generations: 4", "generations: 5").replace(
        "sigma: 0.1", "sigma: 0.2"))
    logs.clear()
    run_pipeline(pipe, tmp_path / "out", progress=False, log=logs.append)
    logs.pop(0)
    assert logs == ["demo: stage first: first/seed1 ran, first/seed2 ran", "demo: stage second: second ran"]


def test_interrupted_stage_is_resumed(pipe, tmp_path):
    out = run_pipeline(pipe, tmp_path / "out", progress=False, log=lambda s: None)
    run = RunDir(out / "first" / "seed2")
    status = json.loads(run.status.read_text())
    status["status"] = "running"
    run.status.write_text(json.dumps(status))
    (run.path / "container.npz").unlink()
    logs = []
    run_pipeline(pipe, tmp_path / "out", progress=False, log=logs.append)
    assert "seed1 reused" in logs[1] and "seed2 resumed" in logs[1]
    assert "reused" in logs[2]  # the resumed run ends bit-identical, so its output is unchanged


def test_validate_and_bad_pipelines(pipe, tmp_path):
    assert validate_pipeline(pipe) == ["first: ok", "second: ok"]
    bad = tmp_path / "bad.yaml"
    for text, message in [
        (PIPE.replace("firsts: first", "firsts: later"), "is not an earlier stage"),
        (PIPE.replace("recipe: second.yaml", "recipe: nope.yaml"), "does not exist"),
        (PIPE.replace("foreach", "forech"), "unknown key 'forech'"),
        (PIPE.replace("{seed: [1, 2]}", "{seed: [1, 2], name: [a]}"), "one length"),
        ("stages: []\n", "non-empty list"),
    ]:
        bad.write_text(text)
        with pytest.raises(RecipeError, match=message):
            load_pipeline(bad)


def test_plugin_stage_reruns_when_a_file_it_names_changes(tmp_path, monkeypatch):
    from qdframe.plugins import load_registry

    class Copy:
        """Copies a file into the stage folder."""

        def __init__(self, *, path: str):
            self.path = path

        def digest_files(self):
            return [tmp_path / self.path]

        def run(self, inputs, out, progress):
            (out / "copy.txt").write_text((tmp_path / self.path).read_text())

    registry = load_registry()
    monkeypatch.setitem(registry._entries["stage"], "copy", type(
        "E", (), {"obj": Copy, "source": "test"}))
    (tmp_path / "note.txt").write_text("one")
    (tmp_path / "p.yaml").write_text("stages:\n  - {name: c, stage: copy, params: {path: note.txt}}\n")
    logs = []
    run_pipeline(tmp_path / "p.yaml", tmp_path / "out", progress=False, log=logs.append)
    run_pipeline(tmp_path / "p.yaml", tmp_path / "out", progress=False, log=logs.append)
    (tmp_path / "note.txt").write_text("two")
    run_pipeline(tmp_path / "p.yaml", tmp_path / "out", progress=False, log=logs.append)
    assert ["ran" in logs[0], "reused" in logs[1], "ran" in logs[2]] == [True, True, True]
    assert (tmp_path / "out" / "c" / "copy.txt").read_text() == "two"


def test_plugin_stage_is_reused_when_its_pipeline_moves_with_its_files(tmp_path, monkeypatch):
    import shutil
    from pathlib import Path

    from qdframe.plugins import load_registry

    class Copy:
        """Copies a file, relative to the pipeline file's folder, into the stage folder."""

        context_params = ("base_dir",)

        def __init__(self, *, path: str, base_dir: Path):
            self.file = Path(base_dir) / path

        def digest_files(self):
            return [self.file]

        def run(self, inputs, out, progress):
            (out / "copy.txt").write_text(self.file.read_text())

    registry = load_registry()
    monkeypatch.setitem(registry._entries["stage"], "copy", type("E", (), {"obj": Copy, "source": "test"}))
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "note.txt").write_text("one")
    (tmp_path / "a" / "p.yaml").write_text("stages:\n  - {name: c, stage: copy, params: {path: note.txt}}\n")
    logs = []
    run_pipeline(tmp_path / "a" / "p.yaml", tmp_path / "a" / "out", progress=False, log=logs.append)
    shutil.move(tmp_path / "a", tmp_path / "b")  # a clone elsewhere, its outputs with it
    run_pipeline(tmp_path / "b" / "p.yaml", tmp_path / "b" / "out", progress=False, log=logs.append)
    assert "ran" in logs[0] and "reused" in logs[1]


def test_overrides_apply_to_every_recipe_stage(pipe, tmp_path):
    out = tmp_path / "out"
    run_pipeline(pipe, out, progress=False, log=lambda s: None)
    before = (out / "second" / "container.npz").read_bytes()
    logs = []  # the executor is not part of a stage's hash: the stages are reused
    run_pipeline(pipe, out, overrides=["executor={type: process, workers: 2}"], progress=False,
                 log=logs.append)
    assert logs[1].count("reused") == 2 and "reused" in logs[2]
    logs.clear()  # a budget is: every recipe stage runs again with it
    run_pipeline(pipe, out, overrides=["budget.generations=3"], progress=False, log=logs.append)
    assert logs[1].count("ran") == 2 and "ran" in logs[2]
    assert {RunDir(out / p).read_recipe()["budget"]["generations"] for p in
            ("first/seed1", "first/seed2", "second")} == {3}
    assert (out / "second" / "container.npz").read_bytes() != before
    assert validate_pipeline(pipe, ["executor={type: serial}"]) == ["first: ok", "second: ok"]
    with pytest.raises(RecipeError, match=r"--set budget.generations: .*KEY.PATH=VALUE"):
        run_pipeline(pipe, out, overrides=["budget.generations"], progress=False, log=lambda s: None)


def test_a_bad_stage_setting_names_the_pipeline_the_stage_and_where_the_value_is(pipe, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(PIPE.replace("foreach: {seed: [1, 2]}", "foreach: {seed: [1, 2]}\n    set: [batch_size=0]"))
    expected = (f"{bad}: stage first: {tmp_path / 'first.yaml'} (a value of the stage's set: or foreach, "
                "or of --set): batch_size: must be")
    for call in (lambda: validate_pipeline(bad), lambda: run_pipeline(bad, tmp_path / "out", progress=False,
                                                                      log=lambda s: None)):
        with pytest.raises(RecipeError) as info:
            call()
        assert str(info.value).startswith(expected), str(info.value)
    assert not (tmp_path / "out").exists()  # refused before anything was written
    bad.write_text(PIPE.replace("foreach: {seed: [1, 2]}", "foreach: {seed: [1, 2]}\n    set: [batch_size]"))
    with pytest.raises(RecipeError, match=rf"^{bad}: stage first: set: batch_size: .*KEY.PATH=VALUE"):
        validate_pipeline(bad)
    (tmp_path / "first.yaml").write_text(FIRST.replace("batch_size: 10", "batch_size: 0"))  # the file's own value
    with pytest.raises(RecipeError) as info:
        validate_pipeline(pipe)
    assert str(info.value).startswith(f"{pipe}: stage first: {tmp_path / 'first.yaml'}: batch_size: ")


def test_until_stops_after_the_named_stage_and_the_next_run_goes_on(pipe, tmp_path):
    import subprocess
    import sys

    logs = []
    out = run_pipeline(pipe, tmp_path / "out", progress=False, until="first", log=logs.append)
    assert sorted(p.name for p in out.iterdir()) == ["first", "pipeline.json"]  # second not begun
    assert [s["name"] for s in json.loads((out / "pipeline.json").read_text())["stages"]] == ["first", "second"]
    logs.clear()
    run_pipeline(pipe, tmp_path / "out", progress=False, log=logs.append)
    assert logs[1].count("reused") == 2 and "ran" in logs[2]
    with pytest.raises(RecipeError, match="--until third: no such stage \\(the stages: first, second\\)"):
        run_pipeline(pipe, tmp_path / "other", progress=False, until="third", log=lambda s: None)
    assert not (tmp_path / "other").exists()
    for args, message in (([str(pipe), "--until", "third"], "no such stage"),
                          ([str(tmp_path / "first.yaml"), "--until", "first"], "--until names a pipeline's stage")):
        r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", *args, "--out", str(tmp_path / "x")],
                           capture_output=True, text=True)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
        assert not (tmp_path / "x").exists()


def test_ctrl_c_in_a_pipeline_says_to_run_it_again(pipe, tmp_path, monkeypatch, capsys):
    """Interrupted in its second stage, a pipeline keeps its finished stages, and the message
    says to run the same command again (not `qdframe resume`, which takes one run); run again,
    it reuses the first stage."""
    from qdframe.cli import main
    from qdframe.runs.run import Runner

    original = Runner.metrics_row

    def stop_in_second(self, *args):
        if "second" in str(self.run.path):
            raise KeyboardInterrupt
        return original(self, *args)

    monkeypatch.setattr(Runner, "metrics_row", stop_in_second)
    args = ["run", str(pipe), "--out", str(tmp_path / "out"), "--quiet"]
    assert main(args) == 130
    err = capsys.readouterr().err
    assert err.startswith("qdframe: interrupted; the same command continues it") and "qdframe resume" not in err
    monkeypatch.setattr(Runner, "metrics_row", original)
    assert main(args) == 0
    assert "first: first/seed1 reused, first/seed2 reused" in capsys.readouterr().out


@pytest.mark.parametrize("stages, message", [
    ("  - {name: a, recipe: first.yaml, foreach: {seed: 3}}\n",
     "stages[0].foreach.seed: expected a list of any value, got 3"),
    ("  - {name: a, recipe: first.yaml}\n  - {name: b, stage: compare, inputs: {x: a, y: a}}\n",
     "b.inputs: x and y both name 'a'; a run counts once over all groups"),
])
def test_pipelines_that_cannot_run_are_refused_before_any_stage(pipe, tmp_path, stages, message):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\nstages:\n" + stages)
    for call in (lambda: validate_pipeline(path), lambda: run_pipeline(path, tmp_path / "o", progress=False)):
        with pytest.raises(RecipeError) as err:
            call()
        assert str(err.value) == f"{path}: {message}"
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("stage, key, message", [
    ("{name: c, stage: compare, inputs: {a: a}, set: [seed=1]}", "set", "a plugin stage does not read it (only a recipe stage does); give its values in params:"),
    ("{name: c, stage: compare, inputs: {a: a}, foreach: {seed: [0, 1]}}", "foreach", "a plugin stage does not read it"),
    ("{name: c, stage: compare, inputs: {a: a}, parallel: 2}", "parallel", "a plugin stage does not read it"),
    ("{name: c, recipe: r.yaml, params: {statistic: mean}}", "params", "a recipe stage does not read it (only a plugin stage does); give its values in set:"),
])
def test_a_key_the_other_kind_of_stage_reads_is_refused_not_ignored(tmp_path, stage, key, message):
    (tmp_path / "r.yaml").write_text("seed: 0\n")
    (tmp_path / "p.yaml").write_text(f"stages:\n  - {{name: a, recipe: r.yaml}}\n  - {stage}\n")
    with pytest.raises(RecipeError) as err:
        load_pipeline(tmp_path / "p.yaml")
    assert str(err.value).startswith(f"{tmp_path / 'p.yaml'}: stages[1].{key}: {message}")
