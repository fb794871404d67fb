"""Legged robots with 3-DoF legs: one table of dimensions (LeggedSpec) and a procedural URDF from it.

PEXOD, the hexapod, is the default everywhere; another leg count is another LeggedSpec (the
quadruped plugin, plugins/quadruped, is one).

Conventions used everywhere in this package:
  * x forward, y left, z up; lengths in m, masses in kg, angles in rad, torques in N m.
  * Hexapod leg order: 0 left-front, 1 left-middle, 2 left-rear, 3 right-front, 4 right-middle,
    5 right-rear. Any spec: the order of ``hips``; a leg with hip y > 0 is a left leg.
  * Joint vector (3 n_legs,): leg-major [leg0 yaw, leg0 elevation, leg0 extension, leg1 yaw, ...].
  * Joint signs: yaw > 0 swings the foot forward (+x) on both sides; elevation > 0 pushes the femur
    down (towards the ground), elevation < 0 lifts it; extension rotates the tibia about the same
    axis as the elevation, so extension = -elevation keeps the tibia vertical.
  * At the all-zero pose the femur is horizontal and the tibia vertical.
"""

from __future__ import annotations

import hashlib
import math
import os
import tempfile
from dataclasses import astuple, dataclass
from pathlib import Path


JOINTS_PER_LEG = 3  # yaw, elevation, extension; links coxa, femur, tibia


@dataclass(frozen=True)
class LeggedSpec:
    """Dimensions, masses, limits and servo torque of a robot with 3-DoF legs; the defaults are the
    18-DoF hexapod (pexod-like numbers).

    hips: (n_legs,) hip positions (x, y) on the body, m, in leg order (y > 0: a left leg).
    splays: (n_legs,) rest yaw of each leg away from pointing straight sideways, rad: < 0 turns
    it towards the front, > 0 towards the rear.
    name: the URDF's robot name.
    """

    name: str = "hexapod"
    body_size: tuple[float, float, float] = (0.24, 0.20, 0.04)
    body_mass: float = 1.0
    hips: tuple[tuple[float, float], ...] = (
        (0.11, 0.04), (-0.01, 0.08), (-0.13, 0.04),
        (0.11, -0.04), (-0.01, -0.08), (-0.13, -0.04),
    )
    splays: tuple[float, ...] = (-0.3, 0.0, 0.3, -0.3, 0.0, 0.3)
    coxa_length: float = 0.06
    femur_length: float = 0.085
    tibia_length: float = 0.14
    segment_radius: float = 0.01
    foot_radius: float = 0.02
    coxa_mass: float = 0.02
    femur_mass: float = 0.08
    tibia_mass: float = 0.04
    yaw_limit: float = math.pi / 2
    elevation_limit: float = math.pi / 4
    extension_limit: float = math.pi / 4
    servo_torque: float = 2.5
    servo_max_velocity: float = 8.0
    foot_friction: float = 0.6  # combined with the ground (1.0) by product; see docs/hexapod-physics.md
    # damage (planning's damage recovery): legs cut off at the hip, whose links keep their joints and
    # servos but touch nothing and weigh REMOVED_MASS_FRACTION of their mass; per-leg tibia length
    # factors (empty: all 1), < 1 a shortened leg
    removed_legs: tuple[int, ...] = ()
    tibia_scales: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not self.hips or len(self.splays) != len(self.hips):
            raise ValueError(f"a LeggedSpec needs one splay per hip and at least one leg, got "
                             f"{len(self.hips)} hips and {len(self.splays)} splays")
        if any(not 0 <= leg < len(self.hips) for leg in self.removed_legs):
            raise ValueError(f"removed_legs must be leg indices in [0, {len(self.hips)}), got {self.removed_legs}")
        if self.tibia_scales and (len(self.tibia_scales) != len(self.hips)
                                  or not all(0 < f <= 1 for f in self.tibia_scales)):
            raise ValueError(f"tibia_scales needs one factor in (0, 1] per leg, got {self.tibia_scales}")

    @property
    def n_legs(self) -> int:
        return len(self.hips)

    @property
    def n_joints(self) -> int:
        return JOINTS_PER_LEG * self.n_legs

    def is_left(self, leg: int) -> bool:
        return self.hips[leg][1] > 0

    @property
    def total_mass(self) -> float:
        """kg, removed legs at REMOVED_MASS_FRACTION of their mass."""
        kept = self.n_legs - len(set(self.removed_legs)) * (1 - REMOVED_MASS_FRACTION)
        return self.body_mass + kept * (self.coxa_mass + self.femur_mass + self.tibia_mass)

    @property
    def standing_height(self) -> float:
        """Body-centre height when standing at the zero pose on flat ground."""
        return self.tibia_length + self.foot_radius

    def tibia(self, leg: int) -> float:
        """Tibia length of a leg, m (tibia_length times its tibia_scales factor)."""
        return self.tibia_length * (self.tibia_scales[leg] if self.tibia_scales else 1.0)

    def leg_direction(self, leg: int) -> float:
        """Rest direction of a leg in the body frame (angle from +x), rad."""
        offset = self.splays[leg]  # < 0: towards +x on both sides
        return math.pi / 2 + offset if self.is_left(leg) else -math.pi / 2 - offset


PEXOD = LeggedSpec()
REMOVED_MASS_FRACTION = 0.01  # of a removed leg's link masses (a massless link would make the servo loop stiff)


