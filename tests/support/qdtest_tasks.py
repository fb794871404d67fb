"""A plugin module for the tests: a slow task (to interrupt runs) and a 3-D descriptor task."""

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

    def evaluate(self, genomes, seeds):
        return Evaluation(np.zeros(len(genomes)), genomes)


@hookimpl
def qdframe_register(registry):
    registry.add("task", "slow_sphere", SlowSphere)
    registry.add("task", "cube", Cube)
