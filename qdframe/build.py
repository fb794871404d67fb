"""From a resolved recipe to live objects: task, algorithm and executor."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .algorithm import QDAlgorithm
from .errors import RecipeError
from .plugins import Registry, load_registry
from .schema import is_placeholder
from .task import Task, TaskSpec


@dataclass
class Built:
    spec: TaskSpec
    task: Task  # a main-process instance, never set up: bounds and dimensions only
    algorithm: QDAlgorithm
    registry: Registry


def make(registry: Registry, kind: str, conf: dict, where: str, context: dict | None = None) -> Any:
    """Instantiate the component conf = {'type': name, **params}; constructor errors become
    RecipeErrors naming the recipe key."""
    cls = registry.get(kind, conf["type"], where=f"{where}.type")
    params = {k: v for k, v in conf.items() if k != "type" and not is_placeholder(v)}
    for name in getattr(cls, "context_params", ()):
        if context and name in context:
            params[name] = context[name]
    try:
        return cls(**params)
    except (ValueError, TypeError) as exc:
        raise RecipeError(f"{where} ({conf['type']}): {exc}") from None


def task_context(task: Task) -> dict:
    return {
        "genome_dim": int(task.genome_dim),
        "descriptor_dim": int(task.descriptor_dim),
        "genome_low": np.asarray(task.genome_low, dtype=float).tolist(),
        "genome_high": np.asarray(task.genome_high, dtype=float).tolist(),
        "descriptor_low": np.asarray(task.descriptor_low, dtype=float).tolist(),
        "descriptor_high": np.asarray(task.descriptor_high, dtype=float).tolist(),
    }


def build(recipe: dict) -> Built:
    """Task, containers, scores, selector and variation or emitters, and the loop of a resolved
    recipe."""
    registry = load_registry(tuple(recipe["plugins"]))
    task_conf = recipe["task"]
    spec = TaskSpec(task_conf["type"], {k: v for k, v in task_conf.items() if k != "type"},
                    tuple(recipe["plugins"]))
    task = make(registry, "task", task_conf, "task")
    ctx = task_context(task)
    container = make(registry, "container", recipe["container"], "container", ctx)
    population = None
    if recipe["population"] is not None:
        population = make(registry, "container", recipe["population"], "population", ctx)
    scores = {name: make(registry, "score", conf, f"scores.{name}", ctx)
              for name, conf in recipe["scores"].items()}
    soft = recipe.get("soft_archive")
    soft_archive = None if soft is None else make(registry, "container", soft, "soft_archive", ctx)
    parts: dict = {}
    entries = recipe.get("emitters")
    if entries is None:
        parts["selector"] = make(registry, "selector", recipe["selector"], "selector", ctx)
        parts["variation"] = [make(registry, "variation", conf, f"variation[{i}]", ctx)
                              for i, conf in enumerate(recipe["variation"])]
    else:
        parts["emitters"] = [make_emitter(registry, e, f"emitters[{i}]", ctx)
                             for i, e in enumerate(entries)]
        parts["emitter_names"] = [f"e{i}_{e['type']}" for i, e in enumerate(entries)]
        sched_ctx = {"batch_size": recipe["batch_size"], "shares": [e["share"] for e in entries],
                     "batches": [e["batch"] for e in entries]}
        parts["scheduler"] = make(registry, "scheduler", recipe["scheduler"], "scheduler", sched_ctx)
    try:
        algorithm = QDAlgorithm(
            container=container, scores=scores, population=population,
            soft_archive=soft_archive, genome_low=np.asarray(ctx["genome_low"]),
            genome_high=np.asarray(ctx["genome_high"]), batch_size=recipe["batch_size"],
            init_size=recipe["init_size"], seed=recipe["seed"], **parts,
        )
    except ValueError as exc:
        raise RecipeError(f"selector: {exc}" if entries is None else str(exc)) from None
    return Built(spec, task, algorithm, registry)


def make_emitter(registry: Registry, entry: dict, where: str, context: dict):
    """The emitter of an ``emitters`` entry, its component parameters built first."""
    cls = registry.get("emitter", entry["type"], where=f"{where}.type")
    conf = {k: v for k, v in entry.items() if k not in ("share", "batch")}
    for name, kind in cls.component_params.items():
        value = conf.pop(name)
        conf[name] = [make(registry, kind, c, f"{where}.{name}[{i}]", context) for i, c in enumerate(value)] \
            if isinstance(value, list) else make(registry, kind, value, f"{where}.{name}", context)
    params = {k: v for k, v in conf.items() if k != "type" and not is_placeholder(v)}
    params.update({k: context[k] for k in cls.context_params if k in context})
    try:
        return cls(**params)
    except (ValueError, TypeError) as exc:
        raise RecipeError(f"{where} ({entry['type']}): {exc}") from None


def make_executor(recipe: dict, registry: Registry | None = None):
    registry = registry or load_registry(tuple(recipe["plugins"]))
    return make(registry, "executor", recipe["executor"], "executor")
