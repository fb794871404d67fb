"""The pybullet engine (engines/contract.py has the contract): built once, reset by restoreState, servo
behaviour independent of dt.

Servos: POSITION_CONTROL with positionGain = timestep / servo_tau, velocityGain = 1 and the spec's
servo torque as force: Bullet's motor constraint drives the joint velocity towards
(target - angle) / servo_tau within the torque, a first-order servo of time constant servo_tau.
Determinism: deterministicOverlappingPairs, so in-place resets are history-free.
"""

from __future__ import annotations

import functools
import os
import sys
import time
from pathlib import Path
from typing import Sequence

import numpy as np

from qdframe_hexapod.robot import PEXOD, LeggedSpec, urdf_path
from qdframe_hexapod.engines.contract import Box, RunResult, RunRules, in_frame, planar_pose, tilt


def _import_pybullet_quietly():
    """pybullet prints its build time to stderr (from C) when imported, once per worker process:
    import it with file descriptor 2 pointing to /dev/null. Import errors still raise."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stderr.flush()
    saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)
    return pybullet


pybullet = _import_pybullet_quietly()



class _Client:
    """pybullet's functions bound to one physics client: ``client.stepSimulation()``."""

    def __init__(self, gui: bool) -> None:
        self.id = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)

    def __getattr__(self, name: str):
        return functools.partial(getattr(pybullet, name), physicsClientId=self.id)


