"""Reference walking genomes and an absurd controller shared by the tests."""

import numpy as np

FORWARD = np.array([0.2] * 6 + [0.8] * 6)  # every leg swings 0.2 -> 0.8: straight ahead
BACKWARD = np.array([0.8] * 6 + [0.2] * 6)
# Left legs swing backwards (push forwards), right legs swing forwards: turns left (yaw > 0).
TURN_LEFT = np.array([0.8, 0.8, 0.8, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.8, 0.8, 0.8])


def bang_bang(steps: int, timestep: float, freq: float, left: float, right: float, ext: float):
    """An absurd controller: square-wave elevation (and extension = ext * elevation) on both sides."""
    t = np.arange(steps) * timestep
    s = np.sign(np.sin(2 * np.pi * freq * t))
    traj = np.zeros((steps, 18))
    for leg in range(6):
        e = (left if leg < 3 else right) * s
        traj[:, 3 * leg + 1] = e
        traj[:, 3 * leg + 2] = ext * e
    return traj
