"""Recipes: a YAML file that names every part of a run, validated before anything runs.

``load_recipe(path, overrides)`` reads, applies ``--set key.path=value`` overrides, checks every
key against the schema (top-level sections below, component parameters from the registry) and
returns the resolved recipe: a plain dict with every default filled in, which is what a run
folder saves and hashes. ``build(recipe)`` turns a resolved recipe into live objects.

Length: the recipe schema (every top-level key with its type, default and meaning) is a table of about 100 lines, and the recipe hash's rule is beside it.
"""

from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml

from qdframe import yamlfile
from qdframe.errors import RecipeError, UserError
from qdframe.storage.names import check_folder_name
from qdframe.plugins import Registry, load_registry
from qdframe.recipes.schema import check, check_params, non_finite, params_of

# Top-level sections: name -> (annotation or a component kind, default, doc). REQUIRED marks
# the ones a recipe must give. Component sections are mappings with a ``type`` key naming a
# registered component plus that component's parameters.
REQUIRED = object()


@dataclass(frozen=True)
class Component:
    kind: str
    optional: bool = False


@dataclass(frozen=True)
class Section:
    fields: dict  # name -> (annotation, default, doc)


TOP: dict[str, tuple[Any, Any, str]] = {
    "name": (str | None, None, "A name for the run; defaults to the recipe file's stem."),
    "seed": (int, 0, "Seed of the run's random generator: same recipe and seed, same result."),
    "plugins": (list[str], [], "Extra plugin modules to import, beside the installed ones."),
    "inputs": (dict[str, str | list[str]], {},
               "Earlier run folders this run consumes, by name; ``${inputs.NAME}`` in task "
               "parameters is replaced by the (absolute) path(s). Each must exist and be complete."),
    "task": (Component("task"), REQUIRED, "What is evaluated."),
    "container": (Component("container"), REQUIRED, "Where individuals are kept."),
    "population": (Component("container", optional=True), None,
                   "An optional second container parents can be drawn from (classic NS)."),
    "scores": (dict[str, dict], {}, "Scores selectors may read, name -> parameters "
               "(fitness is always available)."),
    "selector": (Component("selector", optional=True), None, "How parents are chosen; with "
                 "``variation``, one selection emitter. Give it or ``emitters``."),
    "variation": (list[dict], [], "Variation operators applied in order (each a mapping with "
                  "``type``); an empty list copies parents."),
    "emitters": (list[dict] | None, None, "Several generators sharing each batch, instead of "
                 "``selector``: each a mapping with ``type`` (an emitter), its parameters and "
                 "optionally ``share`` (a weight, default 1) or ``batch`` (genomes per "
                 "generation, given for all or none)."),
    "scheduler": (Component("scheduler", optional=True), None, "How ``emitters`` share the "
                  "batch (default: ``fixed``)."),
    "soft_archive": (Component("container", optional=True), None, "CMA-MAE's threshold "
                     "archive: a grid or cvt with ``learning_rate`` < 1 and ``threshold_min``; "
                     "every evaluated individual goes to it too, and emitters are told its "
                     "results. ``container`` stays the result archive, which is reported."),
    "batch_size": (int, REQUIRED, "Offspring per generation."),
    "init_size": (int | None, None, "Size of the random initial batch (default: batch_size)."),
    "init_from": (str | None, None, "A complete run folder (or ``${inputs.NAME}``): the genomes "
                  "of its final container, re-evaluated by this recipe's task, are the initial "
                  "batch instead of init_size random ones. To refine a repertoire with other task "
                  "parameters, or carry it to another task with the same genomes."),
    "budget": (Section({
        "generations": (int | None, None, "Generations after the initial batch."),
        "evaluations": (int | None, None, "Evaluations in all, initial batch included."),
    }), REQUIRED, "When to stop: give exactly one of generations or evaluations."),
    "executor": (Component("executor"), {"type": "serial"}, "Where evaluations run."),
    "evaluation": (Section({
        "cache": (bool, True, "Take the result of an offspring that is a bitwise copy of a genome "
                  "already evaluated in the run (its unmutated parent, say) from memory instead of "
                  "evaluating it again; only for a task that declares itself deterministic (its "
                  "result depends on the genome alone, seeds ignored: the built-in and robot "
                  "tasks), ignored for others. The archive is bit-identical either way; the "
                  "metrics count ``simulated`` and ``reused`` evaluations apart."),
        "cache_size": (int, 20_000, "Genomes the cache remembers, the least recently used "
                       "forgotten first (entries, >= 1; 286 bytes each for a 12-gene walking controller, "
                       "in general about 8 per gene, descriptor and float extra plus 150, and as "
                       "much again in each checkpoint). 20,000 reuse as much as an unbounded cache at "
                       "the thesis's budgets (measured, benchmarks/README.md); parents are the "
                       "container's members, which a grid of 10,000 cells holds at most."),
        "budget_counts": (Literal["offspring", "simulated"], "offspring", "What "
                          "``budget.evaluations`` counts: every offspring (``offspring``, as "
                          "``evaluations`` in the metrics) or only those the task was run for "
                          "(``simulated``: cached copies are free, so the run goes on until that "
                          "many evaluations were simulated). Only with ``budget.evaluations``."),
    }), {}, "How offspring are evaluated: the evaluation cache (qdframe/executors/cache.py)."),
    "recheck": (Section({
        "task": (dict[str, Any], {}, "Task parameters to change for the re-evaluation."),
    }), None, "Re-evaluate the final members with changed task parameters (a fast run's elites "
              "at the fine timestep, say) and rebuild the container from those results."),
    "checkpoint": (Section({
        "every": (int, 10, "Write a checkpoint at every this many generations (0: only at the end) ..."),
        "min_seconds": (float, 30.0, "... once at least this many seconds of wall time have passed "
                                     "since the last one (0: at each such generation), so a cheap "
                                     "task does not pay for bookkeeping."),
        "keep": (int, 2, "How many recent checkpoints to keep."),
    }), {}, "Periodic checkpoints for resume."),
    "outputs": (Section({
        "metrics": (Literal["csv", "jsonl"], "csv", "Format of the per-generation metrics file."),
        "qd_offset": (float | None, None, "QD score = sum over members of (fitness - qd_offset); "
                      "default (null): the task's lowest fitness (``fitness_low``), so the QD "
                      "score never falls as elites are added. A task that declares none needs "
                      "it set; it may not exceed the task's lowest fitness."),
        "progress": (bool, True, "Show progress: a bar on a terminal, else lines on stderr."),
        "progress_every": (float, 60.0, "Seconds between progress lines when stderr is not a "
                                        "terminal (the log of a long run)."),
    }), {}, "What the run writes."),
}

