"""One writer per folder: an exclusive lock a command takes before it writes a run, pipeline or
plan folder, whether the folder exists yet or not.

The lock is ``PARENT/.NAME.qdframe-lock`` beside the folder (so it holds across the folder being
made, moved aside by ``--overwrite`` and replaced), locked with ``flock`` and holding the pid,
host and command of its holder. A second writer is refused at once, in one line naming the
folder and the process that holds it. The kernel releases the lock of a process that ends in
any way, so a lock file left by a killed process is taken over, and said so. The holder removes
the file when it lets go.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import socket
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from qdframe.errors import UserError

SUFFIX = ".qdframe-lock"
HOLDER_WAIT = 5.0  # s to look again for a holder that has locked but not yet written its record


def lock_path(folder: str | Path) -> Path:
    """Where the lock of folder lives: beside it, hidden."""
    folder = Path(os.path.abspath(folder))
    return folder.with_name(f".{folder.name}{SUFFIX}")


class FolderLock:
    """``with FolderLock(folder):`` the calling process is the folder's only qdframe writer.

    UserError if another process holds it, or the folder's parent cannot be written."""

    def __init__(self, folder: str | Path, log=None) -> None:
        self.folder = Path(folder)
        self.path = lock_path(folder)
        self.log = log if log is not None else (lambda line: print(line, file=sys.stderr))
        self._fd: int | None = None

    def __enter__(self) -> "FolderLock":
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def acquire(self) -> None:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"{self.folder}: cannot be made ({exc.strerror}: {exc.filename})") from None
        end = time.monotonic() + HOLDER_WAIT
        while True:
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise UserError(f"{self.folder}: cannot write beside it in {self.path.parent} "
                                f"({exc.strerror}); choose a folder you can write to") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                os.close(fd)
                if exc.errno not in (errno.EAGAIN, errno.EWOULDBLOCK, errno.EACCES):
                    raise UserError(f"{self.folder}: cannot lock {self.path} ({exc.strerror})") from None
                holder = self._holder()
                if holder.get("pid") is None and time.monotonic() < end:
                    time.sleep(0.05)  # it has only just taken the lock, or is letting go: look again
                    continue
                raise UserError(f"{self.folder}: in use by {describe(holder)}; one command "
                                f"writes a folder at a time: wait for it to end, or stop it") from None
            if self._same_file(fd):
                break
            os.close(fd)  # the holder let go and removed the file; lock the new one
        previous = _read(fd)
        self._fd = fd
        if previous.get("pid") is not None:  # the holder ended without letting go: killed
            self.log(f"qdframe: {self.folder}: taking over the lock left by {describe(previous)}, "
                     f"which has ended")
        doc = {"pid": os.getpid(), "host": socket.gethostname(), "command": " ".join(sys.argv),
               "since": datetime.now(timezone.utc).isoformat(timespec="seconds")}
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(doc).encode(), 0)

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            if self._same_file(self._fd):
                self.path.unlink()
        except OSError:
            pass
        finally:
            os.close(self._fd)  # closing lets go of the flock
            self._fd = None

    def _same_file(self, fd: int) -> bool:
        """Whether the open lock file fd is still the one at self.path (not removed and re-made)."""
        try:
            here = os.stat(self.path)
        except FileNotFoundError:
            return False
        mine = os.fstat(fd)
        return (here.st_ino, here.st_dev) == (mine.st_ino, mine.st_dev)

    def _holder(self) -> dict:
        """The holder's record ({} if it has not written it yet, or has just let go)."""
        try:
            return json.loads(self.path.read_text() or "{}")
        except (OSError, ValueError):
            return {}


def describe(holder: dict) -> str:
    """'process 123 on host (qdframe run ..., since ...)' from a lock file's record."""
    if holder.get("pid") is None:
        return "another process"
    what = f"process {holder['pid']} on {holder.get('host', '?')}"
    extra = [x for x in (holder.get("command"), f"since {holder['since']}" if holder.get("since") else None) if x]
    return what + (f" ({', '.join(extra)})" if extra else "")


def _read(fd: int) -> dict:
    try:
        text = os.pread(fd, 65536, 0).decode()
        return json.loads(text) if text.strip() else {}
    except (OSError, ValueError):
        return {}
