"""The MuJoCo engine (engines/contract.py has the contract): the same world as the pybullet engine's, about 7x faster.

Model: our generated URDF (robot.urdf_text) imported by ``mujoco.MjSpec.from_string`` with
``fusestatic`` off and a free joint on the body; the floor (a plane), the boxes (static world
geoms) and one position actuator per joint are added through MjSpec. implicitfast integrator,
pyramidal friction cones, MuJoCo's default contact softness.

Servos: torque = kv ((target - angle) / servo_tau - velocity), clipped to the spec's servo torque:
a position actuator with kp = kv / servo_tau. With a stiff velocity loop (kv large against the
joint's inertia) the joint velocity follows (target - angle) / servo_tau, the first-order servo
Bullet's motor constraint gives in the pybullet engine. ``servo_damping`` kv and the joint ``armature``
(the servo's reflected rotor inertia, which keeps the stiff loop stable at 240 Hz) were
calibrated against pybullet (benchmarks/mujoco_calibration.py, docs/hexapod-physics.md).

Friction: MuJoCo takes the friction of the geom with the higher priority, so the world geoms set
it to what Bullet's product rule gives a leg: floor foot_friction x 1.0, boxes foot_friction x 0.5
(Bullet's default 0.5 for the boxes). Self-collision: contype / conaffinity bits, one per leg, so
links of different legs collide and a leg never meets itself or the body.

Box contacts: MuJoCo reports a contact only while the geoms overlap, so a foot pushing along a
box side flickers in and out of contact from step to step, where Bullet keeps the pair in its
persistent contact manifold. A (link, box) pair therefore stays in contact until MuJoCo has not
reported it for ``contact_release`` s; onsets are then counted as in the pybullet engine.

Resets: mj_resetData (zeros the state and the solver's warm start: every run is history-free),
then the start pose and joints are written into qpos.
"""

from __future__ import annotations

import math
import os
import threading
import time
from pathlib import Path
from typing import Sequence

import numpy as np

from qdframe_hexapod.robot import JOINTS_PER_LEG, PEXOD, LeggedSpec, urdf_text
from qdframe_hexapod.engines.contract import Box, RunResult, RunRules, in_frame, planar_pose, tilt

import mujoco  # noqa: E402  (after the package's own imports: its import is the slow part)

# s: the timestep whose error against a 1 kHz run stays under one cell of the walks' 100 x 100
# grid (benchmarks/fidelity.py); the MuJoCo recipes set it.
FAITHFUL_TIMESTEP = 1 / 300
SERVO_DAMPING = 1.0  # kv, N m s / rad (calibrated, see the module docstring)
ARMATURE = 0.001  # kg m^2 per leg joint (calibrated)
# s a (link, box) pair stays in contact after MuJoCo last reported it (see the module docstring)
CONTACT_RELEASE = 0.02
_FLOOR_RGBA, _OBSTACLE_RGBA, _WALL_RGBA = (0.8, 0.8, 0.8, 1), (0.6, 0.4, 0.3, 1), (0.5, 0.5, 0.55, 1)


