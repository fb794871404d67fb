"""Layer-2 descriptor and fitness (thesis section 3.3.2), vectorised.

The robot starts at the origin facing +x. The desired arrival orientation beta at the final point
(x, y) is the tangent of the circle through the origin and (x, y) tangent to +x there (centre on the
lateral y axis): by the tangent-chord angle, beta = 2 atan2(y, x). This covers every case without
special-casing: y = 0, x > 0 (straight ahead) and y = 0, x < 0 (straight back) give beta = 0; a purely
lateral point (x = 0, y != 0), a half circle, gives beta = +-pi (both signs are the same direction).
theta = wrap(lambda - beta) to (-pi, pi]; fitness = -|theta| in [-pi, 0].

Runs ending closer than ``min_distance`` (default 0.1 m) to the start have no meaningful tangent
(beta would be noise): for them beta is taken as 0, i.e. fitness = -|lambda| rewards ending with the
starting orientation, which is what a planner assumes of a controller that barely moves (a run
ending exactly ``min_distance`` away is scored against its tangent).

``orientation`` names how the error is read, among the readings the thesis's "fitness = -|beta -
lambda|" allows (an ablation; "direction" is the default and what every shipped run used):
    direction   -|wrap(lambda - beta)|, in [-pi, 0]: the tangent as the direction of travel;
    unwrapped   -|lambda - beta|, both in (-pi, pi], no wrap, in [-2 pi, 0]: the formula literally;
    axis        -min(e, pi - e), e = |wrap(lambda - beta)|, in [-pi/2, 0]: the tangent as a line
                (a robot facing backwards along its arc is as good as one facing forwards).
"""

from __future__ import annotations

import numpy as np

MIN_DISTANCE = 0.1
ORIENTATIONS = ("direction", "unwrapped", "axis")
LOWEST = {"direction": -np.pi, "unwrapped": -2 * np.pi, "axis": -np.pi / 2}  # the worst fitness of each


def wrap_angle(a) -> np.ndarray:
    """Wrap angles (any shape) to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2 * np.pi)


def desired_orientation(x, y, min_distance: float = MIN_DISTANCE) -> np.ndarray:
    """beta (n,) rad: arc tangent at final points x, y (n,) m; 0 closer than min_distance to the start."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    beta = wrap_angle(2.0 * np.arctan2(y, x))
    return np.where(np.hypot(x, y) < min_distance, 0.0, beta)


def orientation_error(x, y, yaw, min_distance: float = MIN_DISTANCE) -> np.ndarray:
    """theta (n,) in (-pi, pi]: arrival yaw (n,) rad minus the desired orientation at (x, y)."""
    return wrap_angle(np.asarray(yaw, dtype=float) - desired_orientation(x, y, min_distance))


def arc_fitness(x, y, yaw, min_distance: float = MIN_DISTANCE) -> np.ndarray:
    """fitness (n,) = -|theta| in [-pi, 0] for final poses x, y (m), yaw (rad) in the start frame."""
    return -np.abs(orientation_error(x, y, yaw, min_distance))


def orientation_fitness(x, y, yaw, orientation: str = "direction", min_distance: float = MIN_DISTANCE) -> np.ndarray:
    """fitness (n,) of final poses x, y (m), yaw (rad, in (-pi, pi]) under one reading of the
    error (``orientation``, see the module docstring); "direction" is ``arc_fitness``."""
    if orientation == "direction":
        return arc_fitness(x, y, yaw, min_distance)
    if orientation == "unwrapped":
        return -np.abs(wrap_angle(yaw) - desired_orientation(x, y, min_distance))
    if orientation == "axis":
        e = np.abs(orientation_error(x, y, yaw, min_distance))
        return -np.minimum(e, np.pi - e)
    raise ValueError(f"orientation must be one of {', '.join(ORIENTATIONS)}, got {orientation!r}")
