"""The guide's distance is the minimum over the 3 x 3 cells around a point (guide.py's
docstring), checked against that definition by brute force on an open 3 x 8 grid whose goal is
at the right end, where a wider window (a fourth column towards the goal) would read less."""

from __future__ import annotations

import math

import numpy as np
import pytest

from qdframe_planning.maps.grid import OccupancyGrid
from qdframe_planning.search.guide import AStarGuide


def octile(a, b):
    """Cost-to-go on an open 8-connected grid of 1 m cells: sqrt 2 per diagonal step, 1 per straight."""
    dr, dc = abs(a[0] - b[0]), abs(a[1] - b[1])
    return math.sqrt(2) * min(dr, dc) + (max(dr, dc) - min(dr, dc))


def test_distance_is_the_nearest_of_the_nine_cells_towards_a_goal_on_the_right():
    rows, cols = 3, 8
    grid = OccupancyGrid(np.zeros((rows, cols), dtype=bool), (0.0, 0.0, float(cols), float(rows)))
    centres = grid.centres()
    goal_cell = (1, cols - 1)
    goal = centres[goal_cell]
    guide = AStarGuide(grid, goal)
    rng = np.random.default_rng(7)
    points = np.column_stack([rng.uniform(0, cols, 300), rng.uniform(0, rows, 300)])
    for xy in points:
        r, c = grid.cell_of(xy)
        if (r, c) == goal_cell:
            continue
        expected = min(math.hypot(*(xy - centres[r + dr, c + dc])) + octile((r + dr, c + dc), goal_cell)
                       for dr in (-1, 0, 1) for dc in (-1, 0, 1) if 0 <= r + dr < rows and 0 <= c + dc < cols)
        assert guide.distance(xy) == pytest.approx(expected, rel=1e-12), xy


def test_a_goal_given_as_one_row_is_a_point():
    grid = OccupancyGrid(np.zeros((3, 8), dtype=bool), (0.0, 0.0, 8.0, 3.0))
    guide = AStarGuide(grid, [[7.5, 1.5]])
    assert guide.goal.shape == (2,) and guide.goal.tolist() == [7.5, 1.5]
    assert guide.distance((7.5, 1.5)) == 0.0
