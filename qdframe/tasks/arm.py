"""The planar robotic arm of the QD literature (Cully & Demiris 2017, Vassiliades et al.)."""

from __future__ import annotations

import numpy as np

from qdframe.task import Evaluation, Task


class PlanarArm(Task):
    """``dof`` joints of equal length summing to 1 m; genome: angles in [-pi, pi] rad.

    descriptor: end-effector (x, y) in metres, within [-1, 1]^2; fitness: -variance of the joint
    angles (prefer smooth arms; 0 is best).

    Parameters:
        dof: joints, hence genes; each link is 1 / dof m long (joints, >= 1)
    """

    deterministic = True  # a function of the genome: seeds are ignored

    def __init__(self, *, dof: int = 10):
        if dof < 1:
            raise ValueError(f"dof must be >= 1, got {dof}")
        self.genome_dim, self.descriptor_dim = int(dof), 2
        self.genome_low = np.full(dof, -np.pi)
        self.genome_high = np.full(dof, np.pi)
        self.descriptor_names = ("end-effector x (m)", "end-effector y (m)")
        self.descriptor_low = np.array([-1.0, -1.0])
        self.descriptor_high = np.array([1.0, 1.0])
        self.fitness_name = "-variance of the joint angles (rad^2)"
        self.fitness_low = -np.pi ** 2  # the largest variance of values in [-pi, pi]

    def evaluate(self, genomes, seeds):
        q = np.asarray(genomes, dtype=float)
        cum = np.cumsum(q, axis=1)
        link = 1.0 / q.shape[1]
        xy = np.column_stack([link * np.cos(cum).sum(axis=1), link * np.sin(cum).sum(axis=1)])
        return Evaluation(-np.var(q, axis=1), xy)
