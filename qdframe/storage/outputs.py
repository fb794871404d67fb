"""Output folders: how every command that writes a folder claims it, so that no command damages
or silently reuses a folder it did not make, and a failed attempt leaves nothing in the way.

Each output folder has a kind: ``run`` (known by its run.json), ``pipeline`` (its
pipeline.json) or a kind named by the command (``plan``, ``report``, ``compare``, ``replay``,
``layer1-study``, a plugin's own), recorded in ``qdframe-output.json`` with whether the command
finished. ``OutputFolder(path, kind, ...)`` is a context manager around the command's work:

- a missing or empty folder is created;
- an existing folder of the same kind is reused only when the command says so (``reuse``: a
  pipeline resuming its stages), or when it is an unfinished output of the same kind (a failed
  attempt), which is replaced;
- any other existing folder is refused with one line naming it, what it holds and the flag
  that replaces it (``--overwrite``); a folder that is not a qdframe output is never replaced,
  nor one that holds an input of the command;
- with ``--overwrite`` the old folder is moved aside and deleted only once the command has
  produced something (``produced()``, or a clean exit): a command that fails before that
  leaves the old folder as it was, and a new folder it created is removed;
- the command is the folder's only writer while it holds the claim (``lock.FolderLock``): a
  second command writing the same folder is refused, naming the process that holds it;
- a folder that cannot be written (read-only, or its parent) is refused before any work.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

from qdframe.storage.checkpoint import atomic_write_text
from qdframe.errors import UserError
from qdframe.storage.lock import FolderLock

MARKER = "qdframe-output.json"
PIPELINE_FILE = "pipeline.json"  # a pipeline's folder: its name and stages
NAMES = {"run": "a qdframe run", "pipeline": "a pipeline's output", "stage": "a pipeline stage's output"}


def folder_kind(path: str | Path) -> str | None:
    """The kind of qdframe output in the folder at path; None if it holds none (or is missing)."""
    path = Path(path)
    try:
        return json.loads((path / MARKER).read_text())["kind"]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    if (path / "pipeline.json").exists():
        return "pipeline"
    if (path / "run.json").exists():
        try:
            return "stage" if "stage" in json.loads((path / "run.json").read_text()) else "run"
        except (OSError, ValueError):
            return "run"
    if (path / "summary.json").exists() and (path / "plan.yaml").exists():
        return "plan"  # made before output folders were marked
    if path.name == "report" and (path.parent / "run.json").exists():
        return "report"
    return None


def is_finished(path: Path) -> bool:
    """Whether the marked output at path (any kind but a run or stage, which are resumed, never
    stale) was finished by its command."""
    try:
        return bool(json.loads((path / MARKER).read_text()).get("complete", True))
    except (OSError, ValueError):
        return True  # legacy outputs were written only by commands that finished


def describe_kind(kind: str) -> str:
    return NAMES.get(kind, f"the output of `qdframe {kind}`")


class OutputFolder:
    """Claim ``path`` for output of ``kind`` (see the module docstring).

    overwrite: replace an existing qdframe output (the user's ``--overwrite``).
    reuse: an existing finished-or-not folder of the same kind is the documented thing to continue
        (``reused`` is then True); otherwise only an unfinished one of the same kind is replaced.
    inputs: folders the command reads; an output that holds one is never replaced.
    hint: what to say besides --overwrite when refusing (e.g. "`qdframe resume RUN` continues it").
    marker: write qdframe-output.json (False for kinds known by their own files: runs, pipelines).
    """

    def __init__(self, path: str | Path, kind: str, *, overwrite: bool = False, reuse: bool = False,
                 inputs: tuple | list = (), hint: str = "", marker: bool = True) -> None:
        self.path, self.kind, self.marker = Path(path), kind, marker
        self.overwrite, self.reuse, self.inputs, self.hint = overwrite, reuse, list(inputs), hint
        self.created = self.reused = False
        self._backup: Path | None = None
        self._produced = False
        self._lock = FolderLock(self.path)

    # -- claiming ----------------------------------------------------------------------------
    def __enter__(self) -> "OutputFolder":
        path = self.path
        if path.exists() and not path.is_dir():
            raise UserError(f"{path}: exists and is not a folder; choose another output folder")
        self._lock.acquire()  # from here on, the only writer: the checks below cannot race
        try:
            if path.is_dir() and not os.access(path, os.W_OK | os.X_OK):
                raise UserError(f"{path}: cannot be written (no permission, or a read-only file "
                                f"system); choose another output folder")
            if path.is_dir() and any(path.iterdir()):
                self._existing(path)
            if not self.reused:
                try:
                    path.mkdir(parents=True, exist_ok=True)
                except OSError as exc:
                    raise UserError(f"{path}: cannot be made ({exc.strerror}); choose another "
                                    f"output folder") from None
                self.created = True
                if self.marker:
                    self._write_marker(complete=False)
        except BaseException:
            self._lock.release()
            raise
        return self

    def _existing(self, path: Path) -> None:
        kind = folder_kind(path)
        if kind is None:
            raise UserError(f"{path}: exists and is not a qdframe output folder; qdframe replaces "
                            f"only folders it made: choose another output folder")
        if kind == self.kind and self.reuse:
            self.reused = True
            return
        stale = kind == self.kind and kind not in ("run", "stage") and not is_finished(path)
        if not (self.overwrite or stale):
            hint = f" {self.hint}," if self.hint and kind == self.kind else ""
            raise UserError(f"{path}: exists and holds {describe_kind(kind)};{hint} use --overwrite "
                            f"to replace it, or choose another output folder")
        held = [p for p in self.inputs if _inside(Path(p), path)]
        if held:
            raise UserError(f"{path}: holds this command's input {held[0]}; choose another output folder")
        if _inside(Path.cwd(), path):
            raise UserError(f"{path}: holds the working directory; choose another output folder")
        self._backup = path.with_name(f".{path.name}.replaced-{os.getpid()}")
        if self._backup.exists():
            shutil.rmtree(self._backup)
        path.rename(self._backup)

    def _write_marker(self, complete: bool) -> None:
        atomic_write_text(self.path / MARKER, json.dumps({"kind": self.kind, "complete": complete}),
                          durable=False)

    # -- finishing ---------------------------------------------------------------------------
    def produced(self) -> None:
        """The command has produced something worth keeping: the replaced folder goes for good,
        and a failure from now on keeps the new folder (resumable, for a run)."""
        self._produced = True
        if self._backup is not None:
            shutil.rmtree(self._backup, ignore_errors=True)
            self._backup = None

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            self._finish(exc_type is None)
        finally:
            self._lock.release()

    def _finish(self, ok: bool) -> None:
        if ok:
            if self.marker:
                self._write_marker(complete=True)
            self.produced()
            return
        if self._produced or not self.created:
            return
        shutil.rmtree(self.path, ignore_errors=True)
        if self._backup is not None:
            self._backup.rename(self.path)
            self._backup = None


def _inside(path: Path, folder: Path) -> bool:
    """Whether path is folder or lies inside it (symbolic links resolved)."""
    return path.resolve().is_relative_to(folder.resolve())
