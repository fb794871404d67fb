"""Swing-height policies for the MPC loop, selectable by name.

A policy has suggest() -> x in [0, 0.4] and observe(x, collisions). Names:
"bo" (SwingHeightBO), "min_swing" (x = 0.4, lowest swing, least energy), "max_swing" (x = 0, highest
swing), "fixed" (x = value).
"""

from __future__ import annotations

from typing import Protocol

from .bo import SwingHeightBO

LOW, HIGH = 0.0, 0.4


class SwingPolicy(Protocol):
    def suggest(self) -> float: ...

    def observe(self, x: float, collisions: float) -> None: ...


class FixedSwing:
    """Always the same x; ignores observations."""

    def __init__(self, x: float):
        if not LOW <= x <= HIGH:
            raise ValueError(f"swing parameter x must be in [{LOW}, {HIGH}], got {x}")
        self.x = float(x)

    def suggest(self) -> float:
        return self.x

    def observe(self, x: float, collisions: float) -> None:
        pass


def make_swing_policy(name: str, **params) -> SwingPolicy:
    """The policy called name; params go to its constructor (value= for "fixed")."""
    if name == "bo":
        return SwingHeightBO(**params)
    if name == "min_swing":
        return FixedSwing(HIGH)
    if name == "max_swing":
        return FixedSwing(LOW)
    if name == "fixed":
        return FixedSwing(params["value"])
    raise ValueError(f"unknown swing policy {name!r} (known: bo, min_swing, max_swing, fixed)")