# THE RECIPE HASH, the whole rule (recipe_hash below; docs/tutorials/robot-plugin.md says it to
# plugin authors, tests/test_recipe_hashes.py pins the hash of every shipped recipe). The hash
# decides whether a folder may be resumed and whether a pipeline reuses a stage. It is the sha256
# of the resolved recipe's canonical JSON, less:
#  1. the sections that do not change results (UNHASHED), so a run may be resumed on another
#     executor, with another checkpoint period or a longer budget;
#  2. the top-level keys added after runs were made (HASHED_WHEN_SET), while they are unset;
#  3. a component's parameters added after runs were made, named in its class attribute
#     ``hashed_when_set``, while they are at their default;
#  4. a component's parameters whose new default changed the results, named in its class
#     attribute ``hashed_unless`` (name -> the value earlier runs had), while they have that value;
# plus ``budget_counts`` when an evaluation budget counts simulated walks (where the run ends).
# So a new parameter of a component keeps every earlier run's hash only if it is named in 3 or 4.
UNHASHED = ("executor", "checkpoint", "budget", "outputs", "evaluation")
HASHED_WHEN_SET = ("init_from", "emitters", "scheduler", "soft_archive")


def recipe_hash(recipe: dict) -> str:
    """sha256 of the result-relevant part of a resolved recipe."""
    core = {k: v for k, v in recipe.items()
            if k not in UNHASHED and not (k in HASHED_WHEN_SET and v is None)}
    counts = (recipe.get("evaluation") or {}).get("budget_counts", "offspring")
    if counts != "offspring":  # where a budget.evaluations ends: a run of the other count is not this one
        core["budget_counts"] = counts
    registry = load_registry(tuple(recipe.get("plugins", [])))
    for key, (ann, _default, _doc) in TOP.items():
        if isinstance(ann, Component) and isinstance(core.get(key), dict):
            core[key] = _hashed_params(registry, ann.kind, core[key])
    if isinstance(core.get("variation"), list):
        core["variation"] = [_hashed_params(registry, "variation", v) for v in core["variation"]]
    return hashlib.sha256(json.dumps(core, sort_keys=True, default=str).encode()).hexdigest()


