"""Plugin discovery and the component registry.

Every component a recipe can name (containers, scores, selectors, variation operators, tasks,
executors, command-line commands) is registered by a plugin through the pluggy hook
``qdframe_register(registry)``. Plugins are found through the package entry-point group
``qdframe.plugins``; the built-in components register through that same group. A recipe may
also list extra plugin modules under ``plugins:``.

A plugin module looks like::

    from qdframe.plugins import hookimpl

    @hookimpl
    def qdframe_register(registry):
        registry.add("task", "my_robot", MyRobotTask)
"""

from __future__ import annotations

import difflib
import importlib
from dataclasses import dataclass
from typing import Any

import pluggy

from .errors import RecipeError

ENTRY_POINT_GROUP = "qdframe.plugins"
KINDS = ("container", "score", "selector", "variation", "emitter", "scheduler", "task", "executor",
         "robot", "stage", "command")

hookspec = pluggy.HookspecMarker("qdframe")
hookimpl = pluggy.HookimplMarker("qdframe")


class _Hooks:
    @hookspec
    def qdframe_register(self, registry: "Registry") -> None:
        """Add components with ``registry.add(kind, name, obj)``."""


@dataclass(frozen=True)
class Entry:
    kind: str
    name: str
    obj: Any
    source: str


class Registry:
    """Name -> component maps, one per kind, remembering which plugin registered each."""

    def __init__(self) -> None:
        self._entries: dict[str, dict[str, Entry]] = {k: {} for k in KINDS}
        self._source = "?"

    def add(self, kind: str, name: str, obj: Any) -> None:
        """Register obj (usually a class) under kind/name. Names are unique per kind."""
        if kind not in KINDS:
            raise ValueError(f"unknown component kind {kind!r}; kinds are {', '.join(KINDS)}")
        if name in self._entries[kind]:
            other = self._entries[kind][name].source
            raise ValueError(f"{kind} {name!r} registered twice (by {other} and {self._source})")
        self._entries[kind][name] = Entry(kind, name, obj, self._source)

    def get(self, kind: str, name: str, where: str = "") -> Any:
        """The component kind/name; a RecipeError naming close matches if there is none."""
        try:
            return self._entries[kind][name].obj
        except KeyError:
            close = difflib.get_close_matches(str(name), list(self._entries[kind]), n=3, cutoff=0.5)
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            known = ", ".join(sorted(self._entries[kind])) or "none"
            prefix = f"{where}: " if where else ""
            raise RecipeError(f"{prefix}unknown {kind} {name!r}{hint} (known: {known})") from None

    def names(self, kind: str) -> list[str]:
        return sorted(self._entries[kind])

    def entries(self) -> list[Entry]:
        return [e for k in KINDS for _, e in sorted(self._entries[k].items())]


_cache: dict[tuple[str, ...], Registry] = {}


def load_registry(extra_modules: tuple[str, ...] | list[str] = (), refresh: bool = False) -> Registry:
    """Discover plugins (entry points plus extra module names) and return their registry.

    Registries are cached per set of extra modules; ``refresh`` discovers again (after a plugin
    was installed in a running process).
    """
    key = tuple(extra_modules)
    if refresh:
        _cache.clear()
    if key in _cache:
        return _cache[key]
    pm = pluggy.PluginManager("qdframe")
    pm.add_hookspecs(_Hooks)
    pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
    for module_name in extra_modules:
        try:
            module = importlib.import_module(module_name)
        except ImportError as exc:
            raise RecipeError(f"plugins: cannot import plugin module {module_name!r}: {exc}") from None
        if pm.is_registered(module):
            continue
        pm.register(module, name=module_name)
    registry = Registry()
    dists = {pm.get_name(p): d for p, d in pm.list_plugin_distinfo()}
    for impl in reversed(pm.hook.qdframe_register.get_hookimpls()):
        dist = dists.get(impl.plugin_name)
        registry._source = (
            f"{impl.plugin_name} ({dist.project_name} {dist.version})" if dist else impl.plugin_name
        )
        impl.function(registry=registry)
    _cache[key] = registry
    return registry
