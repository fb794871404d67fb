"""The layer-1 study's centre share and slice spread, against counts and formulas worked by hand."""

import numpy as np

from qdframe_hexapod.study.layer1 import centre_share, slice_spread


def lattice(cells: int) -> np.ndarray:
    """The cells^3 cell centres of [0, 1]^3, (cells^3, 3)."""
    c = (np.arange(cells) + 0.5) / cells
    return np.stack(np.meshgrid(c, c, c, indexing="ij"), axis=-1).reshape(-1, 3)


def test_centre_share_counts_the_central_cube():
    # of a 20^3 lattice's centres 0.025..0.975, 10 a side lie within 0.25 of 0.5: (10/20)^3
    assert centre_share(lattice(20)) == 1 / 8
    # points crowded round the centre are all in it, points on the faces none
    assert centre_share(np.full((5, 3), 0.5)) == 1.0
    assert centre_share(np.array([[0.0, 0.5, 0.5], [0.5, 1.0, 0.5]])) == 0.0


def test_slice_spread_even_uniform_and_crowded():
    # a 20^3 lattice: the slice [0.45, 0.55) holds the start centres 0.475 and 0.525, 2 x 400
    # points, 8 in each of the 10 x 10 (end, height) cells: no spread
    even = slice_spread(lattice(20))
    assert even["size"] == 800 and even["cv"] == 0.0
    # uniform random points: cell counts are multinomial, CV about 1/sqrt(mean count)
    points = np.random.default_rng(0).uniform(size=(200_000, 3))
    uniform = slice_spread(points)
    expected = (uniform["size"] / 100) ** -0.5
    assert abs(uniform["cv"] - expected) < 0.2 * expected
    # all of the slice in one cell: counts (n, 0, ..., 0) have CV sqrt(99)
    crowded = slice_spread(np.tile([0.5, 0.05, 0.05], (50, 1)))
    assert np.isclose(crowded["cv"], np.sqrt(99))
