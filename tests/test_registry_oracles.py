"""Plugin discovery (qdframe/plugins.py's load_registry) with entry points written here: a
broken plugin, one without a registration hook, or one whose hook raises is skipped with its
reason, and the plugins after it are still loaded; a module named both by an entry point and by
a recipe's ``plugins`` is registered once."""

from __future__ import annotations

import types

import pytest

from qdframe import plugins as P


class Point:
    """A stand-in component."""


def plugin_module(name: str, *components: str, raises: bool = False) -> types.ModuleType:
    """A plugin module registering tasks ``components`` (or raising in its hook)."""
    module = types.ModuleType(name)

    @P.hookimpl
    def qdframe_register(registry):
        if raises:
            raise RuntimeError(f"{name} cannot register")
        for c in components:
            registry.add("task", c, Point)

    module.qdframe_register = qdframe_register
    return module


class EntryPoint:
    def __init__(self, name, load):
        self.name, self._load = name, load
        self.dist = types.SimpleNamespace(name=f"dist-{name}", version="1.0")

    def load(self):
        return self._load()


def fail():
    raise ImportError("no module named nowhere")


@pytest.fixture
def entry_points(monkeypatch, capsys):
    """Install the given entry points as the only ones, with a fresh registry cache."""
    def install(*eps):
        monkeypatch.setattr(P.importlib.metadata, "entry_points", lambda group: list(eps))
        monkeypatch.setattr(P, "_cache", {})
        monkeypatch.setattr(P, "_warned", set())
    return install


def test_plugins_after_a_broken_one_are_still_loaded(entry_points, capsys):
    good = plugin_module("good", "after_broken")
    entry_points(EntryPoint("broken", fail), EntryPoint("good", lambda: good))
    registry = P.load_registry()
    assert registry.get("task", "after_broken") is Point
    assert [(b.name, b.distribution, b.error) for b in registry.broken] == [
        ("broken", "dist-broken 1.0", "ImportError: no module named nowhere")]
    assert capsys.readouterr().err == ("qdframe: warning: plugin 'broken' (distribution dist-broken 1.0) is broken "
                                       "and was skipped: ImportError: no module named nowhere\n")


def test_plugins_after_one_whose_hook_raises_are_still_loaded(entry_points, capsys):
    bad = plugin_module("bad", "never", raises=True)
    good = plugin_module("good", "after_raising")
    entry_points(EntryPoint("bad", lambda: bad), EntryPoint("good", lambda: good))
    registry = P.load_registry()
    assert registry.get("task", "after_raising") is Point
    assert "never" not in registry.names("task")
    assert [(b.name, b.error) for b in registry.broken] == [("bad", "RuntimeError: bad cannot register")]


def test_plugins_after_one_without_a_hook_are_still_loaded(entry_points):
    bare = types.ModuleType("bare")
    good = plugin_module("good", "after_bare")
    entry_points(EntryPoint("bare", lambda: bare), EntryPoint("good", lambda: good))
    assert P.load_registry().get("task", "after_bare") is Point
    # a recipe's module without a hook, before one with it
    entry_points()
    registry = P.load_registry(("json", "qdtest_tasks"))
    assert "scripted" in registry.names("task")


def test_a_module_named_by_an_entry_point_and_a_recipe_is_registered_once(entry_points):
    import qdtest_tasks  # tests/support

    entry_points(EntryPoint("qdtest", lambda: qdtest_tasks))
    registry = P.load_registry(("qdtest_tasks",))
    assert "scripted" in registry.names("task") and registry.broken == []
    twice = P.load_registry(("qdtest_tasks", "qdtest_tasks"))
    assert "scripted" in twice.names("task")
