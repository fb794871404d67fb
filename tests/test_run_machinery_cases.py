"""The run machinery against tables of cases written out here (issue 32): which output folder a
command may create, reuse or replace and which it must refuse, and what a failure leaves
(qdframe/storage/outputs.py); one writer per folder (qdframe/storage/lock.py); which change to a pipeline's
stage re-runs it (qdframe/runs/pipeline.py); checkpoints, resume and metrics rows (qdframe/runs/run.py);
`qdframe status` lines against run folders made by hand (qdframe/runs/status.py); reading a run
folder (qdframe/storage/results.py).

The oracles are the tables themselves, values worked out by hand in the comments beside them,
and plain re-readings of the files with json, csv and numpy; never the module under test."""

from __future__ import annotations

import csv
import errno
import fcntl
import json
import math
import multiprocessing as mp
import os
import shutil
import socket
import sys
import threading
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pytest
import yaml

from qdframe.storage import checkpoint
from qdframe.storage import lock
from qdframe.storage import outputs
from qdframe.errors import CheckpointError, RecipeError, UserError
from qdframe.storage.lock import FolderLock, lock_path
from qdframe.storage.outputs import MARKER, OutputFolder, folder_kind
from processes import reap  # tests/support

FORK = mp.get_context("fork")


def tree(folder: Path) -> dict:
    """Every file below folder (relative path -> bytes); {} for a missing folder."""
    if not folder.exists():
        return {}
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def siblings(path: Path) -> list[str]:
    """What lies beside path in its parent (a backup, a lock file, the folder itself)."""
    return sorted(p.name for p in path.parent.iterdir())


# ------------------------------------------------------------------------------------------------
# Output folders: (what is at the path, kind asked, overwrite, reuse) -> outcome
# ------------------------------------------------------------------------------------------------

def _json(path: Path, doc) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))


def _at(case: str, root: Path) -> tuple[Path, list[Path]]:
    """Make what a row says is at the path; (the path, the command's inputs)."""
    p = root / "o"
    inputs: list[Path] = []
    if case == "missing":
        pass
    elif case == "empty":
        p.mkdir()
    elif case == "finished run":
        _json(p / "run.json", {"status": "complete", "recipe_hash": "h"})
        (p / "metrics.csv").write_text("generation\n0\n")
    elif case == "unfinished run":
        _json(p / "run.json", {"status": "interrupted", "recipe_hash": "h"})
    elif case == "run with a corrupt run.json":
        p.mkdir()
        (p / "run.json").write_text("{")
    elif case == "finished stage":
        _json(p / "run.json", {"status": "complete", "stage": "compare", "stage_hash": "s"})
    elif case == "unfinished stage":
        _json(p / "run.json", {"status": "failed", "stage": "compare", "stage_hash": "s"})
    elif case == "pipeline output":
        _json(p / "pipeline.json", {"name": "p", "stages": []})
        _json(p / "a" / "run.json", {"status": "complete", "recipe_hash": "h"})
    elif case == "finished plan":
        _json(p / MARKER, {"kind": "plan", "complete": True})
        (p / "summary.md").write_text("old")
    elif case == "unfinished plan":
        _json(p / MARKER, {"kind": "plan", "complete": False})
        (p / "half.md").write_text("half")
    elif case == "plan marked before 'complete' was recorded":
        _json(p / MARKER, {"kind": "plan"})
    elif case == "plan made before markers":
        _json(p / "summary.json", {})
        (p / "plan.yaml").write_text("goal: [1, 0]\n")
    elif case == "report made before markers":
        _json(root / "run" / "run.json", {"status": "complete", "recipe_hash": "h"})
        p = root / "run" / "report"
        p.mkdir()
        (p / "archive.png").write_bytes(b"png")
    elif case == "unreadable marker beside a run.json":
        p.mkdir()
        (p / MARKER).write_text("[not a mapping]")
        _json(p / "run.json", {"status": "complete", "recipe_hash": "h"})
    elif case == "marker without a kind":
        _json(p / MARKER, {"complete": False})
        (p / "x.txt").write_text("x")
    elif case == "foreign folder":
        p.mkdir()
        (p / "thesis.tex").write_text("precious")
    elif case == "file":
        p.write_text("a file")
    elif case in ("working directory", "folder holding the input", "input elsewhere", "input by a link inside"):
        _json(p / MARKER, {"kind": "report", "complete": True})
        (p / "run").mkdir()
        if case == "folder holding the input":
            inputs = [root / "elsewhere", p / "run"]
        elif case == "input elsewhere":
            (root / "elsewhere").mkdir()
            inputs = [root / "elsewhere"]
        elif case == "input by a link inside":
            (root / "link").symlink_to(p / "run")
            inputs = [root / "link"]
    else:
        raise AssertionError(case)
    return p, inputs


HINT = "`qdframe resume o` continues it"


def holds(what: str, hint: bool) -> str:
    return (f"{{p}}: exists and holds {what};{' ' + HINT + ',' if hint else ''} use --overwrite to "
            f"replace it, or choose another output folder")


FOREIGN = ("{p}: exists and is not a qdframe output folder; qdframe replaces only folders it made: "
           "choose another output folder")
NOT_A_FOLDER = "{p}: exists and is not a folder; choose another output folder"
CWD = "{p}: holds the working directory; choose another output folder"
INPUT = "{p}: holds this command's input {input}; choose another output folder"

# (what is at the path, kind asked, overwrite, reuse) -> (outcome, left by a failure before
# produced(), left by a failure after it). Outcomes: created / reused / replaced, or the refusal's
# message (the hint is shown only to a command of the folder's own kind). What is left: nothing
# (no folder), old (the folder as it was, byte for byte), new (only what the command wrote),
# old+new (the old folder with what the command wrote).
FOLDER_CASES = [
    ("missing", "report", False, False, "created", "nothing", "new"),
    ("missing", "run", False, False, "created", "nothing", "new"),
    ("empty", "plan", False, False, "created", "nothing", "new"),
    ("empty", "run", True, False, "created", "nothing", "new"),
    ("finished run", "run", False, False, holds("a qdframe run", True), None, None),
    ("finished run", "run", True, False, "replaced", "old", "new"),
    ("finished run", "run", False, True, "reused", "old+new", "old+new"),
    ("finished run", "report", False, False, holds("a qdframe run", False), None, None),
    ("finished run", "pipeline", False, True, holds("a qdframe run", False), None, None),
    ("unfinished run", "run", False, False, holds("a qdframe run", True), None, None),  # resumed, never replaced
    ("unfinished run", "run", True, False, "replaced", "old", "new"),
    ("run with a corrupt run.json", "run", False, False, holds("a qdframe run", True), None, None),
    ("finished stage", "run", False, False, holds("a pipeline stage's output", False), None, None),
    ("unfinished stage", "stage", False, False, holds("a pipeline stage's output", True), None, None),
    ("unfinished stage", "stage", True, False, "replaced", "old", "new"),
    ("pipeline output", "pipeline", False, True, "reused", "old+new", "old+new"),
    ("pipeline output", "pipeline", False, False, holds("a pipeline's output", True), None, None),
    ("pipeline output", "pipeline", True, False, "replaced", "old", "new"),
    ("pipeline output", "run", False, False, holds("a pipeline's output", False), None, None),
    ("pipeline output", "run", False, True, holds("a pipeline's output", False), None, None),
    ("finished plan", "plan", False, False, holds("the output of `qdframe plan`", True), None, None),
    ("finished plan", "plan", True, False, "replaced", "old", "new"),
    ("finished plan", "report", False, False, holds("the output of `qdframe plan`", False), None, None),
    ("finished plan", "report", True, False, "replaced", "old", "new"),
    ("finished plan", "plan", False, True, "reused", "old+new", "old+new"),
    ("unfinished plan", "plan", False, False, "replaced", "old", "new"),  # a failed attempt's leftovers
    ("unfinished plan", "compare", False, False, holds("the output of `qdframe plan`", False), None, None),
    ("plan marked before 'complete' was recorded", "plan", False, False,
     holds("the output of `qdframe plan`", True), None, None),
    ("plan made before markers", "plan", False, False, holds("the output of `qdframe plan`", True), None, None),
    ("report made before markers", "report", False, False, holds("the output of `qdframe report`", True), None, None),
    ("report made before markers", "report", True, False, "replaced", "old", "new"),
    ("unreadable marker beside a run.json", "report", False, False, holds("a qdframe run", False), None, None),
    ("marker without a kind", "plan", False, False, FOREIGN, None, None),
    ("foreign folder", "report", False, False, FOREIGN, None, None),
    ("foreign folder", "report", True, True, FOREIGN, None, None),
    ("file", "report", True, False, NOT_A_FOLDER, None, None),
    ("working directory", "report", True, False, CWD, None, None),
    ("folder holding the input", "report", True, False, INPUT, None, None),
    ("input by a link inside", "report", True, False, INPUT, None, None),
    ("input elsewhere", "report", True, False, "replaced", "old", "new"),
]


def _claim(p: Path, kind: str, overwrite: bool, reuse: bool, inputs) -> OutputFolder:
    # as the commands claim them: runs and pipelines are known by their own files, no marker
    return OutputFolder(p, kind, overwrite=overwrite, reuse=reuse, inputs=inputs, hint=HINT,
                        marker=kind not in ("run", "pipeline"))


def _new_files(kind: str, complete: bool) -> dict:
    made = {"new.txt": b"new"}
    if kind not in ("run", "pipeline"):
        made[MARKER] = json.dumps({"kind": kind, "complete": complete}).encode()
    return made


@pytest.mark.parametrize("case, kind, overwrite, reuse, outcome, before, after", FOLDER_CASES,
                         ids=[f"{c[0]}-{c[1]}-{'overwrite' if c[2] else ''}{'reuse' if c[3] else ''}"
                              for c in FOLDER_CASES])
def test_output_folder_claims_against_the_table(tmp_path, monkeypatch, case, kind, overwrite, reuse, outcome,
                                                before, after):
    root = tmp_path / "root"
    root.mkdir()
    p, inputs = _at(case, root)
    if case == "working directory":
        monkeypatch.chdir(p / "run")
    old = tree(p) if p.is_dir() else None
    beside = siblings(p)
    if outcome not in ("created", "reused", "replaced"):
        with pytest.raises(UserError) as err:
            with _claim(p, kind, overwrite, reuse, inputs):
                raise AssertionError("the claim should have been refused")
        assert str(err.value) == outcome.format(p=p, input=inputs[-1] if inputs else None)
        assert (tree(p) if p.is_dir() else None) == old and siblings(p) == beside  # untouched, no lock left
        if case == "file":
            assert p.read_text() == "a file"
        return
    backup = p.with_name(f".{p.name}.replaced-{os.getpid()}")
    with _claim(p, kind, overwrite, reuse, inputs) as out:
        assert (out.created, out.reused) == (outcome != "reused", outcome == "reused")
        assert json.loads(lock_path(p).read_text())["pid"] == os.getpid()  # held while the command works
        if outcome == "replaced":  # moved aside, whole, until the command has produced something
            assert tree(backup) == old
            assert tree(p) == ({} if kind in ("run", "pipeline") else {MARKER: _new_files(kind, False)[MARKER]})
        elif outcome == "reused":
            assert tree(p) == old and not backup.exists()
        (p / "new.txt").write_text("new")
    left = tree(p)
    if outcome == "reused":
        assert left == {**old, "new.txt": b"new", **({MARKER: _new_files(kind, True)[MARKER]}
                                                     if kind not in ("run", "pipeline") else {})}
    else:
        assert left == _new_files(kind, True)
    assert siblings(p) == sorted(set(beside) | {p.name})  # no backup, no lock file beside it

    # the same claim again from the same start, failing before and after produced()
    for produced, expected in ((False, before), (True, after)):
        shutil.rmtree(root)
        root.mkdir()
        p, inputs = _at(case, root)
        if case == "working directory":
            monkeypatch.chdir(p / "run")
        old = tree(p) if p.is_dir() else None
        with pytest.raises(RuntimeError, match="boom"):
            with _claim(p, kind, overwrite, reuse, inputs) as out:
                (p / "new.txt").write_text("new")
                if produced:
                    out.produced()
                    assert not backup.exists()  # the replaced folder is gone for good
                raise RuntimeError("boom")
        want = {"nothing": None, "old": old, "new": _new_files(kind, False),
                "old+new": {**(old or {}), "new.txt": b"new"}}[expected]
        assert (tree(p) if p.exists() else None) == want, (produced, expected)
        assert siblings(p) == sorted((set(beside) - {p.name}) | ({p.name} if want is not None else set()))


def test_a_replaced_folder_goes_on_a_clean_exit_and_an_old_backup_in_the_way_is_cleared(tmp_path):
    p = tmp_path / "o"
    _json(p / MARKER, {"kind": "plan", "complete": True})
    stale = tmp_path / f".o.replaced-{os.getpid()}"  # left by an earlier process of the same pid
    (stale / "deep").mkdir(parents=True)
    (stale / "deep" / "x").write_text("x")
    with OutputFolder(p, "plan", overwrite=True):
        assert tree(stale) == {MARKER: json.dumps({"kind": "plan", "complete": True}).encode()}
    assert sorted(os.listdir(tmp_path)) == ["o"]
    assert json.loads((p / MARKER).read_text()) == {"kind": "plan", "complete": True}


