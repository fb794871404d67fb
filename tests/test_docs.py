"""The docs stay true: docs/recipes.md is the live schema, and what the other docs name - files,
recipes, commands and their options, scripts, Python names and signatures - exists.

The tutorials' examples are run by tests/test_tutorials.py and the README's install commands
checked by tests/test_readme.py; here everything a user might copy is checked cheaply (no run).
docs/recipes.md and docs/reproduction.md are not scanned (other owners; recipes.md is generated).
"""

import ast
import importlib
import inspect
import json
import pkgutil
import re
from functools import cache
from pathlib import Path

import pytest
import yaml

from qdframe.cli.reference import recipe_reference

REPO = Path(__file__).resolve().parents[1]
HEXAPOD, PLANNING, QUADRUPED = (REPO / "plugins" / name for name in ("hexapod", "planning", "quadruped"))


def test_recipe_reference_is_up_to_date():
    committed = (REPO / "docs" / "recipes.md").read_text()
    assert committed == recipe_reference(), "regenerate: qdframe reference --out docs/recipes.md"


# --- what each doc is read against --------------------------------------------------------------
# doc -> (folders its relative file names are resolved in, besides the doc's own folder;
#         packages its Python names are resolved in)
DOCS = {
    "README.md": ([REPO, REPO / "recipes"], ["qdframe"]),
    "docs/architecture.md": ([REPO], ["qdframe"]),
    "docs/hexapod-physics.md": ([REPO, HEXAPOD, HEXAPOD / "qdframe_hexapod"], ["qdframe_hexapod"]),
    "docs/planning.md": ([REPO, REPO / "recipes", PLANNING / "arenas", REPO / "recipes" / "arenas", PLANNING,
                          PLANNING / "qdframe_planning", PLANNING / "tests", HEXAPOD],
                         ["qdframe_planning", "qdframe_hexapod"]),
    "docs/tutorials/composing-algorithms.md": ([REPO], ["qdframe"]),
    "docs/tutorials/dask.md": ([REPO], ["qdframe"]),
    "docs/tutorials/emitters.md": ([REPO], ["qdframe"]),
    "docs/tutorials/resuming.md": ([REPO], ["qdframe"]),
    "docs/tutorials/robot-plugin.md": ([REPO, QUADRUPED, QUADRUPED / "qdframe_quadruped", QUADRUPED / "recipes",
                                        REPO / "docs" / "tutorials" / "rover"],
                                       ["qdframe_quadruped", "qdframe_hexapod"]),
    "benchmarks/README.md": ([REPO, REPO / "benchmarks"], ["qdframe"]),
    **dict.fromkeys(("docs/reproduction-details.md", "docs/beyond-the-thesis.md"), (
        [REPO, REPO / "recipes", HEXAPOD, HEXAPOD / "qdframe_hexapod", HEXAPOD / "benchmarks", PLANNING,
         PLANNING / "qdframe_planning", PLANNING / "benchmarks"], ["qdframe_hexapod", "qdframe_planning", "qdframe"])),
}
SCANNED = {"README.md", "benchmarks/README.md"} | {
    str(p.relative_to(REPO)) for p in (REPO / "docs").rglob("*.md")} - {"docs/recipes.md", "docs/reproduction.md"}

# names of files a run or a user makes (outputs, placeholders), not files of the repository
MADE = {"my.yaml", "me.yaml", "ns.yaml", "PLAN.yaml", "plan.yaml", "recipe.yaml", "report.md",
        "summary.md", "progress.png", "prediction.png"}
MADE_UNDER = ("RUN/", "VARIANT/", "runs/", "checkpoints/")


def test_every_doc_is_scanned():
    assert SCANNED <= set(DOCS), f"add to DOCS: {sorted(SCANNED - set(DOCS))}"


def text(doc: str) -> str:
    return (REPO / doc).read_text()


def code_blocks(doc: str, langs=None) -> list[str]:
    blocks = re.findall(r"^```([\w-]*)\n(.*?)^```", text(doc), re.S | re.M)
    return [body for lang, body in blocks if langs is None or lang in langs]


