"""User-given names that become folder names: a stage, a ``foreach`` value, a plan variant, a run.

A name that becomes part of a path must be one plain folder name, so that it can never reach
outside the folder it is given: a non-empty string with no ``/`` or ``\\``, not ``.`` or ``..``,
no leading dot (hidden, and where qdframe keeps its own files), no control characters, at most
255 bytes. Where names share a folder they must differ (also in case, for file systems that
ignore it), and none may be one of the files the command writes there (``reserved``).
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable

from qdframe.errors import RecipeError

MAX_BYTES = 255  # the longest file name of common file systems (ext4, APFS, NTFS)


def folder_name_problem(name: object) -> str | None:
    """Why ``name`` cannot be a folder name (a phrase), or None if it can."""
    if not isinstance(name, str):
        return f"must be a string, got {type(name).__name__}"
    if not name.strip():
        return "must not be empty"
    if name in (".", ".."):
        return "must not be '.' or '..'"
    if "/" in name or "\\" in name:
        return "must not contain '/' or '\\'"
    if name.startswith("."):
        return "must not start with '.'"
    bad = next((c for c in name if unicodedata.category(c) == "Cc"), None)  # C0, DEL and C1
    if bad is not None:
        return f"must not contain control characters (found {bad!r})"
    if name != name.strip():
        return "must not start or end with spaces"
    if len(name.encode("utf-8")) > MAX_BYTES:
        return f"must be at most {MAX_BYTES} bytes long"
    return None


def check_folder_name(name: object, where: str) -> str:
    """name if it can be a folder name; else RecipeError '<where>: <name> cannot name a folder: ...'."""
    problem = folder_name_problem(name)
    if problem is not None:
        raise RecipeError(f"{where}: {name!r} cannot name a folder: it {problem}")
    return name  # type: ignore[return-value]


def check_folder_names(names: Iterable[tuple[str, object]], reserved: Iterable[str] = ()) -> None:
    """Each (where, name) a folder name, all distinct (case ignored) and none in ``reserved``."""
    seen: dict[str, tuple[str, str]] = {}
    taken = {r.casefold(): r for r in reserved}
    for where, name in names:
        check_folder_name(name, where)
        key = name.casefold()  # type: ignore[union-attr]
        if key in taken:
            raise RecipeError(f"{where}: {name!r} cannot name a folder: {taken[key]!r} is a file "
                              f"the command writes beside it")
        if key in seen:
            first_where, first = seen[key]
            if first == name:
                raise RecipeError(f"{where}: {name!r} is given twice (also at {first_where}); each names "
                                  f"a folder and must be distinct")
            raise RecipeError(f"{where}: {name!r} and {first!r} ({first_where}) differ only in case and "
                              f"would share a folder where case is ignored; each must be distinct")
        seen[key] = (where, name)  # type: ignore[assignment]
