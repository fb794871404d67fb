"""Layer-1 primitives: the periodic servo functions of thesis section 3.2.1 and their descriptor.

A genotype is (a1, a2, phi), each in [-1, 1]. At 1 Hz the thesis's servo signals are
    servo1 = pi/8 (a1 (cos 2 pi t - 1) + phi),  servo2 = pi/4 a2 sin 2 pi t,  servo3 = -servo2,
and a primitive runs them for half a cycle, t in [0, 0.5) s. In this package's joint convention
(see robot.py) yaw = -servo1 (so a1 > 0 swings the foot forward), elevation = servo2 (a2 < 0 lifts
the leg: a swing; a2 > 0 presses it down: a stance) and extension = servo3.

Descriptor (p_s, p_e, h) in [0, 1]^3, computed from the commanded angles (kinematics; the servo
lag is small and the yaw velocity is zero at both ends of a half cycle):
    p = 0.5 + yaw / (2 YAW_SCALE)  ->  p_s = (1 - phi) / 2,  p_e = p_s + a1,  h = (1 - a2) / 2.
p = 0 / 1 is the foot fully back / forward at the physical yaw limit YAW_SCALE = pi/8 (neighbouring
feet touch beyond it); h = 1 is the highest swing, h = 0 the deepest stance.

Out-of-range genotypes: p_s and h are always in [0, 1] inside the genome box, but p_e = p_s + a1
is not (about half of uniform genotypes). Such genotypes are INVALID (``is_valid``), never clipped:
their yaw would pass the physical limit and clipping would pile many genotypes onto the faces
of the descriptor cube.
"""

from __future__ import annotations

import math

import numpy as np

YAW_SCALE = math.pi / 8
LIFT_SCALE = math.pi / 4
GENOME_LOW = np.array([-1.0, -1.0, -1.0])
GENOME_HIGH = np.array([1.0, 1.0, 1.0])
_EPS = 1e-12  # rounding slack of p_s + a1


def joint_angles(genotypes: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Commanded [yaw, elevation, extension] (rad) of genotypes (n, 3) at times t (k,) s -> (n, k, 3)."""
    g = np.asarray(genotypes, dtype=float).reshape(-1, 3)
    a1, a2, phi = g[:, 0:1], g[:, 1:2], g[:, 2:3]
    w = 2 * math.pi * np.asarray(t, dtype=float)[None, :]
    yaw = -YAW_SCALE * (a1 * (np.cos(w) - 1.0) + phi)
    elevation = LIFT_SCALE * a2 * np.sin(w)
    return np.stack([yaw, elevation, -elevation], axis=-1)


def half_cycle_times(timestep: float) -> np.ndarray:
    """Command times k * timestep of one primitive, k = 0 .. 0.5/timestep - 1 -> (k,) s."""
    return np.arange(steps_per(0.5, timestep)) * timestep


def steps_per(duration: float, timestep: float) -> int:
    """Number of steps in duration s; the timestep must divide it (to 1e-9)."""
    n = round(duration / timestep)
    if n < 1 or abs(n * timestep - duration) > 1e-9:
        raise ValueError(f"timestep {timestep} s must divide {duration} s")
    return n


def descriptors(genotypes: np.ndarray) -> np.ndarray:
    """(p_s, p_e, h) of genotypes (n, 3) -> (n, 3); out-of-range genotypes give p_e outside [0, 1]."""
    g = np.asarray(genotypes, dtype=float).reshape(-1, 3)
    p_s = (1.0 - g[:, 2]) / 2
    return np.stack([p_s, p_s + g[:, 0], (1.0 - g[:, 1]) / 2], axis=1)


def genotypes_from_descriptors(desc: np.ndarray) -> np.ndarray:
    """Exact inverse of ``descriptors``: (n, 3) (p_s, p_e, h) -> (n, 3) (a1, a2, phi)."""
    d = np.asarray(desc, dtype=float).reshape(-1, 3)
    return np.stack([d[:, 1] - d[:, 0], 1.0 - 2 * d[:, 2], 1.0 - 2 * d[:, 0]], axis=1)


def is_valid(genotypes: np.ndarray) -> np.ndarray:
    """(n,) bool: inside the genome box and p_e in [0, 1] (the yaw stays within +-YAW_SCALE)."""
    g = np.asarray(genotypes, dtype=float).reshape(-1, 3)
    p_e = descriptors(g)[:, 1]
    inside = np.all((g >= GENOME_LOW) & (g <= GENOME_HIGH), axis=1)
    return inside & (p_e >= -_EPS) & (p_e <= 1.0 + _EPS)
