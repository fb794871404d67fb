"""Every key a user writes has its meaning in docs/recipes.md, and the meanings stay true to the code.

The meanings come from the components' docstrings (the ``Parameters:`` / ``Inputs:`` convention of
qdframe/cli/reference.py) and the pipeline keys from qdframe.runs.pipeline.PIPELINE_KEYS. These tests fail
when a registered component's parameter has no meaning, when a meaning names a parameter its class
does not have, when PIPELINE_KEYS and what load_pipeline accepts differ (read from load_pipeline's
own refusals, not from PIPELINE_KEYS), when a pipeline stage reads an input its ``Inputs:`` block
does not document (read from the stage's source), and when docs/recipes.md is stale.
"""

from __future__ import annotations

import ast
import inspect
import re
import textwrap
import typing
from functools import cache
from pathlib import Path

import pytest

from qdframe.errors import RecipeError
from qdframe.runs.pipeline import PIPELINE_KEYS, STAGE_KEYS, load_pipeline
from qdframe.plugins import load_registry
from qdframe.cli.reference import INPUTS, KIND_SECTIONS, doc_block, documenting, meanings, recipe_reference
from qdframe.recipes.schema import params_of

REPO = Path(__file__).resolve().parents[1]


def components():
    """(kind, name, class) of every registered component the reference documents."""
    return sorted((e.kind, e.name, e.obj) for e in load_registry().entries() if e.kind in KIND_SECTIONS)


COMPONENTS = components()
IDS = [f"{kind}:{name}" for kind, name, _ in COMPONENTS]
STAGES = [(name, cls) for kind, name, cls in COMPONENTS if kind == "stage"]


@cache
def reference() -> str:
    return recipe_reference()


# --- doc_block, the convention's reader --------------------------------------------------------

def test_doc_block_reads_entries_and_their_continuation_lines():
    doc = """Summary line.

    More text: with a colon, not a block.

    Parameters:
        size: members kept
            (individuals, >= 1)
        mode: ``a`` or ``b``
    """
    assert doc_block(doc) == {"size": "members kept (individuals, >= 1)", "mode": "``a`` or ``b``"}


def test_doc_block_ends_at_a_blank_line_or_a_shallower_line():
    blank = """Summary.

    Parameters:
        k: neighbours (neighbours, >= 1)

        not_an_entry: after the blank line
    """
    assert doc_block(blank) == {"k": "neighbours (neighbours, >= 1)"}
    shallower = """Summary.

    Parameters:
        k: neighbours
    back: at the header's depth, after the block
    """
    assert doc_block(shallower) == {"k": "neighbours"}


def test_doc_block_reads_the_block_asked_for_among_several():
    doc = """Summary.

    Parameters:
        title: the heading

    Inputs:
        layer1: the leg runs
            in leg order
        LABEL: any name
    """
    assert doc_block(doc) == {"title": "the heading"}
    assert doc_block(doc, INPUTS) == {"layer1": "the leg runs in leg order", "LABEL": "any name"}
    assert doc_block("Summary.\n\nNo block here: at all.\n") == {}
    assert doc_block(None) == {}


def test_doc_block_reads_a_header_on_the_first_line():
    doc = """Parameters:
            statistic: the centre
                and band
            generation: where (generations, >= 0)
        """
    assert doc_block(doc) == {"statistic": "the centre and band", "generation": "where (generations, >= 0)"}


def test_doc_block_stops_at_a_line_that_is_not_an_entry():
    doc = """Summary.

    Parameters:
        k: neighbours
        this line has no colon entry
        later: not read
    """
    assert doc_block(doc) == {"k": "neighbours"}


def test_meanings_read_the_method_resolution_order_subclass_first():
    class Base:
        """Base.

        Parameters:
            a: the base's a
            b: the base's b
        """

        def __init__(self, *, a: int = 0, b: int = 0):
            pass

    class Child(Base):
        def __init__(self, *, a: int = 0, b: int = 0):
            """Child's constructor.

            Parameters:
                a: the child's a
            """

    assert meanings(Child) == {"a": "the child's a", "b": "the base's b"}
    assert [owner for owner, _ in documenting(Child)] == [Child, Base]


# --- every parameter of every registered component -----------------------------------------------

def test_every_kind_is_registered():
    """With the three plugins installed (the README's install), every kind has components."""
    kinds = {kind for kind, _, _ in COMPONENTS}
    assert kinds == set(KIND_SECTIONS), set(KIND_SECTIONS) - kinds