def _hashed_params(registry: Registry, kind: str, value: dict) -> dict:
    """A resolved component mapping without the ``hashed_when_set`` parameters at their default."""
    try:
        cls = registry.get(kind, value.get("type"))
    except RecipeError:
        return value
    late, legacy = getattr(cls, "hashed_when_set", ()), getattr(cls, "hashed_unless", {})
    if not late and not legacy:
        return value
    defaults = {p.name: p.default for p in params_of(cls)}
    return {k: v for k, v in value.items() if not (k in late and k in defaults and v == defaults[k])
            and not (k in legacy and v == legacy[k])}


def plain(value: Any) -> Any:
    """value with tuples as lists and numpy scalars as Python ones, for YAML/JSON."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def parse_override(text: str) -> tuple[list[str], Any]:
    """'container.shape=[50,50]' -> (['container', 'shape'], [50, 50]); values are YAML."""
    if "=" not in text:
        raise RecipeError(f"--set {text!r}: expected KEY.PATH=VALUE")
    key, raw = text.split("=", 1)
    try:
        value = yamlfile.load(raw)
    except yaml.YAMLError as exc:
        raise RecipeError(f"--set {text!r}: value is not valid YAML ({exc.problem})") from None
    parts = [p for p in key.strip().split(".") if p]
    if not parts:
        raise RecipeError(f"--set {text!r}: empty key")
    return parts, value


def apply_override(recipe: dict, parts: list[str], value: Any) -> None:
    """Set recipe[parts[0]][parts[1]]... = value; list entries by index. Setting the ``type`` of
    a component to another one keeps only the keys the new type accepts (its defaults fill the
    rest), so ``--set executor.type=serial`` works on an executor with ``workers``."""
    node: Any = recipe
    for i, part in enumerate(parts[:-1]):
        if isinstance(node, list):
            node = node[_index(node, part, parts, i)]
        elif isinstance(node, dict):
            node = node.setdefault(part, {})
        else:
            raise RecipeError(f"--set {'.'.join(parts)}: {'.'.join(parts[:i])} is "
                              f"{node!r}, not a mapping or a list")
    last = parts[-1]
    if isinstance(node, list):
        node[_index(node, last, parts, len(parts) - 1)] = value
    elif isinstance(node, dict):
        if last == "type" and node.get("type") not in (None, value):
            _retype(recipe, parts, node, value)
        node[last] = value
    else:
        raise RecipeError(f"--set {'.'.join(parts)}: {'.'.join(parts[:-1])} is {node!r}, not a mapping")


def _retype(recipe: dict, parts: list[str], node: dict, new: Any) -> None:
    """Drop from the component mapping node the keys its new type ``new`` does not accept."""
    top = TOP.get(parts[0], (None,))[0]
    kind = top.kind if isinstance(top, Component) and len(parts) == 2 else \
        "variation" if parts[0] == "variation" and len(parts) == 3 else None
    if kind is None or not isinstance(new, str):
        return
    try:
        registry = load_registry(tuple(recipe.get("plugins") or ()))
        accepted = {p.name for p in params_of(registry.get(kind, new))}
    except RecipeError:
        return  # an unknown type: the recipe check names it
    for key in [k for k in node if k != "type" and k not in accepted]:
        del node[key]


def _index(node: list, part: str, parts: list[str], i: int) -> int:
    where = f"--set {'.'.join(parts)}: {'.'.join(parts[:i])}"
    try:
        index = int(part)
    except ValueError:
        raise RecipeError(f"{where} is a list: {part!r} must be an index") from None
    if not 0 <= index < len(node):
        raise RecipeError(f"{where} has {len(node)} entries (indices 0 to {len(node) - 1}), "
                          f"not {index}")
    return index


def read_yaml(path: Path) -> dict:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"{path}: no such recipe file") from None
    except UnicodeDecodeError as exc:
        raise RecipeError(f"{path}: not a text file (a recipe is UTF-8 YAML; byte "
                          f"{exc.object[exc.start]:#04x} at offset {exc.start} is not text)") from None
    except OSError as exc:
        raise UserError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        data = yamlfile.load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise RecipeError(f"{path}: not valid YAML{at}: {getattr(exc, 'problem', exc)}") from None
    if data is None:
        raise RecipeError(f"{path}: the file is empty (a recipe is a mapping of sections)")
    if not isinstance(data, dict):
        raise RecipeError(f"{path}: a recipe must be a mapping of sections, got {type(data).__name__}")
    return data


def load_recipe(path: str | Path, overrides: list[str] = (), check_inputs: bool = True) -> dict:
    """The resolved recipe of the file at path with overrides applied (RecipeError if invalid);
    ``check_inputs`` as in ``resolve``."""
    path = Path(path)
    raw = read_yaml(path)
    for text in overrides:
        apply_override(raw, *parse_override(text))
    try:
        recipe = resolve(raw, check_inputs=check_inputs)
    except RecipeError as exc:
        raise RecipeError(f"{path}: {exc}") from None
    if recipe["name"] is None:
        recipe["name"] = path.stem
    return recipe


def _at(raw: Any, path: str) -> Any:
    """The value at a key path of non_finite's form ('container.bounds[0][1]')."""
    import re

    for name, index in re.findall(r"([^.\[\]]+)|\[(\d+)\]", path):
        raw = raw[int(index)] if index else raw[name]
    return raw


