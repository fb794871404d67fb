"""Plugin discovery and the component registry.

Every component a recipe can name (containers, scores, selectors, variation operators, tasks,
executors, robots, planners and adaptations for plan files, pipeline stages, command-line commands) is registered by a plugin through the pluggy hook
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
import importlib.metadata
import sys
from dataclasses import dataclass
from typing import Any

import pluggy

from qdframe.errors import RecipeError

ENTRY_POINT_GROUP = "qdframe.plugins"
KINDS = ("container", "score", "selector", "variation", "emitter", "scheduler", "task", "executor",
         "robot", "planner", "adaptation", "stage", "command")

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
        self.broken: list[Broken] = []  # installed plugins that failed to load, skipped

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
            broken = "".join(f"; the broken plugin {b.label} may provide it ({b.error})" for b in self.broken)
            raise RecipeError(f"{prefix}unknown {kind} {name!r}{hint} (known: {known}){broken}") from None

    def names(self, kind: str) -> list[str]:
        return sorted(self._entries[kind])

    def entries(self) -> list[Entry]:
        return [e for k in KINDS for _, e in sorted(self._entries[k].items())]


@dataclass(frozen=True)
class Broken:
    """An installed plugin that could not be imported or whose registration hook raised."""

    name: str
    distribution: str
    error: str

    @property
    def label(self) -> str:
        return f"{self.name!r} (distribution {self.distribution})"


_cache: dict[tuple[str, ...], Registry] = {}
_warned: set[str] = set()


def _warn(broken: Broken) -> None:
    """One warning line per broken plugin and process."""
    if broken.name not in _warned:
        _warned.add(broken.name)
        print(f"qdframe: warning: plugin {broken.label} is broken and was skipped: {broken.error}",
              file=sys.stderr)


def _error_text(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}".splitlines()[0]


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
    registry = Registry()
    plugins = []  # (module, source label, broken if it fails, or None for a recipe's module)
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        dist = f"{ep.dist.name} {ep.dist.version}" if ep.dist is not None else "?"
        try:
            module = ep.load()
        except Exception as exc:  # a broken installed plugin must not take qdframe down
            registry.broken.append(Broken(ep.name, dist, _error_text(exc)))
            continue
        if not pm.is_registered(module):
            pm.register(module, name=ep.name)
            plugins.append((module, f"{ep.name} ({dist})", Broken(ep.name, dist, "")))
    for module_name in extra_modules:
        try:
            module = importlib.import_module(module_name)
        except Exception as exc:  # the recipe needs it: an error, not a warning
            raise RecipeError(f"plugins: cannot import plugin module {module_name!r}: "
                              f"{_error_text(exc)}") from None
        if not pm.is_registered(module):
            pm.register(module, name=module_name)
            plugins.append((module, module_name, None))
    for module, source, broken in plugins:
        impls = [i for i in pm.hook.qdframe_register.get_hookimpls() if i.plugin is module]
        if not impls:
            continue
        trial = Registry()  # a hook that raises part-way registers nothing at all
        trial._entries = {k: dict(v) for k, v in registry._entries.items()}
        trial._source = source
        try:
            impls[0].function(registry=trial)
        except Exception as exc:
            if broken is None:
                raise RecipeError(f"plugins: plugin module {source!r} failed to register its "
                                  f"components: {_error_text(exc)}") from None
            registry.broken.append(Broken(broken.name, broken.distribution, _error_text(exc)))
            continue
        registry._entries = trial._entries
    for broken in registry.broken:
        _warn(broken)
    _cache[key] = registry
    return registry