def build_model(spec: LeggedSpec = PEXOD, *, timestep: float = 1 / 240, servo_tau: float = 0.03,
                servo_damping: float = SERVO_DAMPING, armature: float = ARMATURE,
                self_collision: bool = False, obstacles: Sequence[Box] = (),
                walls: Sequence[Box] = ()) -> tuple["mujoco.MjModel", list[int], list[int]]:
    """The compiled model and the geom ids of the obstacle and of the wall boxes."""
    s = mujoco.MjSpec.from_string(urdf_text(spec))
    s.compiler.fusestatic = False
    s.option.timestep = timestep
    s.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    s.body("body").add_freejoint()
    all_legs = (1 << (spec.n_legs + 1)) - 2  # bits 1..n_legs; bit 0 is the body
    for g in s.geoms:
        name = g.parent.name  # "body" or "leg{i}_{segment}"
        leg = int(name[3:name.index("_")]) if name.startswith("leg") else -1
        bit = 1 << (leg + 1)
        g.contype = bit
        g.conaffinity = (all_legs & ~bit) if (self_collision and leg >= 0) else 0
        g.friction = [spec.foot_friction, 0.0, 0.0]
    world = s.worldbody

    def static(size, pos, quat, friction, rgba, kind=mujoco.mjtGeom.mjGEOM_BOX):
        return world.add_geom(type=kind, size=size, pos=pos, quat=quat, contype=0, conaffinity=all_legs | 1,
                              priority=1, friction=[friction, 0.0, 0.0], rgba=rgba)

    static([0, 0, 0.05], [0, 0, 0], [1, 0, 0, 0], spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)
    box_geoms = []
    for boxes, rgba in ((obstacles, _OBSTACLE_RGBA), (walls, _WALL_RGBA)):
        box_geoms.append([static(list(b.half_extents), list(b.centre),
                                 [math.cos(b.yaw / 2), 0, 0, math.sin(b.yaw / 2)],
                                 0.5 * spec.foot_friction, rgba) for b in boxes])
    kp = servo_damping / servo_tau
    for leg in range(spec.n_legs):
        for joint in ("yaw", "elevation", "extension"):
            name = f"leg{leg}_{joint}"
            s.joint(name).armature = armature
            a = s.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            a.gaintype, a.biastype = mujoco.mjtGain.mjGAIN_FIXED, mujoco.mjtBias.mjBIAS_AFFINE
            a.gainprm[0] = kp
            a.biasprm[:3] = [0.0, -kp, -servo_damping]
            a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            a.forcerange = [-spec.servo_torque, spec.servo_torque]
    model = s.compile()
    return model, [g.id for g in box_geoms[0]], [g.id for g in box_geoms[1]]


