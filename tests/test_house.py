"""The house's shape: no import circle among the modules of the core or a plugin, and the old
import paths of moved modules (the core's and the plugins') still work: the same module, with a
DeprecationWarning."""

import ast
import importlib
import warnings
from pathlib import Path

import pytest

import qdframe_hexapod
import qdframe_planning
from qdframe.legacy import MOVED as CORE_MOVED

MOVED = {**CORE_MOVED, **qdframe_hexapod.MOVED, **qdframe_planning.MOVED}
REPO = Path(__file__).resolve().parents[1]
PACKAGES = {"qdframe": REPO / "qdframe", "qdframe_hexapod": REPO / "plugins/hexapod/qdframe_hexapod",
            "qdframe_planning": REPO / "plugins/planning/qdframe_planning",
            "qdframe_quadruped": REPO / "plugins/quadruped/qdframe_quadruped"}


def modules() -> dict[str, Path]:
    out = {}
    for top, root in PACKAGES.items():
        for path in root.rglob("*.py"):
            parts = [top, *path.relative_to(root).with_suffix("").parts]
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The repository modules a module imports, anywhere in it (in functions too)."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in known:  # `import a.b.c` names a.b.c; a name inside a module, its module
                t = t.rpartition(".")[0]
            # a package's own __init__ is imported on the way to any of its modules: not an arrow
            if t and t != name and not name.startswith(t + "."):
                found.add(t)
    return found


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_the_circle_finder_finds_a_circle():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"a": {"b"}, "b": set()}) == []


def test_no_import_circle_in_the_core_or_a_plugin():
    found = modules()
    graph = {name: imports(name, path, set(found)) for name, path in found.items()}
    assert circles(graph) == []


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_import_path_gives_the_module_at_its_new_place(old):
    new = importlib.import_module(MOVED[old])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        import sys

        sys.modules.pop(old, None)
        assert importlib.import_module(old) is new
    assert any(issubclass(w.category, DeprecationWarning) and MOVED[old] in str(w.message) for w in caught)


def test_a_name_from_an_old_path_is_the_same_object():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from qdframe.results import RunDir as old
    from qdframe.storage.results import RunDir

    assert old is RunDir


def test_the_public_api_names_the_objects_of_their_modules_and_imports_nothing_on_its_own():
    import subprocess
    import sys

    import qdframe

    checks = {"Grid": "qdframe.containers.grid", "QDAlgorithm": "qdframe.algorithm", "CMAMAE": "qdframe.emitters.cma",
              "Bandit": "qdframe.schedulers.bandit", "hookimpl": "qdframe.plugins", "start_run": "qdframe.runs.run",
              "load_archive": "qdframe.storage.results", "DaskExecutor": "qdframe.executors.dask"}
    for name, module in checks.items():
        assert getattr(qdframe, name) is getattr(importlib.import_module(module), name)
    assert all(getattr(qdframe, name) is not None for name in qdframe.__all__)
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        qdframe.nonesuch
    # in a fresh interpreter: `import qdframe` loads no component module and no dask
    code = "import sys, qdframe; print(sorted(m for m in sys.modules if m.startswith(('qdframe.', 'dask'))))"
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "['qdframe.legacy']"


def test_every_folder_of_modules_is_a_package():
    """A folder without __init__.py imports (a namespace package) but is left out of a wheel by
    setuptools' package discovery and skipped by pkgutil: every folder of modules has one, in git
    too (a folder named like the ignored run folders, qdframe/runs/, once had it ignored)."""
    import subprocess

    tracked = set(subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True).stdout.split())
    for root in PACKAGES.values():
        for folder in {p.parent for p in root.rglob("*.py")}:
            init = folder / "__init__.py"
            assert init.exists(), f"{folder} has no __init__.py"
            if tracked:  # a git checkout
                assert init.relative_to(REPO).as_posix() in tracked, f"{init} is not in git (.gitignore?)"


@pytest.mark.parametrize("module, old, new", [
    ("qdframe_planning", "Path", "GridPath"), ("qdframe_planning", "Plan", "SearchResult"),
    ("qdframe_planning", "Executor", "Execute"), ("qdframe_planning.repertoire", "load_repertoire", "load_actions"),
    ("qdframe_hexapod.tasks", "load_repertoire", "load_leg_repertoire")])
def test_a_renamed_name_still_gives_its_object_with_a_warning(module, old, new):
    """Names that clashed (with pathlib.Path, plan.Plan, qdframe's executors, the other plugin's
    load_repertoire) were renamed; the old name still works, and says the new one."""
    mod = importlib.import_module(module)
    with pytest.warns(DeprecationWarning, match=new):
        assert getattr(mod, old) is getattr(mod, new)


def test_a_module_above_350_lines_says_why_in_its_docstring():
    long = {name: path for name, path in modules().items() if len(path.read_text().splitlines()) > 350}
    silent = [name for name, path in long.items() if "\nLength: " not in (ast.get_docstring(ast.parse(path.read_text())) or "")]
    assert not silent, f"above 350 lines with no 'Length:' paragraph in the docstring: {silent}"
