"""From a resolved recipe to live objects: task, algorithm and executor."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from qdframe.algorithm import QDAlgorithm
from qdframe.executors.cache import make_cache
from qdframe.errors import RecipeError
from qdframe.plugins import Registry, load_registry
from qdframe.recipes.schema import is_placeholder
from qdframe.task import Task, TaskSpec


@dataclass
class Built:
    spec: TaskSpec
    task: Task  # a main-process instance, never set up: bounds and dimensions only
    algorithm: QDAlgorithm
    registry: Registry
    qd_offset: float  # outputs.qd_offset, or the task's fitness_low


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


def _container(registry: Registry, recipe: dict, key: str, task: Task, ctx: dict):
    """The container at recipe[key]; its errors, and a dimension that is not the task's, name
    the task and its descriptor dimension."""
    try:
        container = make(registry, "container", recipe[key], key, ctx)
    except MemoryError:
        raise RecipeError(f"{key} ({recipe[key]['type']}): too large to hold in this machine's memory "
                          f"({', '.join(f'{k}: {v}' for k, v in recipe[key].items() if k != 'type')})") from None
    except RecipeError as exc:
        raise RecipeError(f"{exc} (task {recipe['task']['type']}, descriptor dimension "
                          f"{task.descriptor_dim})") from None
    dim = getattr(container, "descriptor_dim", task.descriptor_dim)
    if dim != task.descriptor_dim:
        raise RecipeError(f"{key} ({recipe[key]['type']}): is {dim}-dimensional but task "
                          f"{recipe['task']['type']} has {task.descriptor_dim}-dimensional descriptors")
    return container


def build(recipe: dict, check_offset: bool = True) -> Built:
    """Task, containers, scores, selector and variation or emitters, and the loop of a resolved
    recipe. ``check_offset=False`` (resuming a saved run) takes its qd_offset as it was saved."""
    registry = load_registry(tuple(recipe["plugins"]))
    task_conf = recipe["task"]
    spec = TaskSpec(task_conf["type"], {k: v for k, v in task_conf.items() if k != "type"},
                    tuple(recipe["plugins"]))
    task = make(registry, "task", task_conf, "task")
    make(registry, "executor", recipe["executor"], "executor")  # its parameters checked up front
    ctx = task_context(task)
    container = _container(registry, recipe, "container", task, ctx)
    population = None
    if recipe["population"] is not None:
        population = _container(registry, recipe, "population", task, ctx)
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
    algorithm.cache = make_cache(recipe, task)  # None unless on and the task is deterministic
    return Built(spec, task, algorithm, registry, qd_offset(recipe, task, check_offset))


def qd_offset(recipe: dict, task: Task, check: bool = True) -> float:
    """The QD score's offset: outputs.qd_offset, else the task's fitness_low; a RecipeError if
    neither is there, or if the offset is above the task's lowest fitness (the QD score could
    then fall as elites are added)."""
    given, low = recipe["outputs"]["qd_offset"], getattr(task, "fitness_low", None)
    name = recipe["task"]["type"]
    if not check:
        return float(given if given is not None else low if low is not None else 0.0)
    if given is None and low is None:
        raise RecipeError(f"outputs.qd_offset: task {name} declares no lowest fitness "
                          f"(fitness_low); set outputs.qd_offset to a value no fitness goes below")
    if given is not None and low is not None and given > low:
        raise RecipeError(f"outputs.qd_offset: {given} is above task {name}'s lowest fitness {low}: "
                          f"QD scores could fall as elites are added; leave it out (default) or lower it")
    return float(low if given is None else given)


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
