"""The single-layer baseline (thesis section 4.2.2): the layer-1 periodic functions for all legs at once.

Genome (3 L,) in [-1, 1] for L legs (18 for the hexapod): leg-major [a1, a2, phi] per leg, run as
full 1 Hz cycles for ``duration`` s with no gait constraint. Leg interpenetration is handled by
bounding the yaw: the commanded yaw is clipped to the physical limit +-primitives.YAW_SCALE
(pi/8), the range layer 1 allows, where neighbouring feet do not meet. (Unclipped, a1 and phi in
[-1, 1] reach +-3 pi/8, within the servo's +-pi/2; ``yaw_limit`` 3 pi/8 gives that range, an
ablation.) Self-collision between legs can be switched on in addition through the task.
"""

from __future__ import annotations

import numpy as np

from qdframe_hexapod import primitives
from qdframe_hexapod.robot import JOINTS_PER_LEG


def baseline_trajectories(genomes: np.ndarray, timestep: float, duration: float = 5.0,
                          yaw_limit: float = primitives.YAW_SCALE) -> np.ndarray:
    """Joint targets (n, duration / timestep, 3 L) rad of baseline genomes (n, 3 L), the yaw
    clipped to +-yaw_limit rad (3 pi/8 or more: unclipped, the functions' own range)."""
    g = np.asarray(genomes, dtype=float)
    g = g.reshape(-1, g.shape[-1])
    n, dim = g.shape
    if dim % 3:
        raise ValueError(f"a single-layer genome has 3 genes per leg, got {dim}")
    t = np.arange(primitives.steps_per(duration, timestep)) * timestep
    angles = primitives.joint_angles(g.reshape(-1, 3), t)  # (n L, steps, 3)
    angles[..., 0] = np.clip(angles[..., 0], -yaw_limit, yaw_limit)
    return angles.reshape(n, dim // 3, len(t), JOINTS_PER_LEG).transpose(0, 2, 1, 3).reshape(n, len(t), dim)