def spans(doc: str) -> list[str]:
    """Inline code spans outside the fenced blocks."""
    prose = re.sub(r"^```[\w-]*\n.*?^```", "", text(doc), flags=re.S | re.M)
    return [s.strip() for s in re.findall(r"`([^`]+)`", prose)]


SHELL = ("bash", "sh", "")  # untagged blocks hold commands too (and the plugin's file tree)


def commands(doc: str) -> list[str]:
    """Shell commands a user would copy: block lines and inline spans, split at && and ;."""
    lines = [line for block in code_blocks(doc, SHELL) for line in block.splitlines()] + spans(doc)
    out = []
    for line in lines:
        line = re.sub(r"(^|\s)#.*$", "", line)  # a comment
        out += [part.strip() for part in re.split(r"&&|;(?=\s)", line) if part.strip()]
    return out


# --- files --------------------------------------------------------------------------------------
FILE = re.compile(r"(?<![\w/.$-])((?:\.\./|/)?[\w${}*.-]*\w[\w${}*-]*(?:/[\w${}*.-]+)*"
                  r"\.(?:py|ya?ml|png|md|toml))(?![\w/])")
TREE = re.compile(r"(?<![\w$.-])((?:qdframe|plugins|recipes|docs|benchmarks|tests)/(?:[\w.-]+/)*)(?=[\s`),:;]|$)")


def named_files(doc: str) -> list[str]:
    names = set(FILE.findall(text(doc))) | set(TREE.findall(text(doc)))
    return sorted(n for n in names if n not in MADE and not n.startswith(MADE_UNDER)
                  and not n.startswith("/"))  # absolute: outside the repository


def resolve(doc: str, name: str) -> list[Path]:
    folders = [(REPO / doc).parent] + DOCS[doc][0]
    for folder in folders:
        found = sorted(folder.glob(name)) if "*" in name else [folder / name] if (folder / name).exists() else []
        if found:
            return found
    return []


# every user-facing text file: the docs, the plugins' own docs, recipes and arenas
USER_FILES = sorted(str(p.relative_to(REPO)) for pattern in ("*.md", "*.yaml", "*.yml")
                    for p in REPO.rglob(pattern)
                    if not {".venv", "runs", ".git", ".pytest_cache"} & set(p.relative_to(REPO).parts))
UP = re.compile(r"(?<![\w.])((?:\.\./)+[\w.-]+(?:/[\w.*-]+)*)")
MACHINE = re.compile(r"(?<![\w.])/(?:work|home|root|Users|mnt)/[\w./-]+")


@pytest.mark.parametrize("path", USER_FILES)
def test_names_nothing_outside_the_repository(path):
    """A clone stands alone: no doc, recipe or arena names a file beside the repository (a
    relative path climbing out of it) or on one machine (an absolute home or work path)."""
    body = (REPO / path).read_text()
    outside = [name for name in UP.findall(body)
               if not (REPO / path).parent.joinpath(name).resolve().is_relative_to(REPO)]
    outside += MACHINE.findall(body)
    assert not outside, f"{path} names paths outside the repository: {outside}"


def test_outside_path_check_catches_a_sibling_folder():
    """The check above would see the two ways a doc can point outside the clone."""
    assert UP.findall("read `../shared/docs/notes.md` first") == ["../shared/docs/notes.md"]
    assert not (REPO / "docs").joinpath("../../shared/x.md").resolve().is_relative_to(REPO)
    assert (REPO / "docs").joinpath("../recipes.md").resolve().is_relative_to(REPO)
    assert MACHINE.findall("see /work/shared/data/x.map") == ["/work/shared/data/x.map"]


@pytest.mark.parametrize("doc", sorted(DOCS))
def test_named_files_exist(doc):
    missing = [name for name in named_files(doc) if not resolve(doc, name)]
    assert not missing, f"{doc} names files that are not there: {missing}"


def named_recipes(doc: str) -> list[Path]:
    paths = {p for name in named_files(doc) if name.endswith((".yaml", ".yml")) for p in resolve(doc, name)}
    return sorted(p for p in paths if "recipes" in p.relative_to(REPO).parts or p.parent.name == "arenas")


