"""TerrainRegion.obstacles box by box from the documented draws, written out with scalars.

A region's boxes are a reproducible function of its seed (arena files name the seed, and the plans'
results depend on the exact boxes): from numpy's default_rng(seed), in this order, n uniform draws
for fill (a cell keeps its box when its draw < fill), n x 2 side lengths uniform in size, n heights
uniform in height, n x 2 jitters u uniform in [-1, 1]; the cells are the whole pitches of the
region, centred in it, x fastest; a box's centre is its cell's centre + u * (spacing - side) / 2.
"""

import math

import numpy as np
import pytest

from qdframe_planning.maps.arena import TerrainRegion


def expected(box, spacing, size, height, fill, seed):
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = box
    nx, ny = round((x1 - x0) / spacing), round((y1 - y0) / spacing)  # whole pitches (the boxes are chosen so)
    n = nx * ny
    draws = rng.random(n)
    sides = rng.uniform(size[0], size[1], size=(n, 2))
    heights = rng.uniform(height[0], height[1], size=n)
    u = rng.uniform(-1.0, 1.0, size=(n, 2))
    centres, halves = [], []
    for k in range(n):
        row, col = divmod(k, nx)
        cx = x0 + (x1 - x0 - nx * spacing) / 2 + (col + 0.5) * spacing
        cy = y0 + (y1 - y0 - ny * spacing) / 2 + (row + 0.5) * spacing
        if draws[k] < fill:
            wx, wy = sides[k]
            centres.append((cx + u[k, 0] * (spacing - wx) / 2, cy + u[k, 1] * (spacing - wy) / 2, heights[k] / 2))
            halves.append((wx / 2, wy / 2, heights[k] / 2))
    return np.array(centres).reshape(-1, 3), np.array(halves).reshape(-1, 3)


@pytest.mark.parametrize("region", [
    dict(box=(0.0, 0.0, 0.3, 0.2), spacing=0.1, size=(0.03, 0.07), height=(0.01, 0.05), fill=1.0, seed=3),
    dict(box=(1.0, -0.5, 1.5, 0.25), spacing=0.25, size=(0.05, 0.2), height=(0.02, 0.03), fill=0.6, seed=11),
])
def test_each_box_is_its_cells_centre_plus_its_jitter(region):
    centres, half = TerrainRegion(**region).obstacles()
    want_c, want_h = expected(**region)
    np.testing.assert_allclose(centres, want_c, rtol=0, atol=1e-12)
    np.testing.assert_allclose(half, want_h, rtol=0, atol=1e-12)


def test_the_first_box_by_hand():
    # one cell of 0.1 m at (0.05, 0.05); the draws of default_rng(5), one after the other
    rng = np.random.default_rng(5)
    rng.random()
    wx, wy = rng.uniform(0.04, 0.06), rng.uniform(0.04, 0.06)
    h = rng.uniform(0.01, 0.02)
    ux, uy = rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)
    centres, half = TerrainRegion((0.0, 0.0, 0.1, 0.1), spacing=0.1, size=(0.04, 0.06), height=(0.01, 0.02),
                                  seed=5).obstacles()
    assert centres.shape == (1, 3)
    assert centres[0, 0] == pytest.approx(0.05 + ux * (0.1 - wx) / 2, abs=1e-15)
    assert centres[0, 1] == pytest.approx(0.05 + uy * (0.1 - wy) / 2, abs=1e-15)
    assert half[0].tolist() == pytest.approx([wx / 2, wy / 2, h / 2], abs=1e-15)
    assert not math.isclose(ux, 0.0) and not math.isclose(uy, 0.0)  # the sign of the jitter shows
