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


def _container(registry: Registry, recipe: dict, key: str, task: Task, ctx: dict):
    """The container at recipe[key]; its errors, and a dimension that is not the task's, name
    the task and its descriptor dimension."""
    try:
        container = make(registry, "container", recipe[key], key, ctx)
    except RecipeError as exc:
        raise RecipeError(f"{exc} (task {recipe['task']['type']}, descriptor dimension "
                          f"{task.descriptor_dim})") from None
    dim = getattr(container, "descriptor_dim", task.descriptor_dim)
    if dim != task.descriptor_dim:
        raise RecipeError(f"{key} ({recipe[key]['type']}): is {dim}-dimensional but task "
                          f"{recipe['task']['type']} has {task.descriptor_dim}-dimensional descriptors")
    return container


def build(recipe: dict) -> Built:
    """Task, containers, scores, selector, variation and the loop of a resolved recipe."""
    registry = load_registry(tuple(recipe["plugins"]))
    task_conf = recipe["task"]
    spec = TaskSpec(task_conf["type"], {k: v for k, v in task_conf.items() if k != "type"},
                    tuple(recipe["plugins"]))
    task = make(registry, "task", task_conf, "task")
    ctx = task_context(task)
    container = _container(registry, recipe, "container", task, ctx)
    population = None
    if recipe["population"] is not None:
        population = _container(registry, recipe, "population", task, ctx)
    scores = {name: make(registry, "score", conf, f"scores.{name}", ctx)
              for name, conf in recipe["scores"].items()}
    selector = make(registry, "selector", recipe["selector"], "selector", ctx)
    variation = [make(registry, "variation", conf, f"variation[{i}]", ctx)
                 for i, conf in enumerate(recipe["variation"])]
    try:
        algorithm = QDAlgorithm(
            container=container, selector=selector, variation=variation, scores=scores,
            population=population, genome_low=np.asarray(ctx["genome_low"]),
            genome_high=np.asarray(ctx["genome_high"]), batch_size=recipe["batch_size"],
            init_size=recipe["init_size"], seed=recipe["seed"],
        )
    except ValueError as exc:
        raise RecipeError(f"selector: {exc}") from None
    return Built(spec, task, algorithm, registry)


def make_executor(recipe: dict, registry: Registry | None = None):
    registry = registry or load_registry(tuple(recipe["plugins"]))
    return make(registry, "executor", recipe["executor"], "executor")
