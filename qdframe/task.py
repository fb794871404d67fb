"""The task contract: what the core asks of anything it evaluates.

A task turns a batch of genomes into fitness, descriptors and optional per-individual extras.
Tasks are built from recipe parameters by name through the plugin registry, once per worker:
``setup()`` runs once before the first evaluation (build a physics world there), ``evaluate()``
is then called many times with batches and must be deterministic: the same genome and seed give
the same result whatever was evaluated before and whichever worker runs it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from qdframe.plugins import load_registry


class Status(IntEnum):
    """Per-individual outcome of an evaluation (stored as int8)."""

    OK = 0
    INVALID = 1  # evaluated fine, the task said valid=False
    FAILED = 2  # every attempt raised, returned NaN, timed out or lost its worker


@dataclass
class Evaluation:
    """Results for a batch of n individuals.

    fitness: (n,) float, higher is better.
    descriptors: (n, descriptor_dim) float.
    valid: (n,) bool; an invalid individual (e.g. a robot that flipped over) is never added.
    extras: name -> (n, ...) array of anything else worth storing with the individual.
    """

    fitness: np.ndarray
    descriptors: np.ndarray
    valid: np.ndarray | None = None
    extras: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.fitness = np.asarray(self.fitness, dtype=float).reshape(-1)
        n = self.fitness.shape[0]
        descriptors = np.asarray(self.descriptors, dtype=float)
        # (n, -1) is ambiguous for n = 0: an empty batch keeps the width it was given
        width = descriptors.shape[-1] if n == 0 and descriptors.ndim == 2 else -1
        self.descriptors = descriptors.reshape(n, width)
        if self.valid is None:
            self.valid = np.ones(n, dtype=bool)
        self.valid = np.asarray(self.valid, dtype=bool).reshape(n)
        self.extras = {k: np.asarray(v) for k, v in self.extras.items()}
        for k, v in self.extras.items():
            if v.shape[:1] != (n,):
                raise ValueError(f"extra {k!r} has shape {v.shape}, expected ({n}, ...)")

    def __len__(self) -> int:
        return self.fitness.shape[0]

    @staticmethod
    def concatenate(parts: list["Evaluation"]) -> "Evaluation":
        """Join evaluations of consecutive chunks into one, in order."""
        keys = parts[0].extras.keys()
        return Evaluation(
            fitness=np.concatenate([p.fitness for p in parts]),
            descriptors=np.concatenate([p.descriptors for p in parts]),
            valid=np.concatenate([p.valid for p in parts]),
            extras={k: np.concatenate([p.extras[k] for p in parts]) for k in keys},
        )


class Task:
    """Base class of every task. Subclasses take their recipe parameters as keyword arguments.

    Attributes a subclass must set in ``__init__`` (cheap, no heavy work there):
      genome_dim: int
      genome_low, genome_high: (genome_dim,) bounds of the genotype
      descriptor_dim: int
      descriptor_low, descriptor_high: (descriptor_dim,) the natural descriptor range
    Optional, for figures and QD scores:
      descriptor_names: one label per descriptor, with its unit;
      fitness_name: the fitness's label, with its unit (higher is always better);
      fitness_low: the lowest fitness the task can return. The QD score counts each member's
        fitness - qd_offset, and qd_offset defaults to fitness_low, so the QD score never falls
        as elites are added. A recipe on a task without it must set ``outputs.qd_offset``.
      deterministic: True when an individual's result (fitness, descriptors, valid, extras)
        depends on its genome alone: the seed is ignored, so a bitwise copy of a genome gets the
        same result bit for bit. The loop then takes a copy's result from its evaluation cache
        instead of evaluating it again (``evaluation.cache``, qdframe/executors/cache.py). Default False;
        a task whose result depends on the seed for some setting (noise, random terrain) must
        say False for that setting (a property, or set it in ``__init__``).
    """

    descriptor_names: tuple[str, ...] = ()
    deterministic: bool = False
    fitness_name: str = "fitness"
    fitness_low: float | None = None
    genome_dim: int
    descriptor_dim: int
    genome_low: np.ndarray
    genome_high: np.ndarray
    descriptor_low: np.ndarray
    descriptor_high: np.ndarray

    def setup(self) -> None:
        """Heavy, once-per-worker initialisation (simulators, worlds). Default: nothing."""

    def evaluate(self, genomes: np.ndarray, seeds: np.ndarray) -> Evaluation:
        """Evaluate genomes (n, genome_dim); seeds (n,) uint64 for stochastic tasks."""
        raise NotImplementedError

    def close(self) -> None:
        """Release what setup() acquired. Default: nothing."""


@dataclass(frozen=True)
class TaskSpec:
    """A picklable description of a task: registry name, parameters and extra plugin modules.

    Executors send this to their workers, which call ``build()`` once and keep the task.
    """

    name: str
    params: dict
    plugins: tuple[str, ...] = ()

    def build(self) -> Task:
        cls = load_registry(self.plugins).get("task", self.name)
        return cls(**self.params)