RECIPES = sorted({(doc, p) for doc in DOCS for p in named_recipes(doc)}, key=lambda x: x[1])
# each file once, with the first doc naming it
RECIPES = list({p: (doc, p) for doc, p in reversed(RECIPES)}.values())


@cache
def walking_repertoire(robot: str) -> Path:
    """A small complete walking-controller repertoire of robot (hexapod or quadruped), its legs'
    layer-1 runs included, in the layout the core writes: what a plan file is checked against."""
    import atexit
    import shutil
    import tempfile

    import numpy as np

    from qdframe.storage import checkpoint

    legs, task = {"hexapod": (6, "hexapod_walk"), "quadruped": (4, "quadruped_walk")}[robot]
    root = Path(tempfile.mkdtemp(prefix=f"qdtest-{robot}-"))
    atexit.register(shutil.rmtree, root, True)
    rng = np.random.default_rng(0)

    def complete_run(folder: Path, recipe: dict, genome, descriptor, **extra) -> Path:
        folder.mkdir(parents=True)
        m = len(genome)
        arrays = {"container/occupied": np.ones(m, bool), "container/genome": genome,
                  "container/descriptor": descriptor, "container/fitness": -rng.uniform(0, 1, m),
                  "container/id": np.arange(m), "container/parent_id": -np.ones(m, int),
                  **{f"container/extra/{k}": v for k, v in extra.items()}}
        checkpoint.save(folder / "container", {"generation": 0}, arrays)
        (folder / "run.json").write_text(json.dumps({"status": "complete"}))
        (folder / "recipe.yaml").write_text(yaml.safe_dump(recipe))
        return folder

    layer1 = [str(complete_run(root / f"leg{leg}", {"task": {"type": f"{robot}_primitive", "leg": leg}},
                               rng.uniform(-0.5, 0.5, (50, 3)), rng.uniform(0, 1, (50, 3))))
              for leg in range(legs)]
    return complete_run(root / "layer2", {"task": {"type": task, "repertoires": layer1, "timestep": 1 / 120}},
                        rng.uniform(0, 1, (40, 2 * legs)), rng.uniform(-0.5, 0.5, (40, 2)),
                        yaw=rng.uniform(-1, 1, 40))


@pytest.mark.parametrize("doc, path", RECIPES, ids=[str(p.relative_to(REPO)) for _, p in RECIPES])
def test_named_recipes_validate(doc, path, capsys, monkeypatch):
    """Recipes and pipelines pass `qdframe validate`, arenas load, plans pass `qdframe plan
    --check` against a small repertoire of their robot made here (their own comes from a
    pipeline run)."""
    from qdframe.cli import main

    monkeypatch.chdir(REPO)
    raw = yaml.safe_load(path.read_text())
    if path.parent.name == "arenas":
        from qdframe_planning.maps.arena import load_arena

        load_arena(path)
    elif "arena" in raw:
        assert (path.parent / raw["arena"]).exists(), f"{path}: arena {raw['arena']} is missing"
        robot = raw["robot"]["type"] if isinstance(raw["robot"], dict) else raw["robot"]
        repertoire = walking_repertoire(robot)  # the plan's own is made by a pipeline run
        assert main(["plan", str(path), "--check", "--set", f"repertoire={repertoire}"]) == 0, \
            capsys.readouterr().err
    else:
        assert main(["validate", str(path)]) == 0, capsys.readouterr().err


def test_readme_recipe_block_is_the_file():
    readme = text("README.md")
    name, block = re.search(r"A recipe \(`(recipes/[\w.-]+\.yaml)`.*?\n\n```yaml\n(.*?)```", readme, re.S).groups()
    assert yaml.safe_load(block) == yaml.safe_load((REPO / name).read_text())
    body = [line for line in (REPO / name).read_text().splitlines() if not line.startswith("#")]
    assert block.strip() == "\n".join(body).strip()


