"""The primitives' maps read any input as float64: float32 descriptors and genotypes (an archive
saved so) give the float64 results of their values (the formulas in Python floats, written here)."""

import numpy as np

from qdframe_hexapod.primitives import descriptors, genotypes_from_descriptors

D32 = np.array([[0.1, 0.7, 0.3], [0.33, 0.41, 0.9]], dtype=np.float32)


def test_float32_descriptors_invert_as_their_float64_values():
    got = genotypes_from_descriptors(D32)
    expected = [[pe - ps, 1.0 - 2 * h, 1.0 - 2 * ps] for ps, pe, h in D32.astype(float).tolist()]
    assert got.dtype == np.float64 and got.tolist() == expected


def test_float32_genotypes_map_as_their_float64_values():
    g32 = np.array([[0.3, -0.2, 0.5], [-0.1, 0.9, -0.7]], dtype=np.float32)
    got = descriptors(g32)
    expected = [[(1.0 - phi) / 2, (1.0 - phi) / 2 + a1, (1.0 - a2) / 2] for a1, a2, phi in g32.astype(float).tolist()]
    assert got.dtype == np.float64 and got.tolist() == expected