def test_an_unwritable_folder_or_one_that_cannot_be_made_is_refused_and_released(tmp_path, monkeypatch):
    """Root may write anywhere, so the permission and the file system's refusal are simulated
    where the module asks them: os.access for write-and-enter, mkdir for making the folder."""
    p = tmp_path / "o"
    p.mkdir()
    real_access = os.access
    monkeypatch.setattr(outputs.os, "access",
                        lambda path, mode: not (mode & os.W_OK) if Path(path) == p else real_access(path, mode))
    with pytest.raises(UserError) as err:
        with OutputFolder(p, "report"):
            pass
    assert str(err.value) == (f"{p}: cannot be written (no permission, or a read-only file system); "
                              f"choose another output folder")
    monkeypatch.setattr(outputs.os, "access",
                        lambda path, mode: not (mode & os.X_OK) if Path(path) == p else real_access(path, mode))
    with pytest.raises(UserError, match="cannot be written"):
        with OutputFolder(p, "report"):
            pass
    monkeypatch.setattr(outputs.os, "access", real_access)
    assert sorted(os.listdir(tmp_path)) == ["o"]  # the lock was let go
    real_mkdir = Path.mkdir

    def read_only(self, *args, **kwargs):
        if self == tmp_path / "new":
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(self))
        return real_mkdir(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", read_only)
    with pytest.raises(UserError) as err:
        with OutputFolder(tmp_path / "new", "report"):
            pass
    assert str(err.value) == f"{tmp_path / 'new'}: cannot be made (Read-only file system); choose another output folder"
    assert sorted(os.listdir(tmp_path)) == ["o"]
    with OutputFolder(p, "report") as out:  # after the refusals the folder can be claimed
        assert out.created


def test_folder_kinds_and_their_names(tmp_path):
    for case, kind in [("finished run", "run"), ("unfinished run", "run"), ("run with a corrupt run.json", "run"),
                       ("finished stage", "stage"), ("pipeline output", "pipeline"), ("finished plan", "plan"),
                       ("plan made before markers", "plan"), ("report made before markers", "report"),
                       ("unreadable marker beside a run.json", "run"), ("foreign folder", None),
                       ("marker without a kind", None), ("missing", None)]:
        root = tmp_path / case.replace(" ", "_").replace("'", "")
        root.mkdir()
        p, _ = _at(case, root)
        assert folder_kind(p) == kind, case
    (tmp_path / "plain").mkdir()
    (tmp_path / "plain" / "summary.json").write_text("{}")  # a summary without its plan.yaml: not a plan
    assert folder_kind(tmp_path / "plain") is None
    (tmp_path / "report").mkdir()  # named report, but not inside a run folder
    assert folder_kind(tmp_path / "report") is None
    _json(tmp_path / "both" / "pipeline.json", {})
    _json(tmp_path / "both" / "run.json", {"stage": "x"})
    assert folder_kind(tmp_path / "both") == "pipeline"  # a pipeline's output may hold stage files
    assert [outputs.describe_kind(k) for k in ("run", "pipeline", "stage", "layer1-study")] == [
        "a qdframe run", "a pipeline's output", "a pipeline stage's output", "the output of `qdframe layer1-study`"]


# ------------------------------------------------------------------------------------------------
# The folder lock
# ------------------------------------------------------------------------------------------------

def _hold(path: Path, record: dict | None) -> int:
    """Lock path as another writer would (its own open file, flock'ed), with record in it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    if record is not None:
        os.write(fd, json.dumps(record).encode())
    return fd


def test_the_lock_file_says_who_holds_it_and_goes_when_let_go(tmp_path):
    folder = tmp_path / "runs" / "r"  # the parent is made for it
    assert lock_path(folder) == tmp_path / "runs" / ".r.qdframe-lock"
    before = datetime.now(timezone.utc).replace(microsecond=0)
    said = []
    with FolderLock(folder, log=said.append) as held:
        doc = json.loads(lock_path(folder).read_text())
        assert set(doc) == {"pid", "host", "command", "since"}
        assert doc["pid"] == os.getpid() and doc["host"] == socket.gethostname()
        assert doc["command"] == " ".join(sys.argv)
        since = datetime.fromisoformat(doc["since"])
        assert since.tzinfo is not None and since.utcoffset().total_seconds() == 0 and since.microsecond == 0
        assert before <= since <= datetime.now(timezone.utc)
        assert not folder.exists()  # the lock does not make the folder
    assert said == [] and not lock_path(folder).exists() and held._fd is None
    held.release()  # a second release is harmless
    monkey = tmp_path / "rel"
    monkey.mkdir()
    cwd = os.getcwd()
    os.chdir(monkey)
    try:  # a relative folder's lock lies beside it, by its absolute path
        assert lock_path("x") == monkey / ".x.qdframe-lock"
        assert lock_path("a/b") == monkey / "a" / ".b.qdframe-lock"
    finally:
        os.chdir(cwd)


def test_a_held_lock_is_refused_naming_its_holder_as_its_record_says(tmp_path):
    folder = tmp_path / "r"
    record = {"pid": 4242, "host": "elsewhere", "command": "qdframe run r.yaml", "since": "2026-01-02T03:04:05+00:00"}
    fd = _hold(lock_path(folder), record)
    try:
        t0 = time.monotonic()
        with pytest.raises(UserError) as err:
            FolderLock(folder).acquire()
        assert time.monotonic() - t0 < lock.HOLDER_WAIT  # a holder that says who it is: refused at once
        assert str(err.value) == (f"{folder}: in use by process 4242 on elsewhere (qdframe run r.yaml, since "
                                  f"2026-01-02T03:04:05+00:00); one command writes a folder at a time: wait "
                                  f"for it to end, or stop it")
        assert json.loads(lock_path(folder).read_text()) == record  # the holder's record untouched
    finally:
        os.close(fd)


@pytest.mark.parametrize("record, said", [
    ({"pid": 7}, "process 7 on ?"),
    ({"pid": 7, "host": "h"}, "process 7 on h"),
    ({"pid": 7, "host": "h", "command": "qdframe plan p.yaml"}, "process 7 on h (qdframe plan p.yaml)"),
    ({"pid": 7, "host": "h", "since": "S"}, "process 7 on h (since S)"),
    ({"pid": 7, "host": "h", "command": "", "since": ""}, "process 7 on h"),
    ({"host": "h"}, "another process"),
    ({}, "another process"),
])
def test_a_holders_record_as_said(record, said):
    assert lock.describe(record) == said


def test_a_holder_that_has_not_written_its_record_yet_is_waited_for(tmp_path, monkeypatch):
    """Locked but empty: looked at again for HOLDER_WAIT seconds; a record written meanwhile is
    named, a holder that lets go meanwhile is followed, and one that never says is 'another process'."""
    monkeypatch.setattr(lock, "HOLDER_WAIT", 0.6)
    folder = tmp_path / "r"
    fd = _hold(lock_path(folder), None)
    try:
        t0 = time.monotonic()
        with pytest.raises(UserError) as err:
            FolderLock(folder).acquire()
        assert 0.6 <= time.monotonic() - t0 < 3.0
        assert str(err.value).startswith(f"{folder}: in use by another process; one command writes")
        timer = threading.Timer(0.15, lambda: os.pwrite(fd, json.dumps({"pid": 99, "host": "h"}).encode(), 0))
        timer.start()
        with pytest.raises(UserError) as err:
            FolderLock(folder).acquire()
        timer.join()
        assert str(err.value).startswith(f"{folder}: in use by process 99 on h; ")
    finally:
        os.close(fd)
    os.unlink(lock_path(folder))
    fd = _hold(lock_path(folder), None)

    def let_go():  # as a holder's release does: the file goes, then the lock
        os.unlink(lock_path(folder))
        os.close(fd)

    threading.Timer(0.15, let_go).start()
    with FolderLock(folder, log=pytest.fail):
        assert json.loads(lock_path(folder).read_text())["pid"] == os.getpid()
    assert not lock_path(folder).exists()


def test_a_lock_left_by_an_ended_process_is_taken_over_and_said_so(tmp_path):
    folder = tmp_path / "r"
    long = {"pid": 31337, "host": "gone", "command": "qdframe run " + "x" * 500, "since": "2026-01-01T00:00:00+00:00"}
    lock_path(folder).write_text(json.dumps(long))  # no flock on it: its process has ended
    said = []
    with FolderLock(folder, log=said.append):
        doc = json.loads(lock_path(folder).read_text())  # the whole file is the new record
        assert doc["pid"] == os.getpid() and doc["command"] == " ".join(sys.argv)
    assert said == [f"qdframe: {folder}: taking over the lock left by process 31337 on gone (qdframe run "
                    f"{'x' * 500}, since 2026-01-01T00:00:00+00:00), which has ended"]
    for leftover in ("", "{half a rec", "{}", json.dumps({"host": "h"})):  # no pid in it: nothing to say
        lock_path(folder).write_text(leftover)
        said.clear()
        with FolderLock(folder, log=said.append):
            assert json.loads(lock_path(folder).read_text())["pid"] == os.getpid()
        assert said == [], leftover


def test_a_lock_file_replaced_under_its_holder_is_not_removed_by_it(tmp_path):
    folder = tmp_path / "r"
    held = FolderLock(folder, log=pytest.fail)
    held.acquire()
    os.unlink(lock_path(folder))
    lock_path(folder).write_text("another writer's")
    held.release()
    assert lock_path(folder).read_text() == "another writer's"


def test_the_lock_cannot_be_taken_where_nothing_can_be_written(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("x")
    with pytest.raises(UserError) as err:
        FolderLock(tmp_path / "file" / "r").acquire()
    assert str(err.value) == f"{tmp_path / 'file' / 'r'}: cannot be made (File exists: {tmp_path / 'file'})"
    real_open = os.open

    def denied(path, *args):
        if Path(path) == lock_path(tmp_path / "r"):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
        return real_open(path, *args)

    monkeypatch.setattr(lock.os, "open", denied)
    with pytest.raises(UserError) as err:
        FolderLock(tmp_path / "r").acquire()
    assert str(err.value) == (f"{tmp_path / 'r'}: cannot write beside it in {tmp_path} (Permission denied); "
                              f"choose a folder you can write to")
    monkeypatch.setattr(lock.os, "open", real_open)

    def no_locks(fd, op):
        raise OSError(errno.ENOLCK, os.strerror(errno.ENOLCK))

    monkeypatch.setattr(lock.fcntl, "flock", no_locks)
    with pytest.raises(UserError) as err:
        FolderLock(tmp_path / "r").acquire()
    assert str(err.value) == f"{tmp_path / 'r'}: cannot lock {lock_path(tmp_path / 'r')} (No locks available)"


def _contend(folder, barrier, results):
    try:
        barrier.wait()
        with FolderLock(folder, log=lambda line: None):
            results.put(("held", os.getpid()))
            time.sleep(0.5)
    except UserError as exc:
        results.put(("refused", str(exc)))


def test_of_two_processes_at_once_one_holds_and_the_other_is_refused_naming_it(tmp_path):
    for attempt in range(3):
        folder = tmp_path / f"r{attempt}"
        results = FORK.Queue()  # not a Manager: its process can outlive shutdown() on a busy machine
        barrier = FORK.Barrier(2)
        procs = [FORK.Process(target=_contend, args=(folder, barrier, results)) for _ in range(2)]
        try:
            for p in procs:
                p.start()
            got = sorted(results.get(timeout=60) for _ in procs)
        finally:
            reap(procs, 60)
        assert [p.exitcode for p in procs] == [0, 0]
        assert [g[0] for g in got] == ["held", "refused"], got
        winner = got[0][1]
        assert got[1][1].startswith(f"{folder}: in use by process {winner} on {socket.gethostname()} ("), got
        assert not lock_path(folder).exists()


# ------------------------------------------------------------------------------------------------
# Pipeline stages: which change re-runs which stage
# ------------------------------------------------------------------------------------------------

A_RECIPE = """\
plugins: [qdtest_tasks]
seed: 1
task: {type: slow_sphere, sleep: 0.0}
container: {type: grid, shape: [6, 6]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 10
budget: {generations: 3}
checkpoint: {every: 2, min_seconds: 0}
"""
# b starts from a's members: its results depend on a's
B_RECIPE = A_RECIPE.replace("seed: 1\n", "seed: 5\ninputs: {init: null}\ninit_from: ${inputs.init}\n")
PIPELINE = """\
name: table
stages:
  - {name: a, recipe: a.yaml}
  - {name: b, recipe: b.yaml, inputs: {init: a}}
  - {name: d, recipe: a.yaml, foreach: {seed: [1, 2]}}
  - {name: n, stage: note, inputs: {src: b}, params: {text: hi, file: note.txt}}
  - {name: m, stage: note, inputs: {src: n}, params: {text: mm, file: m.txt}}
"""


class Note:
    """A plugin stage: writes its text, the contents of a file it names and its inputs."""

    context_params = ("base_dir",)

    def __init__(self, *, text: str, file: str, base_dir: Path, level: int = 0):
        self.text, self.file, self.level = text, Path(base_dir) / file, level

    def digest_files(self):
        return [self.file]

    def run(self, inputs, out, progress):
        (out / "note.txt").write_text(f"{self.text} {self.file.read_text()} {sorted(inputs)}")


@pytest.fixture
def note_stage(monkeypatch):
    from qdframe.plugins import load_registry

    monkeypatch.setitem(load_registry()._entries["stage"], "note", type("E", (), {"obj": Note, "source": "test"}))


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, (path, old)
    path.write_text(text.replace(old, new))


def _status(folder: Path, **changes) -> None:
    doc = json.loads((folder / "run.json").read_text())
    doc.update(changes)
    (folder / "run.json").write_text(json.dumps(doc))


ALL_REUSED = {"a": "reused", "b": "reused", "d/seed1": "reused", "d/seed2": "reused", "n": "reused", "m": "reused"}
RAN_ALL = dict.fromkeys(ALL_REUSED, "ran")

# (the change between two runs of the pipeline, the overrides of the second) -> what each stage
# folder did the second time (None: not a folder of the pipeline any more). A recipe stage's
# result is its final container's digest, a plugin stage's its stage hash: a stage re-run to the
# same result leaves the stages that read it reused.
STAGE_CASES = [
    ("none", [], {}),
    # d's foreach sets its own seeds, so a's seed is not d's
    ("a's seed (changes its results, so b's input and then n's)", [], {"a": "ran", "b": "ran", "n": "ran", "m": "ran"}),
    ("a's variation sigma", [], RAN_ALL),
    ("a's name (re-run, the same results: b and n reused)", [], {"a": "ran", "d/seed1": "ran", "d/seed2": "ran"}),
    ("a's checkpoint period", [], {}),
    ("a's progress output", [], {}),
    ("an executor for every stage", ["executor={type: serial, retries: 0}"], {}),
    # the recipe stages' runs extended from their final states (b's input changed: run again)
    ("the budget raised for every stage", ["budget.generations=4"], {**RAN_ALL, "a": "extended", "d/seed1": "extended",
                                                                     "d/seed2": "extended"}),
    ("a's budget lowered", [], RAN_ALL),  # a run is not cut short: run again
    ("d's seeds reordered (each folder keeps its own seed)", [], {}),
    ("d's second seed changed (a folder of its own)", [], {"d/seed2": None, "d/seed3": "ran"}),
    ("n's text", [], {"n": "ran", "m": "ran"}),
    ("n's params reordered", [], {}),
    ("n's params given a default explicitly", [], {}),  # checked params: the same either way
    ("note.txt's contents", [], {"n": "ran", "m": "ran"}),
    ("note.txt rewritten with the same contents", [], {}),
    ("n's file renamed, same contents", [], {"n": "ran", "m": "ran"}),
    ("d/seed2 interrupted", [], {"d/seed2": "resumed"}),
    ("d/seed2 failed", [], {"d/seed2": "resumed"}),
    ("d/seed2 interrupted with another stage hash", [], {"d/seed2": "ran"}),
    ("b's folder replaced by a run of another recipe", [], {"b": "ran"}),
    ("n failed part-way", [], {"n": "ran"}),
    ("n's folder from another stage hash", [], {"n": "ran"}),
    ("m's file's contents", [], {"m": "ran"}),
    # b's resolved recipe names a's folder by its absolute path, so b runs again (to the same
    # results: n, whose inputs are hashed by content, is reused); a, d and n keep their hashes
    ("the pipeline moved with its files", [], {"b": "ran"}),
]


def _apply(change: str, root: Path) -> Path:
    """Make the change of a row; the pipeline file to run the second time."""
    out = root / "out"
    edits = {
        "a's seed (changes its results, so b's input and then n's)": ("a.yaml", "seed: 1", "seed: 2"),
        "a's variation sigma": ("a.yaml", "sigma: 0.1", "sigma: 0.2"),
        "a's name (re-run, the same results: b and n reused)": ("a.yaml", "seed: 1\n", "seed: 1\nname: other\n"),
        "a's checkpoint period": ("a.yaml", "every: 2", "every: 1"),
        "a's progress output": ("a.yaml", "batch_size: 10\n", "batch_size: 10\noutputs: {progress: false}\n"),
        "a's budget lowered": ("a.yaml", "generations: 3", "generations: 2"),
        "d's seeds reordered (each folder keeps its own seed)": ("p.yaml", "seed: [1, 2]", "seed: [2, 1]"),
        "d's second seed changed (a folder of its own)": ("p.yaml", "seed: [1, 2]", "seed: [1, 3]"),
        "n's text": ("p.yaml", "text: hi", "text: ho"),
        "n's params reordered": ("p.yaml", "{text: hi, file: note.txt}", "{file: note.txt, text: hi}"),
        "n's params given a default explicitly": ("p.yaml", "file: note.txt}", "file: note.txt, level: 0}"),
        "note.txt's contents": ("note.txt", "x", "y"),
        "note.txt rewritten with the same contents": ("note.txt", "x", "x"),
        "m's file's contents": ("m.txt", "y", "z"),
    }
    if change in edits:
        name, old, new = edits[change]
        _edit(root / name, old, new)
    elif change == "n's file renamed, same contents":
        (root / "note.txt").rename(root / "other.txt")
        _edit(root / "p.yaml", "file: note.txt", "file: other.txt")
    elif change == "d/seed2 interrupted":
        _status(out / "d" / "seed2", status="interrupted")
        (out / "d" / "seed2" / "container.npz").unlink()
    elif change == "d/seed2 failed":
        _status(out / "d" / "seed2", status="failed", error="RuntimeError: boom")
    elif change == "d/seed2 interrupted with another stage hash":
        _status(out / "d" / "seed2", status="interrupted", stage_hash="0" * 64)
    elif change == "b's folder replaced by a run of another recipe":
        _status(out / "b", stage_hash="0" * 64)
    elif change == "n failed part-way":
        _status(out / "n", status="failed")
    elif change == "n's folder from another stage hash":
        _status(out / "n", stage_hash="0" * 64)
    elif change == "the pipeline moved with its files":
        shutil.move(root, root.with_name("moved"))
        return root.with_name("moved") / "p.yaml"
    else:
        assert change in ("none", "an executor for every stage", "the budget raised for every stage"), change
    return root / "p.yaml"


def _did(logs: list[str]) -> dict:
    """stage folder -> reused / resumed / ran, from the pipeline's lines."""
    done = {}
    for line in logs:
        assert line.startswith("table: stage "), line
        for part in line.split(": ", 2)[2].split(", "):
            folder, what = part.split(" ", 1)  # "ran (not extended: ...)", "extended from generation 3 to 4"
            done[folder] = what.split(" ")[0]
    return done


@pytest.mark.parametrize("change, overrides, ran", STAGE_CASES, ids=[c[0] for c in STAGE_CASES])
def test_stage_reuse_against_the_table(tmp_path, note_stage, change, overrides, ran):
    from qdframe.runs.pipeline import run_pipeline

    root = tmp_path / "p"
    root.mkdir()
    for name, text in (("a.yaml", A_RECIPE), ("b.yaml", B_RECIPE), ("p.yaml", PIPELINE), ("note.txt", "x"),
                       ("m.txt", "y")):
        (root / name).write_text(text)
    logs: list[str] = []
    run_pipeline(root / "p.yaml", root / "out", progress=False, log=logs.append)
    assert _did(logs) == {k: "ran" for k in ALL_REUSED}
    first = {k: tree(root / "out" / k) for k in ALL_REUSED}
    hashes = {k: json.loads((root / "out" / k / "run.json").read_text())["stage_hash"] for k in ALL_REUSED}
    pipe = _apply(change, root)
    out = pipe.parent / "out"
    logs.clear()
    run_pipeline(pipe, out, progress=False, overrides=overrides, log=logs.append)
    expected = {k: v for k, v in {**ALL_REUSED, **ran}.items() if v is not None}
    assert _did(logs) == expected
    for folder in expected:
        status = json.loads((out / folder / "run.json").read_text())
        assert status["status"] == "complete"
        if expected[folder] == "reused":  # a reused stage folder is left as it was
            assert tree(out / folder) == first[folder], folder
        if expected[folder] == "resumed":  # and a resumed one keeps its stage hash, to be reused next time
            assert status["stage_hash"] == hashes[folder]
    if change == "d's seeds reordered (each folder keeps its own seed)":
        assert [json.loads((out / "pipeline.json").read_text())["stages"][2]["folders"]] == [["d/seed2", "d/seed1"]]
    # each run's name: its stage's, with its foreach value; b starts from a's members where a is now
    names = {k: yaml.safe_load((out / k / "recipe.yaml").read_text())["name"] for k in ("a", "b", "d/seed1")}
    assert names == ({"a": "other", "b": "b", "d/seed1": "other"} if change.startswith("a's name") else
                     {"a": "a", "b": "b", "d/seed1": "d-1"})
    assert yaml.safe_load((out / "b" / "recipe.yaml").read_text())["init_from"] == str((out / "a").resolve())


# ------------------------------------------------------------------------------------------------
# Runs: checkpoints, run.json, metrics rows, resume, the first batch
# ------------------------------------------------------------------------------------------------

SLOW = """\
seed: 7
plugins: [qdtest_tasks]
task: {type: slow_sphere, sleep: 0.0}
container: {type: grid, shape: [10, 10]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 20
budget: {generations: 12}
checkpoint: {every: 3, keep: 2, min_seconds: 0}
"""
TIMING = ("evals_per_s", "elapsed_s", "checkpoint_s")


def _recipe(tmp_path, overrides=(), text=SLOW, name="r.yaml"):
    from qdframe.recipes.recipe import load_recipe

    (tmp_path / name).write_text(text)
    return load_recipe(tmp_path / name, list(overrides))


def _rows(folder: Path) -> list[dict]:
    """The metrics rows as the csv module reads them, numbers as floats."""
    with open(folder / "metrics.csv", newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _untimed(rows):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def _archive(folder: Path) -> dict:
    """The final container's members, read with numpy from container.npz."""
    with np.load(folder / "container.npz") as z:
        occupied = z["container/occupied"].astype(bool)
        return {k: z[f"container/{k}"][occupied] for k in ("genome", "fitness", "descriptor")}


# (generations, every, keep, min_seconds) -> the checkpoints left. A checkpoint is named by the
# batches told (the initial batch is the first), written when that count is a multiple of every,
# never after the last batch (the final container is written then), the newest `keep` kept.
CHECKPOINT_CASES = [
    (12, 3, 2, 0, [9, 12]),
    (11, 3, 2, 0, [6, 9]),  # the 12th batch is the last: no checkpoint after it
    (12, 3, 1, 0, [12]),
    (12, 3, 9, 0, [3, 6, 9, 12]),
    (5, 1, 9, 0, [1, 2, 3, 4, 5]),
    (12, 0, 2, 0, []),  # 0: only at the end
    (12, 3, 2, 3600, []),  # not an hour since the start
]


@pytest.mark.parametrize("gens, every, keep, min_seconds, left", CHECKPOINT_CASES)
def test_checkpoints_against_the_table(tmp_path, gens, every, keep, min_seconds, left):
    from qdframe.runs.run import start_run

    recipe = _recipe(tmp_path, [f"budget.generations={gens}", f"checkpoint.every={every}",
                                f"checkpoint.keep={keep}", f"checkpoint.min_seconds={min_seconds}"])
    start_run(recipe, tmp_path / "out", progress=False)
    out = tmp_path / "out"
    names = sorted(p.name for p in (out / "checkpoints").iterdir()) if (out / "checkpoints").exists() else []
    assert names == [f"checkpoint-{g:06d}.{ext}" for g in left for ext in ("json", "npz")]
    status = json.loads((out / "run.json").read_text())
    rows = _rows(out)
    assert [r["generation"] for r in rows] == list(range(gens + 1))
    for g in left:
        meta = json.loads((out / "checkpoints" / f"checkpoint-{g:06d}.json").read_text())
        assert (meta["generation"], meta["evaluations"], meta["next_id"]) == (g, 20 * g, 20 * g)
        assert meta["recipe_hash"] == status["recipe_hash"] and (meta["failed"], meta["invalid"]) == (0, 0)
        assert rows[g - 1]["elapsed_s"] <= meta["elapsed_s"] + 1e-3 <= status["elapsed_s"] + 2e-3
        assert 0 <= meta["checkpoint_s"] <= status["checkpoint_s"] + 1e-3
    assert (status["checkpoint_s"] > 0) == bool(left)  # the time spent writing them, counted
    checkpoint_times = [r["checkpoint_s"] for r in rows]
    assert checkpoint_times == sorted(checkpoint_times) and checkpoint_times[0] == 0.0
    for value in [status["elapsed_s"], status["checkpoint_s"]] + [r[k] for r in rows for k in TIMING]:
        assert round(value, 3) == value  # to the millisecond
    final = json.loads((out / "container.json").read_text())
    assert final["recipe_hash"] == status["recipe_hash"] and final["generation"] == gens + 1


def test_run_json_through_a_run_and_its_ends(tmp_path, monkeypatch):
    """run.json: the counters and the recipe hash throughout; pid and host only while running
    (what `qdframe status` uses to tell a dead run); finished, stopped and the error at the end.
    Written on the way out of an error or a Ctrl-C without a fsync (that can stall on a busy
    disk), every other time durably."""
    from qdframe.runs import run as run_module
    from qdframe.recipes.recipe import recipe_hash
    from qdframe.runs.run import Runner, start_run

    writes = []
    real_write = run_module.atomic_write_text

    def spy(path, text, durable=True):
        if Path(path).name == "run.json":
            writes.append((json.loads(text)["status"], durable))
        return real_write(path, text, durable=durable)

    monkeypatch.setattr(run_module, "atomic_write_text", spy)
    seen = []
    original = Runner.metrics_row

    def look(self, *args):  # run.json as another process would read it mid-run
        seen.append(json.loads(self.run.status.read_text()))
        return original(self, *args)

    monkeypatch.setattr(Runner, "metrics_row", look)
    recipe = _recipe(tmp_path, ["budget.generations=4", "checkpoint.every=2"])
    start_run(recipe, tmp_path / "out", progress=False, extra_status={"stage_hash": "abc"})
    doc = json.loads((tmp_path / "out" / "run.json").read_text())
    assert set(doc) == {"status", "qdframe_version", "recipe_hash", "name", "generation", "evaluations", "failed",
                        "invalid", "elapsed_s", "checkpoint_s", "updated", "created", "finished", "stage_hash"}
    from qdframe import __version__

    assert (doc["status"], doc["qdframe_version"], doc["recipe_hash"], doc["name"], doc["generation"],
            doc["evaluations"], doc["failed"], doc["invalid"], doc["stage_hash"]) == (
        "complete", __version__, recipe_hash(recipe), "r", 4, 100, 0, 0, "abc")  # the last row's
    assert doc["created"] <= doc["updated"] == doc["finished"]
    assert doc["elapsed_s"] >= _rows(tmp_path / "out")[-1]["elapsed_s"]
    # the status before each batch was recorded: written at the start (no row yet), then at the
    # checkpoints after batches 2 and 4 (generation and evaluations: the last metrics row's)
    assert [(s["status"], s["generation"], s["evaluations"]) for s in seen] == [
        ("running", None, 0), ("running", None, 0), ("running", 1, 40), ("running", 1, 40), ("running", 3, 80)]
    assert all(s["pid"] == os.getpid() and s["host"] == socket.gethostname() and s["stage_hash"] == "abc"
               and s["created"] == doc["created"] for s in seen)
    assert writes == [("running", True)] * 3 + [("complete", True)]

    for error, status in ((KeyboardInterrupt, "interrupted"), (RuntimeError("boom"), "failed")):
        writes.clear()

        def stop(self, *args, error=error):
            if self.algo.generation > 3:
                raise error
            return original(self, *args)

        monkeypatch.setattr(Runner, "metrics_row", stop)
        with pytest.raises(type(error) if isinstance(error, BaseException) else error):
            start_run(recipe, tmp_path / status, progress=False)
        doc = json.loads((tmp_path / status / "run.json").read_text())
        assert doc["status"] == status and "pid" not in doc and "host" not in doc and "finished" not in doc
        # stopped after the 4th batch was told, before its row: rows 0-2 are recorded
        assert doc["stopped"] == doc["updated"] and (doc["generation"], doc["evaluations"]) == (2, 60)
        assert doc.get("error") == (None if status == "interrupted" else "RuntimeError: boom")
        assert writes == [("running", True)] * 2 + [(status, False)]


def _interrupted(tmp_path, stop: int, overrides=(), error=KeyboardInterrupt, name="out"):
    """A run of SLOW stopped once `stop` batches are told and `stop - 1` generations recorded."""
    from qdframe.runs.run import Runner, start_run

    original = Runner.metrics_row

    def stop_there(self, *args):
        if self.algo.generation > stop:
            raise error
        return original(self, *args)

    Runner.metrics_row = stop_there
    try:
        with pytest.raises(BaseException):
            start_run(_recipe(tmp_path, overrides), tmp_path / name, progress=False)
    finally:
        Runner.metrics_row = original
    return tmp_path / name


@pytest.mark.parametrize("stop, error, seeded", [
    (2, KeyboardInterrupt, False),  # before the first checkpoint: resumed from scratch
    (2, KeyboardInterrupt, True),  # from scratch, from an earlier run's members again
    (8, KeyboardInterrupt, False),  # from checkpoint 6, rows 6 and 7 dropped and made again
    (9, RuntimeError, False),  # failed right after checkpoint 9 was written
    (12, KeyboardInterrupt, False),  # the last batch told, not recorded: from checkpoint 12
])
def test_a_resumed_run_ends_where_the_uninterrupted_one_does(tmp_path, stop, error, seeded):
    from qdframe.runs.run import resume_run, start_run

    more = []
    if seeded:
        start_run(_recipe(tmp_path, ["seed=99", "budget.generations=3"], name="src.yaml"), tmp_path / "src",
                  progress=False)
        more = [f"init_from={tmp_path / 'src'}"]
    whole = start_run(_recipe(tmp_path, more), tmp_path / "whole", progress=False).path
    out = _interrupted(tmp_path, stop, more, error=error)
    if seeded:  # the initial batch was the earlier run's members, not batch_size new ones
        assert _rows(out)[0]["evaluations"] == len(_archive(tmp_path / "src")["fitness"]) != 20
    before = json.loads((out / "run.json").read_text())
    resume_run(out, progress=False)
    a, b = _archive(whole), _archive(out)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert _untimed(_rows(out)) == _untimed(_rows(whole))
    after, ref = json.loads((out / "run.json").read_text()), json.loads((whole / "run.json").read_text())
    for key in ("status", "generation", "evaluations", "failed", "invalid", "recipe_hash", "name"):
        assert after[key] == ref[key], key
    assert after["created"] == before["created"]  # the run's own start, not the resume's
    assert sorted(os.listdir(out / "checkpoints")) == sorted(os.listdir(whole / "checkpoints"))
    assert (out / "container.json").exists() and not lock_path(out).exists()


def test_a_resume_carries_on_the_counters_and_times_of_its_checkpoint(tmp_path):
    """The checkpoint's failed / invalid counts and wall times are where the resumed run starts
    from (set here by hand in a checkpoint of the format before its metadata digest)."""
    from qdframe.runs.run import resume_run

    out = _interrupted(tmp_path, 8)
    meta_path = out / "checkpoints" / "checkpoint-000006.json"
    meta = {k: v for k, v in json.loads(meta_path.read_text()).items() if k != "meta_sha256"}
    meta.update(failed=7, invalid=3, elapsed_s=1000.0, checkpoint_s=500.0)
    meta_path.write_text(json.dumps(meta))
    resume_run(out, progress=False)
    doc = json.loads((out / "run.json").read_text())
    assert (doc["failed"], doc["invalid"]) == (7, 3)
    assert 1000.0 <= doc["elapsed_s"] < 1060.0 and 500.0 <= doc["checkpoint_s"] < 560.0
    rows = _rows(out)
    assert all(r["elapsed_s"] < 1000 for r in rows[:6]) and all(1000 <= r["elapsed_s"] < 1060 for r in rows[6:])
    assert all(r["checkpoint_s"] >= 500 for r in rows[6:])


def _checkpoint_meta(out: Path, name: str) -> tuple[Path, dict]:
    path = out / "checkpoints" / f"{name}.json"
    return path, {k: v for k, v in json.loads(path.read_text()).items() if k != "meta_sha256"}


def test_checkpoint_cross_checks_refuse_before_anything_is_touched(tmp_path):
    """Each disagreement between the newest checkpoint and the run is one line naming it; the
    folder is left byte for byte as it was."""
    from qdframe.runs.run import resume_run

    out = _interrupted(tmp_path, 8)  # checkpoints 3 and 6, metrics rows 0-7
    pristine = tree(out)

    def refused(message):
        before = tree(out)
        with pytest.raises(CheckpointError) as err:
            resume_run(out, progress=False)
        assert str(err.value) == message
        assert tree(out) == before

    path, meta = _checkpoint_meta(out, "checkpoint-000006")
    where = f"{path}"
    path.write_text(json.dumps({**meta, "recipe_hash": "0" * 64}))
    refused(f"{where}: made by a different recipe than {out / 'recipe.yaml'} (recipe hash mismatch); refusing to resume")
    path.write_text(json.dumps({k: v for k, v in meta.items() if k != "next_id"}))
    refused(f"{where}: lacks its generation and evaluation counts")
    path.write_text(json.dumps({**meta, "generation": "six"}))
    refused(f"{where}: lacks its generation and evaluation counts")
    path.write_text(json.dumps({**meta, "next_id": 121}))
    refused(f"{where}: says generation 6 and 120 evaluations (ids to 121), which its name and counts do not "
            f"bear out; resume from an earlier checkpoint (delete this pair)")
    path.write_text(json.dumps(meta))
    (out / "metrics.csv").rename(out / "kept.csv")
    refused(f"{out / 'metrics.csv'}: missing; the run's metrics cannot be continued from checkpoint-000006: "
            f"start the run again")
    (out / "kept.csv").rename(out / "metrics.csv")
    lines = (out / "metrics.csv").read_text().splitlines(keepends=True)
    (out / "metrics.csv").write_text("".join(lines[:6]))  # rows 0-4: none for generation 5
    refused(f"{where}: holds generation 5 with 120 evaluations, where metrics.csv has no row for it; the "
            f"checkpoint and the metrics disagree, so the run cannot be resumed: start it again")
    (out / "metrics.csv").write_text("".join(lines))
    rows = _rows(out)
    size = int(rows[5]["size"])
    column = lines[0].split(",").index("size")
    cells = lines[6].split(",")
    cells[column] = str(size + 1)
    (out / "metrics.csv").write_text("".join(lines[:6] + [",".join(cells)] + lines[7:]))
    refused(f"{out / 'checkpoints' / 'checkpoint-000006'}.npz: holds {size:,} members where metrics.csv "
            f"recorded {size + 1:,} at generation 5; the checkpoint and the metrics disagree, so the run "
            f"cannot be resumed: start it again")
    (out / "metrics.csv").write_text("".join(lines))
    arrays = dict(np.load(out / "checkpoints" / "checkpoint-000006.npz"))
    arrays.pop("container/occupied")
    own = {k: v for k, v in meta.items() if k not in ("format", "version", "npz_sha256")}
    checkpoint.save(out / "checkpoints" / "checkpoint-000006", own, arrays)
    with pytest.raises(CheckpointError, match=r"checkpoint-000006\.npz: does not fit this recipe's containers \("):
        resume_run(out, progress=False)
    # a checkpoint of the initial batch alone cannot be one a run writes (generation >= 1)
    for name in ("checkpoint-000003", "checkpoint-000006"):
        (out / "checkpoints" / f"{name}.json").unlink()
        (out / "checkpoints" / f"{name}.npz").unlink()
    path = out / "checkpoints" / "checkpoint-000000"
    checkpoint.save(path, {**own, "generation": 0, "evaluations": 0, "next_id": 0}, {})
    refused(f"{path}.json: says generation 0 and 0 evaluations (ids to 0), which its name and counts do not "
            f"bear out; resume from an earlier checkpoint (delete this pair)")
    assert set(pristine) - set(tree(out)) <= {f"checkpoints/checkpoint-00000{g}.{e}" for g in (3, 6) for e in ("json", "npz")}


def test_a_budget_lowered_under_the_checkpoint_is_refused_in_evaluations_too(tmp_path):
    from qdframe.runs.run import resume_run

    out = _interrupted(tmp_path, 8, ["budget.generations=null", "budget.evaluations=240"])
    recipe = (out / "recipe.yaml").read_text()
    assert "evaluations: 240" in recipe
    (out / "recipe.yaml").write_text(recipe.replace("evaluations: 240", "evaluations: 100"))
    before = tree(out)
    with pytest.raises(CheckpointError) as err:
        resume_run(out, progress=False)
    assert str(err.value) == (
        f"{out / 'checkpoints' / 'checkpoint-000006'}.json: holds 120 evaluations, past the budget of 100 in "
        f"{out / 'recipe.yaml'} (lowered after the run was checkpointed); raise budget.evaluations to at least "
        f"120 there, or start a new run")
    assert tree(out) == before
    (out / "recipe.yaml").write_text(recipe.replace("evaluations: 240", "evaluations: 120"))
    resume_run(out, progress=False)  # at the budget: nothing more to evaluate
    assert [r["evaluations"] for r in _rows(out)] == [20.0 * (g + 1) for g in range(6)]


def test_resume_refusals(tmp_path):
    from qdframe.runs.run import resume_run, start_run

    with pytest.raises(UserError) as err:
        resume_run(tmp_path / "nowhere", progress=False)
    assert str(err.value) == f"{tmp_path / 'nowhere'}: no such run folder"
    done = start_run(_recipe(tmp_path, ["budget.generations=1"]), tmp_path / "done", progress=False).path
    with pytest.raises(UserError) as err:
        resume_run(done, progress=False)
    assert str(err.value) == (f"{done}: run is already complete; to extend it, raise budget.generations in "
                              f"{done / 'recipe.yaml'} above 1 and resume it")
    _json(tmp_path / "stage" / "run.json", {"status": "failed", "stage": "compare", "stage_hash": "s"})
    with pytest.raises(UserError) as err:
        resume_run(tmp_path / "stage", progress=False)
    assert str(err.value) == f"{tmp_path / 'stage'}: not a qdframe run folder (its run.json is a pipeline stage's)"
    _status(done, status="running", pid=os.getppid(), host=socket.gethostname())
    with pytest.raises(UserError) as err:
        resume_run(done, progress=False)
    assert str(err.value) == f"{done}: still running in process {os.getppid()}; stop it first"
    _status(done, status="interrupted", recipe_hash="0" * 64)
    with pytest.raises(CheckpointError) as err:
        resume_run(done, progress=False)
    assert str(err.value) == (f"{done / 'recipe.yaml'}: does not match the recipe this run was started with "
                              f"(recipe hash mismatch)")
    assert not lock_path(done).exists()


def test_metrics_rows_against_the_container_and_the_failures(tmp_path):
    """Faulty gives +inf / -inf to the first 3 individuals of every batch: 3 failed a row. In a
    grid a member is never removed, so the size is the running sum of `new`; the last row's
    figures are the final container's, summed here with numpy."""
    from qdframe.runs.run import start_run

    text = ("seed: 3\nplugins: [qdtest_tasks]\ntask: {type: faulty, infinite: 3}\n"
            "container: {type: grid, shape: [5, 5]}\nselector: {type: uniform}\n"
            "variation: [{type: gaussian, sigma: 0.2}]\nbatch_size: 10\nbudget: {generations: 6}\n"
            "executor: {type: serial, retries: 0}\noutputs: {qd_offset: -2.5}\n")
    out = start_run(_recipe(tmp_path, text=text), tmp_path / "out", progress=False).path
    rows = _rows(out)
    assert [r["generation"] for r in rows] == list(range(7))
    assert [r["evaluations"] for r in rows] == [10.0 * (g + 1) for g in range(7)]
    assert [r["failed"] for r in rows] == [3.0] * 7 and [r["invalid"] for r in rows] == [0.0] * 7
    assert [r["size"] for r in rows] == list(np.cumsum([r["new"] for r in rows]))
    assert all(r["new"] + r["improved"] <= 7 for r in rows)
    assert [r["coverage"] for r in rows] == pytest.approx([r["size"] / 25 for r in rows])
    final = _archive(out)
    assert rows[-1]["size"] == len(final["fitness"])
    assert rows[-1]["qd_score"] == pytest.approx(np.sum(final["fitness"] + 2.5))
    assert rows[-1]["mean_fitness"] == pytest.approx(final["fitness"].mean())
    assert rows[-1]["max_fitness"] == pytest.approx(final["fitness"].max())
    assert all(r["evals_per_s"] > 0 for r in rows)
    assert [r["elapsed_s"] for r in rows] == sorted(r["elapsed_s"] for r in rows)
    doc = json.loads((out / "run.json").read_text())
    assert (doc["failed"], doc["invalid"], doc["evaluations"]) == (21, 0, 70)
    fragile = text.replace("faulty, infinite: 3", "fragile, stands_below: 0.0")
    out = start_run(_recipe(tmp_path, text=fragile, name="f.yaml"), tmp_path / "fragile", progress=False).path
    rows = _rows(out)
    doc = json.loads((out / "run.json").read_text())
    assert doc["invalid"] == sum(r["invalid"] for r in rows) > 0 and doc["failed"] == 0
    assert np.all(_archive(out)["descriptor"][:, 0] <= 0.0)  # the fallen never enter


@pytest.mark.parametrize("budget, evaluations", [
    (50, [20, 40, 50]),  # the last batch cut to the budget
    (40, [20, 40]),
    (20, [20]),
    (7, [7]),  # even the initial batch
])
def test_an_evaluation_budget_is_spent_exactly(tmp_path, budget, evaluations):
    from qdframe.runs.run import start_run

    out = start_run(_recipe(tmp_path, ["budget.generations=null", f"budget.evaluations={budget}"]),
                    tmp_path / "out", progress=False).path
    assert [r["evaluations"] for r in _rows(out)] == evaluations
    assert json.loads((out / "run.json").read_text())["evaluations"] == budget


class _Hopeless:
    """A task of which nothing is usable: every individual invalid (with the boolean extras
    given), or every evaluation raising one of two errors (7 of 10 the first)."""

    genome_dim = descriptor_dim = 2
    genome_low = descriptor_low = np.full(2, -1.0)
    genome_high = descriptor_high = np.full(2, 1.0)
    fitness_low = -2.0

    def __init__(self, *, mode: str = "invalid"):
        self.mode, self.calls = mode, 0

    def setup(self):
        pass

    def evaluate(self, genomes, seeds):
        from qdframe.task import Evaluation

        n = len(genomes)
        if self.mode == "raise":
            self.calls += 1
            raise RuntimeError("the arena\nis missing" if self.calls <= 7 else "the robot is missing")
        extras = {"upside": np.zeros(n, bool), "label": np.arange(n, dtype=float)}
        if self.mode == "flags":
            extras.update(fell=np.arange(n) % 2 == 0, slipped=np.ones(n, bool), grid=np.ones((n, 2), bool))
        return Evaluation(np.zeros(n), genomes.copy(), valid=np.zeros(n, bool), extras=extras)


@pytest.fixture
def hopeless(monkeypatch):
    from qdframe.plugins import load_registry
    from qdframe.task import Task

    cls = type("Hopeless", (_Hopeless, Task), {})
    monkeypatch.setitem(load_registry()._entries["task"], "hopeless", type("E", (), {"obj": cls, "source": "test"}))


@pytest.mark.parametrize("mode, reason", [
    ("invalid", "the task gives no reason"),  # its one boolean extra is never true
    ("flags", "the commonest reason: slipped, 10 of 10"),  # slipped 10, fell 5; the 2-D one not counted
    ("raise", "10 failed, the commonest error: is missing"),  # the last line of each message
])
def test_a_first_batch_with_nothing_usable_stops_the_run_and_keeps_nothing(tmp_path, hopeless, mode, reason):
    from qdframe.runs.run import start_run

    text = ("seed: 1\ntask: {type: hopeless, mode: %s}\ncontainer: {type: grid, shape: [4, 4]}\n"
            "selector: {type: uniform}\nvariation: [{type: gaussian, sigma: 0.1}]\nbatch_size: 10\n"
            "budget: {generations: 50}\nexecutor: {type: serial, retries: 0, chunk_size: %d}\n") % (
                mode, 1 if mode == "raise" else 10)  # one evaluation a message
    with pytest.raises(UserError) as err:
        start_run(_recipe(tmp_path, text=text), tmp_path / "o", progress=False)
    assert str(err.value) == (f"{tmp_path / 'o'}: none of the 10 individuals of the first batch gave a usable "
                              f"result ({reason}); the task's settings (hopeless) cannot give one, so the run "
                              f"stops here and keeps nothing")
    assert sorted(os.listdir(tmp_path)) == ["r.yaml"]


def test_one_usable_individual_in_the_first_batch_is_enough(tmp_path):
    from qdframe.runs.run import start_run

    text = SLOW.replace("slow_sphere, sleep: 0.0", "fragile, stands_below: -0.9").replace(
        "budget: {generations: 12}", "budget: {generations: 2}")
    out = start_run(_recipe(tmp_path, text=text), tmp_path / "o", progress=False).path
    rows = _rows(out)
    assert rows[0]["size"] >= 1 and rows[0]["invalid"] >= 1 and rows[0]["size"] + rows[0]["invalid"] <= 20


OFFSPRING = {"budget_counts": "offspring"}  # what budget.evaluations counts, as resolved recipes say



def test_progress_lines_say_the_share_done_and_the_time_left_at_this_sessions_pace(capsys):
    """One line: name, generations (or evaluations) done of the budget, the evaluations, size,
    coverage, pace and the time left, worked out by hand from the numbers below."""
    from qdframe.runs.progress import Lines as _Lines

    row = {"generation": 6, "evaluations": 1400, "size": 1234, "coverage": 0.4251, "evals_per_s": 1234.56}
    lines = _Lines({"name": "r", "budget": {"generations": 10, "evaluations": None}, "evaluation": OFFSPRING}, 2, 600, 30.0)
    lines.start = 100.0
    lines.row = row
    lines.write(140.0)  # 4 generations in 40 s this session: 4 more take 40 s
    lines.row = {**row, "generation": 10}
    lines.write(160.0)  # done: 0 s left
    lines.row = {**row, "generation": 2}
    lines.write(160.0)  # none made yet this session: unknown
    lines = _Lines({"name": "e", "budget": {"generations": None, "evaluations": 5000}, "evaluation": OFFSPRING}, 0, 1000, 30.0)
    lines.start = 0.0
    lines.row = row
    lines.write(100.0)  # 400 evaluations in 100 s: 3600 more take 900 s
    lines = _Lines({"name": "z", "budget": {"generations": 0, "evaluations": None}, "evaluation": OFFSPRING}, 0, 0, 30.0)
    lines.row = {**row, "generation": 0}
    lines.write(lines.start + 5)
    assert capsys.readouterr().err.splitlines() == [
        "r: generation 6/10 (60%), 1,400 evaluations, 1,234 members, coverage 42.5%, 1,234.6 evals/s, 40 s left",
        "r: generation 10/10 (100%), 1,400 evaluations, 1,234 members, coverage 42.5%, 1,234.6 evals/s, 0 s left",
        "r: generation 2/10 (20%), 1,400 evaluations, 1,234 members, coverage 42.5%, 1,234.6 evals/s, ? left",
        "e: evaluations 1,400/5,000 (28%), 1,400 evaluations, 1,234 members, coverage 42.5%, 1,234.6 evals/s, "
        "15 min 00 s left",
        "z: generation 0/0 (100%), 1,400 evaluations, 1,234 members, coverage 42.5%, 1,234.6 evals/s, 0 s left",
    ]


def test_progress_lines_come_at_most_every_interval_and_a_last_one_if_any_came(capsys, monkeypatch):
    from qdframe.runs import run as run_module
    from qdframe.runs.progress import Lines as _Lines

    clock = [1000.0]
    monkeypatch.setattr(run_module.time, "monotonic", lambda: clock[0])
    row = {"generation": 1, "evaluations": 20, "size": 3, "coverage": 0.03, "evals_per_s": 10.0}
    lines = _Lines({"name": "r", "budget": {"generations": 4, "evaluations": None}, "evaluation": OFFSPRING}, 0, 20, 10.0)
    for t, g in ((1005.0, 1), (1010.0, 2), (1019.9, 3)):  # 5 s, 10 s, 9.9 s after the last line
        clock[0] = t
        lines.update({**row, "generation": g})
    clock[0] = 1020.0
    lines.close()
    assert [line.split(",")[0] for line in capsys.readouterr().err.splitlines()] == [
        "r: generation 2/4 (50%)", "r: generation 3/4 (75%)"]
    quiet = _Lines({"name": "r", "budget": {"generations": 4, "evaluations": None}, "evaluation": OFFSPRING}, 0, 20, 10.0)
    quiet.update(row)  # within its interval
    quiet.close()
    assert capsys.readouterr().err == ""
    assert _Lines({"name": "r", "budget": {}, "evaluation": OFFSPRING}, 0, 0, 1.0).written == 0
    _Lines({"name": "r", "budget": {}, "evaluation": OFFSPRING}, 0, 0, 1.0).close()  # no row at all: nothing
    assert capsys.readouterr().err == ""


def test_the_progress_display_is_a_bar_on_a_terminal_lines_in_a_log_or_nothing(tmp_path, monkeypatch):
    from qdframe.runs.progress import Bar as _Bar, Lines as _Lines, progress_display as _progress

    recipe = _recipe(tmp_path, ["budget.generations=12", "outputs.progress_every=7"])
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    shown = _progress(recipe, 4, 100, True)
    assert isinstance(shown, _Lines) and shown.interval == 7.0
    assert (shown.first_generation, shown.first_evaluations, shown.name) == (4, 100, "r")
    assert _progress(recipe, 4, 100, False) is None
    assert _progress({**recipe, "outputs": {**recipe["outputs"], "progress": False}}, 4, 100, True) is None
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    bar = _progress(recipe, 4, 100, True)
    assert isinstance(bar, _Bar)
    assert (bar.bar.total, bar.bar.n, bar.bar.desc, bar.bar.unit) == (13, 4, "r", "gen")  # generations 0-12
    bar.update({"evals_per_s": 1234.4, "size": 17, "coverage": 0.425})
    assert bar.bar.n == 5 and bar.bar.postfix == "coverage=42.5%, evals_s=1234, size=17"
    size = shutil.get_terminal_size((100, 20))  # a terminal of 0 x 0 would hide the bar
    assert (bar.bar.ncols, bar.bar.nrows) == (size.columns, size.lines)
    bar.close()
    evals = _Bar({**recipe, "budget": {"generations": None, "evaluations": 500}}, 0)
    assert evals.bar.total is None
    evals.close()


def test_init_from_refusals_and_the_bounds_tolerance(tmp_path, monkeypatch):
    from qdframe.runs import run as run_module
    from qdframe.recipes.build import build
    from qdframe.runs.run import seed_initial

    recipe = _recipe(tmp_path)
    recipe["init_from"] = "/runs/earlier"
    cases = [
        (np.zeros((0, 4)), "init_from: /runs/earlier has no members to start from"),
        (np.zeros((3, 3)), "init_from: /runs/earlier has genomes of 3 values; the task (slow_sphere) takes 4"),
        (np.array([[0, 0, 0, 1 + 1e-8]]), "init_from: /runs/earlier has genomes outside the task's genome bounds"),
        (np.array([[-1 - 1e-8, 0, 0, 0]]), "init_from: /runs/earlier has genomes outside the task's genome bounds"),
    ]
    for genomes, message in cases:
        monkeypatch.setattr(run_module, "load_archive", lambda path, g=genomes: {"genome": g})
        built = build(recipe)
        with pytest.raises(UserError) as err:
            seed_initial(recipe, built)
        assert str(err.value) == message
    edge = np.array([[1 + 1e-10, -1 - 1e-10, 0.5, -0.5], [1.0, -1.0, 1.0, -1.0]])  # rounding at the bounds
    monkeypatch.setattr(run_module, "load_archive", lambda path: {"genome": edge})
    built = build(recipe)
    seed_initial(recipe, built)
    assert np.array_equal(built.algorithm.init_genomes, edge)
    built = build({**recipe, "init_from": None})
    seed_initial({**recipe, "init_from": None}, built)
    assert built.algorithm.init_genomes is None


def test_a_recheck_rebuilds_the_container_and_reports_against_a_hand_computed_grid(tmp_path):
    """slow_sphere's descriptor is the genome's first two values plus its shift: a re-check with
    shift 0.05 moves every member by (0.05, 0.05), a distance of 0.05 * sqrt(2). The 10 x 10 grid
    over [-1, 1]^2 has cells 0.2 wide: a member keeps its cell when neither coordinate crosses a
    cell edge (or it is pushed against the top edge)."""
    from qdframe.runs.run import start_run

    text = SLOW + "recheck: {task: {shift: 0.05}}\n"
    out = start_run(_recipe(tmp_path, ["budget.generations=4"], text=text), tmp_path / "out", progress=False).path
    report = json.loads((out / "recheck.json").read_text())
    with np.load(out / "container-unchecked.npz") as z:
        occupied = z["container/occupied"].astype(bool)
        before = z["container/descriptor"][occupied]
        fitness_before = z["container/fitness"][occupied]
    after = before + 0.05

    def cell(d):
        return np.minimum(np.floor((d + 1) / 0.2), 9).astype(int)

    kept = int(np.all(cell(after) == cell(before), axis=1).sum())
    new_cells = {tuple(c) for c in cell(after)}
    final = _archive(out)
    assert report["task"] == {"shift": 0.05} and report["members_before"] == len(before) == report["valid_after"]
    assert report["kept_cell"] == kept
    assert report["members_after"] == len(new_cells) == len(final["fitness"])
    # taken as they come, one by one: a later one of a cell may replace an earlier one
    assert len(new_cells) <= report["added"] <= len(before)
    assert report["descriptor_shift_median"] == pytest.approx(0.05 * math.sqrt(2))
    assert report["descriptor_shift_p90"] == pytest.approx(0.05 * math.sqrt(2))
    assert abs(report["fitness_change_median"]) < 5e-3  # only the seeded noise, 1e-3 a draw, changes
    assert {tuple(c) for c in cell(final["descriptor"])} == new_cells
    rows = _rows(out)
    assert [r["generation"] for r in rows] == list(range(6))  # the re-check's row: one more generation
    assert rows[-1]["evaluations"] == rows[-2]["evaluations"] + len(before) == 100 + len(before)
    assert (rows[-1]["size"], rows[-1]["new"], rows[-1]["improved"]) == (
        len(new_cells), len(new_cells), report["added"] - len(new_cells))  # into an empty grid
    assert rows[-1]["max_fitness"] == pytest.approx(final["fitness"].max())
    doc = json.loads((out / "run.json").read_text())
    # run.json: the last row's, the re-check's
    assert (doc["status"], doc["generation"], doc["evaluations"]) == ("complete", 5, 100 + len(before))
    assert np.all(final["descriptor"][:, :2] >= -0.95 - 1e-9) and len(fitness_before) == len(before)


# ------------------------------------------------------------------------------------------------
# `qdframe status`: its line against run folders made by hand
# ------------------------------------------------------------------------------------------------

def _dead_pid() -> int:
    import subprocess

    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid


def _hand_run(folder: Path, status: dict, budget: dict, rows: list[tuple], fmt: str = "csv",
              task: dict | None = None, written: float = 1_700_000_000.0) -> Path:
    """A run folder: run.json, recipe.yaml (its budget and task) and metrics rows of
    (generation, evaluations, size, elapsed_s), coverage size / 100; the metrics file last
    written at `written` (s since the epoch)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "run.json").write_text(json.dumps({"recipe_hash": "h", **status}))
    (folder / "recipe.yaml").write_text(yaml.safe_dump({"task": task or {"type": "sphere"}, "budget": budget}))
    table = [{"generation": g, "evaluations": e, "size": s, "coverage": s / 100, "elapsed_s": t} for g, e, s, t in rows]
    path = folder / f"metrics.{fmt}"
    if fmt == "csv":
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["generation", "evaluations", "size", "coverage", "elapsed_s"])
            w.writeheader()
            w.writerows(table)
    else:
        path.write_text("".join(json.dumps(r) + "\n\n" for r in table))
    os.utime(path, (written, written))
    return folder


# generations 0-5, 20 evaluations each, 2 s apart: 10 evaluations a second, 2 s a generation
SIX = [(g, 20 * (g + 1), 3 + 2 * g, 2.0 * g) for g in range(6)]
FIGURES = "120 evaluations, 13 members, coverage 13.0%"
AGO = "; last written 2 min 05 s ago"  # the metrics file 125 s before `now`
GEN10 = {"generations": 10, "evaluations": None}
RESUME = "(`qdframe resume {f}` continues it)"

# (run.json, budget, rows, more) -> the line. more: what else the folder holds
STATUS_CASES = [
    ("complete", {"status": "complete"}, {"generations": 5, "evaluations": None}, SIX, {},
     f"complete, generations 5/5 (100%), {FIGURES}, 10.0 evals/s"),
    ("running here", {"status": "running", "pid": "parent", "host": "here"}, GEN10, SIX, {},
     f"running, generations 5/10 (50%), {FIGURES}, 10.0 evals/s, about 10 s left at this pace{AGO}"),
    ("its process gone", {"status": "running", "pid": "dead", "host": "here"}, GEN10, SIX, {},
     "stopped (its process {pid} ended without finishing: killed, or an evaluation ended the process; "
     f"`qdframe resume {{f}}` continues it), generations 5/10 (50%), {FIGURES}, 10.0 evals/s, about 10 s left "
     f"at this pace{AGO}"),
    ("on another host", {"status": "running", "pid": "dead", "host": "elsewhere"}, GEN10, SIX, {},
     f"running, generations 5/10 (50%), {FIGURES}, 10.0 evals/s, about 10 s left at this pace{AGO}"),
    ("running, no pid", {"status": "running"}, GEN10, SIX, {},
     f"running, generations 5/10 (50%), {FIGURES}, 10.0 evals/s, about 10 s left at this pace{AGO}"),
    ("failed", {"status": "failed", "error": "RuntimeError: boom"}, GEN10, SIX, {},
     f"failed: RuntimeError: boom {RESUME}, generations 5/10 (50%), {FIGURES}, 10.0 evals/s, about 10 s left "
     f"at this pace{AGO}"),
    ("interrupted", {"status": "interrupted"}, GEN10, SIX, {},
     f"interrupted {RESUME}, generations 5/10 (50%), {FIGURES}, 10.0 evals/s, about 10 s left at this pace{AGO}"),
    ("past its budget", {"status": "interrupted"}, {"generations": 3, "evaluations": None}, SIX, {},
     f"interrupted {RESUME}, generations 5, past its budget of 3 (lowered in recipe.yaml after the run went "
     f"past it), {FIGURES}, 10.0 evals/s{AGO}"),
    ("at its budget, not finished", {"status": "interrupted"}, {"generations": 5, "evaluations": None}, SIX, {},
     f"interrupted {RESUME}, generations 5/5 (100%), {FIGURES}, 10.0 evals/s, about 0 s left at this pace{AGO}"),
    ("an evaluation budget", {"status": "running"}, {"generations": None, "evaluations": 200}, SIX, {},
     f"running, evaluations 120/200 (60%), {FIGURES}, 10.0 evals/s, about 8 s left at this pace{AGO}"),
    ("an evaluation budget, finished", {"status": "complete"}, {"generations": None, "evaluations": 120}, SIX, {},
     f"complete, evaluations 120/120 (100%), {FIGURES}, 10.0 evals/s"),
    ("no budget in its recipe", {"status": "running"}, {}, SIX, {},
     f"running, evaluations 120/0, {FIGURES}, 10.0 evals/s{AGO}"),
    ("nothing evaluated yet", {"status": "running"}, GEN10, [], {}, "running, nothing evaluated yet"),
    ("no metrics file", {"status": "running"}, GEN10, None, {}, "running, nothing evaluated yet"),
    ("a plugin stage", {"status": "complete", "stage": "compare", "recipe_hash": None}, GEN10, None, {}, "complete"),
    ("no status", {}, GEN10, SIX[:1], {}, f"?, generations 0/10 (0%), 20 evaluations, 3 members, coverage 3.0%{AGO}"),
    ("the initial batch only", {"status": "complete"}, {"generations": 0, "evaluations": None}, SIX[:1], {},
     "complete, generations 0/0, 20 evaluations, 3 members, coverage 3.0%"),
    ("jsonl metrics", {"status": "complete"}, {"generations": 5, "evaluations": None}, SIX, {"fmt": "jsonl"},
     f"complete, generations 5/5 (100%), {FIGURES}, 10.0 evals/s"),
    ("re-checking its members", {"status": "running"}, {"generations": 5, "evaluations": None}, SIX,
     {"unchecked": True}, f"running, generations 5/5 (100%), {FIGURES}, 10.0 evals/s, re-checking its 13 "
                          f"members (recheck.task){AGO}"),
    # the re-check's row: 13 more evaluations, 11 members kept, 2 s later
    ("re-checked", {"status": "complete"}, {"generations": 5, "evaluations": None}, SIX + [(6, 133, 11, 12.0)],
     {"unchecked": True, "report": True},
     "complete, generations 5/5 (100%), 133 evaluations, 11 members after the re-check, coverage 11.0%, 9.4 evals/s"),
    ("a pace no row gives", {"status": "running"}, GEN10, [(g, 20 * (g + 1), 3, 5.0) for g in range(3)], {},
     f"running, generations 2/10 (20%), 60 evaluations, 3 members, coverage 3.0%{AGO}"),
    ("finished in no time", {"status": "complete"}, GEN10, [(g, 20 * (g + 1), 3, 5.0) for g in range(3)], {},
     "complete, generations 2/10 (20%), 60 evaluations, 3 members, coverage 3.0%"),
    ("a task naming its physics engine", {"status": "complete"}, {"generations": 5, "evaluations": None}, SIX,
     {"task": {"type": "engined", "engine": "mujoco"}},
     f"complete, generations 5/5 (100%), {FIGURES}, engine mujoco, 10.0 evals/s"),
    ("a saved recipe from before the engine", {"status": "complete"}, {"generations": 5, "evaluations": None}, SIX,
     {"task": {"type": "engined"}}, f"complete, generations 5/5 (100%), {FIGURES}, engine pybullet, 10.0 evals/s"),
    ("a task no longer installed", {"status": "complete"}, {"generations": 5, "evaluations": None}, SIX,
     {"task": {"type": "gone"}}, f"complete, generations 5/5 (100%), {FIGURES}, 10.0 evals/s"),
]


@pytest.fixture
def engined(monkeypatch):
    from qdframe.plugins import load_registry
    from qdframe.task import Task

    class Engined(Task):
        status_params = ("engine", "timestep")

        def __init__(self, *, engine: str = "pybullet", timestep: float = 0.025):
            self.engine = engine

    monkeypatch.setitem(load_registry()._entries["task"], "engined", type("E", (), {"obj": Engined, "source": "t"}))
    return Engined


@pytest.mark.parametrize("case, status, budget, rows, more, line", STATUS_CASES, ids=[c[0] for c in STATUS_CASES])
def test_status_lines_against_the_table(tmp_path, engined, case, status, budget, rows, more, line):
    engined.status_params = ("engine",)
    f = tmp_path / "run"
    pid = {"parent": os.getppid(), "dead": _dead_pid()}.get(status.get("pid"))
    status = {**status, **({"pid": pid} if pid else {}),
              **({"host": socket.gethostname() if status["host"] == "here" else status["host"]} if "host" in status else {})}
    status = {k: v for k, v in status.items() if v is not None}
    if case == "a plugin stage":
        f.mkdir()
        (f / "run.json").write_text(json.dumps(status))
    else:
        _hand_run(f, status, budget, rows or [], more.get("fmt", "csv"), more.get("task"))
        if rows is None:
            (f / "metrics.csv").unlink()
    if more.get("unchecked"):
        (f / "container-unchecked.npz").write_bytes(b"")
    if more.get("report"):
        (f / "recheck.json").write_text("{}")
    from qdframe.runs.status import describe

    assert describe(f, now=1_700_000_125.0) == line.format(f=f, pid=pid)


def test_a_task_names_each_of_its_status_params(tmp_path, engined):
    from qdframe.runs.status import describe

    f = _hand_run(tmp_path / "run", {"status": "complete"}, {"generations": 5}, SIX, task={"type": "engined"})
    assert describe(f) == f"complete, generations 5/5 (100%), {FIGURES}, engine pybullet, timestep 0.025, 10.0 evals/s"
    (f / "recipe.yaml").write_text(yaml.safe_dump({"task": "sphere", "budget": {"generations": 5}}))
    assert describe(f) == f"complete, generations 5/5 (100%), {FIGURES}, 10.0 evals/s"


def test_a_running_runs_pace_is_the_median_over_its_last_twenty_rows(tmp_path):
    """Intervals, oldest first: 5 stalls of 1000 s, 9 generations of 3 s, 10 of 1 s (20
    evaluations each). The last 20 rows span the last 19 intervals (9 of 3 s, 10 of 1 s): their
    median is 1 s a generation and 20 evaluations a second. Over 20 intervals it would be 2 s,
    over 21, 3 s."""
    from qdframe.runs.status import PACE_ROWS, describe, run_pace

    assert PACE_ROWS == 20
    steps = [1000.0] * 5 + [3.0] * 9 + [1.0] * 10
    elapsed = np.concatenate([[0.0], np.cumsum(steps)])
    rows = [(g, 20 * (g + 1), 5, t) for g, t in enumerate(elapsed)]
    f = _hand_run(tmp_path / "run", {"status": "running"}, {"generations": 30}, rows)
    line = describe(f, now=1_700_000_125.0)
    assert line == (f"running, generations 24/30 (80%), 500 evaluations, 5 members, coverage 5.0%, 20.0 evals/s, "
                    f"about 6 s left at this pace{AGO}")  # 6 generations at 1 s
    table = [{"generation": g, "evaluations": e, "elapsed_s": t} for g, e, _, t in rows]
    assert run_pace(table, "generation", whole=True) == pytest.approx((480 / 5037.0, 5037.0 / 24))
    # a row that did not advance the budget (a resumed run's repeated generation) gives no step
    table = [{"generation": g, "evaluations": 20 * i, "elapsed_s": 4.0 * i} for i, g in enumerate([0, 1, 1, 2])]
    assert run_pace(table, "generation", whole=False) == pytest.approx((5.0, 4.0))
    table = [{"generation": 0, "evaluations": 20, "elapsed_s": float(i)} for i in range(3)]  # time, no steps
    assert run_pace(table, "generation", whole=False) == pytest.approx((0.0, 0.0))
    assert run_pace(table[:1], "generation", whole=True) is None
    assert run_pace(table[:1], "generation", whole=False) is None


@pytest.mark.parametrize("seconds, text", [
    (0, "0 s"), (0.4, "0 s"), (12.6, "13 s"), (59.4, "59 s"), (59.6, "1 min 00 s"), (60, "1 min 00 s"),
    (61, "1 min 01 s"), (3599, "59 min 59 s"), (3599.6, "1 h 00 min"), (3600, "1 h 00 min"),
    (7325, "2 h 02 min"), (90061, "25 h 01 min"), (float("nan"), "?"),
])
def test_durations_as_status_writes_them(seconds, text):
    from qdframe.runs.status import format_duration

    assert format_duration(seconds) == text


def test_status_of_a_folder_lists_its_runs_in_pipeline_order_then_path_order(tmp_path):
    from qdframe.runs.status import run_folders, status_lines

    root = tmp_path / "out"
    for rel in ("b", "a/seed2", "a/seed1", "x/y/z"):
        _hand_run(root / rel, {"status": "complete"}, {"generations": 5}, SIX)
    assert run_folders(root) == [root / "a" / "seed1", root / "a" / "seed2", root / "b"]  # not three down
    assert run_folders(root / "b") == [root / "b"]
    done = f"complete, generations 5/5 (100%), {FIGURES}, 10.0 evals/s"
    assert status_lines(root) == [f"a/seed1: {done}", f"a/seed2: {done}", f"b: {done}"]
    assert status_lines(root / "b") == [f"{root / 'b'}: {done}"]
    _json(root / "pipeline.json", {"name": "p", "stages": [
        {"name": "b", "folders": ["b"]}, {"name": "c", "folders": ["c"]},
        {"name": "a", "folders": ["a/seed2", "a/seed3"]}]})
    assert status_lines(root) == [f"b: {done}", "c: not started", f"a/seed2: {done}", "a/seed3: not started",
                                  f"a/seed1: {done}"]
    (root / "pipeline.json").write_text("{broken")  # a damaged plan: the folders found, in path order
    assert status_lines(root) == [f"a/seed1: {done}", f"a/seed2: {done}", f"b: {done}"]
    _json(root / "pipeline.json", {"name": "p", "stages": [{"name": "c", "folders": ["c"]}]})
    shutil.rmtree(root / "a")
    shutil.rmtree(root / "b")
    assert status_lines(root) == ["c: not started"]  # planned, none reached; x/y/z three levels down
    assert status_lines(root / "x") == [f"y/z: {done}"]
    for path, message in ((tmp_path / "none", f"{tmp_path / 'none'}: no such folder"),
                          (tmp_path / "r.yaml", f"{tmp_path / 'r.yaml'}: not a folder"),
                          (root / "void", f"{root / 'void'}: no run folders here (none has a run.json)")):
        if path.name == "r.yaml":
            path.write_text("x")
        if path.name == "void":
            (path / "deep" / "er").mkdir(parents=True)
        with pytest.raises(UserError) as err:
            status_lines(path)
        assert str(err.value) == message


# ------------------------------------------------------------------------------------------------
# Reading a run folder
# ------------------------------------------------------------------------------------------------

def _container(folder: Path, stem: str = "container", **extra) -> dict:
    """A final container of 4 slots, slots 0 and 2 filled, with every kind of array a container
    writes: per-slot values, extras, private state, centroids, a scalar and a table of its own."""
    arrays = {
        "container/occupied": np.array([1, 0, 1, 0], dtype=np.uint8),
        "container/genome": np.arange(8.0).reshape(4, 2),
        "container/descriptor": np.arange(8.0).reshape(4, 2) / 10,
        "container/fitness": np.array([-1.0, np.nan, -3.0, np.nan]),
        "container/id": np.array([5, -1, 9, -1]),
        "container/extra/flipped": np.array([True, False, False, False]),
        "container/_thresholds": np.zeros(4),
        "container/centroids": np.zeros((4, 2)),
        "container/count": np.array(7),
        "container/edges": np.zeros(3),
        **extra,
    }
    checkpoint.save(folder / stem, {"generation": 3}, arrays)
    return arrays


def test_load_archive_reads_the_members_of_a_hand_made_container(tmp_path):
    from qdframe.storage.results import load_archive

    run = tmp_path / "run"
    _json(run / "run.json", {"status": "complete"})
    _container(run, **{"population/occupied": np.array([0, 1]), "population/genome": np.array([[1.0], [2.0]])})
    got = load_archive(run)
    assert sorted(got) == ["descriptor", "fitness", "flipped", "genome", "id", "slot"]
    assert got["slot"].tolist() == [0, 2] and got["genome"].tolist() == [[0.0, 1.0], [4.0, 5.0]]
    assert got["descriptor"].tolist() == [[0.0, 0.1], [0.4, 0.5]]
    assert got["fitness"].tolist() == [-1.0, -3.0] and got["id"].tolist() == [5, 9]
    assert got["flipped"].tolist() == [True, False]
    population = load_archive(run, "population")
    assert sorted(population) == ["genome", "slot"] and population["genome"].tolist() == [[2.0]]
    with pytest.raises(UserError) as err:
        load_archive(run, "soft_archive")
    assert str(err.value) == f"{run}: the run has no soft_archive"
    with pytest.raises(UserError) as err:
        load_archive(run, unchecked=True)
    assert str(err.value) == f"{run}: the run was not re-checked (its recipe has no recheck)"
    _container(run, "container-unchecked", **{"container/fitness": np.array([-2.0, 0.0, -4.0, 0.0])})
    assert load_archive(run, unchecked=True)["fitness"].tolist() == [-2.0, -4.0]
    assert load_archive(run)["fitness"].tolist() == [-1.0, -3.0]


def test_check_complete_against_hand_made_folders(tmp_path, monkeypatch):
    from qdframe.storage.results import check_complete, load_archive

    run = tmp_path / "run"
    with pytest.raises(UserError) as err:
        check_complete(run, "inputs.x")
    assert str(err.value) == f"inputs.x: {run} does not exist"
    run.mkdir()
    with pytest.raises(UserError) as err:
        check_complete(run, "inputs.x")
    assert str(err.value) == f"{run}: not a qdframe run folder (no run.json)"
    for status, said in (({"status": "running"}, "running"), ({}, "?"), ({"status": "failed"}, "failed")):
        _json(run / "run.json", status)
        with pytest.raises(UserError) as err:
            check_complete(run, "inputs.x")
        assert str(err.value) == (f"inputs.x: {run} is not a complete run (status: {said}); finish it with "
                                  f"`qdframe resume {run}`")
    _json(run / "run.json", {"status": "complete"})
    missing = (f"inputs.x: {run} says it is complete but its final container (container.npz + .json) is "
               f"missing; run it again (--overwrite)")
    for present in ((), ("npz",), ("json",)):
        for ext in ("npz", "json"):
            (run / f"container.{ext}").unlink(missing_ok=True)
        for ext in present:
            (run / f"container.{ext}").write_bytes(b"")
        with pytest.raises(UserError) as err:
            check_complete(run, "inputs.x")
        assert str(err.value) == missing
    _container(run)
    assert check_complete(run, "inputs.x") == run.resolve()
    monkeypatch.chdir(tmp_path)
    assert check_complete(Path("run"), "w") == run.resolve()  # absolute, for a recipe that names it
    with pytest.raises(UserError) as err:
        load_archive(tmp_path / "nope")
    assert str(err.value) == f"{tmp_path / 'nope'}: {tmp_path / 'nope'} does not exist"


def test_a_run_folders_files_read_or_refused_in_one_line(tmp_path, monkeypatch):
    from qdframe.storage.results import RunDir, process_alive, read_metrics

    run = RunDir(tmp_path / "r")
    assert (run.recipe, run.status, run.checkpoints, run.final, run.unchecked, run.recheck_report) == tuple(
        tmp_path / "r" / n for n in ("recipe.yaml", "run.json", "checkpoints", "container", "container-unchecked",
                                     "recheck.json"))
    assert run.metrics() == tmp_path / "r" / "metrics.csv" and run.metrics("jsonl") == tmp_path / "r" / "metrics.jsonl"
    assert run.checkpoint_stems() == []
    for g in (12, 3, 100):
        _json(run.checkpoints / f"checkpoint-{g:06d}.json", {})
    (run.checkpoints / "checkpoint-000200.npz").write_bytes(b"")  # no .json: not written to the end
    assert [p.name for p in run.checkpoint_stems()] == ["checkpoint-000003", "checkpoint-000012", "checkpoint-000100"]
    with pytest.raises(UserError) as err:
        run.read_status()
    assert str(err.value) == f"{run.path}: not a qdframe run folder (no run.json)"
    run.status.write_text("{")
    with pytest.raises(CheckpointError, match=rf"^{run.status}: unreadable or corrupt \("):
        run.read_status()
    with pytest.raises(UserError) as err:
        run.read_recipe()
    assert str(err.value) == f"{run.path}: no recipe.yaml in the run folder"
    run.recipe.write_text("task: {type: sphere}\nbudget: [1,\n")
    with pytest.raises(CheckpointError) as err:
        run.read_recipe()
    assert str(err.value).startswith(f"{run.recipe}: corrupt, not valid YAML at line 3, column 1: ")
    run.recipe.unlink()
    run.recipe.mkdir()
    with pytest.raises(CheckpointError) as err:
        run.read_recipe()
    assert str(err.value) == f"{run.recipe}: unreadable (Is a directory)"
    with pytest.raises(UserError) as err:
        read_metrics(run.path)
    assert str(err.value) == f"{run.path}: no metrics file in the run folder"
    run.metrics("jsonl").write_text('{"generation": 0, "size": 2}\n\n{"generation": 1, "size": 3}\n')
    assert read_metrics(run.path) == [{"generation": 0, "size": 2}, {"generation": 1, "size": 3}]
    run.metrics("csv").write_text("generation,size\n0,4\n1,5.5\n")  # the csv first
    assert read_metrics(run.path) == [{"generation": 0.0, "size": 4.0}, {"generation": 1.0, "size": 5.5}]

    here = socket.gethostname()
    alive = {"status": "running", "pid": os.getppid(), "host": here}
    assert process_alive(alive)
    for status in ({**alive, "status": "interrupted"}, {**alive, "host": "elsewhere"}, {"status": "running", "host": here},
                   {**alive, "pid": os.getpid()}, {**alive, "pid": _dead_pid()}, {**alive, "pid": str(_dead_pid())}):
        assert not process_alive(status), status
    assert process_alive({**alive, "pid": str(os.getppid())})

    def not_yours(pid, sig):
        raise PermissionError(errno.EPERM, "Operation not permitted")

    monkeypatch.setattr(os, "kill", not_yours)
    assert process_alive(alive)  # another user's process: alive


def test_a_silent_holder_is_looked_at_every_50_ms_for_5_s(tmp_path, monkeypatch):
    """On a clock of its own (no real waiting): the look-again loop's period and its limit."""
    clock = {"now": 100.0, "sleeps": []}

    class Clock:
        @staticmethod
        def monotonic():
            return clock["now"]

        @staticmethod
        def sleep(seconds):
            clock["sleeps"].append(seconds)
            clock["now"] += seconds

    monkeypatch.setattr(lock, "time", Clock)
    assert lock.HOLDER_WAIT == 5.0
    folder = tmp_path / "r"
    fd = _hold(lock_path(folder), None)
    try:
        with pytest.raises(UserError, match="in use by another process"):
            FolderLock(folder).acquire()
    finally:
        os.close(fd)
    assert set(clock["sleeps"]) == {0.05} and 5.0 <= clock["now"] - 100.0 < 5.0 + 0.05 + 1e-9


def test_the_lock_file_is_readable_by_all_and_written_by_its_holder(tmp_path):
    old = os.umask(0o022)
    try:
        with FolderLock(tmp_path / "r"):
            assert os.stat(lock_path(tmp_path / "r")).st_mode & 0o777 == 0o644
    finally:
        os.umask(old)


# (a pipeline file's stages, or the whole file) -> its one-line refusal, after "{path}: "
A = "{name: a, recipe: a.yaml}"
PIPELINE_ERRORS = [
    ("name: x\nstges: []\n", "unknown key 'stges' (keys: name, description, stages)"),
    ("stages: {a: 1}\n", "stages: expected a non-empty list of stages"),
    ("stages: []\n", "stages: expected a non-empty list of stages"),
    ("stages: [a.yaml]\n", "stages[0]: expected a mapping, got 'a.yaml'"),
    (f"stages:\n  - {A}\n  - {{name: b, recipe: a.yaml, sets: []}}\n",
     "stages[1]: unknown key 'sets' (keys: foreach, inputs, name, parallel, params, recipe, set, stage)"),
    ("stages:\n  - {recipe: a.yaml}\n", "stages[0].name: expected a string, got None"),
    ("stages:\n  - {name: a}\n", "stages[0]: give exactly one of 'recipe' or 'stage'"),
    ("stages:\n  - {name: a, recipe: a.yaml, stage: compare}\n", "stages[0]: give exactly one of 'recipe' or 'stage'"),
    ("stages:\n  - {name: a, recipe: a.yaml, inputs: [b]}\n", "stages[0].inputs: expected a mapping of names to strings, got ['b']"),
    (f"stages:\n  - {A}\n  - {{name: b, recipe: a.yaml, inputs: {{x: b}}}}\n", "stages[1].inputs.x: 'b' is not an earlier stage"),
    ("stages:\n  - {name: a, recipe: 3}\n", "stages[0].recipe: expected a string, got 3"),
    ("stages:\n  - {name: a, recipe: nope.yaml, foreach: {seed: []}}\n", "stages[0].recipe: {dir}/nope.yaml does not exist"),
    ("stages:\n  - {name: a, recipe: a.yaml, foreach: {}}\n",
     "stages[0].foreach: expected KEY.PATH: [values] entries, non-empty and of one length (they are zipped)"),
    ("stages:\n  - {name: a, recipe: a.yaml, foreach: {seed: []}}\n",
     "stages[0].foreach: expected KEY.PATH: [values] entries, non-empty and of one length (they are zipped)"),
    ("stages:\n  - {name: a, recipe: a.yaml, foreach: {seed: [1, 2], name: [x]}}\n",
     "stages[0].foreach: expected KEY.PATH: [values] entries, non-empty and of one length (they are zipped)"),
    ("stages:\n  - {name: a, recipe: a.yaml, foreach: {seed: [1, 1]}}\n",
     "stages[0].foreach.seed[1] (folder 'seed1'): 'seed1' is given twice (also at {path}: stages[0].foreach.seed[0] "
     "(folder 'seed1')); each names a folder and must be distinct"),
    ("stages:\n  - {name: a, recipe: a.yaml, parallel: 0}\n", "stages[0].parallel: must be >= 1 (runs at a time), got 0"),
    ("stages:\n  - {name: a, recipe: a.yaml, parallel: two}\n", "stages[0].parallel: expected an integer, got 'two'"),
    ("stages:\n  - {name: a, recipe: a.yaml, set: budget.generations=2}\n",
     "stages[0].set: expected a list of strings, got 'budget.generations=2'"),
    ("stages:\n  - {name: a, stage: compare, params: [1]}\n", "stages[0].params: expected a mapping of names to any value, got [1]"),
    (f"stages:\n  - {A}\n  - {A}\n", "stages[1].name: 'a' is given twice (also at {path}: stages[0].name); each "
                                    "names a folder and must be distinct"),
    ("stages:\n  - {name: pipeline.json, recipe: a.yaml}\n",
     "stages[0].name: 'pipeline.json' cannot name a folder: 'pipeline.json' is a file the command writes beside it"),
    ("stages:\n  - {name: Qdframe-Output.json, recipe: a.yaml}\n",
     "stages[0].name: 'Qdframe-Output.json' cannot name a folder: 'qdframe-output.json' is a file the command "
     "writes beside it"),
    ("name: [x]\nstages:\n  - {name: a, recipe: a.yaml}\n", "name: expected a string, got ['x']"),
]


@pytest.mark.parametrize("text, message", PIPELINE_ERRORS, ids=[m[:40] for _, m in PIPELINE_ERRORS])
def test_pipeline_files_refused_against_the_table(tmp_path, text, message):
    from qdframe.runs.pipeline import load_pipeline

    (tmp_path / "a.yaml").write_text(A_RECIPE)
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(RecipeError) as err:
        load_pipeline(path)
    assert str(err.value) == f"{path}: " + message.format(dir=tmp_path, path=path)


def test_a_pipeline_file_read(tmp_path):
    from qdframe.runs.pipeline import is_pipeline, load_pipeline

    (tmp_path / "a.yaml").write_text(A_RECIPE)
    (tmp_path / "sub").mkdir()
    path = tmp_path / "sub" / "p.yaml"
    path.write_text("description: d\nstages:\n"
                    "  - {name: a, recipe: ../a.yaml, foreach: {task.shift: [0.0, 0.5], seed: [3, 4]}, parallel: 2}\n"
                    "  - {name: c, stage: compare, inputs: {x: a}, params: {statistic: mean}}\n")
    name, stages = load_pipeline(path)
    assert name == "p"  # the file's name without a name: key
    a, c = stages
    assert (a.name, a.recipe, a.component, a.overrides, a.inputs, a.params, a.parallel) == (
        "a", tmp_path / "a.yaml", None, [], {}, {}, 2)
    assert a.folders(tmp_path / "o") == [tmp_path / "o" / "a" / "shift0.0", tmp_path / "o" / "a" / "shift0.5"]
    assert a.items() == [{"task.shift": 0.0, "seed": 3}, {"task.shift": 0.5, "seed": 4}]
    assert (c.recipe, c.component, c.inputs, c.params, c.parallel, c.foreach) == (
        None, "compare", {"x": "a"}, {"statistic": "mean"}, 1, None)
    assert c.folders(tmp_path / "o") == [tmp_path / "o" / "c"] and c.items() == [None]
    assert is_pipeline({"stages": []}) and not is_pipeline({"task": {}})


def test_a_pipelines_folders_inputs_and_its_validation(tmp_path, note_stage):
    from qdframe.runs.pipeline import load_pipeline, run_pipeline, stage_inputs, validate_pipeline

    root = tmp_path / "p"
    root.mkdir()
    for name, text in (("a.yaml", A_RECIPE), ("b.yaml", B_RECIPE), ("p.yaml", PIPELINE), ("note.txt", "x"),
                       ("m.txt", "y")):
        (root / name).write_text(text)
    _, stages = load_pipeline(root / "p.yaml")
    assert stage_inputs(stages, stages[1], {"a": ["/o/a"]}) == {"init": "/o/a"}
    assert stage_inputs(stages, stages[4], {"n": ["/o/n"]}) == {"src": "/o/n"}
    fanned = [s for s in stages if s.name == "d"][0]
    fanned.inputs = {}
    stages[4].inputs = {"all": "d"}  # a foreach stage's input: all its folders
    assert stage_inputs(stages, stages[4], {"d": ["/o/d/seed1", "/o/d/seed2"]}) == {"all": ["/o/d/seed1", "/o/d/seed2"]}
    assert validate_pipeline(root / "p.yaml") == ["a: ok", "b: ok", "d: ok", "n: ok", "m: ok"]
    logs = []
    out = run_pipeline(root / "p.yaml", root / "out", progress=False, until="b", log=logs.append)
    assert out == root / "out" and _did(logs) == {"a": "ran", "b": "ran"}
    assert json.loads((out / "pipeline.json").read_text()) == {"name": "table", "stages": [
        {"name": "a", "folders": ["a"]}, {"name": "b", "folders": ["b"]}, {"name": "d", "folders": ["d/seed1", "d/seed2"]},
        {"name": "n", "folders": ["n"]}, {"name": "m", "folders": ["m"]}]}
    assert sorted(os.listdir(out)) == ["a", "b", "pipeline.json"]
    logs.clear()
    run_pipeline(root / "p.yaml", root / "out", progress=False, log=logs.append)
    assert _did(logs) == {**ALL_REUSED, "d/seed1": "ran", "d/seed2": "ran", "n": "ran", "m": "ran"}
    doc = json.loads((out / "n" / "run.json").read_text())
    assert set(doc) == {"status", "stage", "stage_hash"} and (doc["status"], doc["stage"]) == ("complete", "note")
    assert (out / "n" / "note.txt").read_text() == "hi x ['src']"
    with pytest.raises(UserError) as err:  # another pipeline's output
        (root / "q.yaml").write_text(PIPELINE.replace("name: table", "name: other"))
        run_pipeline(root / "q.yaml", root / "out", progress=False, log=logs.append)
    assert str(err.value) == (f"{root / 'out'}: exists and holds a pipeline's output; use --overwrite to replace it, "
                              f"or choose another output folder")
    (root / "q.yaml").write_text(PIPELINE.replace("name: table", "name: other\ndescription: \"takes\\n   a  while\""))
    logs.clear()
    run_pipeline(root / "q.yaml", root / "out", progress=False, overwrite=True, log=logs.append)
    assert logs[0] == "other: takes a while"  # said first, on one line
    assert [line.split(": ")[2] for line in logs[1:]] == ["a ran", "b ran", "d/seed1 ran, d/seed2 ran", "n ran", "m ran"]
    assert json.loads((out / "pipeline.json").read_text())["name"] == "other"
    (out / "pipeline.json").write_text("{")  # a damaged pipeline.json: not known to be this pipeline's
    with pytest.raises(UserError, match="exists and holds a pipeline's output; use --overwrite"):
        run_pipeline(root / "q.yaml", root / "out", progress=False, log=logs.append)


def test_a_plugin_stage_refusing_its_params_names_them(tmp_path):
    from qdframe.runs.pipeline import run_pipeline, validate_pipeline

    (tmp_path / "a.yaml").write_text(A_RECIPE)
    path = tmp_path / "p.yaml"
    path.write_text("stages:\n  - {name: a, recipe: a.yaml}\n  - {name: c, stage: compare, inputs: {x: a}, "
                    "params: {generation: -1}}\n")
    for call in (lambda: validate_pipeline(path), lambda: run_pipeline(path, tmp_path / "o", progress=False,
                                                                       log=lambda line: None)):
        with pytest.raises(RecipeError) as err:
            call()
        assert str(err.value) == f"{path}: c.params: generation must be >= 0, got -1"
    assert sorted(os.listdir(tmp_path / "o")) == ["a", "pipeline.json"]  # the stage before it ran and is kept


def test_a_stage_of_runs_in_parallel_hands_them_to_a_pool_of_at_most_one_process_a_run(tmp_path, monkeypatch):
    """parallel: N runs a foreach stage's runs N at a time in a spawned process pool; here the
    pool is one that runs them in this process in turn (a real pool's processes can outlive its
    `with` block on a busy machine, to be reaped by whoever waits for any child), so what is
    checked is what goes to it and what comes back."""
    from qdframe.runs import pipeline
    from qdframe.runs.pipeline import run_pipeline

    pools = []

    class Pool:
        def __init__(self, method, n):
            pools.append((method, n))

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def map(self, fn, jobs):
            pools[-1] += (len(jobs),)
            return [fn(job) for job in reversed(jobs)][::-1]  # in another order, returned in job order

    class Context:
        def __init__(self, method):
            self.method = method

        def Pool(self, n):
            return Pool(self.method, n)

    monkeypatch.setattr(pipeline.mp, "get_context", Context)
    (tmp_path / "a.yaml").write_text(A_RECIPE)
    for parallel, seeds in ((1, [1, 2]), (2, [1, 2]), (3, [1, 2]), (4, [1])):
        (tmp_path / "p.yaml").write_text(
            f"name: par\nstages:\n  - {{name: d, recipe: a.yaml, foreach: {{seed: {seeds}}}, parallel: {parallel}}}\n")
        logs = []
        run_pipeline(tmp_path / "p.yaml", tmp_path / f"o{parallel}", progress=False, log=logs.append)
        assert logs == ["par: stage d: " + ", ".join(f"d/seed{s} ran" for s in seeds)]
    assert pools == [("spawn", 2, 2), ("spawn", 2, 2)]  # parallel 2 and 3: at most one process a run; one run: no pool
    for seed in (1, 2):
        one, two = tmp_path / "o1" / "d" / f"seed{seed}", tmp_path / "o3" / "d" / f"seed{seed}"
        assert _untimed(_rows(one)) == _untimed(_rows(two))
        a, b = _archive(one), _archive(two)
        assert all(np.array_equal(a[k], b[k]) for k in a)
    (tmp_path / "o3" / "d" / "seed2" / "run.json").write_text(json.dumps(
        {**json.loads((tmp_path / "o3" / "d" / "seed2" / "run.json").read_text()), "status": "interrupted"}))
    logs = []
    (tmp_path / "p.yaml").write_text("name: par\nstages:\n  - {name: d, recipe: a.yaml, foreach: {seed: [1, 2]}, parallel: 3}\n")
    run_pipeline(tmp_path / "p.yaml", tmp_path / "o3", progress=False, log=logs.append)
    assert logs == ["par: stage d: d/seed1 reused, d/seed2 resumed"]  # each run's own answer, in order


def test_the_first_batch_check_on_its_own(tmp_path):
    """Straight from a batch's statuses: one individual is a first batch too, and failures with
    no message say so."""
    from types import SimpleNamespace

    from qdframe.runs.run import Runner
    from qdframe.task import Evaluation, Status

    me = SimpleNamespace(run=SimpleNamespace(path=tmp_path / "o"), recipe={"task": {"type": "t"}})
    head = f"{tmp_path / 'o'}: none of the "
    tail = "; the task's settings (t) cannot give one, so the run stops here and keeps nothing"
    one = Evaluation(np.zeros(1), np.zeros((1, 2)), valid=np.zeros(1, bool))
    with pytest.raises(UserError) as err:
        Runner.check_first_batch(me, one, np.array([Status.INVALID]), {})
    assert str(err.value) == head + "1 individuals of the first batch gave a usable result (the task gives no reason)" + tail
    two = Evaluation(np.zeros(2), np.zeros((2, 2)))
    with pytest.raises(UserError) as err:
        Runner.check_first_batch(me, two, np.array([Status.FAILED, Status.FAILED]), {0: "", 1: " \n "})
    assert str(err.value) == head + "2 individuals of the first batch gave a usable result (2 failed, the commonest " \
                                    "error: no message)" + tail
    Runner.check_first_batch(me, two, np.array([Status.FAILED, Status.OK]), {0: "x"})  # one usable: on it goes
    empty = SimpleNamespace(valid=np.zeros(0, bool), extras={})  # an empty batch: nothing to judge
    Runner.check_first_batch(me, empty, np.zeros(0, dtype=np.int8), {})


def test_the_marker_is_a_status_file_written_without_a_fsync(tmp_path, monkeypatch):
    """As checkpoint.atomic_write_bytes says of status files: a fsync can stall for seconds on a
    busy disk, so claiming and finishing a folder never waits for one."""
    synced = []
    monkeypatch.setattr(os, "fsync", lambda fd: synced.append(fd))
    with OutputFolder(tmp_path / "o", "report"):
        (tmp_path / "o" / "x").write_text("x")
    assert json.loads((tmp_path / "o" / MARKER).read_text()) == {"kind": "report", "complete": True}
    assert synced == []


def test_a_backup_gone_before_the_command_produced_something_is_no_error(tmp_path):
    p = tmp_path / "o"
    _json(p / MARKER, {"kind": "plan", "complete": True})
    with OutputFolder(p, "plan", overwrite=True) as out:
        shutil.rmtree(tmp_path / f".o.replaced-{os.getpid()}")  # cleared by hand meanwhile
        out.produced()
        out.produced()  # twice: nothing more to do
    assert sorted(os.listdir(tmp_path)) == ["o"]


def test_a_command_that_removed_its_own_new_folder_fails_with_its_own_error(tmp_path):
    with pytest.raises(RuntimeError, match="boom"):
        with OutputFolder(tmp_path / "o", "report"):
            shutil.rmtree(tmp_path / "o")
            raise RuntimeError("boom")
    assert os.listdir(tmp_path) == []
    _json(tmp_path / "o" / MARKER, {"kind": "plan", "complete": True})
    with pytest.raises(RuntimeError, match="boom"):  # and the folder it replaced comes back
        with OutputFolder(tmp_path / "o", "plan", overwrite=True):
            shutil.rmtree(tmp_path / "o")
            raise RuntimeError("boom")
    assert tree(tmp_path / "o") == {MARKER: json.dumps({"kind": "plan", "complete": True}).encode()}


def test_a_refusal_without_a_hint_names_only_the_flag(tmp_path):
    _json(tmp_path / "o" / MARKER, {"kind": "plan", "complete": True})
    with pytest.raises(UserError) as err:
        with OutputFolder(tmp_path / "o", "plan"):
            pass
    assert str(err.value) == (f"{tmp_path / 'o'}: exists and holds the output of `qdframe plan`; use --overwrite to "
                              f"replace it, or choose another output folder")


def test_a_run_is_resumed_with_the_qd_offset_it_was_started_with(tmp_path):
    """The offset is checked against the task's lowest fitness when a run starts, not when it is
    resumed (a newer task may declare another lowest fitness): here set above it in recipe.yaml
    after the start (outputs are not part of the recipe hash)."""
    from qdframe.runs.run import resume_run

    out = _interrupted(tmp_path, 8)
    text = (out / "recipe.yaml").read_text()
    assert "qd_offset: null" in text
    (out / "recipe.yaml").write_text(text.replace("qd_offset: null", "qd_offset: 1.0"))
    resume_run(out, progress=False)
    rows, final = _rows(out), _archive(out)
    assert rows[-1]["qd_score"] == pytest.approx(np.sum(final["fitness"] - 1.0))
