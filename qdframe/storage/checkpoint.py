"""Versioned, pickle-free files written atomically: ``.npz`` arrays plus ``.json`` metadata.

A file is written beside its destination and moved over it with ``os.replace`` after fsync, so
a crash never leaves a half-written file in place of a good one. A checkpoint is a pair
NAME.npz + NAME.json; the JSON (written last) records the npz's sha256, so a damaged or
mismatched pair is detected and refused; the JSON also records the sha256 of its own content
(``meta_sha256``), so metadata edited by hand (a generation moved, a counter changed) is refused
too, rather than resumed into a run that differs from the one that was saved.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from pathlib import Path

import numpy as np

from qdframe.errors import CheckpointError

FORMAT = "qdframe-checkpoint"
VERSION = 1


def atomic_write_bytes(path: Path, data: bytes, *, durable: bool = True) -> None:
    """Write data to path through a temporary file moved over it: another process (or one that
    reads after a crash of this one) sees the old file or the new, never a part. ``durable``:
    fsync the file and its folder first, so the new file also survives a power loss (for
    checkpoints; a status file is written without, since a fsync can stall for seconds on a
    busy disk, and one must not delay the answer to a Ctrl-C)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            if durable:
                f.flush()
                os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    if durable:
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)


def atomic_write_text(path: Path, text: str, *, durable: bool = True) -> None:
    atomic_write_bytes(path, text.encode(), durable=durable)


def save(stem: Path, meta: dict, arrays: dict[str, np.ndarray]) -> None:
    """Write stem.npz then stem.json (the commit marker)."""
    buf = io.BytesIO()
    np.savez(buf, **{k: np.asarray(v) for k, v in arrays.items()})
    data = buf.getvalue()
    atomic_write_bytes(stem.with_suffix(".npz"), data)
    doc = json.loads(json.dumps({"format": FORMAT, "version": VERSION,
                                 "npz_sha256": hashlib.sha256(data).hexdigest(), **meta}))
    doc["meta_sha256"] = _meta_digest(doc)
    atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=True))


def _meta_digest(doc: dict) -> str:
    """sha256 of a checkpoint's metadata as JSON reads it back, its own digest left out."""
    body = {k: v for k, v in doc.items() if k != "meta_sha256"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def load(stem: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """(meta, arrays) of the pair at stem; CheckpointError if missing, corrupt or foreign."""
    jpath, npath = stem.with_suffix(".json"), stem.with_suffix(".npz")
    try:
        meta = json.loads(jpath.read_text())
    except FileNotFoundError:
        raise CheckpointError(f"{jpath}: missing") from None
    except (OSError, ValueError) as exc:
        raise CheckpointError(f"{jpath}: unreadable or corrupt ({exc})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise CheckpointError(f"{jpath}: not a qdframe checkpoint")
    if meta.get("version") != VERSION:
        raise CheckpointError(f"{jpath}: format version {meta.get('version')}, this qdframe "
                              f"reads version {VERSION}")
    if "meta_sha256" in meta and meta["meta_sha256"] != _meta_digest(meta):  # older ones have none
        raise CheckpointError(f"{jpath}: edited after it was written (its checksum does not match "
                              f"its content); a checkpoint cannot be changed by hand: resume from "
                              f"an earlier one (delete this pair) or start the run again")
    try:
        data = npath.read_bytes()
    except FileNotFoundError:
        raise CheckpointError(f"{npath}: missing (its metadata {jpath.name} exists)") from None
    if hashlib.sha256(data).hexdigest() != meta.get("npz_sha256"):
        raise CheckpointError(f"{npath}: corrupt (checksum does not match {jpath.name})")
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except Exception as exc:  # a checksum-valid file that numpy cannot read
        raise CheckpointError(f"{npath}: unreadable ({exc})") from None
    return meta, arrays
