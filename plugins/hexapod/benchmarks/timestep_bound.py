"""The largest timestep each engine integrates stably: walks at coarse timesteps against 1 kHz.

    python plugins/hexapod/benchmarks/timestep_bound.py [n_controllers] [--engine E] [--hz F ...]
                                                 # 32 controllers, both engines, ~5 min

For pybullet and MuJoCo, the controllers of fidelity.py are walked at timesteps that divide 0.5 s
(100 Hz down to 2 Hz) and compared with each engine's own 1 kHz run: the share of walks valid,
the agreement of the validity flags, the median final-position error of the walks valid in both
and the median body tilt. Stable means the validity flags agree with the reference and the error
stays within a few grid cells; the hexapod tasks refuse timesteps above the bound this shows
(``qdframe_hexapod.engines.contract.MAX_TIMESTEP``).
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from fidelity import controllers  # noqa: E402

from qdframe_hexapod.gait import walk_trajectories  # noqa: E402
from qdframe_hexapod.engines import make_simulator  # noqa: E402

HZ = [1000, 100, 60, 50, 40, 30, 20, 10, 4, 2]  # each divides 0.5 s (a half cycle)


def walk(genomes: np.ndarray, timestep: float, engine: str):
    with make_simulator(engine, timestep=timestep) as sim:
        t0 = time.perf_counter()
        results = [sim.run(tr) for tr in walk_trajectories(genomes, timestep)]
        seconds = (time.perf_counter() - t0) / len(genomes)
    return (np.array([r.pose for r in results]), np.array([r.valid for r in results]),
            np.array([r.max_tilt for r in results]), seconds)


def main() -> None:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int, nargs="?", default=32, help="controllers (default 32)")
    ap.add_argument("--engine", choices=["pybullet", "mujoco"], action="append", help="default: both")
    ap.add_argument("--hz", type=int, action="append", help=f"rates to try (default {HZ[1:]})")
    args = ap.parse_args()
    n = args.n
    genomes = controllers(n)
    for engine in args.engine or ("pybullet", "mujoco"):
        ref, ref_valid, _, _ = walk(genomes, 1 / HZ[0], engine)
        print(f"\n{engine}, {n} controllers; 1 kHz: {ref_valid.sum()} valid")
        print("timestep   valid  flags_agree  median_err_m  p90_err_m  median_tilt_rad  s/walk")
        for hz in args.hz or HZ[1:]:
            poses, valid, tilt, seconds = walk(genomes, 1 / hz, engine)
            both = valid & ref_valid
            err = np.hypot(*(poses[both, :2] - ref[both, :2]).T) if both.any() else np.array([np.nan])
            print(f"{hz:4d} Hz  {valid.mean():6.2f}  {np.mean(valid == ref_valid):11.2f}  "
                  f"{np.median(err):12.4f}  {np.percentile(err, 90):9.4f}  {np.median(tilt):15.3f}  "
                  f"{seconds:6.3f}", flush=True)


if __name__ == "__main__":
    main()
