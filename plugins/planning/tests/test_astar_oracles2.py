"""Which of several optimal paths A* returns: the one its order gives, pinned (values written here).

The planned path of an MPC episode (mpc.run_mpc) is astar's, recorded with the episode, so a run
reproduces it cell for cell only if A* breaks ties the same way: the heap's order (f = g + the
Euclidean distance to the goal, then g, then the cell) and the first parent found kept (a later
path of equal cost does not replace it). On open ground that makes the path hug the straight line
to the goal. The paths below are those of that rule; their lengths are checked against the
optimal length by hand (k diagonals and m straight moves).
"""

import math

import numpy as np

from qdframe_planning.search.astar import astar


def test_on_open_ground_the_path_hugs_the_straight_line():
    path = astar(np.zeros((7, 7), dtype=bool), (0, 0), (6, 3))
    assert path.cells.tolist() == [[0, 0], [1, 1], [2, 1], [3, 2], [4, 2], [5, 2], [6, 3]]
    assert math.isclose(path.length, 3 * math.sqrt(2) + 3) # 3 diagonals, 3 straight: optimal


def test_around_a_corner_the_tie_goes_the_way_the_order_gives():
    blocked = np.zeros((6, 6), dtype=bool)
    blocked[2, 2] = blocked[2, 3] = blocked[3, 2] = True
    path = astar(blocked, (0, 0), (5, 5))
    assert path.cells.tolist() == [[0, 0], [1, 1], [1, 2], [1, 3], [1, 4], [2, 4], [3, 4], [4, 4], [5, 5]]
    assert math.isclose(path.length, 2 * math.sqrt(2) + 6)  # 2 diagonals, 6 straight: optimal


def test_a_short_tie_keeps_the_first_parent_found():
    path = astar(np.zeros((3, 4), dtype=bool), (2, 2), (1, 0))
    assert path.cells.tolist() == [[2, 2], [2, 1], [1, 0]]
    assert math.isclose(path.length, 1 + math.sqrt(2))