def _inertia_cylinder(mass: float, radius: float, length: float) -> tuple[float, float]:
    """(about the axis, about a transverse axis through the centre)."""
    return mass * radius**2 / 2, mass * (3 * radius**2 + length**2) / 12


def _num(v: float) -> str:
    """Positional notation (no exponent) for small inertia values."""
    return f"{v:.15f}".rstrip("0").rstrip(".") or "0"


def _inertia_xml(ixx: float, iyy: float, izz: float) -> str:
    return (f'<inertia ixx="{_num(ixx)}" ixy="0" ixz="0" iyy="{_num(iyy)}" iyz="0" '
            f'izz="{_num(izz)}"/>')


def _link(name: str, mass: float, axis: str, length: float, radius: float, foot: float = 0.0,
          collides: bool = True) -> str:
    """A cylinder link along local +x (axis 'x') or -z (axis 'z'), optionally with a sphere foot;
    without collision shapes unless collides."""
    ia, it = _inertia_cylinder(mass, radius, length)
    if axis == "x":
        centre, rpy, inertia = f"{length / 2} 0 0", "0 1.5707963267948966 0", (ia, it, it)
    else:
        centre, rpy, inertia = f"0 0 {-length / 2}", "0 0 0", (it, it, ia)
    geometry = f'<geometry><cylinder radius="{radius}" length="{length}"/></geometry>'
    shapes = (
        f'<visual><origin xyz="{centre}" rpy="{rpy}"/>{geometry}</visual>'
        + (f'<collision><origin xyz="{centre}" rpy="{rpy}"/>{geometry}</collision>' if collides else "")
    )
    if foot:
        sphere = f'<geometry><sphere radius="{foot}"/></geometry>'
        shapes += (
            f'<visual><origin xyz="0 0 {-length}"/>{sphere}</visual>'
            + (f'<collision><origin xyz="0 0 {-length}"/>{sphere}</collision>' if collides else "")
        )
    return (
        f'<link name="{name}"><inertial><origin xyz="{centre}"/><mass value="{mass}"/>'
        f"{_inertia_xml(*inertia)}"
        f"</inertial>{shapes}</link>"
    )


def _joint(name: str, parent: str, child: str, xyz: str, rpy: str, axis: str, limit: float,
           spec: LeggedSpec) -> str:
    return (
        f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
        f'<limit lower="{-limit}" upper="{limit}" effort="{spec.servo_torque}" '
        f'velocity="{spec.servo_max_velocity}"/></joint>'
    )


def urdf_text(spec: LeggedSpec = PEXOD) -> str:
    """The URDF of the robot; link indices in pybullet equal joint indices 0..n_joints-1 (leg-major)."""
    bx, by, bz = spec.body_size
    ixx = spec.body_mass * (by**2 + bz**2) / 12
    iyy = spec.body_mass * (bx**2 + bz**2) / 12
    izz = spec.body_mass * (bx**2 + by**2) / 12
    box = f'<geometry><box size="{bx} {by} {bz}"/></geometry>'
    parts = [
        f'<?xml version="1.0"?><robot name="{spec.name}">',
        f'<link name="body"><inertial><mass value="{spec.body_mass}"/>'
        f"{_inertia_xml(ixx, iyy, izz)}</inertial>"
        f"<visual>{box}</visual><collision>{box}</collision></link>",
    ]
    r = spec.segment_radius
    for leg, (hx, hy) in enumerate(spec.hips):
        yaw_axis = "0 0 -1" if spec.is_left(leg) else "0 0 1"  # positive yaw = foot forward
        coxa, femur, tibia = f"leg{leg}_coxa", f"leg{leg}_femur", f"leg{leg}_tibia"
        kept = leg not in spec.removed_legs
        m = 1.0 if kept else REMOVED_MASS_FRACTION
        parts += [
            _joint(f"leg{leg}_yaw", "body", coxa, f"{hx} {hy} 0", f"0 0 {spec.leg_direction(leg)}",
                   yaw_axis, spec.yaw_limit, spec),
            _link(coxa, m * spec.coxa_mass, "x", spec.coxa_length, r, collides=kept),
            _joint(f"leg{leg}_elevation", coxa, femur, f"{spec.coxa_length} 0 0", "0 0 0",
                   "0 1 0", spec.elevation_limit, spec),
            _link(femur, m * spec.femur_mass, "x", spec.femur_length, r, collides=kept),
            _joint(f"leg{leg}_extension", femur, tibia, f"{spec.femur_length} 0 0", "0 0 0",
                   "0 1 0", spec.extension_limit, spec),
            _link(tibia, m * spec.tibia_mass, "z", spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),
        ]
    parts.append("</robot>")
    return "\n".join(parts)  # pybullet's parser failed on some one-line versions of this file


def urdf_path(spec: LeggedSpec = PEXOD) -> Path:
    """Write the URDF once into a cache folder (keyed by the spec) and return its path."""
    digest = hashlib.sha1(repr(astuple(spec)).encode()).hexdigest()[:12]
    folder = Path(tempfile.gettempdir()) / "qdframe_hexapod"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{spec.name}_{digest}.urdf"
    if not path.exists():
        tmp = folder / f".{path.name}.{os.getpid()}"
        tmp.write_text(urdf_text(spec))
        os.replace(tmp, path)  # atomic: concurrent workers never read a half-written file
    return path
