"""qdframe.runs.metrics.reach_fill: the filled share of the region a grid run reached."""

import numpy as np

from qdframe.runs.metrics import reach_fill


def disc(shape, radius):
    """Flat indices of the cells within radius of the grid's centre."""
    coords = np.indices(shape).reshape(len(shape), -1).T
    return np.flatnonzero(np.linalg.norm(coords - (np.asarray(shape) - 1) / 2, axis=1) <= radius)


def test_a_full_convex_region_reads_one_whatever_the_grid_around_it():
    for shape in ((40, 40), (100, 60), (15, 15, 15)):
        assert reach_fill(disc(shape, 6), shape) == 1.0


def test_thinning_the_inside_lowers_it_in_proportion():
    shape = (100, 100)
    full = disc(shape, 30)
    rng = np.random.default_rng(0)
    ring = full[np.linalg.norm(np.stack(np.unravel_index(full, shape), 1) - 49.5, axis=1) > 29]
    kept = np.union1d(ring, rng.choice(full, len(full) // 2, replace=False))  # same hull
    assert abs(reach_fill(kept, shape) - len(kept) / len(full)) < 1e-12
    assert 0.5 < reach_fill(kept, shape) < 0.6


def test_undefined_without_a_hull_or_beyond_three_dimensions():
    assert np.isnan(reach_fill([0], (10, 10)))
    assert np.isnan(reach_fill([0, 1, 2], (10, 10)))  # one row: no area
    assert np.isnan(reach_fill([0, 5, 9], (10,)))
    assert np.isnan(reach_fill(np.arange(50), (3, 3, 3, 3)))
