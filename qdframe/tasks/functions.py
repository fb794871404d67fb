"""Sphere and Rastrigin with linear-projection descriptors (Fontaine et al. 2020, pyribs)."""

from __future__ import annotations

import numpy as np

from qdframe.task import Evaluation, Task


class _Projected(Task):
    """Genome in [-bound, bound]^dim; optimum shifted to 0.4 * bound (pyribs's convention).

    fitness: 100 * (f(x) - f_max) / (0 - f_max) mapped to [0, 100] (100 best), f the function at
    x - shift; descriptors: sum of the clipped first and second halves of x, the first dim // 2
    coordinates in [-bound * (dim // 2), bound * (dim // 2)], the others in [-bound * (dim -
    dim // 2), bound * (dim - dim // 2)] (one range for even dim, each bound * dim/2). f_max is f
    at the corner (-bound, ..., -bound), the sphere's maximum over the box; Rastrigin's is a
    little higher, so its lowest fitness is a little below 0 (``fitness_low``, computed exactly
    per coordinate: f is separable).

    The descriptors are fixed: no parameter chooses them. Other descriptors of the same
    function need a task of one's own, loaded through the recipe's ``plugins:`` key
    (docs/tutorials/composing-algorithms.md).

    Parameters:
        dim: genome dimensions; the first descriptor sums the first dim // 2 of them, the second
            the others (genes, >= 2)
        bound: the genome box is [-bound, bound] per gene, the optimum at 0.4 bound (genome
            units, > 0)
    """

    fitness_name = "fitness (0-100, 100 at the optimum)"
    deterministic = True  # a function of the genome: seeds are ignored

    def __init__(self, *, dim: int = 100, bound: float = 5.12):
        if dim < 2:
            raise ValueError(f"dim must be >= 2, got {dim}")
        if not bound > 0:
            raise ValueError(f"bound must be > 0, got {bound}")
        self.genome_dim, self.descriptor_dim = int(dim), 2
        self.bound = float(bound)
        self.genome_low = np.full(dim, -self.bound)
        self.genome_high = np.full(dim, self.bound)
        # the first descriptor sums dim // 2 coordinates, the second the others (one more for odd dim)
        first, second = self.bound * (dim // 2), self.bound * (dim - dim // 2)
        self.descriptor_low = np.array([-first, -second])
        self.descriptor_high = np.array([first, second])
        self.descriptor_names = ("sum of the clipped first half of x", "sum of the clipped second half")
        self.shift = 0.4 * self.bound
        self._worst = self.raw(np.full((1, dim), -self.bound))[0]
        # <= 0: the corner is in the box (min() drops rounding in the sphere's exact case)
        self.fitness_low = min(0.0, float(100.0 * (self._worst - self.raw_max()) / self._worst))

    def raw(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def raw_max(self) -> float:
        """The largest f over the genome box: f is a sum of one function per coordinate, so dim
        times that function's maximum on a grid 5e-5 apart; exact when it lies at an end (the
        sphere's), else plus 1e-6 per coordinate for what the grid can miss between points."""
        x = np.linspace(-self.bound, self.bound, 200_001)[:, None]
        f = self.raw(x)
        best = int(np.argmax(f))
        return self.genome_dim * (float(f[best]) + (0.0 if best in (0, len(f) - 1) else 1e-6))

    def evaluate(self, genomes, seeds):
        x = np.asarray(genomes, dtype=float)
        fitness = 100.0 * (self._worst - self.raw(x)) / self._worst
        clipped = np.where(np.abs(x) <= self.bound, x, self.bound / np.where(x == 0.0, 1.0, x))
        half = self.genome_dim // 2
        desc = np.column_stack([clipped[:, :half].sum(axis=1), clipped[:, half:].sum(axis=1)])
        return Evaluation(fitness, desc)


class Sphere(_Projected):
    """f(x) = sum((x - shift)^2), shift = 0.4 bound, in [-bound, bound]^dim; descriptors fixed:
    the sums of the first and of the second half of x (coordinates beyond the bound count as
    bound / x, pyribs's clipping). Other descriptors: a task module of one's own through the
    recipe's ``plugins:`` (docs/tutorials/composing-algorithms.md)."""

    def raw(self, x):
        return np.sum((x - self.shift) ** 2, axis=1)


class Rastrigin(_Projected):
    """f(x) = 10 dim + sum((x - shift)^2 - 10 cos(2 pi (x - shift))), shift = 0.4 bound, in
    [-bound, bound]^dim; descriptors fixed: the sums of the first and of the second half of x
    (coordinates beyond the bound count as bound / x, pyribs's clipping). Other descriptors: a
    task module of one's own through the recipe's ``plugins:``
    (docs/tutorials/composing-algorithms.md)."""

    def raw(self, x):
        z = x - self.shift
        return 10.0 * x.shape[1] + np.sum(z * z - 10.0 * np.cos(2 * np.pi * z), axis=1)
