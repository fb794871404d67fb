"""qdframe/storage/lock.py's edges that tests/test_lock.py and tests/test_run_machinery_cases.py leave
open, each against what the module's docstring promises, written out here: the take-over line
goes to stderr by default, a lock two missing folders deep makes them, a release before any
acquire does nothing, and a lock file removed under the taker is locked again (not held
unlinked)."""

from __future__ import annotations

import json
import os

from qdframe.storage.lock import FolderLock, lock_path


def test_the_take_over_line_goes_to_stderr_by_default(tmp_path, capsys):
    folder = tmp_path / "run"
    # a record left by a process that ended without letting go: the file exists, nobody flocks it
    lock_path(folder).write_text(json.dumps({"pid": 4242, "host": "elsewhere", "command": "qdframe run r.yaml"}))
    with FolderLock(folder):
        pass
    out, err = capsys.readouterr()
    assert out == ""
    assert err == (f"qdframe: {folder}: taking over the lock left by process 4242 on elsewhere "
                   f"(qdframe run r.yaml), which has ended\n")


def test_a_lock_below_missing_folders_makes_them(tmp_path):
    folder = tmp_path / "a" / "b" / "run"
    with FolderLock(folder) as lock:
        assert (tmp_path / "a" / "b").is_dir() and lock.path == tmp_path / "a" / "b" / ".run.qdframe-lock"
        assert json.loads(lock.path.read_text())["pid"] == os.getpid()
    assert not lock.path.exists()


def test_a_release_before_any_acquire_does_nothing(tmp_path):
    lock = FolderLock(tmp_path / "run")
    lock.release()
    lock.release()
    assert not lock.path.exists()


def test_a_lock_file_removed_under_the_taker_is_locked_again(tmp_path, monkeypatch):
    """Between open and flock the holder may let go and remove the file: the taker's fd is then
    an unlinked file, so it closes it and locks the file at the path anew."""
    lock = FolderLock(tmp_path / "run")
    real = FolderLock._same_file
    calls = []

    def first_removed(self, fd):
        calls.append(fd)
        if len(calls) == 1:  # the file the taker opened is removed before it checks
            os.unlink(self.path)
        return real(self, fd)

    monkeypatch.setattr(FolderLock, "_same_file", first_removed)
    lock.acquire()
    try:
        assert len(calls) == 2  # checked twice: the removed file, then the new one
        assert lock.path.exists() and json.loads(lock.path.read_text())["pid"] == os.getpid()
        st = os.stat(lock.path)
        assert (st.st_ino, st.st_dev) == (os.fstat(lock._fd).st_ino, os.fstat(lock._fd).st_dev)
    finally:
        monkeypatch.setattr(FolderLock, "_same_file", real)
        lock.release()
    assert not lock.path.exists()


def test_same_file_is_false_once_the_path_is_gone(tmp_path):
    lock = FolderLock(tmp_path / "run")
    fd = os.open(lock.path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        assert lock._same_file(fd)
        os.unlink(lock.path)
        assert not lock._same_file(fd)
    finally:
        os.close(fd)
