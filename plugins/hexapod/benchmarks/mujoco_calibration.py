"""Calibrating MuJoCo's servo (kv = servo_damping, joint armature) against pybullet's servo model.

Two comparisons per (kv, armature), MuJoCo and pybullet both at 240 Hz:
  step: a 0.3 rad yaw step on one leg in free fall (no contact), RMS difference of the joint angle
        from pybullet's over the first 3 tau (in % of the step), and the fraction reached at tau;
  walks: final points of n walking controllers (straight, turning, uniform random), median and p90
        distance from pybullet's, and the median yaw difference.
Usage: python mujoco_calibration.py [n_controllers]
"""

import sys

import numpy as np

from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.engines.mujoco_engine import MujocoSimulator
from qdframe_hexapod.engines.pybullet_engine import PybulletSimulator

from fidelity import controllers

DT = 1 / 240
GRID = [(kv, arm) for kv in (0.5, 1.0, 2.0) for arm in (0.0005, 0.001, 0.002, 0.005)]
FALL = dict(spawn_clearance=2.0, settle_time=0.0, airborne_time=10.0, launch_height=10.0)


def step_response(sim, angle) -> np.ndarray:
    """Yaw of leg 0 after each step (fraction of a 0.3 rad step commanded from step 1 on)."""
    traj = np.zeros((3 * 8 + 1, 18))
    traj[1:, 0] = 0.3
    seen = []
    sim.run(traj, on_step=lambda k: seen.append(angle(sim)))
    return np.array(seen) / 0.3


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 24
    trajs = walk_trajectories(controllers(n), DT)
    with PybulletSimulator(**FALL) as pb:
        ref_step = step_response(pb, lambda s: s.client.getJointState(s.robot, 0)[0])
    with PybulletSimulator() as pb:
        ref = np.array([pb.run(t).pose for t in trajs])
    tau = round(0.03 / DT)
    print(f"{n} controllers, 240 Hz; pybullet reaches {ref_step[tau]:.3f} of a step at tau")
    print("kv    armature  step_rms_%  at_tau  walks_median_m  walks_p90_m  median_yaw_diff")
    for kv, arm in GRID:
        with MujocoSimulator(servo_damping=kv, armature=arm, **FALL) as mj:
            q = step_response(mj, lambda s: s.data.qpos[7])
        with MujocoSimulator(servo_damping=kv, armature=arm) as mj:
            poses = np.array([mj.run(t).pose for t in trajs])
        err = np.hypot(*(poses[:, :2] - ref[:, :2]).T)
        yaw = np.abs(np.angle(np.exp(1j * (poses[:, 2] - ref[:, 2]))))
        rms = 100 * np.sqrt(np.mean((q - ref_step) ** 2))
        print(f"{kv:4.1f}  {arm:8.4f}  {rms:10.1f}  {q[tau]:6.3f}  {np.median(err):14.4f}  "
              f"{np.percentile(err, 90):11.4f}  {np.median(yaw):15.4f}", flush=True)


if __name__ == "__main__":
    main()
