"""The recipe reference, generated from the schema the validator uses (so it cannot drift).

``recipe_reference()`` renders docs/recipes.md (``qdframe reference --out docs/recipes.md``):
the recipe's top-level sections (qdframe.recipes.recipe.TOP), every registered component's parameters
(qdframe.recipes.schema.params_of: the named parameters of its ``__init__`` minus its
``context_params``) with their type, default and meaning, and the pipeline file's keys
(qdframe.runs.pipeline.PIPELINE_KEYS) with the inputs each plugin stage reads.

The meaning of a parameter comes from the component's docstrings, in one convention. A
``Parameters:`` line opens a block with one entry per recipe parameter, indented under it::

    Parameters:
        threshold: the novelty a newcomer must exceed to be added, a distance in descriptor
            space (descriptor units, >= 0)
        mode: ``novelty`` or ``replace``, the admission rule above

``name: meaning``, the name exactly the constructor's; a longer meaning goes on over lines
indented deeper than the names; a blank line or a line indented less ends the block. A number's
meaning ends with its unit and range in parentheses, ``(unit, range)``: the range the
constructor enforces (``(neighbours, >= 1)``), or ``unchecked`` where it enforces none, with the
range that is meant (``(neighbours, unchecked: >= 1 is meant)``), and ``null: ...`` for what
null means. Say what the code does: a range is claimed only where the constructor (or what it
calls at once) refuses values outside it. The block goes in the class docstring or in the docstring of
the ``__init__`` that declares the parameters (a dataclass, whose ``__init__`` is generated: its
class docstring). A subclass inherits the meanings with the constructor: the docstrings of each
class of its method resolution order are read in turn (class docstring, then its own
``__init__``'s), and the first entry found for a name is the one shown, so a subclass may
describe a parameter again. A docstring's first line may be the header itself (an
``__init__``'s docstring opening with ``Parameters:``). tests/test_reference_meanings.py fails when a registered
component's parameter has no entry or an entry names no parameter of the class whose docstring
holds it.

A pipeline stage component documents the inputs it reads (the NAMEs of a stage's ``inputs:
{NAME: STAGE}``) the same way in an ``Inputs:`` block of its class docstring; an upper-case
name (``LABEL``) stands for any name.
"""

from __future__ import annotations

import inspect
import re

import numpy as np

from qdframe.plugins import KINDS, load_registry
from qdframe.recipes.recipe import TOP, Component, Section
from qdframe.recipes.schema import describe, params_of

KIND_SECTIONS = {"task": "task", "container": "container, population", "score": "scores",
                 "selector": "selector", "variation": "variation", "emitter": "emitters",
                 "scheduler": "scheduler", "executor": "executor",
                 "robot": "robot, in planning plans", "planner": "planner, in planning plans",
                 "adaptation": "adaptation, in planning plans", "stage": "stage, in pipelines"}
PARAMETERS, INPUTS = "Parameters:", "Inputs:"
_ENTRY = re.compile(r"(\w+): (.*)")


def doc_block(doc: str | None, header: str = PARAMETERS) -> dict[str, str]:
    """name -> meaning of the entries of the ``header`` block of a docstring (the convention
    above; continuation lines joined with spaces); {} when it has none."""
    lines = (doc or "").expandtabs().splitlines()
    out: dict[str, str] = {}
    for i, line in enumerate(lines):
        if line.strip() != header:
            continue
        # only depths relative to the header matter; a header on the docstring's first line
        # (right after the quotes) sits above anything indented after it
        base = -1 if i == 0 else len(line) - len(line.lstrip())
        indent, name = None, None
        for entry in lines[i + 1:]:
            depth = len(entry) - len(entry.lstrip())
            if not entry.strip() or depth <= base:
                break
            indent = depth if indent is None else indent
            match = _ENTRY.fullmatch(entry.strip()) if depth == indent else None
            if match:
                name = match.group(1)
                out[name] = match.group(2).strip()
            elif depth > indent and name is not None:
                out[name] += " " + entry.strip()
            else:  # not an entry: the block ends
                break
        break
    return out


def documenting(cls: type) -> list[tuple[type, str]]:
    """(class, docstring) pairs read for cls's meanings, in order: for each class of cls's
    method resolution order, its own docstring and its own ``__init__``'s."""
    out = []
    for owner in inspect.getmro(cls):
        if owner is object:
            continue
        init = owner.__dict__.get("__init__")
        for doc in (owner.__dict__.get("__doc__"), getattr(init, "__doc__", None)):
            if doc:
                out.append((owner, doc))
    return out


def meanings(cls: type, header: str = PARAMETERS) -> dict[str, str]:
    """name -> meaning of the entries of cls's ``header`` blocks, a subclass's first."""
    out: dict[str, str] = {}
    for _owner, doc in documenting(cls):
        for name, text in doc_block(doc, header).items():
            out.setdefault(name, text)
    return out


def _cell(text: str) -> str:
    """text fit for a Markdown table cell."""
    return " ".join(text.split()).replace("|", "\\|")


