"""Timestep fidelity: final poses of walking controllers at several timesteps against a 1 kHz reference.

Prints, per timestep: median / 90th-percentile final-position error (m), median yaw error (rad),
Spearman rank agreement of the travelled distance, agreement of the validity flags, the share of
controllers whose final point stays within one cell of the 100 x 100 grid (2.5 x 1.6 cm) of the
reference, and s per evaluation. Usage: python fidelity.py [n_controllers] [engine]
(engine: pybullet, the default, or mujoco; each is compared with its own 1 kHz run).
"""

import sys
import time

import numpy as np
from scipy.stats import spearmanr

from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.engines import make_simulator

TIMESTEPS = {"1000 Hz": 1 / 1000, "500 Hz": 1 / 500, "400 Hz": 1 / 400, "300 Hz": 1 / 300,
             "240 Hz": 1 / 240, "200 Hz": 1 / 200, "120 Hz": 1 / 120, "100 Hz": 1 / 100}
CELL = (2.5 / 100, 1.6 / 100)  # m, the 100 x 100 grid over x in [-1.25, 1.25], y in [-0.8, 0.8]


def controllers(n: int) -> np.ndarray:
    """Straight, turning and uniform random walking genomes (n, 12)."""
    rng = np.random.default_rng(42)
    fixed = [np.r_[[0.2] * 6, [0.8] * 6], np.r_[[0.0] * 6, [1.0] * 6], np.r_[[0.8] * 6, [0.2] * 6],
             np.r_[[0.8] * 3, [0.2] * 3, [0.2] * 3, [0.8] * 3], np.r_[[0.3] * 3, [0.1] * 3, [0.7] * 3, [0.9] * 3]]
    return np.vstack([np.array(fixed), rng.random((max(0, n - len(fixed)), 12))])[:n]


def run_all(genomes: np.ndarray, timestep: float, engine: str = "pybullet"):
    with make_simulator(engine, timestep=timestep) as sim:
        t0 = time.perf_counter()
        results = [sim.run(tr) for tr in walk_trajectories(genomes, timestep)]
        elapsed = time.perf_counter() - t0
    poses = np.array([r.pose for r in results])
    valid = np.array([r.valid for r in results])
    return poses, valid, elapsed / len(genomes)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 32
    engine = sys.argv[2] if len(sys.argv) > 2 else "pybullet"
    if engine not in ("pybullet", "mujoco"):
        sys.exit(f"engine: 'pybullet' or 'mujoco', got {engine!r}")
    genomes = controllers(n)
    ref, ref_valid, ref_time = run_all(genomes, TIMESTEPS["1000 Hz"], engine)
    dist_ref = np.hypot(ref[:, 0], ref[:, 1])
    print(f"{engine}, {n} controllers; reference 1000 Hz: {ref_time:.3f} s/eval, {(~ref_valid).sum()} "
          f"invalid, median travel {np.median(dist_ref):.3f} m")
    print("timestep  median_err_m  p90_err_m  err/travel  median_yaw_err  spearman  valid_agree  "
          "same_cell  s/eval")
    for name, dt in TIMESTEPS.items():
        poses, valid, t = run_all(genomes, dt, engine)
        both = valid & ref_valid
        err = np.hypot(*(poses[both, :2] - ref[both, :2]).T)
        yaw_err = np.abs(np.angle(np.exp(1j * (poses[both, 2] - ref[both, 2]))))
        rho = spearmanr(np.hypot(poses[both, 0], poses[both, 1]), dist_ref[both]).statistic
        in_cell = np.all(np.abs(poses[both, :2] - ref[both, :2]) < CELL, axis=1)
        print(f"{name:8s}  {np.median(err):12.4f}  {np.percentile(err, 90):9.4f}  "
              f"{np.median(err) / np.median(dist_ref[both]):10.3f}  {np.median(yaw_err):14.4f}  "
              f"{rho:8.3f}  {np.mean(valid == ref_valid):11.3f}  {np.mean(in_cell):9.3f}  {t:6.3f}", flush=True)


if __name__ == "__main__":
    main()