def resolve(raw: dict, check_inputs: bool = True) -> dict:
    """Validate a raw recipe mapping and fill in every default (RecipeError names the key).

    ``check_inputs=False`` validates without the input folders: they are taken as given,
    unchecked, and an input the task names but the recipe does not give stands as the
    placeholder "<inputs.NAME>" (to validate a pipeline stage, or a recipe a pipeline feeds)."""
    unknown = [k for k in raw if k not in TOP]
    if unknown:
        import difflib

        close = difflib.get_close_matches(unknown[0], list(TOP), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise RecipeError(f"unknown key {unknown[0]!r}{hint} (sections: {', '.join(TOP)})")
    bad = non_finite(raw)
    if bad:  # nowhere in a recipe is NaN or infinity a meaningful value
        raise RecipeError(f"{bad}: expected a finite number, got {_at(raw, bad)!r}")
    plugins = check(raw.get("plugins", []), list[str], "plugins")
    inputs = check(raw.get("inputs") or {}, TOP["inputs"][0], "inputs")
    if check_inputs:
        inputs = {k: check_input(k, v) for k, v in inputs.items()}
    raw = {**raw, "inputs": inputs}
    if isinstance(raw.get("task"), dict):
        raw["task"] = substitute_inputs(raw["task"], inputs, placeholders=not check_inputs)
    if isinstance(raw.get("init_from"), str):
        raw["init_from"] = substitute_inputs(raw["init_from"], inputs, not check_inputs, "init_from")
        if check_inputs:
            from qdframe.storage.results import check_complete

            raw["init_from"] = str(check_complete(Path(raw["init_from"]), "init_from"))
    registry = load_registry(tuple(plugins))
    out: dict[str, Any] = {}
    for key, (ann, default, _doc) in TOP.items():
        given = key in raw and raw[key] is not None
        if not given and default is REQUIRED:
            raise RecipeError(f"missing required section {key!r}")
        value = raw[key] if given else copy.deepcopy(default)
        if isinstance(ann, Component):
            out[key] = None if value is None else component(registry, ann.kind, value, key)
        elif isinstance(ann, Section):
            out[key] = None if value is None else section(ann, value, key)
        else:
            out[key] = check(value, ann, key)
    out["scores"] = {name: component(registry, "score", {"type": name, **(params or {})},
                                     f"scores.{name}")
                     for name, params in out["scores"].items()}
    if out["recheck"] is not None:
        task_cls = registry.get("task", out["task"]["type"])
        merged = {**{k: v for k, v in out["task"].items() if k != "type"}, **out["recheck"]["task"]}
        check_params(task_cls, {k: merged[k] for k in out["recheck"]["task"]}, "recheck.task")
    out["variation"] = [component(registry, "variation", v, f"variation[{i}]")
                        for i, v in enumerate(out["variation"])]
    if (out["selector"] is None) == (out["emitters"] is None):
        raise RecipeError("give either 'selector' (and 'variation') or 'emitters'")
    if out["emitters"] is not None:
        if out["variation"]:
            raise RecipeError("variation: give the variation of a selection emitter inside its "
                              "entry of 'emitters'")
        if not out["emitters"]:
            raise RecipeError("emitters: give at least one emitter")
        out["emitters"] = [emitter_entry(registry, e, f"emitters[{i}]")
                           for i, e in enumerate(out["emitters"])]
        out["scheduler"] = component(registry, "scheduler", out["scheduler"] or {"type": "fixed"},
                                     "scheduler")
    else:
        for key in ("scheduler", "soft_archive"):
            if out[key] is not None:
                raise RecipeError(f"{key}: only with 'emitters' (the emitters read it)")
    budget = out["budget"]
    if (budget["generations"] is None) == (budget["evaluations"] is None):
        raise RecipeError("budget: give exactly one of 'generations' or 'evaluations'")
    if budget["generations"] is not None and budget["generations"] < 0:
        raise RecipeError(f"budget.generations: must be >= 0, got {budget['generations']}")
    if budget["evaluations"] is not None and budget["evaluations"] < 1:  # 0 would evaluate nothing
        raise RecipeError(f"budget.evaluations: must be >= 1, got {budget['evaluations']}")
    if out["evaluation"]["cache_size"] < 1:
        raise RecipeError(f"evaluation.cache_size: must be >= 1, got {out['evaluation']['cache_size']}")
    if out["evaluation"]["budget_counts"] == "simulated" and budget["evaluations"] is None:
        raise RecipeError("evaluation.budget_counts: 'simulated' counts toward budget.evaluations; "
                          "this budget is in generations (leave it out, or give budget.evaluations)")
    if out["batch_size"] < 1:
        raise RecipeError(f"batch_size: must be >= 1, got {out['batch_size']}")
    if out["init_size"] is None:
        out["init_size"] = out["batch_size"]
    if out["init_size"] < 0:
        raise RecipeError(f"init_size: must be >= 0, got {out['init_size']}")
    for key, low in (("seed", 0), ("checkpoint.every", 0), ("checkpoint.keep", 1),
                     ("checkpoint.min_seconds", 0), ("outputs.progress_every", 0)):
        section_name, _, field_name = key.rpartition(".")
        value = out[section_name][field_name] if section_name else out[key]
        if value < low:
            raise RecipeError(f"{key}: must be >= {low}, got {value}")
    if out["name"] is not None:  # the default run folder is runs/NAME
        check_folder_name(out["name"], "name")
    return plain(out)


def component(registry: Registry, kind: str, value: Any, where: str) -> dict:
    """A component mapping checked: its type is registered and its parameters fit."""
    if isinstance(value, str):
        value = {"type": value}
    if not isinstance(value, dict):
        raise RecipeError(f"{where}: expected a mapping with 'type', got {value!r}")
    if "type" not in value:
        raise RecipeError(f"{where}: missing required key 'type' (the {kind} to use: "
                          f"{', '.join(registry.names(kind))})")
    name = value["type"]
    cls = registry.get(kind, name, where=f"{where}.type")
    params = check_params(cls, {k: v for k, v in value.items() if k != "type"}, where)
    return {"type": name, **params}


def emitter_entry(registry: Registry, value: Any, where: str) -> dict:
    """An entry of ``emitters``: an emitter component plus its ``share`` or ``batch``; the
    emitter's component parameters (a selection emitter's selector, variation) checked too."""
    if not isinstance(value, dict):
        raise RecipeError(f"{where}: expected a mapping with 'type', got {value!r}")
    share = check(value.get("share", 1.0), float, f"{where}.share")
    batch = check(value.get("batch"), int | None, f"{where}.batch")
    if share <= 0:
        raise RecipeError(f"{where}.share: must be > 0 (a weight of the batch), got {share:g}")
    if batch is not None and batch < 1:
        raise RecipeError(f"{where}.batch: must be >= 1 (genomes per generation), got {batch}")
    out = component(registry, "emitter", {k: v for k, v in value.items()
                                          if k not in ("share", "batch")}, where)
    for name, kind in getattr(registry.get("emitter", out["type"]), "component_params", {}).items():
        if isinstance(out[name], (list, tuple)):
            out[name] = [component(registry, kind, v, f"{where}.{name}[{i}]")
                         for i, v in enumerate(out[name])]
        else:
            out[name] = component(registry, kind, out[name], f"{where}.{name}")
    return {**out, "share": share, "batch": batch}


def section(spec: Section, value: Any, where: str) -> dict:
    if not isinstance(value, dict):
        raise RecipeError(f"{where}: expected a mapping, got {value!r}")
    unknown = [k for k in value if k not in spec.fields]
    if unknown:
        raise RecipeError(f"{where}: unknown key {unknown[0]!r} (keys: {', '.join(spec.fields)})")
    return {k: check(value[k], ann, f"{where}.{k}") if k in value else copy.deepcopy(d)
            for k, (ann, d, _doc) in spec.fields.items()}


def check_input(name: str, value: str | list[str]) -> str | list[str]:
    """Input run folder(s) as absolute paths, each checked to exist and be complete."""
    from qdframe.storage.results import check_complete

    paths = [value] if isinstance(value, str) else list(value)
    resolved = [str(check_complete(Path(p), f"inputs.{name}")) for p in paths]
    return resolved[0] if isinstance(value, str) else resolved


def substitute_inputs(value: Any, inputs: dict, placeholders: bool = False, where: str = "task") -> Any:
    """Replace '${inputs.NAME}' strings anywhere in value (the recipe's ``where``) by the
    input's path(s)."""
    if isinstance(value, dict):
        return {k: substitute_inputs(v, inputs, placeholders, where) for k, v in value.items()}
    if isinstance(value, list):
        return [substitute_inputs(v, inputs, placeholders, where) for v in value]
    if isinstance(value, str) and value.startswith("${inputs.") and value.endswith("}"):
        name = value[len("${inputs."):-1]
        if name in inputs:
            return inputs[name]
        if placeholders:
            return f"<inputs.{name}>"
        raise RecipeError(f"{where}: {value} names no entry of 'inputs' (inputs: "
                          f"{', '.join(inputs) or 'none'}); give it with --set "
                          f"'inputs.{name}=...' or run the recipe as a pipeline stage")
    return value