@pytest.mark.parametrize("kind, name, cls", COMPONENTS, ids=IDS)
def test_every_parameter_has_a_meaning(kind, name, cls):
    known = meanings(cls)
    missing = [p.name for p in params_of(cls) if not known.get(p.name, "").strip()]
    assert not missing, (f"{kind} {name} ({cls.__module__}.{cls.__qualname__}): no meaning for "
                         f"{missing}; add them to a 'Parameters:' block of its docstring")


@pytest.mark.parametrize("kind, name, cls", COMPONENTS, ids=IDS)
def test_every_meaning_names_a_parameter_of_its_class(kind, name, cls):
    for owner, doc in documenting(cls):
        own = {p.name for p in params_of(owner)}
        stray = [entry for entry in doc_block(doc) if entry not in own]
        assert not stray, (f"{owner.__module__}.{owner.__qualname__}: its 'Parameters:' block names "
                           f"{stray}, not parameters of it ({sorted(own)})")


def _is_number(ann) -> bool:
    args = typing.get_args(ann) or (ann,)
    return any(a in (int, float) for a in args) and bool not in args


@pytest.mark.parametrize("kind, name, cls", COMPONENTS, ids=IDS)
def test_a_number_says_its_unit_and_range(kind, name, cls):
    """A number's meaning has its (unit, range) in parentheses: at least a parenthesis."""
    known = meanings(cls)
    bare = [p.name for p in params_of(cls) if _is_number(p.annotation) and "(" not in known.get(p.name, "(")]
    assert not bare, f"{kind} {name}: give the unit and range of {bare} in parentheses"


# --- pipeline keys: PIPELINE_KEYS against what load_pipeline accepts ------------------------------

def _refused_keys(path: Path) -> set[str]:
    """The keys load_pipeline lists when it refuses an unknown one."""
    with pytest.raises(RecipeError) as exc:
        load_pipeline(path)
    listed = re.search(r"\(keys: ([^)]*)\)", str(exc.value))
    assert listed, str(exc.value)
    return {k.strip() for k in listed.group(1).split(",")}


def test_pipeline_top_level_keys_are_what_load_pipeline_accepts(tmp_path):
    (tmp_path / "p.yaml").write_text("not_a_key: 1\nstages: [{name: a, stage: compare}]\n")
    assert _refused_keys(tmp_path / "p.yaml") == set(PIPELINE_KEYS["pipeline"])
    (tmp_path / "r.yaml").write_text("seed: 0\n")
    (tmp_path / "all.yaml").write_text(
        "".join(f"{key}: {value}\n" for key, value in
                {"name": "demo", "description": "a pipeline", "stages": "[{name: a, recipe: r.yaml}]"}.items()
                if key in PIPELINE_KEYS["pipeline"]))
    name, stages = load_pipeline(tmp_path / "all.yaml")
    assert name == "demo" and [s.name for s in stages] == ["a"]


def test_stage_keys_are_what_load_pipeline_accepts(tmp_path):
    (tmp_path / "p.yaml").write_text("stages: [{name: a, stage: compare, not_a_key: 1}]\n")
    accepted = _refused_keys(tmp_path / "p.yaml")
    assert accepted == set(PIPELINE_KEYS["stage"]) == STAGE_KEYS
    # every documented key, in use: a recipe stage and a plugin stage between them
    (tmp_path / "r.yaml").write_text("seed: 0\n")
    (tmp_path / "all.yaml").write_text(textwrap.dedent("""\
        stages:
          - {name: a, recipe: r.yaml, set: [seed=1], foreach: {seed: [0, 1]}, parallel: 2}
          - {name: b, stage: compare, inputs: {arm: a}, params: {statistic: mean}}
        """))
    _, stages = load_pipeline(tmp_path / "all.yaml")
    used = {"name", "recipe", "set", "foreach", "parallel"} | {"name", "stage", "inputs", "params"}
    assert used == set(PIPELINE_KEYS["stage"])
    assert stages[0].parallel == 2 and stages[1].inputs == {"arm": "a"}


def test_every_pipeline_key_has_a_meaning():
    for level, keys in PIPELINE_KEYS.items():
        for key, (_, default, text) in keys.items():
            assert default and len(text.split()) >= 3, f"PIPELINE_KEYS[{level!r}][{key!r}]"


# --- the inputs each plugin stage reads ------------------------------------------------------------

