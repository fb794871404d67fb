"""A plugin module for the tests: a slow task (to interrupt runs), a 3-D descriptor task and a
faulty one (infinite fitness, a process ended by its evaluation)."""

import os
import time

import numpy as np

from qdframe.plugins import hookimpl
from qdframe.task import Evaluation, Task


class SlowSphere(Task):
    """The 4-D sphere with a sleep per batch, so a run can be killed part-way."""

    def __init__(self, *, sleep: float = 0.05, shift: float = 0.0):
        self.sleep, self.shift = sleep, shift
        self.genome_dim, self.descriptor_dim = 4, 2
        self.genome_low, self.genome_high = np.full(4, -1.0), np.full(4, 1.0)
        self.descriptor_low, self.descriptor_high = np.full(2, -1.0), np.full(2, 1.0)
        self.fitness_low = -4.1  # -4 at a corner, and the noise

    def evaluate(self, genomes, seeds):
        time.sleep(self.sleep)
        noise = np.array([np.random.default_rng(int(s)).normal() for s in seeds]) * 1e-3
        return Evaluation(-np.sum(genomes ** 2, axis=1) + noise, genomes[:, :2] + self.shift,
                          extras={"seed_noise": noise})


class Cube(Task):
    """Genome in [0, 1]^3 is its own 3-D descriptor; fitness 0 (an NS-like task)."""

    def __init__(self, *, sources: list[str] | None = None):
        self.sources = sources
        self.genome_dim = self.descriptor_dim = 3
        self.genome_low = self.descriptor_low = np.zeros(3)
        self.genome_high = self.descriptor_high = np.ones(3)
        self.fitness_low = 0.0

    def evaluate(self, genomes, seeds):
        return Evaluation(np.zeros(len(genomes)), genomes)


class Faulty(Task):
    """The 2-D sphere whose first ``infinite`` individuals of each batch get fitness +inf and -inf
    in turn, and whose evaluation ends its process with exit code 3 on batch ``exit_on`` (counted
    in this process from 0; -1: never); ``broken_setup``: its setup in each worker raises."""

    def __init__(self, *, infinite: int = 0, exit_on: int = -1, broken_setup: bool = False):
        self.infinite, self.exit_on, self.batches = infinite, exit_on, 0
        self.broken_setup = broken_setup
        self.genome_dim = self.descriptor_dim = 2
        self.genome_low = self.descriptor_low = np.full(2, -1.0)
        self.genome_high = self.descriptor_high = np.full(2, 1.0)
        self.fitness_low = -2.0

    def setup(self):
        if self.broken_setup:
            raise RuntimeError("this task cannot start")

    def evaluate(self, genomes, seeds):
        if self.batches == self.exit_on:
            os._exit(3)
        self.batches += 1
        fitness = -np.sum(genomes ** 2, axis=1)
        fitness[:self.infinite] = np.where(np.arange(min(self.infinite, len(genomes))) % 2, -np.inf, np.inf)
        return Evaluation(fitness, genomes.copy())


class Unbounded(Faulty):
    """Faulty's sphere, declaring no lowest fitness (as a task may not know it)."""

    fitness_low = None

    def __init__(self):
        super().__init__()
        del self.fitness_low


class Fragile(Task):
    """The 2-D sphere whose individuals with x0 above ``stands_below`` fall over: invalid, with the
    boolean extras flipped (x0 > stands_below) and slipped (also x1 > 0), as a robot's task gives."""

    def __init__(self, *, stands_below: float = 0.0):
        self.stands_below = stands_below
        self.genome_dim = self.descriptor_dim = 2
        self.genome_low = self.descriptor_low = np.full(2, -1.0)
        self.genome_high = self.descriptor_high = np.full(2, 1.0)
        self.fitness_low = -2.0

    def evaluate(self, genomes, seeds):
        flipped = genomes[:, 0] > self.stands_below
        return Evaluation(-np.sum(genomes ** 2, axis=1), genomes.copy(), valid=~flipped,
                          extras={"flipped": flipped, "slipped": flipped & (genomes[:, 1] > 0)})


@hookimpl
def qdframe_register(registry):
    registry.add("task", "slow_sphere", SlowSphere)
    registry.add("task", "cube", Cube)
    registry.add("task", "faulty", Faulty)
    registry.add("task", "unbounded", Unbounded)
    registry.add("task", "fragile", Fragile)