def test_named_install_extras_and_plugins_exist():
    try:
        import tomllib  # Python 3.11
    except ImportError:  # Python 3.10: the extras of the installed metadata (an editable install of this tree)
        from importlib.metadata import metadata

        extras = set(metadata("qdframe").get_all("Provides-Extra") or [])
    else:
        extras = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    for doc in DOCS:
        for command in commands(doc):
            if "pip install" not in command:
                continue
            for extra in re.findall(r"\.\[([\w,-]+)\]", command):
                assert set(extra.split(",")) <= set(extras), (doc, command)
            for plugin in re.findall(r"-e\s+(plugins/\w+)", command):
                assert (REPO / plugin / "pyproject.toml").exists(), (doc, command)


# --- qdframe commands and their options ---------------------------------------------------------
def qdframe_invocations() -> dict[str, list[tuple[str, str]]]:
    """subcommand -> [(doc, option)] for every `qdframe SUBCOMMAND ...` in the docs."""
    found: dict[str, list[tuple[str, str]]] = {}
    for doc in sorted(DOCS):
        for command in commands(doc):
            words = command.split()
            for i, word in enumerate(words[:-1]):
                if word == "qdframe" or word.endswith("/qdframe"):
                    sub = words[i + 1]
                    options = re.findall(r"(?<![\w-])(--[a-z][\w-]*)", " ".join(words[i + 2:]))
                    found.setdefault(sub, []).extend((doc, o) for o in options)
                    found[sub].append((doc, ""))
    return found


INVOCATIONS = qdframe_invocations()


def test_docs_name_the_commands():
    assert {"run", "resume", "validate", "plugins", "report", "compare", "reference", "plan", "replay",
            "layer1-study"} <= set(INVOCATIONS)


@pytest.mark.parametrize("sub", sorted(INVOCATIONS))
def test_named_subcommands_and_options_are_real(sub, capsys):
    from qdframe.cli import main

    docs = sorted({doc for doc, _ in INVOCATIONS[sub]})
    with pytest.raises(SystemExit) as exit:
        main([sub, "--help"])
    assert exit.value.code == 0, f"`qdframe {sub}` (named in {docs}) is not a subcommand"
    usage = capsys.readouterr().out
    unknown = sorted({(doc, o) for doc, o in INVOCATIONS[sub] if o and not re.search(rf"{o}\b", usage)})
    assert not unknown, f"options `qdframe {sub}` does not have: {unknown}"


def test_set_examples_apply(tmp_path):
    """`--set` examples resolve against the recipes they are shown with."""
    from qdframe.recipes.recipe import load_recipe

    me = re.search(r"```yaml\n(.*?)```", text("docs/tutorials/composing-algorithms.md"), re.S).group(1)
    (tmp_path / "me.yaml").write_text(me)
    shown = {"docs/tutorials/composing-algorithms.md": tmp_path / "me.yaml",
             "README.md": REPO / "recipes" / "ns-arm.yaml"}
    checked = 0
    for doc, recipe in shown.items():
        for span in spans(doc):
            sets = re.findall(r"--set\s+(\S+)", span)
            if sets:
                load_recipe(recipe, sets)
                checked += 1
    assert checked >= 2


# --- scripts ------------------------------------------------------------------------------------
def script_calls(doc: str) -> list[tuple[Path, list[str]]]:
    """(script, its arguments) for every `[python] path/to/script.py ARGS` in the doc."""
    calls = []
    for command in commands(doc):
        words = command.split()
        for i, word in enumerate(words):
            run = i == 0 and command in spans(doc) or i > 0 and re.search(r"(^|/)python3?$", words[i - 1])
            if word.endswith(".py") and "/benchmarks/" in f"/{word}" and run:
                paths = resolve(doc, word)
                assert paths, f"{doc}: {command}: no {word}"
                calls.append((paths[0], words[i + 1:]))
    if doc == "benchmarks/README.md":  # "Other options: `--operator gaussian|iso_line|both`, ..."
        calls += [(REPO / "benchmarks" / "bench_core.py", s.split()) for s in spans(doc) if s.startswith("--")]
    return calls


SCRIPT_CALLS = [(doc, path, args) for doc in sorted(DOCS) for path, args in script_calls(doc)]


