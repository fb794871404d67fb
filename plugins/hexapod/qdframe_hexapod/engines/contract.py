"""The simulator contract of the legged robots, which every engine (engines.pybullet_engine,
engines.mujoco_engine; chosen by name with engines.make_simulator) follows.

Both engines build one world (flat ground, the robot of a robot.LeggedSpec,
optional static boxes: obstacles and walls) once and reset it cheaply before every run.

A run: reset the world, place the robot at a world pose (x, y, yaw), set the joints to the
trajectory's first row (the controller's t = 0 pose), hold it for ``settle_time`` s, then command
trajectory[k] during step k. A run with ``reset=False`` skips the reset, placing and settling and
goes on from the state the previous run left (reset-free walking). The start frame is the settled body pose at that moment (x forward
along its heading); the final pose (x, y, yaw) is returned in it and in the world.

Safety flags (either makes the run invalid, never a walk; both stop it early):
  flipped:  tilt of the body (angle between body z and world z) reaching 90 deg, equivalent to
            |roll| or |pitch| reaching 90 deg;
  launched: the body rising ``launch_height`` m above its settled height, or no robot contact
            with anything for ``airborne_time`` s (checked every ``contact_check_every`` steps,
            every step when there are boxes).
Box contacts: contact onsets between robot links (any, body included; link -1 is the body, link j
the link moved by joint j) and boxes, counted per (link, box) pair coming into contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Literal, Optional, Protocol, Sequence

import numpy as np

from qdframe_hexapod.fitness import wrap_angle
from qdframe_hexapod.robot import LeggedSpec

Engine = Literal["pybullet", "mujoco"]
ENGINES: tuple[str, ...] = ("pybullet", "mujoco")
# s: the largest timestep each engine integrates stably, measured by benchmarks/timestep_bound.py
# (32 walking controllers against a 1 kHz run, validity flags agreeing on all 32): pybullet at
# 40 Hz (4.4 cm median error), every walk invalid at 36 Hz; MuJoCo at 80 Hz (10.6 cm), 1 of 32
# valid at 70 Hz. Stable is not faithful: the faithful timesteps are 1/240 and 1/300 s.
MAX_TIMESTEP = {"pybullet": 1 / 40, "mujoco": 1 / 80}


def check_timestep(timestep: float, engine: str) -> float:
    """timestep (s) as a float, if it is > 0 and within what ``engine`` integrates stably
    (MAX_TIMESTEP); ValueError saying which bound it breaks otherwise."""
    timestep = float(timestep)
    if not timestep > 0:
        raise ValueError(f"timestep must be > 0 s, got {timestep:g}")
    bound = MAX_TIMESTEP.get(engine)
    if bound is not None and timestep > bound * (1 + 1e-9):
        raise ValueError(f"timestep {timestep:g} s is above the {bound:g} s ({1 / bound:g} Hz) that {engine} "
                         f"integrates stably (at coarser steps its walks fall over or fly off); use a "
                         f"smaller one, such as 1/240 (pybullet) or 1/300 (MuJoCo)")
    return timestep


@dataclass(frozen=True)
class Box:
    """A static box (obstacle or wall): centre (x, y, z) m, half extents (hx, hy, hz) m, yaw rad."""

    centre: tuple[float, float, float]
    half_extents: tuple[float, float, float]
    yaw: float = 0.0


@dataclass(frozen=True)
class RunResult:
    """Outcome of one run.

    pose: (3,) final (x, y, yaw) in the start frame (m, m, rad in (-pi, pi]).
    world_pose / start_world_pose: (3,) final / settled-start (x, y, yaw) in the world.
    max_tilt: largest body tilt, rad. max_rise: highest body rise above the settled height, m.
    collisions / wall_contacts: contact onsets between robot links (any, body included) and
    obstacles / walls, counted per (link, box) pair coming into contact.
    """

    pose: np.ndarray
    world_pose: np.ndarray
    start_world_pose: np.ndarray
    flipped: bool
    launched: bool
    max_tilt: float
    max_rise: float
    collisions: int
    wall_contacts: int
    steps: int

    @property
    def valid(self) -> bool:
        return not (self.flipped or self.launched)


class Simulator(Protocol):
    """What every engine gives (the constructor parameters are make_simulator's).

    obstacle_ids / wall_ids: the engine's ids of the obstacle / wall boxes (opaque ints).
    """

    spec: LeggedSpec
    timestep: float
    obstacle_ids: frozenset[int]
    wall_ids: frozenset[int]

    def run(self, trajectory: np.ndarray, *, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
            on_step: Optional[Callable[[int], None]] = None, reset: bool = True) -> RunResult:
        """Run joint targets (steps, n_joints) rad from world pose (x, y, yaw); on_step(k) after step k.
        reset False: no reset, placing or settling; the run goes on from the state the last run left
        (reset-free walking), its start frame the body pose at that moment."""

    def joint_angles(self) -> np.ndarray:
        """(n_joints,) the joints' angles now, rad."""

    def box_contacts(self) -> list[tuple[int, int, float]]:
        """The robot's contacts with boxes now (during on_step): (link, box id, z of the contact normal)."""

    def play(self, trajectory: np.ndarray, *, start_pose: Sequence[float] = (0.0, 0.0, 0.0)) -> RunResult:
        """Run in a window in real time (the simulator was made with gui=True)."""

    def render(self, trajectory: np.ndarray, out_dir: str | Path, *, every: int = 8, width: int = 480,
               height: int = 360, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
               distance: float = 1.0) -> tuple[RunResult, list[Path]]:
        """Run and save every ``every``-th step as a PNG (offscreen), camera following the body."""

    def close(self) -> None: ...


class RunRules:
    """What every engine's simulator keeps of the run rules above, in steps of its timestep."""

    def _set_run_rules(self, spec: LeggedSpec, timestep: float, settle_time: float, spawn_clearance: float,
                       launch_height: float, airborne_time: float, contact_check_every: int) -> None:
        self.spec = spec
        self.timestep = float(timestep)
        self.settle_steps = round(settle_time / timestep)
        self.launch_height = launch_height
        self.airborne_steps = max(1, round(airborne_time / timestep))
        self.contact_check_every = contact_check_every
        self.spawn_height = spec.standing_height + spawn_clearance


def planar_pose(x: float, y: float, qw: float, qx: float, qy: float, qz: float) -> np.ndarray:
    """(x, y, yaw) of a body at (x, y, .) with orientation quaternion (w, x, y, z)."""
    return np.array([x, y, math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))])


def in_frame(world: np.ndarray, start: np.ndarray) -> np.ndarray:
    """World pose (x, y, yaw) expressed in the frame of the world pose ``start``."""
    c, s = math.cos(start[2]), math.sin(start[2])
    dx, dy = world[0] - start[0], world[1] - start[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, float(wrap_angle(world[2] - start[2]))])


def tilt(min_up: float) -> float:
    """Body tilt, rad, from the smallest world z of the body z axis."""
    return math.acos(max(-1.0, min(1.0, min_up)))
