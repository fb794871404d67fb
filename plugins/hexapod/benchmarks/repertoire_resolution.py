"""How much does the nearest-primitive look-up of layer 2 change a walk, by repertoire size?

Layer-2 genomes are evaluated with the exact inverse map (an ideal repertoire) and with stand-in
repertoires of n uniform random valid primitives per leg (an NS archive covers the cube similarly);
prints the descriptor distance of the looked-up primitives and the final-point shift.
Usage: python repertoire_resolution.py [n_controllers]
"""

import sys

import numpy as np

from qdframe_hexapod import gait, primitives
from qdframe_hexapod.tasks import HexapodWalkTask


def random_repertoire(n: int, rng) -> gait.Repertoire:
    g = rng.uniform(-1, 1, (3 * n, 3))
    g = g[primitives.is_valid(g)][:n]
    return gait.Repertoire(g, primitives.descriptors(g))


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    rng = np.random.default_rng(5)
    genomes = rng.random((n, 12))
    ideal = HexapodWalkTask().evaluate(genomes)
    travel = np.hypot(*ideal.descriptors.T)
    print(f"{n} random controllers, median travel (ideal repertoire) {np.median(travel):.3f} m")
    print("primitives/leg  median_lookup_dist  median_shift_m  max_shift_m  median_|dyaw|_rad")
    for size in (2000, 10000, 70000):
        reps = [random_repertoire(size, rng) for _ in range(6)]
        swing, stance = gait.primitive_queries(genomes)
        queries = np.concatenate([swing, stance], axis=1)  # (n, 12, 3), legs 0..5 twice
        dist = np.concatenate([reps[leg % 6].tree.query(queries[:, leg])[0] for leg in range(12)])
        task = HexapodWalkTask(repertoires=reps)  # in memory: Repertoire objects
        ev = task.evaluate(genomes)
        task.close()
        shift = np.hypot(*(ev.descriptors - ideal.descriptors).T)
        dyaw = np.abs(np.angle(np.exp(1j * (ev.extras["yaw"] - ideal.extras["yaw"]))))
        print(f"{size:14d}  {np.median(dist):18.4f}  {np.median(shift):14.4f}  {shift.max():11.4f}  "
              f"{np.median(dyaw):17.4f}")


if __name__ == "__main__":
    main()
