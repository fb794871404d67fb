"""Adaptations: what sets the swing parameter x of every controller (registry kind ``adaptation``).

An adaptation component is a class registered with ``registry.add("adaptation", NAME, cls)`` and
constructed from the plan file's parameters (checked by qdframe.recipes.schema, as every component's). One
instance serves a variant's whole run, all its goals: ``suggest() -> x`` before each controller,
``observe(x, collisions)`` after it, with the robot's collision count for that controller.

x in [0, 0.4] (thesis 3.4): swing height 1 - x, so x = 0 is the *highest* swing and x = 0.4 the
lowest; a controller costs 1 - x unless the robot reports its energy. An adaptation with a GP model
has ``gp``, ``grid``, ``observations`` and ``acquisition`` as bo.SwingHeightBO does; the plan draws
that model (bo-NNN.png, plot.plot_bo) for those only. Registered by this plugin: ``gp_ucb``,
``fixed``, ``min_swing``, ``max_swing``; ``make_swing_policy(name)`` builds them by name for run_mpc
("bo" is gp_ucb's earlier name, as in plan files' ``swing:`` key).
"""

from __future__ import annotations

from typing import Protocol

from qdframe_planning.adapt.bo import COLLISION_PENALTY, GaussianProcess, SwingHeightBO

LOW, HIGH = 0.0, 0.4


class SwingPolicy(Protocol):
    def suggest(self) -> float: ...

    def observe(self, x: float, collisions: float) -> None: ...


class FixedSwing:
    """Always the same swing parameter x = value, in [0, 0.4]; ignores observations.

    Parameters:
        value: the swing parameter x of every controller: swing height 1 - x (0 to 0.4; 0 the
            highest swing)
    """

    def __init__(self, value: float):
        if not LOW <= value <= HIGH:
            raise ValueError(f"swing parameter x must be in [{LOW}, {HIGH}], got {value}")
        self.x = float(value)

    def suggest(self) -> float:
        return self.x

    def observe(self, x: float, collisions: float) -> None:
        pass


class MinSwing(FixedSwing):
    """The lowest swing, x = 0.4 (the least energy per controller, the most trips)."""

    def __init__(self):
        super().__init__(HIGH)


class MaxSwing(FixedSwing):
    """The highest swing, x = 0 (the most energy per controller, the fewest trips)."""

    def __init__(self):
        super().__init__(LOW)


class GPUCB(SwingHeightBO):
    """GP-UCB over x (bo.py, thesis 3.4): a GP with prior mean x on the last ``window`` observations
    y = x - penalty * collisions, maximising mean + kappa * std.

    Parameters:
        window: the latest observations the GP is fitted to (controllers, >= 1)
        kappa: weight of the posterior standard deviation in the acquisition mean + kappa * std
            (>= 0; 0: pure exploitation)
        penalty: what one collision costs in the observed performance x - penalty * collisions
            (x units per collision, >= 0)
        length_scale: the RBF kernel's length scale, fixed (x units, > 0; bo.py says why)
        signal_variance: the kernel's signal variance, fixed (x units squared, > 0)
        noise_variance: the observation noise variance, fixed (x units squared, >= 0)
    """

    def __init__(self, *, window: int = 5, kappa: float = 0.2, penalty: float = COLLISION_PENALTY,
                 length_scale: float = 0.1, signal_variance: float = 0.04, noise_variance: float = 0.01):
        if kappa < 0 or penalty < 0:
            raise ValueError(f"kappa and penalty must be >= 0, got {kappa}, {penalty}")
        super().__init__(window=window, kappa=kappa, penalty=penalty,
                         gp=GaussianProcess(length_scale, signal_variance, noise_variance))


ADAPTATIONS = {"gp_ucb": GPUCB, "fixed": FixedSwing, "min_swing": MinSwing, "max_swing": MaxSwing}


def make_swing_policy(name: str, **params) -> SwingPolicy:
    """The adaptation called name ("bo" for gp_ucb); params go to its constructor (value= for "fixed")."""
    cls = ADAPTATIONS.get("gp_ucb" if name == "bo" else name)
    if cls is None:
        raise ValueError(f"unknown swing policy {name!r} (known: bo, {', '.join(ADAPTATIONS)})")
    return cls(**params)
