"""The swing-height parameter must not move where a controller goes (thesis 3.4) - true for the
swing-only coupling (the default), not for the thesis's coupling (measured in physics)."""

import numpy as np

from qdframe_hexapod.tasks import HexapodWalkTask


def final_points(genomes, x, coupling):
    task = HexapodWalkTask(timestep=1 / 120, swing_height=x, coupling=coupling)
    try:
        return task.evaluate(genomes).descriptors
    finally:
        task.close()


def test_swing_only_keeps_the_final_point_and_the_thesis_coupling_does_not():
    genomes = np.random.default_rng(3).random((8, 12))
    genomes[:4, :6], genomes[:4, 6:] = 0.2, 0.8  # some real walks among the random ones
    ref = final_points(genomes, 0.0, "swing_only")
    swing_only = np.linalg.norm(final_points(genomes, 0.4, "swing_only") - ref, axis=1)
    thesis = np.linalg.norm(final_points(genomes, 0.4, "thesis") - ref, axis=1)
    assert swing_only.mean() < 0.02  # m: under a grid cell (2.5 x 1.6 cm) on average
    assert thesis.mean() > 3 * swing_only.mean()