def test_docs_name_the_scripts():
    named = {path.name for _, path, _ in SCRIPT_CALLS}
    assert {"bench_core.py", "swing_height.py", "bench_planning.py", "studies.py", "plan_timing.py",
            "reach.py"} <= named


@pytest.mark.parametrize("doc, path, args", SCRIPT_CALLS,
                         ids=[f"{p.relative_to(REPO)} {' '.join(a)}" for _, p, a in SCRIPT_CALLS])
def test_named_script_options_are_real(doc, path, args):
    source = path.read_text()
    for arg in args:
        if arg.startswith("--"):
            assert f'"{arg}"' in source, f"{doc}: {path.name} has no option {arg}"
        elif re.fullmatch(r"[a-z_]+(\|[a-z_]+)*", arg):  # a choice, e.g. `studies.py exploration`
            for choice in arg.split("|"):
                assert f'"{choice}"' in source, f"{doc}: {path.name} has no choice {choice}"


# --- Python names -------------------------------------------------------------------------------
@cache
def namespace(packages: tuple[str, ...]) -> tuple[dict, dict]:
    """(short module name -> module, public top-level name -> object) over the packages."""
    modules, names = {}, {}
    for package in packages:
        root = importlib.import_module(package)
        for info in pkgutil.walk_packages(root.__path__, package + "."):
            if info.name.endswith(".__main__"):  # running it would run the command
                continue
            module = importlib.import_module(info.name)
            modules.setdefault(info.name.rsplit(".", 1)[1], module)
            for key, value in vars(module).items():
                if not key.startswith("_"):
                    names.setdefault(key, value)
    return modules, names


def component(name: str):
    from qdframe.plugins import load_registry

    registry = load_registry()
    for kind in ("task", "robot"):
        if name in registry.names(kind):
            return registry.get(kind, name)
    return None


THIRD_PARTY = {"np": "numpy", "numpy": "numpy", "scipy": "scipy", "functools": "functools",
               "GaussianProcessRegressor": "sklearn.gaussian_process"}
MISSING = object()


def attribute(obj, name: str):
    value = getattr(obj, name, MISSING)
    if value is MISSING and name in getattr(obj, "__dataclass_fields__", {}):
        value = obj.__dataclass_fields__[name]
    if value is MISSING and inspect.isclass(obj):
        try:
            if re.search(rf"self\.{name}\b", inspect.getsource(obj)):
                value = name  # an instance attribute
        except (OSError, TypeError):
            pass
    return value


def lookup(doc: str, dotted: str, call: bool):
    """The object a doc's `a.b.c` names; None when the doc's packages do not say (a recipe key
    path such as `task.timestep`), MISSING when they should have it and do not."""
    modules, names = namespace(tuple(DOCS[doc][1]))
    head, *rest = dotted.split(".")
    if head in ("qdframe", "qdframe_hexapod", "qdframe_planning", "qdframe_quadruped"):
        obj = importlib.import_module(head)
    elif head in THIRD_PARTY:
        obj = importlib.import_module(THIRD_PARTY[head])
        obj = getattr(obj, head, obj)
    elif head in names or component(head) is not None:
        obj = names[head] if head in names else component(head)
    elif head in modules:
        obj = modules[head]
    else:
        capital = head[0].isupper() or (rest and rest[-1][0].isupper())
        return MISSING if capital or (rest and call) else None
    for part in rest:
        value = attribute(obj, part)
        if value is MISSING and inspect.ismodule(obj):  # a submodule not imported by its package
            try:
                value = importlib.import_module(f"{obj.__name__}.{part}")
            except ImportError:
                pass
        if value is MISSING:
            # `checkpoint.every` is a recipe key path although qdframe has a module checkpoint
            key_path = head in modules and not call and dotted.islower()
            return None if key_path else MISSING
        obj = value
    return obj


DATA = re.compile(r"\.(py|ya?ml|png|md|toml|csv|jsonl?|npz|html|gif)$")  # file names
NAME = re.compile(r"([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)(\((?:.*)\))?(?:\s*->.*)?", re.S)
# spans that name no Python object of the repository although they look like one
NOT_NAMES = {
    "benchmarks/README.md": {"source.members()"},  # the code of the measured commit (c41e4fb)
}


