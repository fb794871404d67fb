"""Does self-collision between legs matter once the yaw is bounded to +-pi/8?

Evaluates random layer-2 and random baseline genomes with and without self-collision and prints
how far the final points move and how many controllers change by more than 1 cm.
Usage: python self_collision.py [n_controllers]
"""

import sys

import numpy as np

from qdframe_hexapod.tasks import HexapodSingleLayerTask, HexapodWalkTask


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    rng = np.random.default_rng(11)
    print("task                  median_shift_m  max_shift_m  share>1cm  validity_changed")
    for name, cls, genomes in [("hexapod_walk", HexapodWalkTask, rng.random((n, 12))),
                               ("hexapod_single_layer", HexapodSingleLayerTask,
                                rng.uniform(-1, 1, (n, 18)))]:
        off = cls(self_collision=False).evaluate(genomes)
        on = cls(self_collision=True).evaluate(genomes)
        both = off.valid & on.valid
        shift = np.hypot(*(on.descriptors[both] - off.descriptors[both]).T)
        print(f"{name:20s}  {np.median(shift):14.4f}  {shift.max():11.4f}  {np.mean(shift > 0.01):9.1%}  "
              f"{np.sum(off.valid != on.valid):16d}")


if __name__ == "__main__":
    main()