class PybulletSimulator(RunRules):
    """One pybullet world with one legged robot (``spec``, the hexapod by default) on a plane and
    optional static boxes (obstacles, walls).

    timestep: s per step. servo_tau: servo time constant s (positionGain = timestep / servo_tau,
    velocityGain = 1, force = servo torque), so the servo response does not depend on timestep.
    self_collision: collisions between links of different legs (a leg with itself or the body: never).
    obstacles, walls: static boxes; contacts with each are counted apart (RunResult).
    gui: open a pybullet GUI window instead of DIRECT. The safety thresholds are described above.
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
    ) -> None:
        self._set_run_rules(spec, timestep, settle_time, spawn_clearance, launch_height, airborne_time,
                            contact_check_every)
        self._p = _Client(gui)
        p = self._p
        p.resetSimulation()
        p.setPhysicsEngineParameter(fixedTimeStep=self.timestep, deterministicOverlappingPairs=1)
        p.setGravity(0, 0, -9.81)
        plane = p.createCollisionShape(pybullet.GEOM_PLANE)
        self.ground = p.createMultiBody(0, plane)
        p.changeDynamics(self.ground, -1, lateralFriction=1.0)
        flags = pybullet.URDF_USE_SELF_COLLISION | pybullet.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS
        self.robot = p.loadURDF(
            str(urdf_path(spec)), [0, 0, self.spawn_height], flags=flags if self_collision else 0
        )
        self.joints = list(range(spec.n_joints))
        for j in self.joints:
            # friction anchors: without them a standing robot crept up to 1 cm and 0.02 rad in 5 s
            p.changeDynamics(self.robot, j, lateralFriction=spec.foot_friction, frictionAnchor=1)
            p.setJointMotorControl2(self.robot, j, pybullet.VELOCITY_CONTROL, force=0)
        self.obstacle_ids = frozenset(self._add_box(b) for b in obstacles)
        self.wall_ids = frozenset(self._add_box(b, (0.5, 0.5, 0.55, 1)) for b in walls)
        self._gains = dict(
            positionGains=[self.timestep / servo_tau] * spec.n_joints,
            velocityGains=[1.0] * spec.n_joints,
            forces=[spec.servo_torque] * spec.n_joints,
        )
        self._state = p.saveState()
        # calls of the per-step loop, bound once
        self._step = p.stepSimulation
        self._base_pose = functools.partial(p.getBasePositionAndOrientation, self.robot)
        self._contacts = functools.partial(p.getContactPoints, bodyA=self.robot)
        self._motors = functools.partial(p.setJointMotorControlArray, self.robot, self.joints,
                                         pybullet.POSITION_CONTROL, **self._gains)

    @property
    def client(self) -> _Client:
        """The world's pybullet functions (``client.getLinkStates(sim.robot, ...)``), to inspect it."""
        return self._p

    def _add_box(self, box: Box, rgba=(0.6, 0.4, 0.3, 1)) -> int:
        p = self._p
        shape = p.createCollisionShape(pybullet.GEOM_BOX, halfExtents=list(box.half_extents))
        visual = p.createVisualShape(pybullet.GEOM_BOX, halfExtents=list(box.half_extents),
                                     rgbaColor=list(rgba))
        return p.createMultiBody(
            0, shape, visual, list(box.centre), p.getQuaternionFromEuler([0, 0, box.yaw]),
            useMaximalCoordinates=True,
        )

    def _reset(self, initial: np.ndarray, start_pose: Sequence[float]) -> None:
        p = self._p
        p.restoreState(self._state)
        x, y, yaw = start_pose
        p.resetBasePositionAndOrientation(
            self.robot, [x, y, self.spawn_height], p.getQuaternionFromEuler([0, 0, yaw])
        )
        for j, q in zip(self.joints, initial):
            p.resetJointState(self.robot, j, float(q), 0.0)
        self._motors(targetPositions=list(initial))
        for _ in range(self.settle_steps):
            self._step()

    def joint_angles(self) -> np.ndarray:
        """(n_joints,) the joints' angles now, rad."""
        return np.array([s[0] for s in self._p.getJointStates(self.robot, self.joints)])

    def run(self, trajectory: np.ndarray, *, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
            on_step=None, reset: bool = True) -> RunResult:
        """Run joint targets (steps, n_joints) rad from world pose (x, y, yaw); on_step(k) after step k.
        reset False: go on from the world's state as the last run left it (start_pose unused)."""
        traj = np.asarray(trajectory, dtype=float)
        if traj.ndim != 2 or traj.shape[1] != self.spec.n_joints:
            raise ValueError(f"trajectory must be (steps, {self.spec.n_joints}), got {traj.shape}")
        if reset:
            self._reset(traj[0], start_pose)
        step, base_pose, get_contacts, motors = self._step, self._base_pose, self._contacts, self._motors
        pos, quat = base_pose()
        start = planar_pose(pos[0], pos[1], quat[3], *quat[:3])
        z0 = pos[2]
        ceiling = z0 + self.launch_height
        boxes, obstacles = self.obstacle_ids | self.wall_ids, self.obstacle_ids
        check_every = self.contact_check_every
        min_up, max_z, collisions, wall_contacts = 1.0, pos[2], 0, 0
        touching: set = set() if reset else {(c[3], c[2]) for c in get_contacts() if c[2] in boxes}
        last_contact = 0
        flipped = launched = False
        targets = traj.tolist()
        k = -1  # no step run (an empty trajectory, reset-free): steps 0
        for k, target in enumerate(targets):
            motors(targetPositions=target)
            step()
            pos, quat = base_pose()
            up = 1.0 - 2.0 * (quat[0] * quat[0] + quat[1] * quat[1])  # world z of the body z axis
            min_up = min(min_up, up)
            max_z = max(max_z, pos[2])
            if boxes or k % check_every == 0:
                contacts = get_contacts()
                if contacts:
                    last_contact = k
                if boxes:
                    now = {(c[3], c[2]) for c in contacts if c[2] in boxes}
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
            if pos[2] > ceiling or k - last_contact >= self.airborne_steps:
                launched = True
                break
        world = planar_pose(pos[0], pos[1], quat[3], *quat[:3])
        return RunResult(
            pose=in_frame(world, start), world_pose=world, start_world_pose=start, flipped=flipped,
            launched=launched, max_tilt=tilt(min_up), max_rise=max_z - z0,
            collisions=collisions, wall_contacts=wall_contacts, steps=k + 1,
        )

    def box_contacts(self) -> list[tuple[int, int, float]]:
        """The robot's contacts with boxes now: (link, box body id, z of the normal on the box)."""
        boxes = self.obstacle_ids | self.wall_ids
        return [(c[3], c[2], c[7][2]) for c in self._contacts() if c[2] in boxes]

    def play(self, trajectory: np.ndarray, *, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
             distance: float = 1.0) -> RunResult:
        """Run in the GUI window (made with gui=True) in real time, the camera following the body
        from ``distance`` m (the window's side panels hidden: the robot fills the view)."""
        p = self._p
        p.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)

        start = time.perf_counter()

        def show(k: int) -> None:  # in real time (no later than it)
            if k % 8 == 0:
                pos, _ = p.getBasePositionAndOrientation(self.robot)
                p.resetDebugVisualizerCamera(distance, 30, -30, pos)
            time.sleep(max(0.0, (k + 1) * self.timestep - (time.perf_counter() - start)))

        return self.run(trajectory, start_pose=start_pose, on_step=show)

    def render(self, trajectory: np.ndarray, out_dir: str | Path, *, every: int = 8,
               width: int = 480, height: int = 360, start_pose: Sequence[float] = (0.0, 0.0, 0.0),
               distance: float = 1.0) -> tuple[RunResult, list[Path]]:
        """Run and save every ``every``-th step as a PNG (TinyRenderer, works headless)."""
        from PIL import Image

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        frames: list[Path] = []
        p = self._p
        projection = p.computeProjectionMatrixFOV(60, width / height, 0.05, 20)

        def grab(k: int) -> None:
            if k % every:
                return
            pos, _ = p.getBasePositionAndOrientation(self.robot)
            view = p.computeViewMatrixFromYawPitchRoll(pos, distance, 30, -30, 0, 2)
            _, _, rgba, _, _ = p.getCameraImage(width, height, view, projection,
                                                renderer=pybullet.ER_TINY_RENDERER)
            path = out / f"frame_{len(frames):05d}.png"
            Image.fromarray(np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]).save(path)
            frames.append(path)

        return self.run(trajectory, start_pose=start_pose, on_step=grab), frames

    def close(self) -> None:
        if self._p is not None:
            self._p.disconnect()
            self._p = None

    def __enter__(self) -> "PybulletSimulator":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