def python_names(doc: str) -> list[tuple[str, str, str]]:
    """(span, dotted name, argument list or '') for the spans that look like Python names."""
    out = []
    for span in spans(doc):
        if span in NOT_NAMES.get(doc, ()) or DATA.search(span) or span in ("None", "True", "False"):
            continue
        span = re.sub(r"^(\w+)_(\w+)/(\w+)$", r"\1_\2 \1_\3", span)  # WALK_DESCRIPTOR_LOW/HIGH
        for part in span.split(" ") if re.fullmatch(r"\w+ \w+", span) else [span]:
            m = NAME.fullmatch(part)
            if m and (m.group(2) or "." in m.group(1) or m.group(1)[0].isupper() and len(m.group(1)) > 1):
                out.append((part, m.group(1), m.group(2) or ""))
    return out


def parameters(args: str) -> tuple[list[str], bool] | None:
    """The parameter names of a doc's signature `(a, b=1, *, c: int = 2)`, and whether it lists
    them all; None for what is not a signature."""
    listed = re.sub(r",\s*\.\.\.(?=\s*\))", "", args)  # `(a, b=1, ...)`: and more
    try:
        tree = ast.parse(f"def f{listed}: pass")
    except SyntaxError:
        return None
    a = tree.body[0].args
    named = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    if not (a.defaults or a.kwonlyargs or any(x.annotation for x in a.args)):
        return None  # `load_archive(run)`: names of values, not of parameters
    return named, bool(a.kwonlyargs) and "..." not in args


@pytest.mark.parametrize("doc", sorted(DOCS))
def test_named_python_objects_exist(doc):
    """Classes, functions, methods and constants named in `code` exist, with the parameters shown
    (all of them when the doc gives a keyword-only signature without `...`)."""
    problems = []
    for span, dotted, args in python_names(doc):
        obj = lookup(doc, dotted, bool(args))
        if obj is MISSING:
            problems.append(f"`{span}`: no {dotted}")
            continue
        shown = parameters(args) if args and obj is not None and callable(obj) else None
        if not shown:
            continue
        try:
            signature = inspect.signature(obj)
        except (TypeError, ValueError):
            continue
        real = [p for p in signature.parameters if p != "self"]
        if any(p.kind is p.VAR_KEYWORD for p in signature.parameters.values()):
            continue
        names, complete = shown
        if not set(names) <= set(real) or (complete and set(names) != set(real)):
            problems.append(f"`{dotted}{args}`: the parameters are {real}")
    assert not problems, f"{doc}:\n" + "\n".join(problems)


def test_named_tests_exist():
    tests = "\n".join(p.read_text() for p in [*REPO.glob("tests/test_*.py"), *REPO.glob("plugins/*/tests/test_*.py")])
    for doc in DOCS:
        for name in re.findall(r"`(test_\w+)`", text(doc)):
            assert f"def {name}(" in tests, f"{doc} names the test {name}, which is not there"


def test_architecture_tables_name_registered_components():
    from qdframe.plugins import load_registry

    registry = load_registry()
    rows = re.findall(r"^\| (\w+) \| [^|]* \| ([^|]*) \| [^|]* \|$", text("docs/architecture.md"), re.M)
    concepts = {concept: re.findall(r"`([\w-]+)`", builtins) for concept, builtins in rows}
    for kind in ("task", "container", "score", "selector", "variation", "executor", "command"):
        assert concepts[kind] and set(concepts[kind]) <= set(registry.names(kind)), kind
    sources = {e.source.split(" ")[0] for e in registry.entries()}
    assert set(concepts["plugin"]) <= sources
    algorithms = re.findall(r"^\| [\w -]+ \| `(\w+)`[^|]* \| [^|]* \| `(\w+)`(?: \(([^)]*)\))? \|$",
                            text("docs/architecture.md"), re.M)
    assert len(algorithms) >= 5
    for container, selector, scores in algorithms:
        assert container in registry.names("container") and selector in registry.names("selector")
        assert set(re.findall(r"`(\w+)`", scores or "")) <= set(registry.names("score"))
