"""The import paths of modules moved when the package was regrouped into concept folders.

``import qdframe.run`` (and ``from qdframe.results import RunDir``, ``qdframe.emitters.schedulers``)
still works: it gives the module at its new place, the same object, with a DeprecationWarning
naming that place. Checkpoints pickled before the move load unchanged. One table, for the core
and for plugins (which call :func:`alias` with their own); :func:`renamed` does the same for
names renamed inside a module.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

MOVED = {
    "qdframe.selectors": "qdframe.operators.selectors",
    "qdframe.scores": "qdframe.operators.scores",
    "qdframe.variation": "qdframe.operators.variation",
    "qdframe.emitters.schedulers": "qdframe.schedulers",
    "qdframe.checkpoint": "qdframe.storage.checkpoint",
    "qdframe.results": "qdframe.storage.results",
    "qdframe.lock": "qdframe.storage.lock",
    "qdframe.outputs": "qdframe.storage.outputs",
    "qdframe.names": "qdframe.storage.names",
    "qdframe.cache": "qdframe.executors.cache",
    "qdframe.recipe": "qdframe.recipes.recipe",
    "qdframe.schema": "qdframe.recipes.schema",
    "qdframe.build": "qdframe.recipes.build",
    "qdframe.reference": "qdframe.cli.reference",
    "qdframe.commands": "qdframe.cli.commands",
    "qdframe.run": "qdframe.runs.run",
    "qdframe.status": "qdframe.runs.status",
    "qdframe.pipeline": "qdframe.runs.pipeline",
    "qdframe.metrics": "qdframe.runs.metrics",
    "qdframe.interrupts": "qdframe.runs.interrupts",
    "qdframe.groups": "qdframe.analysis.groups",
    "qdframe.report": "qdframe.analysis.report",
    "qdframe.stages": "qdframe.analysis.compare",
}


class _Finder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old name and loads it as the module at the new one."""

    def __init__(self):
        self.table: dict[str, str] = {}

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in self.table:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec):
        new = self.table[spec.name]
        warnings.warn(f"{spec.name} moved to {new}: import it from there", DeprecationWarning, stacklevel=2)
        return importlib.import_module(new)

    def exec_module(self, module):
        """The module at the new place ran when it was imported."""


_FINDER = _Finder()


def renamed(module: str, table: dict[str, str]):
    """A module-level ``__getattr__`` for ``module`` whose old names (``table``: old -> new) give
    the object under its new name, with a DeprecationWarning naming it."""
    def __getattr__(name: str):
        if name in table:
            warnings.warn(f"{module}.{name} is now {table[name]}", DeprecationWarning, stacklevel=2)
            return getattr(sys.modules[module], table[name])
        raise AttributeError(f"module {module!r} has no attribute {name!r}")
    return __getattr__


def alias(table: dict[str, str]) -> None:
    """Make each old dotted module name in ``table`` import the module at its new name."""
    _FINDER.table.update(table)
    if _FINDER not in sys.meta_path:
        sys.meta_path.append(_FINDER)


alias(MOVED)