def read_input_names(cls) -> set[str]:
    """The input names cls's source reads, as far as a static reading can tell: string keys of
    ``inputs.get(...)`` / ``inputs[...]`` (and of a mapping built from ``inputs.items()``), also
    through a loop variable over a literal tuple or a module-level constant of them, and names
    compared with an input's name (``name != "repertoire"``)."""
    module = inspect.getmodule(cls)
    tree = ast.parse(inspect.getsource(module))
    constants = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            try:
                constants[node.targets[0].id] = ast.literal_eval(node.value)
            except Exception:  # not a literal
                pass
    body = next(n for n in ast.walk(tree) if isinstance(n, ast.ClassDef) and n.name == cls.__name__)
    receivers = {"inputs"}
    for node in ast.walk(body):  # X = {k: ... for k, v in inputs.items()}: X holds the inputs too
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.DictComp):
            gens = node.value.generators
            if any(isinstance(g.iter, ast.Call) and isinstance(g.iter.func, ast.Attribute)
                   and isinstance(g.iter.func.value, ast.Name) and g.iter.func.value.id in receivers
                   for g in gens):
                receivers |= {t.id for t in node.targets if isinstance(t, ast.Name)}
    names, variables = set(), set()

    def key(node):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            names.add(node.value)
        elif isinstance(node, ast.Name):
            variables.add(node.id)

    for node in ast.walk(body):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "get"
                and isinstance(node.func.value, ast.Name) and node.func.value.id in receivers and node.args):
            key(node.args[0])
        elif isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id in receivers:
            key(node.slice)
        elif isinstance(node, ast.comprehension) and isinstance(node.iter, ast.Name) and node.iter.id in receivers:
            loop = node.target.id if isinstance(node.target, ast.Name) else None
            for cond in node.ifs:  # name for name in inputs if name != "repertoire"
                for c in ast.walk(cond):
                    if isinstance(c, ast.Compare) and isinstance(c.left, ast.Name) and c.left.id == loop:
                        for side in c.comparators:
                            key(side)
    for node in ast.walk(body):  # loop variables used as keys: what they run over
        if isinstance(node, (ast.For, ast.comprehension)):
            target = node.target
            slots = [target] if isinstance(target, ast.Name) else list(getattr(target, "elts", []))
            for position, slot in enumerate(slots):
                if not (isinstance(slot, ast.Name) and slot.id in variables):
                    continue
                if isinstance(node.iter, ast.Name) and node.iter.id in constants:
                    values = constants[node.iter.id]
                else:
                    try:
                        values = ast.literal_eval(node.iter)
                    except Exception:  # not a literal: nothing to read
                        continue
                for value in values:
                    if not isinstance(target, ast.Name):
                        value = value[position] if isinstance(value, (tuple, list)) and len(value) > position else None
                    if isinstance(value, str):
                        names.add(value)
    return names


def documented_inputs(cls) -> dict[str, str]:
    return meanings(cls, INPUTS)


def test_read_input_names_reads_what_a_stage_reads():
    assert read_input_names(_ExampleStage) == {"plain", "indexed", "kept", "first", "second", "third", "fourth"}


SCENARIOS = (("third", "a label"), ("fourth", "another"))


class _ExampleStage:
    """A stage written in the ways the reader knows."""

    def run(self, inputs, out, progress):
        unknown = [name for name in inputs if name != "kept"]
        get = {k: v for k, v in inputs.items()}
        a = inputs.get("plain"), inputs["indexed"]
        b = {k: get.get(k) for k in ("first", "second")}
        c = [get[key] for key, _ in SCENARIOS]
        return unknown, a, b, c


@pytest.mark.parametrize("name, cls", STAGES, ids=[n for n, _ in STAGES])
def test_every_stage_documents_the_inputs_it_reads(name, cls):
    documented = documented_inputs(cls)
    assert documented, f"stage {name}: no 'Inputs:' block in its docstring"
    assert all(text.strip() for text in documented.values()), name
    wildcard = any(n.isupper() for n in documented)
    read = read_input_names(cls)
    assert wildcard or read, f"stage {name}: no input read from its source, and no LABEL documented"
    undocumented = sorted(read - set(documented))
    assert wildcard or not undocumented, f"stage {name} reads inputs {undocumented} its 'Inputs:' block lacks"
    stale = sorted(set(documented) - read)
    assert wildcard or not stale, f"stage {name} documents inputs {stale} it does not read"


# --- docs/recipes.md -----------------------------------------------------------------------------

def test_recipes_md_is_up_to_date():
    assert (REPO / "docs" / "recipes.md").read_text() == reference(), \
        "regenerate: qdframe reference --out docs/recipes.md"


def test_recipes_md_gives_every_row_a_meaning():
    empty = [line for line in reference().splitlines()
             if line.startswith("| `") and line.rstrip().endswith("|  |")]
    assert not empty, empty[:5]


def test_recipes_md_has_the_pipeline_keys_and_every_stage_input():
    text = reference()
    assert "\n## Pipeline keys\n" in text
    for level in PIPELINE_KEYS.values():
        for key in level:
            assert f"| `{key}` |" in text
    for name, cls in STAGES:
        for input_name in documented_inputs(cls):
            assert f"| `{name}` | `{input_name}` |" in text
