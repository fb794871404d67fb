"""Output folders: no command damages or silently reuses a folder it did not make, and a failed
attempt leaves nothing in the way of the next (qdframe/storage/outputs.py, and each command using it)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from inprocess import cli  # tests/support

from qdframe.errors import UserError
from qdframe.storage.outputs import MARKER, OutputFolder, folder_kind

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"


def qdframe(*args, cwd=None):
    """``qdframe ARGS`` in this process (tests/support/inprocess.py)."""
    return cli(*args, cwd=cwd)


def process(*args):
    """``qdframe ARGS`` in a process of its own: for a run that crashes or ends its process."""
    return subprocess.run([sys.executable, "-m", "qdframe.cli", *map(str, args)], capture_output=True, text=True)


def one_line_error(r, *parts):
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    for part in parts:
        assert part in lines[0], lines[0]
    return lines[0]


def test_a_new_folder_is_made_and_marked(tmp_path):
    with OutputFolder(tmp_path / "a" / "b", "report") as out:
        assert out.created and (tmp_path / "a" / "b").is_dir()
        assert json.loads((tmp_path / "a" / "b" / MARKER).read_text()) == {"kind": "report", "complete": False}
    assert json.loads((tmp_path / "a" / "b" / MARKER).read_text())["complete"] is True
    assert folder_kind(tmp_path / "a" / "b") == "report"


def test_a_folder_qdframe_did_not_make_is_never_replaced(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("precious")
    for overwrite in (False, True):
        with pytest.raises(UserError, match="is not a qdframe output folder"):
            with OutputFolder(mine, "report", overwrite=overwrite):
                pass
    assert (mine / "thesis.tex").read_text() == "precious" and sorted(os.listdir(mine)) == ["thesis.tex"]
    (tmp_path / "file").write_text("x")
    with pytest.raises(UserError, match="is not a folder"):
        with OutputFolder(tmp_path / "file", "report"):
            pass


def test_another_kind_or_a_finished_output_needs_overwrite(tmp_path):
    with OutputFolder(tmp_path / "o", "compare"):
        (tmp_path / "o" / "table.md").write_text("old")
    for kind in ("compare", "plan"):
        with pytest.raises(UserError, match="use --overwrite to replace it"):
            with OutputFolder(tmp_path / "o", kind):
                pass
    with OutputFolder(tmp_path / "o", "plan", overwrite=True):
        assert not (tmp_path / "o" / "table.md").exists()
    assert folder_kind(tmp_path / "o") == "plan"


def test_a_failing_replacement_leaves_the_old_folder_as_it_was(tmp_path):
    with OutputFolder(tmp_path / "o", "plan"):
        (tmp_path / "o" / "summary.md").write_text("old")
    with pytest.raises(RuntimeError):
        with OutputFolder(tmp_path / "o", "plan", overwrite=True):
            (tmp_path / "o" / "summary.md").write_text("half")
            raise RuntimeError("boom")
    assert (tmp_path / "o" / "summary.md").read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["o"]  # no backup left beside it
    with pytest.raises(RuntimeError):  # once it has produced something, the new one is kept
        with OutputFolder(tmp_path / "o", "plan", overwrite=True) as out:
            (tmp_path / "o" / "summary.md").write_text("new")
            out.produced()
            raise RuntimeError("boom")
    assert (tmp_path / "o" / "summary.md").read_text() == "new" and len(list(tmp_path.iterdir())) == 1


def test_a_failed_attempt_leaves_nothing_and_an_unfinished_one_is_replaced(tmp_path):
    with pytest.raises(RuntimeError):
        with OutputFolder(tmp_path / "o", "plan"):
            (tmp_path / "o" / "plan.yaml").write_text("x")
            raise RuntimeError("boom")
    assert not (tmp_path / "o").exists()
    (tmp_path / "o").mkdir()  # as a killed attempt leaves it: marked, not finished
    (tmp_path / "o" / MARKER).write_text(json.dumps({"kind": "plan", "complete": False}))
    with OutputFolder(tmp_path / "o", "plan") as out:
        assert out.created
    with pytest.raises(UserError):  # finished now
        with OutputFolder(tmp_path / "o", "plan"):
            pass


def test_overwrite_never_removes_an_input_or_the_working_directory(tmp_path, monkeypatch):
    with OutputFolder(tmp_path / "o", "report"):
        (tmp_path / "o" / "run").mkdir()
    with pytest.raises(UserError, match="holds this command's input"):
        with OutputFolder(tmp_path / "o", "report", overwrite=True, inputs=[tmp_path / "o" / "run"]):
            pass
    monkeypatch.chdir(tmp_path / "o")
    with pytest.raises(UserError, match="holds the working directory"):
        with OutputFolder(tmp_path / "o", "report", overwrite=True):
            pass
    assert (tmp_path / "o" / "run").is_dir()


def test_run_into_an_existing_folder_of_another_kind_is_refused(tmp_path):
    assert qdframe("run", QUICK, "--out", tmp_path / "run", "--quiet").returncode == 0
    before = sorted(p.name for p in (tmp_path / "run").iterdir())
    pipe = tmp_path / "pipe.yaml"
    pipe.write_text(f"stages:\n  - {{name: a, recipe: {QUICK}, set: [budget.generations=2]}}\n")
    one_line_error(qdframe("run", pipe, "--out", tmp_path / "run", "--quiet"), str(tmp_path / "run"),
                   "holds a qdframe run", "--overwrite")
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == before
    one_line_error(qdframe("compare", tmp_path / "run", "--out", tmp_path / "run"), "holds a qdframe run")
    one_line_error(qdframe("report", tmp_path / "run", "--out", tmp_path / "run", "--overwrite"),
                   "holds this command's input")
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == before


def test_a_pipeline_continues_only_its_own_output(tmp_path):
    one = tmp_path / "one.yaml"
    one.write_text(f"name: one\nstages:\n  - {{name: a, recipe: {QUICK}, set: [budget.generations=2]}}\n")
    other = tmp_path / "other.yaml"
    other.write_text(f"name: other\nstages:\n  - {{name: a, recipe: {QUICK}, set: [budget.generations=3]}}\n")
    out = tmp_path / "out"
    assert qdframe("run", one, "--out", out, "--quiet").returncode == 0
    again = qdframe("run", one, "--out", out, "--quiet")
    assert again.returncode == 0 and "a reused" in again.stdout + again.stderr
    one_line_error(qdframe("run", other, "--out", out, "--quiet"), "holds a pipeline's output", "--overwrite")
    assert json.loads((out / "pipeline.json").read_text())["name"] == "one"
    assert qdframe("run", other, "--out", out, "--quiet", "--overwrite").returncode == 0
    assert json.loads((out / "pipeline.json").read_text())["name"] == "other"


def test_report_and_compare_refuse_their_own_finished_output(tmp_path):
    assert qdframe("run", QUICK, "--out", tmp_path / "run", "--quiet").returncode == 0
    assert qdframe("report", tmp_path / "run").returncode == 0
    png = (tmp_path / "run" / "report" / "archive.png").read_bytes()
    one_line_error(qdframe("report", tmp_path / "run"), "holds the output of `qdframe report`", "--overwrite")
    assert qdframe("report", tmp_path / "run", "--overwrite").returncode == 0
    assert (tmp_path / "run" / "report" / "archive.png").read_bytes()[:8] == png[:8]
    assert qdframe("compare", tmp_path / "run", "--out", tmp_path / "c").returncode == 0
    one_line_error(qdframe("compare", tmp_path / "run", "--out", tmp_path / "c"), "--overwrite")


FAULTY = ("seed: 1\nplugins: [qdtest_tasks]\ntask: {type: faulty, %s}\n"
          "container: {type: grid, shape: [5, 5]}\nselector: {type: uniform}\n"
          "variation: [{type: gaussian, sigma: 0.1}]\nbatch_size: 10\n"
          "budget: {generations: 5}\ncheckpoint: {every: 1, min_seconds: 0}\n")


@pytest.mark.parametrize("executor", ["serial", "process"])
def test_a_run_failing_at_executor_start_leaves_no_folder(tmp_path, executor):
    recipe = tmp_path / "r.yaml"
    recipe.write_text(FAULTY % "broken_setup: true" + f"executor: {{type: {executor}}}\n")
    r = process("run", recipe, "--out", tmp_path / "out", "--quiet")
    assert r.returncode != 0 and "this task cannot start" in r.stderr
    assert not (tmp_path / "out").exists()
    assert qdframe("run", QUICK, "--out", tmp_path / "out", "--quiet").returncode == 0  # not in the way


def test_a_run_ended_by_its_evaluation_is_resumable_and_says_so(tmp_path):
    from qdframe.storage.results import load_archive

    recipe = tmp_path / "r.yaml"
    recipe.write_text(FAULTY % "exit_on: 3")  # the 4th batch of a process ends it
    assert process("run", recipe, "--out", tmp_path / "out", "--quiet").returncode == 3
    status = process("status", tmp_path / "out")
    assert status.returncode == 0 and "stopped (its process" in status.stdout, status.stdout
    assert f"`qdframe resume {tmp_path / 'out'}` continues it" in status.stdout
    # checkpointed after the 3rd batch: run.json's generation is the last metrics row's
    from qdframe.storage.results import read_metrics

    assert json.loads((tmp_path / "out" / "run.json").read_text())["generation"] == 2
    assert read_metrics(tmp_path / "out")[-1]["generation"] == 2
    assert process("resume", tmp_path / "out", "--quiet").returncode == 0  # 3 batches: 3, 4, 5
    (tmp_path / "whole.yaml").write_text(FAULTY % "exit_on: -1")
    assert qdframe("run", tmp_path / "whole.yaml", "--out", tmp_path / "whole", "--quiet").returncode == 0
    a, b = load_archive(tmp_path / "out"), load_archive(tmp_path / "whole")
    assert all((a[k] == b[k]).all() for k in ("genome", "fitness", "slot"))
