"""The hexapod as a planning robot: qdframe.robot.Robot over one simulated world (registered "hexapod").

WalkingRobot works for any robot.LeggedSpec: a robot plugin subclasses it and sets ``spec``,
``swing_first`` and ``walk_task`` (the task type of its layer-2 runs), as HexapodRobot does.

A planner builds the world once (walls and terrain obstacles as static boxes) and asks for one
walking controller (a layer-2 genome, 12 genes) at a time from a world pose with a swing-height
parameter x in [0, 0.4], and the robot runs the 5-cycle tripod gait and reports the world pose
after it.

Reset-free (``reset_free: true``, the default): a controller asked for from the pose the last one
reported (as model-predictive control asks) runs straight on from the robot's actual state - joint
angles, base pose and velocities as the last controller left them, no re-placing, no settling. The
joint targets jump to the new controller's first targets, which the servos reach in their own time
constant; ``transition`` > 0 s moves them there linearly first (measured: a longer transition only
adds motion the repertoire does not predict, docs/planning.md). The robot is placed and settled at
the pose (the world restored, Simulator.run's reset) for its first controller, after a fall (an
invalid step) and when asked for from another pose (a plan's ``from_start``); with ``reset_free:
false`` before every controller, as the repertoire's walks were evaluated.

Where the controllers come from: ``repertoires`` (the 6 layer-1 run folders or .npz files the
walks were evolved with), or ``walks`` (the layer-2 run folder: its recipe.yaml names them in
task.repertoires, and also gives task.timestep, task.coupling and task.engine unless given here). A
walk must be executed with the repertoires, timestep, coupling and physics engine it was evolved
with, or it goes elsewhere.

Collisions (Step.collisions) are *trips*: contact onsets (a (link, box) pair coming into contact,
Simulator's rule) between a leg's links and a terrain obstacle while that leg is in its swing half
cycle, with a mostly horizontal contact normal (|n_z| < side_normal = 0.7): a swinging leg running
into a box's side. Stance contacts (feet sliding into boxes while pushing, about 2/3 of all onsets on
dense terrain) and landings on a box top do not depend on the swing height and are not counted
(measured in docs/planning.md: all onsets hardly change with x, trips do). Contacts already present
at the first step (the robot settled on a box) are not counted. Wall contacts are Simulator's
wall_contacts (all onsets with wall boxes).

Spawn height: with terrain the robot is dropped from ``spawn_clearance`` above the tallest terrain
box (walls excluded), so its feet never start inside a box (pybullet would push them out violently).

Damage (``damage``, for damage recovery): a list of {leg, kind} with kind
- ``removed``: the leg is cut off at the hip: its links touch nothing and keep 1 % of their mass
  (robot.REMOVED_MASS_FRACTION); its servos still run;
- ``stuck``: its three joints hold ``angles`` (yaw, elevation, extension rad; default 0, 0, 0: the
  standing pose, foot down) whatever the controller asks;
- ``shortened``: its tibia is ``factor`` (default 0.5) of its length.
The controllers are the intact robot's: the damage is what the planner and its adaptation have to
find out from what the robot does.

radius: the footprint radius the planner inflates walls by, derived from the dimensions
(``footprint_radius``): the farthest foot edge from the body centre over the legs' yaw range
(+-pi/8, primitives.YAW_SCALE) at the zero pose, plus ``margin``; 0.289 m + 0.02 m for PEXOD.
Registered as robot "hexapod".
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import ClassVar, Literal, Optional, Sequence

import numpy as np
from qdframe.errors import UserError
from qdframe.robot import BoxSpec, Robot, Step

from qdframe_hexapod import gait, primitives
from qdframe_hexapod.robot import JOINTS_PER_LEG, PEXOD, LeggedSpec
from qdframe_hexapod.engines.contract import Engine, check_timestep

DEFAULT_TIMESTEP = 1 / 240
DAMAGE_KINDS = {"removed": set(), "stuck": {"angles"}, "shortened": {"factor"}}  # kind -> its optional keys


def damaged_spec(spec: LeggedSpec, damage: Sequence[dict]) -> tuple[LeggedSpec, dict[int, np.ndarray]]:
    """spec with damage's removed and shortened legs, and the stuck legs' joint angles {leg: (3,) rad}.
    damage: [{leg, kind, ...}] as in the module docstring; a UserError naming damage[i] otherwise."""
    removed, scales, stuck = [], [1.0] * spec.n_legs, {}
    for i, d in enumerate(damage):
        where = f"damage[{i}]"
        if not isinstance(d, dict) or "leg" not in d or "kind" not in d:
            raise UserError(f"{where}: expected a mapping with leg and kind, got {d!r}")
        leg, kind = d["leg"], d["kind"]
        if kind not in DAMAGE_KINDS:
            raise UserError(f"{where}.kind: must be one of {', '.join(DAMAGE_KINDS)}, got {kind!r}")
        extra = set(d) - {"leg", "kind"} - DAMAGE_KINDS[kind]
        if extra:
            raise UserError(f"{where}: unknown key {sorted(extra)[0]!r} for kind {kind} "
                            f"(keys: leg, kind{''.join(', ' + k for k in sorted(DAMAGE_KINDS[kind]))})")
        if isinstance(leg, bool) or not isinstance(leg, int) or not 0 <= leg < spec.n_legs:
            raise UserError(f"{where}.leg: must be a leg index in [0, {spec.n_legs}), got {leg!r}")
        if leg in removed or leg in stuck or scales[leg] != 1.0:
            raise UserError(f"{where}.leg: leg {leg} is damaged twice")
        if kind == "removed":
            removed.append(leg)
        elif kind == "shortened":
            factor = d.get("factor", 0.5)
            if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not 0 < factor < 1:
                raise UserError(f"{where}.factor: must be a number in (0, 1), got {factor!r}")
            scales[leg] = float(factor)
        else:
            angles = d.get("angles", [0.0, 0.0, 0.0])
            limits = (spec.yaw_limit, spec.elevation_limit, spec.extension_limit)
            if (not isinstance(angles, (list, tuple)) or len(angles) != JOINTS_PER_LEG
                    or not all(isinstance(a, (int, float)) and not isinstance(a, bool) and abs(a) <= lim
                               for a, lim in zip(angles, limits))):
                raise UserError(f"{where}.angles: must be [yaw, elevation, extension] rad within the joint "
                                f"limits {[round(x, 3) for x in limits]}, got {angles!r}")
            stuck[leg] = np.asarray(angles, dtype=float)
    if len(removed) + len(stuck) == spec.n_legs:
        raise UserError(f"damage: every one of the {spec.n_legs} legs is removed or stuck, so the robot "
                        f"cannot move; leave at least one leg that can")
    spec = dataclasses.replace(spec, removed_legs=tuple(sorted(removed)),
                               tibia_scales=tuple(scales) if any(f != 1.0 for f in scales) else ())
    return spec, stuck


def footprint_radius(spec: LeggedSpec = PEXOD) -> float:
    """Largest distance, m, from the body centre to a foot's outer edge with the tibia vertical and the
    leg yaw anywhere in +-YAW_SCALE (the primitives' range): the robot's planar footprint."""
    reach = spec.coxa_length + spec.femur_length
    best = 0.0
    for leg in range(spec.n_legs):
        hx, hy = spec.hips[leg]
        d = spec.leg_direction(leg)
        for yaw in np.linspace(-primitives.YAW_SCALE, primitives.YAW_SCALE, 33):
            best = max(best, math.hypot(hx + reach * math.cos(d + yaw), hy + reach * math.sin(d + yaw)))
    half_body = math.hypot(spec.body_size[0] / 2, spec.body_size[1] / 2)
    return max(best + spec.foot_radius, half_body)


def walks_settings(run_dir: str | Path, task_type: str = "hexapod_walk", n_legs: int = PEXOD.n_legs) -> dict:
    """task.repertoires, task.timestep, task.coupling, task.engine and task.cycles of a layer-2 run
    folder's recipe.yaml."""
    from qdframe.storage.results import RunDir

    recipe = RunDir(run_dir).read_recipe()
    task = recipe.get("task") if isinstance(recipe, dict) else None
    if not isinstance(task, dict) or task.get("type") != task_type:
        raise UserError(f"{run_dir}: recipe.yaml: task: not a {task_type} run (task {task!r})")
    reps = task.get("repertoires")
    if not isinstance(reps, list) or len(reps) != n_legs:
        raise UserError(f"{run_dir}: recipe.yaml: task.repertoires: expected the {n_legs} layer-1 run "
                        f"folders, got {reps!r}")
    return {"repertoires": [str(r) for r in reps], "timestep": float(task.get("timestep", DEFAULT_TIMESTEP)),
            "coupling": task.get("coupling", "swing_only"), "engine": task.get("engine", "pybullet"),
            "cycles": task.get("cycles", 5)}


class WalkingRobot(Robot):
    """A simulated robot of ``spec`` executing layer-2 walking controllers (see the module docstring).

    A walk must be executed with the repertoires, timestep, coupling, engine and cycles it was
    evolved with: give ``walks`` and leave those unset.

    Parameters:
        repertoires: the layer-1 run folders (or .npz files) of the walks, one per leg in leg
            order (one entry per leg; null: the walks' own, or without walks the exact inverse map,
            gait's ideal repertoire)
        walks: the layer-2 run folder of the controllers, whose recipe.yaml gives repertoires,
            timestep, coupling, engine and cycles unless set here (a run of the robot's walk task; null:
            none)
        timestep: the physics step (s, > 0, at most pybullet 1/40 or MuJoCo 1/80, dividing 0.5 s;
            null: the walks' or 1/240)
        coupling: the stance height of swing parameter x: ``swing_only`` or ``thesis`` (gait.py;
            null: the walks' or swing_only)
        engine: the physics engine, ``pybullet`` or ``mujoco`` (null: the walks' or pybullet)
        radius: the footprint radius the planner inflates walls by (m, unchecked; null: the
            farthest foot edge over the legs' yaw range, footprint_radius(), plus margin)
        margin: added to the computed footprint radius when radius is null (m, unchecked)
        cycles: 1 Hz gait cycles a controller walks (cycles, >= 1; null: the walks' or 5)
        spawn_clearance: the height above the tallest terrain box the robot is dropped from (m,
            unchecked)
        side_normal: a swinging leg's contact onset with a terrain box counts as a trip when the
            contact normal's |z| is below this (a box's side) (|n_z|, unchecked: 0 to 1 is meant)
        reset_free: a controller asked for from the pose the last one reported runs straight on
            from the robot's state (true), or the robot is placed and settled before every
            controller (false), as the walks were evaluated
        transition: joint targets move linearly from where the last controller left them to the
            new one's first for this long, when a controller goes on from the last (s, >= 0; 0:
            they jump)
        damage: damaged legs, a list of {leg, kind} mappings, kind ``removed``, ``stuck`` (with
            optional ``angles``: yaw, elevation, extension rad within the joint limits) or
            ``shortened`` (with optional ``factor`` in (0, 1)); each leg at most once, one leg
            able to move (module docstring; null: intact)
    """

    spec: ClassVar[LeggedSpec] = PEXOD
    swing_first: ClassVar[Sequence[int]] = gait.TRIPOD_SWING_FIRST
    walk_task: ClassVar[str] = "hexapod_walk"
    adaptable: ClassVar[dict] = {"swing_height": (0.0, gait.SWING_HEIGHT_MAX)}

    def __init__(
        self,
        *,
        repertoires: Optional[list[str]] = None,
        walks: Optional[str] = None,
        timestep: Optional[float] = None,
        coupling: Optional[Literal["swing_only", "thesis"]] = None,
        engine: Optional[Engine] = None,
        radius: Optional[float] = None,
        margin: float = 0.02,
        cycles: Optional[int] = None,
        spawn_clearance: float = 0.01,
        side_normal: float = 0.7,
        reset_free: bool = True,
        transition: float = 0.0,
        damage: Optional[list[dict]] = None,
    ) -> None:
        self.damage = list(damage or [])
        self.spec, self.stuck = damaged_spec(type(self).spec, self.damage)
        n_legs = self.spec.n_legs
        settings = walks_settings(walks, self.walk_task, n_legs) if walks is not None else {}
        self.repertoire_sources = repertoires if repertoires is not None else settings.get("repertoires")
        if self.repertoire_sources is not None and len(self.repertoire_sources) != n_legs:
            raise UserError(f"repertoires: expected {n_legs} layer-1 run folders, got {len(self.repertoire_sources)}")
        self.coupling = coupling if coupling is not None else settings.get("coupling", "swing_only")
        self.engine = engine if engine is not None else settings.get("engine", "pybullet")
        self.timestep = check_timestep(timestep if timestep is not None else settings.get("timestep", DEFAULT_TIMESTEP),
                                       self.engine)
        primitives.steps_per(0.5, self.timestep)
        self.radius = float(radius) if radius is not None else footprint_radius(self.spec) + margin
        cycles = cycles if cycles is not None else settings.get("cycles", 5)
        if isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 1:
            raise UserError(f"cycles: must be a whole number >= 1 (gait cycles a controller walks), got {cycles!r}")
        self.cycles = cycles
        self.spawn_clearance = spawn_clearance
        self.side_normal = side_normal
        if transition < 0:
            raise UserError(f"transition: must be >= 0 s, got {transition}")
        self.reset_free = reset_free
        self.transition_steps = round(transition / self.timestep)
        self.last_other_contacts = 0
        self._last_pose: np.ndarray | None = None  # the world pose the last valid controller ended at
        self.repertoires: list[gait.Repertoire] | None = None
        self.simulator = None
        self.wall_ids: frozenset[int] = frozenset()
        self.obstacle_ids: frozenset[int] = frozenset()

    def build(self, walls: Sequence[BoxSpec] = (), obstacles: Sequence[BoxSpec] = ()) -> None:
        from qdframe_hexapod.engines import Box, make_simulator
        from qdframe_hexapod.tasks import load_leg_repertoire

        self.close()
        if self.repertoire_sources is not None and self.repertoires is None:
            self.repertoires = [load_leg_repertoire(s) for s in self.repertoire_sources]
        wall_boxes = [Box(tuple(map(float, c)), tuple(map(float, h))) for c, h in walls]
        obstacle_boxes = [Box(tuple(map(float, c)), tuple(map(float, h))) for c, h in obstacles]
        top = max((b.centre[2] + b.half_extents[2] for b in obstacle_boxes), default=0.0)
        self.simulator = make_simulator(self.engine, spec=self.spec, timestep=self.timestep,
                                        walls=wall_boxes, obstacles=obstacle_boxes,
                                        spawn_clearance=self.spawn_clearance + top)
        self.wall_ids = self.simulator.wall_ids
        self.obstacle_ids = self.simulator.obstacle_ids
        self._last_pose = None

    def trajectory(self, genome: np.ndarray, swing_height: float) -> np.ndarray:
        """(steps, n_joints) joint targets, rad, of a walking controller; stuck legs hold their angles."""
        traj = gait.walk_trajectories(np.asarray(genome, dtype=float).reshape(1, 2 * self.spec.n_legs),
                                      self.timestep, repertoires=self.repertoires,
                                      swing_height=float(swing_height), coupling=self.coupling,
                                      cycles=self.cycles, swing_first=self.swing_first)[0]
        for leg, angles in self.stuck.items():
            traj[:, JOINTS_PER_LEG * leg: JOINTS_PER_LEG * (leg + 1)] = angles
        return traj

    def execute(self, genome: np.ndarray, pose: Sequence[float], swing_height: float = 0.0) -> Step:
        """Run a walking controller at swing parameter ``swing_height`` (x: swing height 1 - x);
        its energy is 1 - x, the thesis's model; seconds: its simulated time, transition included."""
        if self.simulator is None:
            self.build()
        sim = self.simulator
        traj = self.trajectory(genome, swing_height)
        goes_on = self.reset_free and self._last_pose is not None and np.array_equal(
            np.asarray(pose, dtype=float), self._last_pose)
        lead = self.transition_steps if goes_on else 0  # steps before the controller's own
        if lead:
            q = sim.joint_angles()
            ramp = q + (traj[0] - q) * (np.arange(1, lead + 1) / lead)[:, None]
            traj = np.vstack([ramp, traj])
        obstacles = self.obstacle_ids
        contacts, side = sim.box_contacts, self.side_normal
        half = primitives.steps_per(0.5, self.timestep)
        first = gait.swing_first_mask(self.swing_first, self.spec.n_legs)
        state = {"obst": set(), "trips": 0, "other": 0}

        def on_step(k: int) -> None:
            if not obstacles:
                return
            now = {}
            for link, box, normal_z in contacts():
                if box in obstacles:
                    now.setdefault((link, box), abs(normal_z) < side)
            if k > 0:  # contacts present at the first step belong to where the robot stands
                swing_first = ((k - lead) // half) % 2 == 0  # the legs of self.swing_first are swinging
                for link, body in now.keys() - state["obst"]:
                    swinging = k >= lead and link >= 0 and first[link // JOINTS_PER_LEG] == swing_first
                    if swinging and now[(link, body)]:
                        state["trips"] += 1
                    else:
                        state["other"] += 1
            state["obst"] = set(now)

        result = sim.run(traj, start_pose=tuple(float(v) for v in pose), on_step=on_step, reset=not goes_on)
        self.last_other_contacts = state["other"]
        pose_after = np.asarray(result.world_pose, dtype=float)
        self._last_pose = pose_after if result.valid else None
        return Step(pose=pose_after, collisions=int(state["trips"]),
                    wall_contacts=int(result.wall_contacts), valid=bool(result.valid),
                    energy=1.0 - float(swing_height), seconds=len(traj) * self.timestep)

    def close(self) -> None:
        if self.simulator is not None:
            self.simulator.close()
            self.simulator = None


class HexapodRobot(WalkingRobot):
    """The hexapod executing its layer-2 (hexapod_walk) walking controllers, tripod gait."""
