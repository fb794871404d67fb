"""One writer per folder: of two commands started at the same instant into one folder (two runs,
two resumes, a run and a pipeline), exactly one goes on and the other is refused in one line
naming the folder and the process that holds it; a lock left by a killed process is taken over."""

import json
import multiprocessing as mp
import os
import signal
import socket
from pathlib import Path

import pytest

from qdframe.errors import UserError
from qdframe.storage.lock import FolderLock, lock_path
from processes import reap  # tests/support

REPO = Path(__file__).resolve().parents[1]
QUICK = str(REPO / "recipes" / "quick-sphere.yaml")
FORK = mp.get_context("fork")  # children start in milliseconds, so both meet at the barrier at once


def _released(barrier, args, results, i):
    """A child: wait for the other, then run `qdframe ARGS`; (i, exit code, stderr) into results."""
    import contextlib
    import io

    from qdframe.cli import main

    err = io.StringIO()
    barrier.wait()
    with contextlib.redirect_stderr(err):
        rc = main(args)
    results.put((i, rc, err.getvalue()))


def at_once(*commands):
    """Run each command (argument lists) in its own process, released at the same instant."""
    # a queue, not a Manager: a manager's process can outlive its shutdown() on a busy machine, and
    # a child left behind is reaped by whoever waits for any child (mutmut's runner does)
    results = FORK.Queue()
    barrier = FORK.Barrier(len(commands))
    procs = [FORK.Process(target=_released, args=(barrier, args, results, i)) for i, args in enumerate(commands)]
    try:
        for p in procs:
            p.start()
        got = dict((i, (rc, err)) for i, rc, err in (results.get(timeout=120) for _ in procs))
    finally:
        reap(procs)
    assert [p.exitcode for p in procs] == [0] * len(procs)
    return [got[i] for i in range(len(commands))]


def generations(run: Path) -> list[int]:
    lines = (run / "metrics.csv").read_text().splitlines()
    column = lines[0].split(",").index("generation")
    return [int(line.split(",")[column]) for line in lines[1:]]


def test_of_two_runs_into_one_new_folder_exactly_one_goes_on(tmp_path):
    for i in range(8):
        out = tmp_path / f"run{i}"
        args = ["run", QUICK, "--set", "budget.generations=30", "--out", str(out), "--quiet"]
        results = at_once(args, args)
        codes = sorted(rc for rc, _ in results)
        assert codes == [0, 2], results
        refusal = next(err for rc, err in results if rc == 2).strip()
        # the loser finds the folder locked, or (if it came late) finished
        assert refusal.startswith(f"qdframe: error: {out}: ") and "\n" not in refusal
        assert "in use by process" in refusal or "exists and holds a qdframe run" in refusal, refusal
        assert generations(out) == list(range(31))  # every generation once
        assert json.loads((out / "run.json").read_text())["status"] == "complete"
        assert not lock_path(out).exists()


def test_of_two_resumes_of_one_run_exactly_one_goes_on(tmp_path):
    from qdframe.cli import main
    from qdframe.runs.run import Runner

    for i in range(5):
        out = tmp_path / f"run{i}"
        original = Runner.metrics_row

        def stop_at_12(self, *args):  # an interrupted run, checkpointed at generation 10
            if self.algo.generation > 12:
                raise KeyboardInterrupt
            return original(self, *args)

        Runner.metrics_row = stop_at_12
        try:
            assert main(["run", QUICK, "--set", "budget.generations=40", "--set", "checkpoint.min_seconds=0",
                         "--out", str(out), "--quiet"]) == 130
        finally:
            Runner.metrics_row = original
        results = at_once(["resume", str(out), "--quiet"], ["resume", str(out), "--quiet"])
        assert sorted(rc for rc, _ in results) == [0, 2], results
        refusal = next(err for rc, err in results if rc == 2)
        assert "in use by process" in refusal or "already complete" in refusal, refusal
        assert generations(out) == list(range(41))


def test_a_held_lock_names_its_process_and_a_dead_holders_lock_is_taken_over(tmp_path):
    folder = tmp_path / "f"
    ready, done = FORK.Event(), FORK.Event()

    def hold():
        with FolderLock(folder):
            ready.set()
            done.wait(30)

    holder = FORK.Process(target=hold)
    holder.start()
    try:
        assert ready.wait(30)
        with pytest.raises(UserError) as err:
            FolderLock(folder).acquire()
        assert str(err.value).startswith(f"{folder}: in use by process {holder.pid} on {socket.gethostname()} (")
    finally:
        done.set()
        reap([holder], 30)
    assert not lock_path(folder).exists()  # let go cleanly: the file is gone

    def killed():
        FolderLock(folder).acquire()
        os.kill(os.getpid(), signal.SIGKILL)

    victim = FORK.Process(target=killed)
    victim.start()
    reap([victim], 30)
    assert victim.exitcode == -signal.SIGKILL and lock_path(folder).exists()
    said = []
    with FolderLock(folder, log=said.append):
        assert json.loads(lock_path(folder).read_text())["pid"] == os.getpid()
    assert len(said) == 1 and said[0].startswith(
        f"qdframe: {folder}: taking over the lock left by process {victim.pid} on {socket.gethostname()} (")
    assert said[0].endswith(", which has ended")


def test_a_running_pipeline_holds_its_folder_and_its_stages(tmp_path):
    """While a pipeline runs a stage, a second run of the pipeline and a resume of the stage's run
    folder are refused, naming the pipeline's process."""
    import time

    from qdframe.runs.pipeline import run_pipeline
    from qdframe.runs.run import resume_run

    pipe = tmp_path / "pipe.yaml"
    (tmp_path / "r.yaml").write_text(Path(QUICK).read_text())
    pipe.write_text("name: p\nstages:\n  - {name: s, recipe: r.yaml, set: ['budget.generations=10000000']}\n")
    out = tmp_path / "out"
    child = FORK.Process(target=run_pipeline, args=(pipe, out), kwargs={"progress": False, "log": lambda line: None})
    child.start()
    try:
        deadline = time.monotonic() + 60
        while not (out / "s" / "metrics.csv").exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        with pytest.raises(UserError, match=rf"^{out}: in use by process {child.pid} "):
            run_pipeline(pipe, out, progress=False, log=lambda line: None)
        with pytest.raises(UserError, match=rf"^{out / 's'}: in use by process {child.pid} "):
            resume_run(out / "s", progress=False)
    finally:
        child.kill()
        child.join(30)
