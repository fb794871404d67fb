"""Foot friction against timestep fidelity: why the default foot friction is 0.6.

For each foot friction (combined with the ground's 1.0 by product), compares final points of
walking controllers at 240 Hz and 120 Hz with a 1 kHz reference of the same robot.
Usage: python friction.py [n_controllers]
"""

import dataclasses
import sys

import numpy as np
from scipy.stats import spearmanr

from fidelity import controllers
from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.robot import PEXOD
from qdframe_hexapod.engines.pybullet_engine import PybulletSimulator as Simulator


def final_points(genomes, timestep, spec):
    with Simulator(timestep=timestep, spec=spec) as sim:
        return np.array([sim.run(tr).pose[:2] for tr in walk_trajectories(genomes, timestep)])


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 24
    genomes = controllers(n)
    print(f"{n} controllers: median final-point error (m) and Spearman rho of distance vs 1 kHz")
    for friction in (0.6, 0.8, 1.0):
        spec = dataclasses.replace(PEXOD, foot_friction=friction)
        ref = final_points(genomes, 1 / 1000, spec)
        dist = np.hypot(*ref.T)
        line = f"friction {friction}: median travel {np.median(dist):.3f} m"
        for hz in (240, 120):
            pts = final_points(genomes, 1 / hz, spec)
            err = np.median(np.hypot(*(pts - ref).T))
            rho = spearmanr(np.hypot(*pts.T), dist).statistic
            line += f" | {hz} Hz err {err:.4f} rho {rho:.3f}"
        print(line, flush=True)


if __name__ == "__main__":
    main()