class MujocoSimulator(RunRules):
    """One MuJoCo world with one legged robot (``spec``) on a plane and optional static boxes.

    Parameters as engines.pybullet_engine.PybulletSimulator's (timestep s, servo_tau s, settle_time s, ...),
    plus servo_damping (kv, N m s / rad), armature (kg m^2) and contact_release (s). gui is taken
    for the contract and not needed: play() opens MuJoCo's viewer when called. obstacle_ids /
    wall_ids are geom ids.
    """

    def __init__(
        self,
        *,
        spec: LeggedSpec = PEXOD,
        timestep: float = 1 / 240,
        servo_tau: float = 0.03,
        settle_time: float = 0.5,
        self_collision: bool = False,
        obstacles: Sequence[Box] = (),
        walls: Sequence[Box] = (),
        gui: bool = False,
        spawn_clearance: float = 0.01,
        launch_height: float = 0.3,
        airborne_time: float = 0.25,
        contact_check_every: int = 10,
        servo_damping: float = SERVO_DAMPING,
        armature: float = ARMATURE,
        contact_release: float = CONTACT_RELEASE,
    ) -> None:
        self._set_run_rules(spec, timestep, settle_time, spawn_clearance, launch_height, airborne_time,
                            contact_check_every)
        self.release_steps = round(contact_release / timestep)
        self.model, obstacle_geoms, wall_geoms = build_model(
            spec, timestep=self.timestep, servo_tau=servo_tau, servo_damping=servo_damping,
            armature=armature, self_collision=self_collision, obstacles=obstacles, walls=walls)
        self.data = mujoco.MjData(self.model)
        self.obstacle_ids = frozenset(obstacle_geoms)
        self.wall_ids = frozenset(wall_geoms)
        m = self.model
        n = spec.n_joints
        names = [m.joint(int(j)).name for j in range(1, m.njnt)]
        expected = [f"leg{i // JOINTS_PER_LEG}_{('yaw', 'elevation', 'extension')[i % 3]}" for i in range(n)]
        if names != expected or m.nu != n:
            raise RuntimeError(f"MuJoCo ordered the joints {names}, expected {expected}")
        # per geom: the robot link it belongs to (-1 body, j: the link of joint j; MuJoCo body id
        # 1 is the body, 2 + j the link of joint j) and the box it is (-1: not a box)
        self._link = (m.geom_bodyid - 2).astype(int)
        self._box = np.full(m.ngeom, -1)
        self._box[obstacle_geoms + wall_geoms] = obstacle_geoms + wall_geoms
        self._held: dict[tuple[int, int], tuple[int, float]] = {}  # (link, box) -> (step seen, normal z)

    def _reset(self, initial: np.ndarray, start_pose: Sequence[float]) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        x, y, yaw = start_pose
        d.qpos[:7] = [x, y, self.spawn_height, math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        d.qpos[7:] = initial
        d.ctrl[:] = initial
        if self.settle_steps:
            mujoco.mj_step(m, d, nstep=self.settle_steps)  # the same steps, one call (9 % faster)

    def _update_contacts(self, k: int) -> None:
        """Record step k's (link, box) contacts in ``_held``; drop pairs apart for longer than the
        release time."""
        d, held = self.data, self._held
        if d.ncon:
            geoms = d.contact.geom
            box = self._box[geoms]
            on_box = (box[:, 0] >= 0) | (box[:, 1] >= 0)
            if on_box.any():
                second = box[:, 1] >= 0  # the box is geom 2, the robot link geom 1
                link = np.where(second, self._link[geoms[:, 0]], self._link[geoms[:, 1]])[on_box]
                which = np.where(second, box[:, 1], box[:, 0])[on_box]
                normal_z = d.contact.frame[on_box, 2]
                for pair in zip(link.tolist(), which.tolist(), normal_z.tolist()):
                    held[pair[:2]] = (k, pair[2])
        for pair in [p for p, (seen, _) in held.items() if k - seen > self.release_steps]:
            del held[pair]

    def joint_angles(self) -> np.ndarray:
        """(n_joints,) the joints' angles now, rad."""
        return self.data.qpos[7:].copy()

    def run(self, trajectory: np.ndarray, *, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
            on_step=None, reset: bool = True) -> RunResult:
        """Run joint targets (steps, n_joints) rad from world pose (x, y, yaw); on_step(k) after step k.
        reset False: go on from the world's state as the last run left it (start_pose unused)."""
        traj = np.asarray(trajectory, dtype=float)
        if traj.ndim != 2 or traj.shape[1] != self.spec.n_joints:
            raise ValueError(f"trajectory must be (steps, {self.spec.n_joints}), got {traj.shape}")
        if reset:
            self._reset(traj[0], start_pose)
            self._held = {}
        m, d = self.model, self.data
        step, qpos, ctrl = mujoco.mj_step, d.qpos, d.ctrl
        x, y, z0, qw, qx, qy, qz = qpos[:7].tolist()
        start = planar_pose(x, y, qw, qx, qy, qz)
        ceiling = z0 + self.launch_height
        boxes, obstacles = self.obstacle_ids | self.wall_ids, self.obstacle_ids
        check_every = self.contact_check_every
        min_up, max_z, collisions, wall_contacts = 1.0, z0, 0, 0
        touching: set = set(self._held)  # empty after a reset; the held contacts when going on
        last_contact = 0
        flipped = launched = False
        k = -1  # no step run (an empty trajectory, reset-free): steps 0
        for k in range(len(traj)):
            ctrl[:] = traj[k]
            step(m, d)
            x, y, z, qw, qx, qy, qz = qpos[:7].tolist()
            up = 1.0 - 2.0 * (qx * qx + qy * qy)  # world z of the body z axis
            min_up = min(min_up, up)
            max_z = max(max_z, z)
            if boxes or k % check_every == 0:
                if d.ncon:
                    last_contact = k
                if boxes:
                    self._update_contacts(k)
                    now = set(self._held)
                    for _, box in now - touching:
                        if box in obstacles:
                            collisions += 1
                        else:
                            wall_contacts += 1
                    touching = now
            if on_step is not None:
                on_step(k)
            if up <= 0.0:
                flipped = True
                break
            if z > ceiling or k - last_contact >= self.airborne_steps:
                launched = True
                break
        # a reset-free run counts its steps from 0 again: the held contacts' last sightings in its steps
        self._held = {pair: (seen - (k + 1), normal_z) for pair, (seen, normal_z) in self._held.items()}
        world = planar_pose(x, y, qw, qx, qy, qz)
        return RunResult(
            pose=in_frame(world, start), world_pose=world, start_world_pose=start, flipped=flipped,
            launched=launched, max_tilt=tilt(min_up), max_rise=max_z - z0,
            collisions=collisions, wall_contacts=wall_contacts, steps=k + 1,
        )

    def box_contacts(self) -> list[tuple[int, int, float]]:
        """The robot's contacts with boxes now (held for the release time): (link, box geom id, z of
        the latest contact normal)."""
        return [(link, box, normal_z) for (link, box), (_, normal_z) in self._held.items()]

    def play(self, trajectory: np.ndarray, *, start_pose: Sequence[float] = (0.0, 0.0, 0.0)) -> RunResult:
        """Run in MuJoCo's viewer (passive: our loop steps, the viewer shows) in real time, its camera
        following the body and its panels hidden."""
        import mujoco.viewer

        light = self.model.vis.headlight  # the model has no lights: a brighter headlight, visual only
        light.ambient[:], light.diffuse[:] = 0.4, 0.7
        before = set(threading.enumerate())
        viewer = mujoco.viewer.launch_passive(self.model, self.data, show_left_ui=False, show_right_ui=False)
        ui = set(threading.enumerate()) - before  # the viewer's thread: closing only asks it to end
        with viewer:
            viewer.cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING  # follow the body, as pybullet's does
            viewer.cam.trackbodyid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "body")
            viewer.cam.distance, viewer.cam.azimuth, viewer.cam.elevation = 1.0, 120.0, -30.0

            every, start = max(1, round(1 / (60 * self.timestep))), time.perf_counter()

            def show(k: int) -> None:  # about 60 frames a second, in real time (no later than it)
                if k % every == 0:
                    viewer.sync()
                time.sleep(max(0.0, (k + 1) * self.timestep - (time.perf_counter() - start)))

            result = self.run(trajectory, start_pose=start_pose, on_step=show)
        for thread in ui:  # else the process can end while the window is torn down (a segfault)
            thread.join(10)
        return result

    def render(self, trajectory: np.ndarray, out_dir: str | Path, *, every: int = 8,
               width: int = 480, height: int = 360, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
               distance: float = 1.0) -> tuple[RunResult, list[Path]]:
        """Run and save every ``every``-th step as a PNG, rendered offscreen (EGL or OSMesa:
        MUJOCO_GL=egl / osmesa; a RuntimeError says why when neither works)."""
        from PIL import Image

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        frames: list[Path] = []
        renderer = offscreen_renderer(self.model, width, height)
        camera = mujoco.MjvCamera()
        camera.distance, camera.azimuth, camera.elevation = distance, 120.0, -30.0

        def grab(k: int) -> None:
            if k % every:
                return
            camera.lookat[:] = self.data.qpos[:3]
            renderer.update_scene(self.data, camera=camera)
            path = out / f"frame_{len(frames):05d}.png"
            Image.fromarray(renderer.render()).save(path)
            frames.append(path)

        try:
            return self.run(trajectory, start_pose=start_pose, on_step=grab), frames
        finally:
            renderer.close()

    def close(self) -> None:
        self.model = self.data = None

    def __enter__(self) -> "MujocoSimulator":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def offscreen_renderer(model: "mujoco.MjModel", width: int, height: int) -> "mujoco.Renderer":
    """A mujoco.Renderer, or a RuntimeError saying in one line why offscreen rendering is impossible
    here (the backend is MUJOCO_GL, egl or osmesa, read when mujoco is first imported)."""
    try:
        return mujoco.Renderer(model, height=height, width=width)
    except Exception as exc:  # noqa: BLE001 - every backend failure is reported the same way
        backend = os.environ.get("MUJOCO_GL", "unset (glfw: needs a display)")
        raise RuntimeError(f"MuJoCo cannot render offscreen here (MUJOCO_GL={backend}): {exc}; "
                           f"set MUJOCO_GL=egl (GPU/EGL) or MUJOCO_GL=osmesa (libOSMesa) and "
                           f"retry") from None
