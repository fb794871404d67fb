"""The single-layer baseline (thesis section 4.2.2): the layer-1 periodic functions for all legs at once.

Genome (18,) in [-1, 1]: leg-major [a1, a2, phi] per leg, run as full 1 Hz cycles for ``duration``
s with no tripod constraint. Leg interpenetration is handled by bounding the yaw: the commanded
yaw is clipped to the physical limit +-primitives.YAW_SCALE (pi/8), the range layer 1 allows,
where neighbouring feet do not meet. (Unclipped, a1 and phi in [-1, 1] reach +-3 pi/8.)
Self-collision between legs can be switched on in addition through the task.
"""

from __future__ import annotations

import numpy as np

from . import primitives
from .robot import N_JOINTS, N_LEGS

GENOME_DIM = 3 * N_LEGS


def baseline_trajectories(genomes: np.ndarray, timestep: float, duration: float = 5.0) -> np.ndarray:
    """Joint targets (n, duration / timestep, 18) rad of baseline genomes (n, 18)."""
    g = np.asarray(genomes, dtype=float).reshape(-1, GENOME_DIM)
    n = g.shape[0]
    t = np.arange(primitives.steps_per(duration, timestep)) * timestep
    angles = primitives.joint_angles(g.reshape(-1, 3), t)  # (n * 6, steps, 3)
    angles[..., 0] = np.clip(angles[..., 0], -primitives.YAW_SCALE, primitives.YAW_SCALE)
    return angles.reshape(n, N_LEGS, len(t), 3).transpose(0, 2, 1, 3).reshape(n, len(t), N_JOINTS)