def recipe_reference() -> str:
    """Markdown: every top-level section and every registered component's parameters, and the
    pipeline keys."""
    lines = ["# Recipe reference", "",
             "Generated by `qdframe reference` from the schema the validator uses and the "
             "components' docstrings (qdframe/cli/reference.py says how a plugin documents its "
             "parameters); do not edit. Units and ranges are in parentheses: the range the "
             "constructor enforces, *unchecked* where it enforces none. Pipeline files: "
             "[Pipeline keys](#pipeline-keys), at the end.",
             "", "## Top-level sections", "", "| key | type | default | meaning |",
             "|---|---|---|---|"]
    for key, (ann, default, doc) in TOP.items():
        from qdframe.recipes.recipe import REQUIRED

        d = "required" if default is REQUIRED else f"`{default!r}`"
        if isinstance(ann, Component):
            kind = f"a {ann.kind} (mapping with `type`)"
        elif isinstance(ann, Section):
            kind = "a mapping (below)"
        else:
            kind = describe(ann)
        lines.append(f"| `{key}` | {kind} | {d} | {doc} |")
        if isinstance(ann, Section):
            for sub, (sann, sdef, sdoc) in ann.fields.items():
                lines.append(f"| `{key}.{sub}` | {describe(sann)} | `{sdef!r}` | {sdoc} |")
    registry = load_registry()
    stages = []
    for kind in KINDS:
        if kind == "command" or kind not in KIND_SECTIONS:
            continue
        lines += ["", f"## {kind.capitalize()}s (`{KIND_SECTIONS[kind]}`)", ""]
        for entry in sorted(registry.entries(), key=lambda e: e.name):
            if entry.kind != kind:
                continue
            if kind == "stage":
                stages.append(entry)
            doc = inspect.getdoc(entry.obj) or ""
            first = doc.split("\n\n")[0].replace("\n", " ")
            lines += [f"### `{entry.name}`", "", f"{first} *(from {entry.source.split()[0]})*", ""]
            params = params_of(entry.obj)
            if not params:
                lines += ["No parameters.", ""]
                continue
            meaning = meanings(entry.obj)
            lines += ["| key | type | default | meaning |", "|---|---|---|---|"]
            for p in params:
                d = "required" if p.required else f"`{p.default!r}`"
                lines.append(f"| `{p.name}` | {p.describe()} | {d} | {_cell(meaning.get(p.name, ''))} |")
            lines.append("")
            if kind == "task":
                lines += _task_spaces(entry.obj)
    lines += _pipeline_keys(stages)
    return "\n".join(lines).rstrip() + "\n"


def _pipeline_keys(stages) -> list[str]:
    """The pipeline file's keys (qdframe.runs.pipeline.PIPELINE_KEYS) and each plugin stage's inputs."""
    from qdframe.runs.pipeline import PIPELINE_KEYS

    lines = ["", "## Pipeline keys", "",
             "A pipeline file (`qdframe run PIPELINE.yaml --out OUT`) is a mapping with the keys "
             "below; each entry of `stages` is one stage, a QD recipe (`recipe:`) or a plugin stage "
             "(`stage:`, a component of the Stages section above, with its `params`). The stages run "
             "in order into `OUT/NAME/`; a stage whose recipe or parameters and inputs are unchanged "
             "is reused, an interrupted one resumed.", ""]
    for level, title in (("pipeline", "Top-level keys"), ("stage", "Keys of each entry of `stages`")):
        lines += [f"### {title}", "", "| key | type | default | meaning |", "|---|---|---|---|"]
        for key, (ann, default, doc) in PIPELINE_KEYS[level].items():
            lines.append(f"| `{key}` | {describe(ann)} | {default} | {_cell(doc)} |")
        lines.append("")
    lines += ["### Inputs of the plugin stages", "",
              "The names a plugin stage reads from its `inputs: {NAME: STAGE}` (each an earlier "
              "stage's folder, or the list of a `foreach` stage's folders); an upper-case name "
              "stands for any name.", "", "| stage | input | meaning |", "|---|---|---|"]
    for entry in stages:
        inputs = meanings(entry.obj, INPUTS)
        for name, text in inputs.items() or [("", "not documented")]:
            lines.append(f"| `{entry.name}` | {f'`{name}`' if name else ''} | {_cell(text)} |")
    return lines


def _range(low, high) -> str:
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    if low.size and np.all(low == low[0]) and np.all(high == high[0]):
        return f"[{low[0]:.4g}, {high[0]:.4g}] each"
    return ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in zip(low, high))


def _task_spaces(cls) -> list[str]:
    """What a task with its default parameters evaluates: genome, descriptors, fitness (for
    sizing containers and QD-score offsets)."""
    try:
        task = cls()
    except Exception:  # required parameters: nothing to show without them
        return []
    names = ", ".join(getattr(task, "descriptor_names", ()) or ()) or "unnamed"
    low = getattr(task, "fitness_low", None)
    return [f"With its defaults: genome {task.genome_dim} values in {_range(task.genome_low, task.genome_high)}; "
            f"descriptors {task.descriptor_dim} ({names}) in {_range(task.descriptor_low, task.descriptor_high)}; "
            f"fitness: {getattr(task, 'fitness_name', 'fitness')}, higher is better, lowest "
            f"{'not declared' if low is None else f'{low:.6g}'} (the default QD-score offset).", ""]
