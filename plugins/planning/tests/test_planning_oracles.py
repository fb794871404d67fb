"""The planning plugin against oracles written here: frames composed with cos and sin by hand,
boxes and segments against brute force, occupancy grids against hand-drawn maps, the A* guide
against a Dijkstra over the grid written for the test, M-BOA against scikit-learn's GP, the MPC
loop's stop rules recomputed step by step on a scripted robot, and the plan summaries'
statistics against scipy. No physics: the scripted robots here and the rover (rover_case.py)."""

from __future__ import annotations

import heapq
import json
import math

import numpy as np
import pytest

from qdframe_planning.maps import geometry
from qdframe_planning.maps.grid import OccupancyGrid

SQRT2 = math.sqrt(2.0)


# --------------------------------------------------------------------------------------------
# geometry.py: boxes, points and segments
# --------------------------------------------------------------------------------------------

def test_inflate_grows_every_side_by_the_margin():
    out = geometry.inflate(np.array([[1.0, 2.0, 3.0, 5.0], [-1.0, -2.0, 0.0, 0.5]]), 0.25)
    np.testing.assert_array_equal(out, [[0.75, 1.75, 3.25, 5.25], [-1.25, -2.25, 0.25, 0.75]])
    np.testing.assert_array_equal(geometry.inflate([[0, 0, 1, 1]], 0.0), [[0.0, 0.0, 1.0, 1.0]])


def test_border_boxes_are_the_four_strips_just_outside_the_bounds():
    # left, right, bottom, top strips of thickness 1 m (the default) round [0, 4] x [0, 3]
    np.testing.assert_array_equal(geometry.border_boxes((0, 0, 4, 3)), [
        [-1, -1, 0, 4], [4, -1, 5, 4], [-1, -1, 5, 0], [-1, 3, 5, 4]])
    np.testing.assert_array_equal(geometry.border_boxes((-2, 1, 2, 2.5), thickness=0.5), [
        [-2.5, 0.5, -2, 3.0], [2, 0.5, 2.5, 3.0], [-2.5, 0.5, 2.5, 1], [-2.5, 2.5, 2.5, 3.0]])


def test_points_in_boxes_counts_the_border_as_inside():
    box = np.array([[1.0, 2.0, 3.0, 4.0]])
    on_border = [[1.0, 3.0], [3.0, 3.0], [2.0, 2.0], [2.0, 4.0], [1.0, 2.0], [3.0, 4.0]]
    outside = [[0.999, 3.0], [3.001, 3.0], [2.0, 1.999], [2.0, 4.001]]
    assert geometry.points_in_boxes(np.array(on_border), box)[:, 0].all()
    assert not geometry.points_in_boxes(np.array(outside), box)[:, 0].any()
    rng = np.random.default_rng(0)
    boxes = np.sort(rng.integers(0, 6, (5, 2, 2)), axis=1).transpose(0, 2, 1).reshape(5, 4)  # (x0, y0, x1, y1)
    pts = rng.integers(-1, 7, (200, 2))  # integers: many on the borders
    got = geometry.points_in_boxes(pts, boxes)
    for i, (x, y) in enumerate(pts):
        for j, (x0, y0, x1, y1) in enumerate(boxes):
            assert got[i, j] == (x0 <= x <= x1 and y0 <= y <= y1)
    assert got.shape == (200, 5)
    assert geometry.points_in_boxes(np.zeros((3, 4, 2)), boxes).shape == (3, 4, 5)


def test_point_box_distance_is_the_distance_to_the_clipped_point():
    rng = np.random.default_rng(1)
    lo = rng.uniform(-2, 2, (6, 2))
    boxes = np.hstack([lo, lo + rng.uniform(0.1, 2, (6, 2))])
    pts = rng.uniform(-5, 5, (300, 2))
    got = geometry.point_box_distance(pts, boxes)
    for j, b in enumerate(boxes):
        nearest = np.clip(pts, b[:2], b[2:])  # the box's point nearest each point
        np.testing.assert_allclose(got[:, j], np.hypot(*(pts - nearest).T), atol=1e-12)
    # by hand: right of the box, above it, and a corner
    box = np.array([[0.0, 0.0, 2.0, 1.0]])
    np.testing.assert_allclose(geometry.point_box_distance(np.array([[3.0, 0.5], [1.0, 4.0], [5.0, 5.0],
                                                                     [1.0, 0.5]]), box)[:, 0], [1.0, 3.0, 5.0, 0.0])


def test_boxes_overlap_is_a_positive_intersection_area():
    rng = np.random.default_rng(2)
    corners = np.sort(rng.integers(0, 5, (40, 2, 2)), axis=1)  # integers: many touching edges
    boxes = corners.transpose(0, 2, 1).reshape(40, 4)
    boxes = boxes[(boxes[:, 2] > boxes[:, 0]) & (boxes[:, 3] > boxes[:, 1])]
    a, b = boxes[:15], boxes[15:]
    got = geometry.boxes_overlap(a, b)
    for i, p in enumerate(a):
        for j, q in enumerate(b):
            w = min(p[2], q[2]) - max(p[0], q[0])
            h = min(p[3], q[3]) - max(p[1], q[1])
            assert got[i, j] == (w > 0 and h > 0), (p, q)
    unit = np.array([[0, 0, 1, 1]])
    touching = np.array([[1, 0, 2, 1], [-1, 0, 0, 1], [0, 1, 1, 2], [0, -1, 1, 0], [1, 1, 2, 2]])
    assert not geometry.boxes_overlap(unit, touching).any()
    assert geometry.boxes_overlap(unit, np.array([[0.5, 0.5, 3, 3], [-1, -1, 2, 2], [0.9, -1, 1.1, 0.1]])).all()


def first_touch(p0, p1, box, n=20001):
    """The smallest sampled t in [0, 1] where p0 + t (p1 - p0) is in the box (border included), or inf."""
    t = np.linspace(0.0, 1.0, n)
    pts = p0 + t[:, None] * (p1 - p0)
    inside = (pts[:, 0] >= box[0]) & (pts[:, 0] <= box[2]) & (pts[:, 1] >= box[1]) & (pts[:, 1] <= box[3])
    return t[np.argmax(inside)] if inside.any() else np.inf


def test_segment_box_entry_is_the_first_touch_along_the_segment():
    rng = np.random.default_rng(3)
    boxes = np.array([[1.0, 1.0, 2.0, 2.0], [-1.5, 0.5, -0.5, 3.0], [0.2, -2.0, 0.6, -0.4]])
    p0 = rng.uniform(-3, 3, (60, 2))
    p1 = rng.uniform(-3, 3, (60, 2))
    got = geometry.segment_box_entry(p0, p1, boxes)
    assert got.shape == (60, 3)
    for i in range(60):
        for j in range(3):
            expected = first_touch(p0[i], p1[i], boxes[j])
            if np.isinf(expected):  # a graze between samples is allowed to count
                assert np.isinf(got[i, j]) or 0 <= got[i, j] <= 1
            else:
                assert got[i, j] == pytest.approx(expected, abs=1e-4), (p0[i], p1[i], boxes[j])


def test_segment_box_entry_by_hand():
    box = np.array([[1.0, -1.0, 2.0, 1.0]])
    cases = [  # (p0, p1, t)
        ((0, 0), (4, 0), 0.25), ((0, 0), (1, 0), 1.0),  # reaching the wall exactly at the end: touching
        ((0, 0), (1.5, 0), 2 / 3), ((0, 0), (0.9, 0), np.inf), ((3, 0), (0, 0), 1 / 3),
        ((1.5, 0), (5, 0), 0.0),  # starting inside
        ((0, 2), (4, 2), np.inf), ((0, 1), (4, 1), 0.25),  # along the top edge: touching
        ((1.5, -3), (1.5, 3), 1 / 3), ((1.5, 3), (1.5, 2), np.inf),  # vertical (no x motion)
        ((0.5, -3), (0.5, 3), np.inf), ((2.5, -3), (2.5, 3), np.inf),  # vertical, beside the box
        ((-3, 0.5), (-1, 0.5), np.inf), ((0.0, 0.0), (0.0, 0.0), np.inf), ((1.2, 0.2), (1.2, 0.2), 0.0),
        ((0, 3.5), (3.5, 0), np.inf), ((0, 2), (2, 0), 0.5),  # through the corner (1, 1) exactly
        ((0, -1), (4, -1), 0.25), ((2, -3), (2, 3), 1 / 3), ((1, 3), (1, -3), 1 / 3),  # along the other edges
    ]
    for p0, p1, t in cases:
        got = geometry.segment_box_entry(np.array([p0], float), np.array([p1], float), box)[0, 0]
        assert got == pytest.approx(t, abs=1e-12), (p0, p1)
    # integer inputs, several segments against several boxes at once
    got = geometry.segment_box_entry([[0, 0], [0, 5]], [[4, 0], [4, 5]], np.array([[1, -1, 2, 1], [2, 4, 3, 6.0]]))
    np.testing.assert_allclose(got, [[0.25, np.inf], [np.inf, 0.5]])


def test_segment_box_entry_divides_by_no_zero():
    # axis-aligned and zero-length segments, with every floating-point warning an error
    box = np.array([[1.0, -1.0, 2.0, 1.0], [0.0, 0.0, 0.5, 0.5]])
    with np.errstate(all="raise"):
        got = geometry.segment_box_entry(np.array([[0.0, 0.0], [1.5, -3.0], [0.2, 0.2], [3.0, 3.0]]),
                                         np.array([[4.0, 0.0], [1.5, 3.0], [0.2, 0.2], [3.0, 3.0]]), box)
    np.testing.assert_array_equal(got, [[0.25, 0.0], [1 / 3, np.inf], [np.inf, 0.0], [np.inf, np.inf]])


# --------------------------------------------------------------------------------------------
# grid.py: occupancy against hand-drawn maps
# --------------------------------------------------------------------------------------------

def rows_to_blocked(*text):
    """Hand-drawn rows, the first on top (highest y), '#' blocked: the (rows, cols) array, row 0 lowest y."""
    return np.array([[ch == "#" for ch in row] for row in text[::-1]])


def test_occupancy_of_one_wall_cell_and_the_robot_radius():
    # 1 m cells over [0, 4] x [0, 3]; the wall is exactly the cell x 1-2, y 1-2 (row 1, col 1)
    wall = np.array([[1.0, 1.0, 2.0, 2.0]])
    grid = OccupancyGrid.from_walls(wall, (0, 0, 4, 3), cells=(4, 3), robot_radius=0.0)
    assert grid.shape == (3, 4) and grid.bounds == (0.0, 0.0, 4.0, 3.0)
    assert (grid.blocked == rows_to_blocked("....", ".#..", "....")).all()
    # the four side neighbours' centres are 0.5 m from the wall, the diagonal ones 0.71 m
    for radius, drawn in ((0.5, ("....", ".#..", "....")), (0.51, (".#..", "###.", ".#..")),
                          (0.70, (".#..", "###.", ".#..")), (0.71, ("###.", "###.", "###.")),
                          (1.5, ("###.", "###.", "###.")), (1.51, ("###.", "####", "###.")),
                          (1.59, ("####", "####", "####"))):
        got = OccupancyGrid.from_walls(wall, (0, 0, 4, 3), (4, 3), radius).blocked
        assert (got == rows_to_blocked(*drawn)).all(), radius
    # the default robot radius is 0.2 m: on 0.2 m cells, a wall from x = 0.65 overlaps cells 3 and 4
    # and is 0.15 m from the centre of cell 2 (x = 0.5), 0.35 m from cell 1's
    near = np.array([[0.65, 0.0, 1.0, 0.2]])
    assert (OccupancyGrid.from_walls(near, (0, 0, 1, 0.2), (5, 1)).blocked == rows_to_blocked("..###")).all()
    assert (OccupancyGrid.from_walls(near, (0, 0, 1, 0.2), (5, 1), 0.1).blocked == rows_to_blocked("...##")).all()
    assert not OccupancyGrid.from_walls(np.zeros((0, 4)), (0, 0, 4, 3), (4, 3), 1.0).blocked.any()
    # the default is 10 x 10 cells
    assert OccupancyGrid.from_walls(wall, (0, 0, 4, 3)).shape == (10, 10)


def test_occupancy_overlap_rule_on_unequal_cells():
    # cells 0.5 m wide and 1 m high over [0, 2] x [0, 3]; a thin wall x 0.9-1.1, y 0.2-1.0
    grid = OccupancyGrid.from_walls(np.array([[0.9, 0.2, 1.1, 1.0]]), (0, 0, 2, 3), (4, 3), 0.0)
    assert grid.cell_size == (0.5, 1.0)
    assert (grid.blocked == rows_to_blocked("....", "....", ".##.")).all()  # it ends on the row edge y = 1
    # a wall ending on an edge up to rounding (0.7 * 3 on 0.3 m cells) does not block the next cell,
    # nor one starting on an edge up to rounding; a wall 1e-6 of a cell past the edge does
    for lo, hi, cols in ((0.3, 0.7 * 3, [1, 2, 3, 4, 5, 6]), (0.1 * 3, 0.6, [1]), (0.3, 0.6 + 3e-7, [1, 2]),
                         (0.3 - 3e-7, 0.6, [0, 1])):
        g = OccupancyGrid.from_walls(np.array([[lo, 0.9, hi, 1.2]]), (0, 0, 3.0, 3.0), (10, 10), 0.0)
        assert np.argwhere(g.blocked).tolist() == [[3, c] for c in cols], (lo, hi)
    # the same for y: a wall y 0.3-2.1 on 0.3 m rows blocks rows 1-6, x 0.9-1.2 column 3
    g = OccupancyGrid.from_walls(np.array([[0.9, 0.1 * 3, 1.2, 0.7 * 3]]), (0, 0, 3.0, 3.0), (10, 10), 0.0)
    assert np.argwhere(g.blocked).tolist() == [[r, 3] for r in range(1, 7)]


def test_the_overlap_tolerance_is_1e9_of_the_larger_cell_side():
    # cells 10 m wide and 1 m high (then 1 m wide and 10 m high): the tolerance is 1e-8 m either
    # way; the wall fills cell (1, 1) and runs e m past one of its sides
    for bounds, (cx, cy) in (((5.0, 2.0, 45.0, 6.0), (10.0, 1.0)), ((2.0, 5.0, 6.0, 45.0), (1.0, 10.0))):
        x0, y0 = bounds[0] + cx, bounds[1] + cy  # the corner of cell (1, 1)
        for e, extra in ((5e-9, False), (1.5e-8, True)):
            for side, neighbour in ((0, (1, 0)), (1, (0, 1)), (2, (1, 2)), (3, (2, 1))):
                wall = np.array([x0, y0, x0 + cx, y0 + cy])
                wall[side] += e if side >= 2 else -e
                g = OccupancyGrid.from_walls(wall[None], bounds, (4, 4), 0.0)
                expected = [[1, 1]] + ([list(neighbour)] if extra else [])
                assert np.argwhere(g.blocked).tolist() == sorted(expected), (bounds, e, side)


def test_occupancy_refuses_empty_grids():
    for cells in ((0, 3), (3, 0), (-1, 2)):
        with pytest.raises(ValueError) as err:
            OccupancyGrid.from_walls(np.zeros((0, 4)), (0, 0, 1, 1), cells)
        assert str(err.value) == f"cells must be positive, got {cells}"
    assert OccupancyGrid.from_walls(np.zeros((0, 4)), (0, 0, 1, 1), (1, 1)).shape == (1, 1)


def test_cell_of_centres_and_cell_size_by_hand():
    grid = OccupancyGrid(np.zeros((3, 4), bool), (-1.0, 2.0, 1.0, 5.0))  # cells 0.5 wide, 1 high
    assert grid.cell_size == (0.5, 1.0)
    assert grid.cell_of((-1.0, 2.0)) == (0, 0) and grid.cell_of((-0.5, 3.0)) == (1, 1)  # edges go up
    assert grid.cell_of((0.99, 4.99)) == (2, 3) and grid.cell_of((1.0, 5.0)) == (2, 3)  # clipped
    assert grid.cell_of((-7.0, 9.0)) == (2, 0) and grid.cell_of((8.0, -3.0)) == (0, 3)
    assert grid.cell_of((0.26, 2.1)) == (0, 2)
    c = grid.centres()
    assert c.shape == (3, 4, 2)
    np.testing.assert_allclose(c[0, 0], [-0.75, 2.5])
    np.testing.assert_allclose(c[2, 3], [0.75, 4.5])
    np.testing.assert_allclose(c[1, 2], [0.25, 3.5])


def test_nearest_free_measures_metres_not_cells():
    # cells 1 m wide and 3 m high: from (1, 1), the free cell two columns away (2 m) is nearer
    # than the free cell one row up (3 m)
    grid = OccupancyGrid(rows_to_blocked("#####", "#####", "#####"), (0.0, 0.0, 5.0, 9.0))
    assert grid.nearest_free((1, 1)) is None
    blocked = rows_to_blocked("#.###", "####.", "#####")  # free: (2, 1) and (1, 4)
    grid = OccupancyGrid(blocked, (0.0, 0.0, 5.0, 9.0))
    assert grid.nearest_free((1, 2)) == (1, 4)  # 2 m across against sqrt(1 + 9) m up and left
    grid = OccupancyGrid(blocked, (0.0, 0.0, 5.0, 0.6))  # now cells 1 m wide, 0.2 m high
    assert grid.nearest_free((1, 2)) == (2, 1)  # sqrt(1 + 0.04) m against 2 m
    assert grid.nearest_free((2, 1)) == (2, 1)  # a free cell is its own
    r, c = grid.nearest_free((0, 0))
    assert isinstance(r, int) and isinstance(c, int)


# --------------------------------------------------------------------------------------------
# guide.py: the A* guide against a Dijkstra over the grid written here
# --------------------------------------------------------------------------------------------

NEIGHBOURS = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]


def step_allowed(blocked, r, c, dr, dc):
    """A move from (r, c) (itself free or not) to a free cell in the grid, diagonals not cutting a corner."""
    rows, cols = blocked.shape
    nr, nc = r + dr, c + dc
    if not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr, nc]:
        return False
    return not (dr and dc and (blocked[r + dr, c] or blocked[r, c + dc]))


def dijkstra_to(blocked, goal, cell_size):
    """(rows, cols) shortest 8-connected path length (m) from every cell to goal, inf when none."""
    cx, cy = cell_size
    rows, cols = blocked.shape
    dist = np.full((rows, cols), np.inf)
    if blocked[goal]:
        return dist
    dist[goal] = 0.0
    heap = [(0.0, goal)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        for dr, dc in NEIGHBOURS:
            # the moves are symmetric: arriving at (r, c) from (r + dr, c + dc) is allowed when leaving
            # (r, c) towards it is, both cells being free here
            if not step_allowed(blocked, r, c, dr, dc):
                continue
            nd = d + math.hypot(dr * cy, dc * cx)
            if nd < dist[r + dr, c + dc]:
                dist[r + dr, c + dc] = nd
                heapq.heappush(heap, (nd, (r + dr, c + dc)))
    return dist


# 9 columns x 7 rows, row 0 on top; the room on the right (cols 6-8, rows 4-6) is closed
GUIDE_MAP = ("...#.....",
             ".#.#.....",
             ".#...#...",
             ".####.###",
             "......#..",
             "..#...#..",
             "..#...#..")


def guide_grid(cell=(0.5, 0.8)):
    blocked = rows_to_blocked(*GUIDE_MAP)
    rows, cols = blocked.shape
    return OccupancyGrid(blocked, (-1.0, 0.5, -1.0 + cols * cell[0], 0.5 + rows * cell[1]))


@pytest.mark.parametrize("goal_cell", [(6, 8), (0, 0), (4, 0), (2, 4)])
def test_guide_cost_and_waypoints_are_the_brute_force_optimal_next_step(goal_cell):
    from qdframe_planning.search.guide import AStarGuide

    grid = guide_grid()
    centres = grid.centres()
    goal = centres[goal_cell] + np.array([0.1, -0.2])  # a goal point off the cell centre
    guide = AStarGuide(grid, goal)
    assert guide.goal_cell == goal_cell
    dist = dijkstra_to(grid.blocked, goal_cell, grid.cell_size)
    np.testing.assert_allclose(guide.cost, dist, rtol=1e-12)
    assert np.isinf(dist).sum() >= grid.blocked.sum() + 1  # the closed room or the rest is unreachable
    cx, cy = grid.cell_size
    rows, cols = grid.shape
    assert guide.waypoints.shape == (rows, cols, 2)
    for r in range(rows):
        for c in range(cols):
            through = {(r + dr, c + dc): math.hypot(dr * cy, dc * cx) + dist[r + dr, c + dc]
                       for dr, dc in NEIGHBOURS if step_allowed(grid.blocked, r, c, dr, dc)}
            best = min(through.values(), default=np.inf)
            got = guide.waypoints[r, c]
            if (r, c) == goal_cell or not np.isfinite(best):
                np.testing.assert_array_equal(got, goal)
                continue
            optimal = [n for n, v in through.items() if v <= best + 1e-9]
            allowed = [goal if n == goal_cell else centres[n] for n in optimal]
            assert any(np.array_equal(got, a) for a in allowed), ((r, c), got, optimal)
            xy = centres[r, c] + np.array([0.2 * cx, -0.3 * cy])
            np.testing.assert_array_equal(guide.waypoint(xy), got)
    # a point in the goal cell, or one move from it, is guided to the goal point itself
    np.testing.assert_array_equal(guide.waypoint(centres[goal_cell]), goal)


def test_guide_distance_is_the_nearest_of_the_nine_cells_around():
    from qdframe_planning.search.guide import AStarGuide

    grid = guide_grid()
    centres = grid.centres()
    rows, cols = grid.shape
    goal = centres[6, 0] + np.array([0.05, 0.1])
    guide = AStarGuide(grid, goal)
    dist = dijkstra_to(grid.blocked, (6, 0), grid.cell_size)
    rng = np.random.default_rng(4)
    x0, y0, x1, y1 = grid.bounds
    points = np.column_stack([rng.uniform(x0 - 0.3, x1 + 0.3, 400), rng.uniform(y0 - 0.3, y1 + 0.3, 400)])
    points = np.vstack([points, centres.reshape(-1, 2), [[x0, y0], [x1, y1], [x0, y1], [x1, y0]]])
    for xy in points:
        r, c = grid.cell_of(xy)
        if (r, c) == (6, 0):
            expected = math.hypot(*(xy - goal))
        else:
            expected = min(math.hypot(*(xy - centres[r + dr, c + dc])) + dist[r + dr, c + dc]
                           for dr in (-1, 0, 1) for dc in (-1, 0, 1)
                           if 0 <= r + dr < rows and 0 <= c + dc < cols)
        assert guide.distance(xy) == pytest.approx(expected, rel=1e-12), xy
    assert guide.distance(goal) == 0.0
    inside_room = centres[1, 7]
    assert guide.distance(inside_room) == np.inf and not guide.reachable(inside_room)


def test_guide_reachable_from_the_nearest_free_cell():
    from qdframe_planning.search.guide import AStarGuide

    grid = guide_grid()
    centres = grid.centres()
    guide = AStarGuide(grid, centres[6, 0])
    dist = dijkstra_to(grid.blocked, (6, 0), grid.cell_size)
    for r in range(grid.shape[0]):
        for c in range(grid.shape[1]):
            near = grid.nearest_free((r, c))
            assert guide.reachable(centres[r, c]) == bool(np.isfinite(dist[near])), (r, c)
    everything = OccupancyGrid(np.ones((2, 2), bool), (0, 0, 1, 1))
    g = AStarGuide(everything, (0.5, 0.5))
    assert not g.reachable((0.2, 0.2)) and np.isinf(g.cost).all()


# --------------------------------------------------------------------------------------------
# mboa.py and rte.py: M-BOA's GP against scikit-learn, ITE's loop and RTE's correction
# --------------------------------------------------------------------------------------------

def sklearn_posterior(actions, tried, achieved, length_scale, signal_std, noise):
    """(mean (n, 3), latent std (n, 3)) of scikit-learn GPs on the residuals achieved - predicted,
    inputs the descriptors over the larger of their x and y extents (yaw residuals wrapped)."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

    actions = np.asarray(actions, float)
    span = max(np.ptp(actions[:, 0]), np.ptp(actions[:, 1]))
    x = actions[:, :2] / span
    mean, std = actions.copy(), np.tile(np.asarray(signal_std, float), (len(actions), 1))
    if not len(tried):
        return mean, std
    resid = np.asarray(achieved, float) - actions[tried]
    resid[:, 2] = (resid[:, 2] + math.pi) % (2 * math.pi) - math.pi
    for k in range(3):
        s2 = signal_std[k] ** 2
        kernel = (ConstantKernel(s2, "fixed") * Matern(length_scale, "fixed", nu=2.5)
                  + WhiteKernel(noise * s2, "fixed"))
        m, sd = GaussianProcessRegressor(kernel, alpha=0.0, optimizer=None).fit(x[tried], resid[:, k]).predict(x, return_std=True)
        mean[:, k] += m
        std[:, k] = np.sqrt(np.maximum(sd ** 2 - noise * s2, 0.0))
    mean[:, 2] = (mean[:, 2] + math.pi) % (2 * math.pi) - math.pi
    return mean, std


def small_repertoire(n=40, seed=5):
    """Actions spanning more in y (2.4 m) than in x (1 m), yaws near +-pi to wrap."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-0.5, 0.5, n), rng.uniform(-1.2, 1.2, n), rng.uniform(-3.1, 3.1, n)])


def test_mboa_defaults_and_a_y_span_against_scikit_learn():
    from qdframe_planning.adapt.mboa import RepertoireGP

    actions = small_repertoire()
    gp = RepertoireGP(actions)  # defaults: length scale 0.15, signal std (0.2, 0.2, 0.6) m, m, rad, noise 0.1
    np.testing.assert_array_equal(gp.mean, actions)
    np.testing.assert_array_equal(gp.std, np.tile([0.2, 0.2, 0.6], (len(actions), 1)))
    rng = np.random.default_rng(6)
    tried = [3, 11, 3, 27]
    achieved = actions[tried] + rng.normal(0, [0.1, 0.1, 0.5], (4, 3))
    achieved[:, 2] = (achieved[:, 2] + math.pi) % (2 * math.pi) - math.pi
    for k, (i, a) in enumerate(zip(tried, achieved)):
        gp.observe(i, a)
        mean, std = sklearn_posterior(actions, tried[:k + 1], achieved[:k + 1], 0.15, (0.2, 0.2, 0.6), 0.1)
        np.testing.assert_allclose(gp.mean, mean, atol=1e-9)
        np.testing.assert_allclose(gp.std, std, atol=1e-7)
    assert gp.observed == tried
    np.testing.assert_allclose(gp.residuals[:, :2], achieved[:, :2] - actions[tried, :2])
    assert (gp.mean[:, 2] >= -math.pi).all() and (gp.mean[:, 2] < math.pi).all()
    # the prior is not touched (a copy of the repertoire's predictions)
    np.testing.assert_array_equal(gp.prior, actions)


def test_mboa_on_a_small_repertoire_and_a_single_controller():
    from qdframe_planning.adapt.mboa import RepertoireGP

    # descriptors within 0.5 m: the inputs are scaled by that span, not by 1 m
    rng = np.random.default_rng(12)
    actions = np.column_stack([rng.uniform(0.0, 0.5, 25), rng.uniform(-0.1, 0.2, 25), rng.uniform(-1, 1, 25)])
    gp = RepertoireGP(actions, length_scale=0.3)
    achieved = [[0.1, 0.0, 0.2], [0.45, 0.1, -0.5]]
    gp.observe(3, achieved[0])
    gp.observe(17, np.array([achieved[1]]))  # any shape holding the three numbers
    mean, std = sklearn_posterior(actions, [3, 17], achieved, 0.3, (0.2, 0.2, 0.6), 0.1)
    np.testing.assert_allclose(gp.mean, mean, atol=1e-9)
    np.testing.assert_allclose(gp.std, std, atol=1e-7)
    # one controller (no span at all): its own trial corrects it, by the noise-weighted share
    one = RepertoireGP([[0.3, 0.1, 0.0]], noise=0.25)
    one.observe(0, [0.5, 0.1, 0.4])
    np.testing.assert_allclose(one.mean, [[0.3 + 0.2 / 1.25, 0.1, 0.4 / 1.25]], atol=1e-12)
    np.testing.assert_allclose(one.std, [[0.2 * math.sqrt(1 - 1 / 1.25), 0.2 * math.sqrt(1 - 1 / 1.25),
                                          0.6 * math.sqrt(1 - 1 / 1.25)]], atol=1e-12)
    for bad in ((0.2, 0.2), (0.2, 0.2, 0.6, 0.6)):
        with pytest.raises(ValueError):
            RepertoireGP(actions, signal_std=bad)


@pytest.mark.parametrize("bad", [{"length_scale": 0.0}, {"noise": 0.0}, {"signal_std": (0.2, 0.0, 0.6)},
                                 {"length_scale": -1.0}, {"signal_std": (0.2, 0.2, -0.1)}])
def test_mboa_refuses_non_positive_hyperparameters(bad):
    from qdframe_planning.adapt.mboa import RepertoireGP

    with pytest.raises(ValueError) as err:
        RepertoireGP(small_repertoire(), **bad)
    assert str(err.value) == "length_scale, signal_std and noise must be > 0"


def test_wrap_and_displacement_by_hand():
    from qdframe_planning.adapt.mboa import displacement, wrap

    np.testing.assert_allclose(wrap([math.pi, -math.pi, 1.5 * math.pi, -0.5, 7.0, 2 * math.pi]),
                               [-math.pi, -math.pi, -0.5 * math.pi, -0.5, 7.0 - 2 * math.pi, 0.0], atol=1e-12)
    # facing +y (yaw pi/2) and moving 1 m up: 1 m forward, turning from 3 rad to -3 rad: +0.28 rad
    d = displacement([1.0, 2.0, math.pi / 2], [1.0, 3.0, math.pi])
    np.testing.assert_allclose(d, [1.0, 0.0, math.pi / 2], atol=1e-12)
    d = displacement([0.0, 0.0, 3.0], [0.0, 0.0, -3.0])
    np.testing.assert_allclose(d, [0.0, 0.0, 2 * math.pi - 6.0], atol=1e-12)
    yaw = 0.7
    c, s = math.cos(yaw), math.sin(yaw)
    d = displacement([2.0, -1.0, yaw], [2.0 + 0.3 * c - 0.4 * s, -1.0 + 0.3 * s + 0.4 * c, yaw - 0.2])
    np.testing.assert_allclose(d, [0.3, 0.4, -0.2], atol=1e-12)


def ite_oracle(actions, truth, direction, kappa, stop, max_trials, hyper):
    """ITE's loop written out with scikit-learn's posterior: [(controller, performance)]."""
    u = np.array([math.cos(direction), math.sin(direction)])
    tried, achieved, done = [], [], []
    while len(done) < max_trials:
        mean, std = sklearn_posterior(actions, tried, achieved, *hyper)
        perf = mean[:, 0] * u[0] + mean[:, 1] * u[1]
        spread = np.sqrt(std[:, 0] ** 2 * u[0] ** 2 + std[:, 1] ** 2 * u[1] ** 2)
        best = perf.max()
        if done and max(p for _, p in done) >= best - (1 - stop) * abs(best):
            break
        i = int(np.argmax(perf + kappa * spread))
        tried.append(i)
        achieved.append(truth[i])
        done.append((i, float(truth[i, 0] * u[0] + truth[i, 1] * u[1])))
    return done


@pytest.mark.parametrize("direction, kappa, stop, max_trials", [
    (0.0, 0.05, 0.9, 20), (math.pi / 2, 1.0, 0.8, 6), (-math.pi / 2, 0.0, 0.95, 3), (math.pi, 0.5, 0.9, 20),
    (math.pi / 4, 2.0, 0.9, 8), (0.3, 5.0, 0.97, 6), (None, None, None, None)])
def test_ite_trials_follow_the_loop_written_out(direction, kappa, stop, max_trials):
    from qdframe_planning.adapt.mboa import RepertoireGP, ite_trials

    rng = np.random.default_rng(7)
    actions = np.column_stack([rng.uniform(-0.2, 1.0, 50), rng.uniform(-0.6, 0.6, 50), rng.uniform(-1, 1, 50)])
    # the damaged robot: 30 % shorter, drifting 0.15 m to the right
    truth = np.column_stack([0.7 * actions[:, 0], 0.7 * actions[:, 1] - 0.15, actions[:, 2]])
    hyper = (0.2, (0.15, 0.15, 0.5), 0.05)
    gp = RepertoireGP(actions, length_scale=hyper[0], signal_std=hyper[1], noise=hyper[2])
    if direction is None:  # the defaults: forward, kappa 0.05, stop at 90 %, at most 20 trials
        got = ite_trials(gp, lambda i: truth[i])
        direction, kappa, stop, max_trials = 0.0, 0.05, 0.9, 20
    else:
        got = ite_trials(gp, lambda i: truth[i], direction, kappa=kappa, stop=stop, max_trials=max_trials)
    expected = ite_oracle(actions, truth, direction, kappa, stop, max_trials, hyper)
    assert [i for i, _ in got] == [i for i, _ in expected]
    assert [p for _, p in got] == pytest.approx([p for _, p in expected], abs=1e-12)
    assert 1 <= len(got) <= max_trials and gp.observed == [i for i, _ in got]


def test_ite_trials_defaults_and_the_rule_for_a_direction_nobody_walks():
    from qdframe_planning.adapt.mboa import RepertoireGP, ite_trials

    # every controller walks forward; asked to walk backwards the best prediction is -0.1 m: the
    # loop stops once a trial reaches -0.1 - 0.1 * 0.1 = -0.11 m
    actions = np.array([[0.1, 0.0, 0.0], [0.5, 0.1, 0.0], [1.0, -0.2, 0.0], [0.3, 0.4, 0.0]])
    calls = []
    trials = ite_trials(RepertoireGP(actions), lambda i: calls.append(i) or actions[i] + [0.005, 0, 0], math.pi)
    assert calls == [0] and trials == [(0, pytest.approx(-0.105))]
    truth = actions * [1.0, 1.0, 1.0] + [0.3, 0.0, 0.0]  # all 0.3 m further forward than predicted
    trials = ite_trials(RepertoireGP(actions), lambda i: truth[i], math.pi, max_trials=4)
    assert trials == ite_oracle(actions, truth, math.pi, 0.05, 0.9, 4, (0.15, (0.2, 0.2, 0.6), 0.1))
    assert len(trials) >= 2  # -0.4 m is not 90 % of the -0.1 m first hoped for
    # defaults: kappa 0.05, stop 0.9, at most 20 trials: a robot doing nothing is tried 20 times
    trials = ite_trials(RepertoireGP(actions), lambda i: np.zeros(3))
    assert len(trials) == 20 and all(p == 0.0 for _, p in trials)
    exactly = ite_trials(RepertoireGP(actions), lambda i: actions[i], 0.0, max_trials=5)
    assert exactly == [(2, 1.0)]  # the best predicted, as predicted: 100 % >= 90 %
    assert ite_trials(RepertoireGP(actions), lambda i: actions[i], max_trials=5) == [(2, 1.0)]  # forward by default
    # stop = 1: the best prediction itself is enough (>=), reached by the first trial
    assert ite_trials(RepertoireGP(actions), lambda i: actions[i], 0.0, stop=1.0, max_trials=5) == [(2, 1.0)]
    assert ite_trials(RepertoireGP(actions), lambda i: actions[i], 0.0, max_trials=0) == []


def test_rte_config_and_its_correction_against_scikit_learn():
    from qdframe_planning.search.mcts import MCTSConfig
    from qdframe_planning.search.rte import RTEConfig, RTEPlanner

    actions = small_repertoire(30, seed=8)
    assert RTEConfig() == RTEConfig(length_scale=0.15, signal_std_xy=0.2, signal_std_yaw=0.6, noise=0.1)
    assert isinstance(RTEConfig(), MCTSConfig) and RTEConfig().iterations == MCTSConfig().iterations
    for config, hyper in ((RTEConfig(iterations=5), (0.15, (0.2, 0.2, 0.6), 0.1)),
                          (RTEConfig(iterations=5, length_scale=0.3, signal_std_xy=0.1, signal_std_yaw=0.9, noise=0.02),
                           (0.3, (0.1, 0.1, 0.9), 0.02))):
        planner = config.build(actions, np.zeros((0, 4)), (0, 0, 5, 5), 0.2)
        assert isinstance(planner, RTEPlanner) and planner.config is config
        np.testing.assert_array_equal(planner.actions, actions)
        # controller 4 from pose (1, 2, yaw 2.5): the robot really went 0.3 m forward and 0.1 m to
        # its right, turning by -0.4 rad, written in the world frame with cos and sin
        yaw = 2.5
        c, s = math.cos(yaw), math.sin(yaw)
        before = np.array([1.0, 2.0, yaw])
        after = np.array([1.0 + 0.3 * c + 0.1 * s, 2.0 + 0.3 * s - 0.1 * c, yaw - 0.4])
        planner.observe(4, before, after)
        planner.observe(9, after, after + [0.0, 0.0, 0.1])  # turned on the spot
        mean, std = sklearn_posterior(actions, [4, 9], [[0.3, -0.1, -0.4], [0.0, 0.0, 0.1]], *hyper)
        np.testing.assert_allclose(planner.actions, mean, atol=1e-9)
        np.testing.assert_allclose(planner.gp.mean, mean, atol=1e-9)
        # the mean does not depend on the signal std (noise is a fraction of it); the std does
        np.testing.assert_allclose(planner.gp.std, std, atol=1e-7)
        # the planner predicts with the corrected actions: controller 4 from `before` lands near `after`
        pose = planner.predict(before, 4)
        np.testing.assert_allclose(pose[:2], before[:2] + [c * mean[4, 0] - s * mean[4, 1],
                                                          s * mean[4, 0] + c * mean[4, 1]], atol=1e-12)


@pytest.mark.parametrize("bad", [{"length_scale": 0}, {"signal_std_xy": 0}, {"signal_std_yaw": -1}, {"noise": 0}])
def test_rte_config_refuses_non_positive_gp_parameters_by_name(bad):
    from qdframe_planning.search.rte import RTEConfig

    with pytest.raises(ValueError) as err:
        RTEConfig(**bad)
    assert str(err.value) == "length_scale, signal_std_xy, signal_std_yaw and noise must be > 0"
    with pytest.raises(ValueError, match="iterations and candidates must be >= 1"):
        RTEConfig(iterations=0)  # and the MCTS checks still apply


# --------------------------------------------------------------------------------------------
# synthetic.py: the kinematic robot's moves written out
# --------------------------------------------------------------------------------------------

def wrapped(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_arc_repertoire_ends_on_arcs_tangent_at_the_start():
    from scipy import stats

    from qdframe_planning.synthetic import arc_repertoire

    a = arc_repertoire(3000, seed=1)
    assert a.shape == (3000, 3)
    assert (np.abs(a[:, 0]) <= 1.25).all() and (np.abs(a[:, 1]) <= 0.8).all()
    assert (np.hypot(a[:, 0], a[:, 1]) >= 0.1).all() and np.hypot(a[:, 0], a[:, 1]).min() < 0.12
    # the end yaw is tangent to the circle through the start tangent to +x: twice the bearing
    for dx, dy, dyaw in a[:50]:
        assert dyaw == pytest.approx(wrapped(2 * math.atan2(dy, dx)), abs=1e-12)
    # uniform in the box [-1.25, 1.25] x [-0.8, 0.8] (a 0.1 m disc left out)
    assert stats.kstest(a[:, 0] / 1.25, "uniform", args=(-1, 2)).pvalue > 1e-3
    assert stats.kstest(a[:, 1] / 0.8, "uniform", args=(-1, 2)).pvalue > 1e-3
    assert np.abs(a[:, 0]).max() > 1.24 and np.abs(a[:, 1]).max() > 0.79
    np.testing.assert_array_equal(arc_repertoire(3000, seed=1), a)
    assert not np.array_equal(arc_repertoire(3000, seed=2), a)
    b = arc_repertoire(500, seed=0, reach=(0.5, 2.0), min_distance=0.6)
    assert b.shape == (500, 3) and (np.abs(b[:, 0]) <= 0.5).all() and (np.abs(b[:, 1]) <= 2.0).all()
    assert np.abs(b[:, 1]).max() > 1.95 and np.hypot(b[:, 0], b[:, 1]).min() >= 0.6
    assert np.hypot(b[:, 0], b[:, 1]).min() < 0.65
    assert len(arc_repertoire(7, seed=3)) == 7 and len(arc_repertoire(1, seed=3)) == 1


def test_kinematic_executor_moves_by_the_frame_change_written_out():
    from qdframe_planning.synthetic import KinematicExecutor

    actions = np.array([[0.5, 0.2, 0.3], [-0.3, 0.1, -2.0], [0.0, 0.0, 1.0]])
    start = np.array([1.0, 1.0, 2.8])
    robot = KinematicExecutor(actions, np.zeros((0, 4)), start, noise=(0.0, 0.0))
    x, y, yaw = start
    for a in (0, 0, 1, 2, 2, 2, 1):
        dx, dy, dyaw = actions[a]
        c, s = math.cos(yaw), math.sin(yaw)
        x, y, yaw = x + c * dx - s * dy, y + s * dx + c * dy, wrapped(yaw + dyaw)
        pose, collisions = robot(a, 0.0)
        np.testing.assert_allclose(pose, [x, y, yaw], atol=1e-12)
        assert collisions == 0 and -math.pi <= pose[2] < math.pi
        pose[0] = 99.0  # a copy: the robot's own pose is untouched
        assert robot.pose[0] == pytest.approx(x)
    np.testing.assert_array_equal(start, [1.0, 1.0, 2.8])  # the caller's start is not moved


def test_kinematic_executor_blocks_moves_into_walls_and_out_of_the_arena():
    from qdframe_planning.synthetic import KinematicExecutor

    actions = np.array([[0.5, 0.0, 0.4], [0.8, 0.0, 0.4], [0.85, 0.0, 0.4], [-0.5, 0.0, 0.0], [0.55, 0.0, 0.0]])
    wall = np.array([[2.0, 0.0, 3.0, 2.0]])  # inflated by 0.2 m (the default radius): x from 1.8

    def run(pose, action, **kw):
        robot = KinematicExecutor(actions, wall, pose, noise=(0.0, 0.0), **kw)
        return robot(action, 0.0)

    pose, hits = run([1.0, 1.0, 0.0], 0)
    np.testing.assert_allclose(pose, [1.5, 1.0, 0.4])
    assert hits == 0
    for action in (1, 2):  # ending on the inflated wall's edge (x = 1.8), or inside it: blocked, no turn
        pose, hits = run([1.0, 1.0, 0.0], action)
        np.testing.assert_array_equal(pose, [1.0, 1.0, 0.0])
        assert hits == 1
    pose, hits = run([1.0, 1.0, 0.0], 2, robot_radius=0.1)  # x = 1.85 is clear of a 0.1 m inflation
    np.testing.assert_allclose(pose, [1.85, 1.0, 0.4])
    assert hits == 0
    # a robot already within the radius of the wall may move away, not onto the wall itself
    pose, hits = run([1.9, 1.0, 0.0], 3)
    np.testing.assert_allclose(pose, [1.4, 1.0, 0.0])
    assert hits == 0
    pose, hits = run([1.9, 1.0, 0.0], 4)
    np.testing.assert_array_equal(pose, [1.9, 1.0, 0.0])
    assert hits == 1
    pose, hits = run([1.9, 1.0, math.pi / 2], 0)  # along the wall, within the radius: allowed
    np.testing.assert_allclose(pose, [1.9, 1.5, math.pi / 2 + 0.4])
    assert hits == 0
    # the arena's border: a move to x = 4.0 of a 4 m arena is blocked with bounds, not without
    pose, hits = run([3.5, 3.0, 0.0], 0, bounds=(0, 0, 4, 4))
    np.testing.assert_array_equal(pose, [3.5, 3.0, 0.0])
    assert hits == 1
    pose, hits = run([3.5, 3.0, 0.0], 0)
    np.testing.assert_allclose(pose, [4.0, 3.0, 0.4])
    assert hits == 0
    pose, hits = run([1.0, 3.5, math.pi / 2], 0, bounds=(0, 0, 4, 4))  # y = 4.0 at the top border
    np.testing.assert_array_equal(pose, [1.0, 3.5, math.pi / 2])
    assert hits == 1
    pose, hits = run([1.0, 3.2, math.pi / 2], 0, bounds=(0, 0, 4, 5))
    np.testing.assert_allclose(pose, [1.0, 3.7, math.pi / 2 + 0.4], atol=1e-12)
    assert hits == 0


def terrain(*boxes):
    """(centres, half extents) of terrain boxes given as (x, y, half x, half y, height)."""
    b = np.array(boxes, float).reshape(-1, 5)
    return np.column_stack([b[:, :2], b[:, 4] / 2]), np.column_stack([b[:, 2:4], b[:, 4] / 2])


def test_kinematic_executor_stumbles_on_terrain_taller_than_the_foot_clearance():
    from qdframe_planning.synthetic import KinematicExecutor

    actions = np.array([[1.0, 0.0, 0.3]])

    def run(boxes, x, **kw):
        robot = KinematicExecutor(actions, np.zeros((0, 4)), [1.0, 1.0, 0.0], noise=(0.0, 0.0),
                                  terrain=terrain(*boxes), **kw)
        return robot(0, x)

    # clearance 0.08 (1 - x) m: a 0.1 m box is hit at any x, a 0.06 m one only from x = 0.25 up
    tall, mid = (1.5, 1.0, 0.05, 0.05, 0.1), (1.5, 1.0, 0.05, 0.05, 0.06)
    for boxes, x, hits in (([tall], 0.0, 1), ([tall], 0.4, 1), ([mid], 0.0, 0), ([mid], 0.2, 0), ([mid], 0.3, 1),
                           ([mid], 0.4, 1)):
        pose, n = run(boxes, x)
        assert n == hits, (boxes, x)
        # each collision takes 15 % off the move's length; the turn is kept
        np.testing.assert_allclose(pose, [1.0 + (1.0 - 0.15 * hits), 1.0, 0.3], atol=1e-12)
    # beside the path: a box 0.04 m away is within the feet's 0.05 m reach, 0.06 m away is not
    near, far = (1.5, 1.09, 0.05, 0.05, 0.1), (1.5, 1.11, 0.05, 0.05, 0.1)
    assert run([near], 0.0)[1] == 1 and run([far], 0.0)[1] == 0
    assert run([far], 0.0, foot_reach=0.07)[1] == 1
    assert run([(2.5, 1.0, 0.05, 0.05, 0.1)], 0.0)[1] == 0  # beyond the end of the move
    # two boxes: two collisions, 30 % off; with max_clearance 0.2 m neither is tall enough
    two = [tall, (1.8, 1.0, 0.05, 0.05, 0.1)]
    pose, n = run(two, 0.0)
    assert n == 2 and pose[0] == pytest.approx(1.7)
    assert run(two, 0.0, max_clearance=0.2)[1] == 0
    pose, n = run(two, 0.0, stumble=0.25)
    assert n == 2 and pose[0] == pytest.approx(1.5)
    pose, n = run(two + [(1.2, 1.0, 0.05, 0.05, 0.1)], 0.0, stumble=0.5)  # 150 % off: it stays
    assert n == 3 and pose[0] == pytest.approx(1.0) and pose[2] == pytest.approx(0.3)
    # a stumble that stops short of a wall it would have reached is no wall collision
    robot = KinematicExecutor(actions, np.array([[2.05, 0.0, 3.0, 2.0]]), [1.0, 1.0, 0.0], noise=(0.0, 0.0),
                              terrain=terrain(tall), robot_radius=0.1)
    pose, n = robot(0, 0.0)
    assert n == 1 and pose[0] == pytest.approx(1.85)
    robot = KinematicExecutor(actions, np.array([[1.85, 0.0, 3.0, 2.0]]), [1.0, 1.0, 0.0], noise=(0.0, 0.0),
                              terrain=terrain(tall), robot_radius=0.1)
    pose, n = robot(0, 0.0)  # still into the wall: one terrain and one wall collision, no move
    assert n == 2 and pose.tolist() == [1.0, 1.0, 0.0]


def test_kinematic_executor_noise_has_the_given_standard_deviations():
    from qdframe_planning.synthetic import KinematicExecutor

    actions = np.array([[0.0, 0.0, 0.0]])
    for noise in ((0.05, 0.1), None):
        kw = {} if noise is None else {"noise": noise}
        robot = KinematicExecutor(actions, np.zeros((0, 4)), [0.0, 0.0, 0.0], seed=3, **kw)
        poses = np.array([robot(0, 0.0)[0] for _ in range(3000)])
        steps = np.diff(np.vstack([[0.0, 0.0, 0.0], poses]), axis=0)
        steps[:, 2] = wrapped(steps[:, 2])
        sx, syaw = noise or (0.02, 0.02)  # the defaults
        for k, sd in ((0, sx), (1, sx), (2, syaw)):
            assert steps[:, k].std() == pytest.approx(sd, rel=0.06), (noise, k)
            assert abs(steps[:, k].mean()) < 4 * sd / math.sqrt(3000)
    a = KinematicExecutor(actions, np.zeros((0, 4)), [0.0, 0.0, 0.0], seed=5)
    b = KinematicExecutor(actions, np.zeros((0, 4)), [0.0, 0.0, 0.0], seed=5)
    c = KinematicExecutor(actions, np.zeros((0, 4)), [0.0, 0.0, 0.0])
    assert a(0, 0.0)[0].tolist() == b(0, 0.0)[0].tolist() != c(0, 0.0)[0].tolist()
    d = KinematicExecutor(actions, np.zeros((0, 4)), [0.0, 0.0, 0.0], seed=0)
    assert KinematicExecutor(actions, np.zeros((0, 4)), [0.0, 0.0, 0.0])(0, 0.0)[0].tolist() == d(0, 0.0)[0].tolist()


# --------------------------------------------------------------------------------------------
# mpc.py: the loop's stop rules recomputed step by step on a scripted robot
# --------------------------------------------------------------------------------------------

class Decision:
    def __init__(self, action, predicted_pose):
        self.action, self.predicted_pose = action, predicted_pose


class ScriptedPlanner:
    """Always action 0, predicting 0.4 m forward; records what the loop gives it and one rng draw."""

    def __init__(self, learns=False):
        self.calls, self.draws, self.observed = [], [], []
        if learns:
            self.observe = lambda a, before, after: self.observed.append((a, before.copy(), after.copy()))

    def plan(self, pose, goal, goal_radius, rng, guide):
        self.calls.append((np.array(pose), np.array(goal), goal_radius, guide))
        self.draws.append(rng.random())
        return Decision(len(self.calls) % 3, np.array([pose[0] + 0.4, pose[1], pose[2]]))


class StepRobot:
    """Moves (step, 0) in the world each controller; collisions and energies from scripts."""

    def __init__(self, pose, step=0.5, collisions=(), energies=None):
        self.pose, self.step = np.array(pose, float), step
        self.collisions, self.energies, self.calls = list(collisions), energies, []

    def __call__(self, action, x):
        self.calls.append((action, x))
        self.pose = self.pose + [self.step, 0.0, 0.0]
        k = len(self.calls) - 1
        hits = self.collisions[k] if k < len(self.collisions) else 0
        if self.energies is None:
            return self.pose.copy(), hits
        return self.pose.copy(), hits, self.energies[k]


class RecordingSwing:
    def __init__(self, xs):
        self.xs, self.seen = list(xs), []

    def suggest(self):
        return self.xs[len(self.seen) % len(self.xs)]

    def observe(self, x, collisions):
        self.seen.append((x, collisions))


OPEN = OccupancyGrid(np.zeros((2, 8), bool), (0.0, 0.0, 4.0, 1.0))  # 0.5 m cells, nothing blocked


@pytest.mark.parametrize("radius, max_steps, status, steps", [
    (0.25, 50, "reached", 5), (0.5, 50, "reached", 4), (0.49, 50, "reached", 5), (0.5, 4, "reached", 4),
    (0.5, 3, "step_cap", 3), (0.1, 2, "step_cap", 2), (2.5, 10, "reached", 0), (0.5, 0, "step_cap", 0),
    (3.0, 0, "reached", 0)])
def test_mpc_stop_rules_recomputed_step_by_step(radius, max_steps, status, steps):
    from qdframe_planning.mpc import run_mpc

    start, goal = np.array([0.5, 0.5, 0.0]), np.array([3.0, 0.5])
    # by hand: after k controllers of 0.5 m the robot is 2.5 - 0.5 k m from the goal; the loop stops
    # at the first k with that distance <= radius, or at max_steps
    k = 0
    while k < max_steps and 2.5 - 0.5 * k > radius + 1e-12:
        k += 1
    assert k == steps
    robot = StepRobot(start)
    ep = run_mpc(ScriptedPlanner(), OPEN, start, goal, radius, robot, swing="min_swing", max_steps=max_steps)
    assert ep.status == status and len(ep.steps) == steps == len(robot.calls)
    assert ep.message == (f"goal reached in {steps} controllers" if status == "reached"
                          else f"goal not reached in {max_steps} controllers")
    np.testing.assert_allclose(ep.poses[:, 0], 0.5 + 0.5 * np.arange(steps + 1))
    np.testing.assert_array_equal(ep.start, start)
    np.testing.assert_array_equal(ep.goal, goal)


def test_mpc_step_records_and_what_the_planner_and_policy_are_given():
    from qdframe_planning.mpc import run_mpc

    start, goal = np.array([0.5, 0.5, 0.0]), np.array([3.0, 0.5])
    planner, swing = ScriptedPlanner(learns=True), RecordingSwing([0.1, 0.3])
    robot = StepRobot(start, collisions=[0, 2, 1, 0, 0], energies=[None, 3.5, None, 0.25, 1.0])
    ep = run_mpc(planner, OPEN, start, goal, 0.25, robot, swing=swing, seed=11)
    assert ep.status == "reached" and len(ep.steps) == 5
    assert [s.action for s in ep.steps] == [a for a, _ in robot.calls] == [1, 2, 0, 1, 2]
    assert [s.swing_x for s in ep.steps] == [x for _, x in robot.calls] == [0.1, 0.3, 0.1, 0.3, 0.1]
    assert [s.collisions for s in ep.steps] == [0, 2, 1, 0, 0] and ep.collisions == 3
    assert all(type(s.collisions) is int and type(s.energy) is float for s in ep.steps)
    # no energy (or None) from the robot: the thesis's 1 - x
    assert [s.energy for s in ep.steps] == pytest.approx([0.9, 3.5, 0.9, 0.25, 1.0])
    assert ep.energy == pytest.approx(6.55)
    np.testing.assert_allclose(ep.swing, [0.1, 0.3, 0.1, 0.3, 0.1])
    assert swing.seen == [(0.1, 0), (0.3, 2), (0.1, 1), (0.3, 0), (0.1, 0)]
    for k, s in enumerate(ep.steps):
        np.testing.assert_allclose(s.pose, [1.0 + 0.5 * k, 0.5, 0.0])
        np.testing.assert_allclose(s.predicted_pose, [0.9 + 0.5 * k, 0.5, 0.0])  # the planner's, not the robot's
        assert s.plan_seconds >= 0.0
        pose, g, r, guide = planner.calls[k]
        np.testing.assert_allclose(pose, [0.5 + 0.5 * k, 0.5, 0.0])
        np.testing.assert_array_equal(g, goal)
        assert r == 0.25
        assert guide.grid is OPEN and guide.goal.tolist() == [3.0, 0.5]
        a, before, after = planner.observed[k]
        assert a == s.action
        np.testing.assert_allclose(before, pose)
        np.testing.assert_allclose(after, s.pose)
    assert r == 0.25 and len(planner.observed) == 5
    # the planner draws from one Generator seeded with seed
    assert planner.draws == np.random.default_rng(11).random(5).tolist()
    rng = np.random.default_rng(3)
    planner = ScriptedPlanner()
    run_mpc(planner, OPEN, start, goal, 0.25, StepRobot(start), swing="max_swing", seed=rng)
    assert planner.draws == np.random.default_rng(3).random(5).tolist()  # a Generator is used as it is
    planner = ScriptedPlanner()
    run_mpc(planner, OPEN, start, goal, 0.25, StepRobot(start), swing="max_swing")
    assert planner.draws == np.random.default_rng(0).random(5).tolist()  # seed 0 by default


def test_mpc_defaults_fifty_controllers_and_gp_ucb():
    from qdframe_planning.adapt.adaptations import make_swing_policy
    from qdframe_planning.mpc import run_mpc

    start, goal = np.array([0.5, 0.5, 0.0]), np.array([3.0, 0.5])
    ep = run_mpc(ScriptedPlanner(), OPEN, start, goal, 0.25, StepRobot(start, step=0.0))
    assert ep.status == "step_cap" and len(ep.steps) == 50 and ep.message == "goal not reached in 50 controllers"
    hits = [5, 5, 5, 5, 0, 0, 0, 0]
    by_default = run_mpc(ScriptedPlanner(), OPEN, start, goal, 0.25, StepRobot(start, step=0.0, collisions=hits),
                         max_steps=8)
    explicit = run_mpc(ScriptedPlanner(), OPEN, start, goal, 0.25, StepRobot(start, step=0.0, collisions=hits),
                       swing=make_swing_policy("gp_ucb"), max_steps=8)
    assert by_default.swing.tolist() == explicit.swing.tolist() and by_default.swing[0] == pytest.approx(0.4)
    assert len(set(by_default.swing.tolist())) > 1  # the collisions moved it


def test_mpc_astar_path_is_the_brute_force_shortest_from_the_nearest_free_cell():
    from qdframe_planning.mpc import run_mpc

    grid = guide_grid()
    centres = grid.centres()
    start_cell, goal_cell = (3, 2), (6, 8)  # (3, 2) is a wall cell: the loop starts from its nearest free
    assert grid.blocked[start_cell]
    start = np.array([*centres[start_cell], 0.0])
    goal = centres[goal_cell]
    ep = run_mpc(ScriptedPlanner(), grid, start, goal, 0.3, lambda a, x: (start, 0), swing="max_swing", max_steps=1)
    path = ep.astar_path
    near = grid.nearest_free(start_cell)
    np.testing.assert_allclose(path[0], centres[near])
    np.testing.assert_allclose(path[-1], centres[goal_cell])
    length = np.sum(np.hypot(*np.diff(path, axis=0).T))
    assert length == pytest.approx(dijkstra_to(grid.blocked, goal_cell, grid.cell_size)[near], rel=1e-12)
    cx, cy = grid.cell_size
    steps = np.abs(np.diff(path, axis=0)) / [cx, cy]
    assert np.allclose(np.round(steps), steps) and (np.round(steps) <= 1).all()  # neighbour to neighbour


def test_mpc_unreachable_goals_and_their_messages():
    from qdframe_planning.mpc import run_mpc

    grid = guide_grid()  # 9 x 7 cells of 0.5 x 0.8 m from (-1, 0.5)
    centres = grid.centres()
    calls = []
    robot = lambda a, x: calls.append(a) or (np.array([0.0, 0.0, 0.0]), 0)  # noqa: E731
    start = np.array([*centres[6, 0], 0.0])
    ep = run_mpc(ScriptedPlanner(), grid, start, centres[3, 1], 0.2, robot)
    assert ep.status == "unreachable" and ep.astar_path is None and not ep.steps
    assert ep.message == (f"goal ({centres[3, 1][0]:g}, {centres[3, 1][1]:g}) lies in a blocked cell of the 9x7 grid: "
                          "it is closer than the robot radius to a wall, or the grid is too coarse")
    ep = run_mpc(ScriptedPlanner(), grid, start, centres[1, 7], 0.2, robot)
    assert ep.status == "unreachable" and ep.astar_path is None and not ep.steps
    assert ep.message == (f"no path from ({start[0]:g}, {start[1]:g}) to goal ({centres[1, 7][0]:g}, "
                          f"{centres[1, 7][1]:g}): A* found none on the 9x7 grid")
    assert not calls
    # pushed into the closed room after the first controller: unreachable from where it ended
    room = np.array([centres[1, 7][0], centres[1, 7][1], 0.5])
    ep = run_mpc(ScriptedPlanner(), grid, start, centres[6, 4], 0.2, lambda a, x: (room, 0), swing="max_swing")
    assert ep.status == "unreachable" and len(ep.steps) == 1 and ep.astar_path is not None
    assert ep.message == f"no grid path to the goal from ({room[0]:g}, {room[1]:g}) where the robot ended"
    with pytest.raises(ValueError) as err:
        run_mpc(ScriptedPlanner(), grid, start, centres[6, 4], 0.2, lambda a, x: (np.array([np.nan, 1.0, 0.0]), 0),
                swing="max_swing")
    assert str(err.value) == "the executor returned a non-finite pose [nan, 1.0, 0.0] for action 1"


def test_run_goals_chains_the_episodes_with_one_policy_and_one_generator():
    from qdframe_planning.mpc import run_goals

    start = np.array([0.5, 0.5, 0.0])
    goals = [3.0, 0.5, 3.5, 0.5, 1.0, 0.5]  # flat: read as (3, 2)
    planner, robot = ScriptedPlanner(), StepRobot(start, collisions=[5, 5, 5, 5, 5, 0, 1])
    eps = run_goals(planner, OPEN, start, goals, 0.25, robot, max_steps=6, seed=4)
    assert [e.status for e in eps] == ["reached", "reached", "step_cap"]
    assert [len(e.steps) for e in eps] == [5, 1, 6]
    np.testing.assert_array_equal(eps[0].start, start)
    for a, b in zip(eps, eps[1:]):
        np.testing.assert_array_equal(b.start, a.poses[-1])
    assert planner.draws == np.random.default_rng(4).random(12).tolist()
    # one GP-UCB policy for all the goals (the default "bo"), as if passed as an object
    from qdframe_planning.adapt.adaptations import make_swing_policy

    again = run_goals(ScriptedPlanner(), OPEN, start, goals, 0.25, StepRobot(start, collisions=[5, 5, 5, 5, 5, 0, 1]),
                      swing=make_swing_policy("bo"), max_steps=6, seed=4)
    assert [e.swing.tolist() for e in eps] == [e.swing.tolist() for e in again]
    # a fresh policy per goal would have started the third goal at x = 0.4 with no memory
    fresh = run_goals(ScriptedPlanner(), OPEN, eps[1].poses[-1], goals[4:], 0.25, StepRobot(start, collisions=[1]),
                      max_steps=6, seed=4)
    assert fresh[0].swing.tolist() != eps[2].swing.tolist()
    swing = RecordingSwing([0.2])
    eps = run_goals(ScriptedPlanner(), OPEN, start, goals, 0.25, StepRobot(start), swing=swing, max_steps=6)
    assert len(swing.seen) == sum(len(e.steps) for e in eps) == 12
    assert len(run_goals(ScriptedPlanner(), OPEN, start, goals, 0.25, StepRobot(start))[2].steps) == 50


# --------------------------------------------------------------------------------------------
# repertoire.py: a run folder's archive as actions
# --------------------------------------------------------------------------------------------

def write_run(folder, occupied, descriptors, yaw=None, genomes=None):
    """A complete run folder whose final container holds these slots (occupied (k,) bool)."""
    from qdframe.storage import checkpoint

    occupied = np.asarray(occupied, bool)
    k = len(occupied)
    arrays = {"container/occupied": occupied, "container/descriptor": np.asarray(descriptors, float),
              "container/genome": np.arange(2 * k, dtype=float).reshape(k, 2) if genomes is None else genomes,
              "container/fitness": np.zeros(k), "container/id": np.arange(k), "container/parent_id": -np.ones(k, int)}
    if yaw is not None:
        arrays["container/extra/yaw"] = np.asarray(yaw, float)
    folder.mkdir(parents=True)
    checkpoint.save(folder / "container", {"generation": 0}, arrays)
    (folder / "run.json").write_text(json.dumps({"status": "complete"}))
    return folder


def test_load_repertoire_reads_descriptor_and_yaw_as_actions(tmp_path):
    from qdframe_planning.repertoire import load_actions

    desc = [[0.3, 0.4], [9.0, 9.0], [0.06, 0.08], [-1.0, 0.0], [0.0, 0.0], [0.6, -0.8]]
    yaw = [0.1, 9.0, -0.2, 3.0, 0.0, -1.0]
    run = write_run(tmp_path / "run", [1, 0, 1, 1, 1, 1], desc, yaw)  # slot 1 empty
    actions, genomes = load_actions(run)
    np.testing.assert_array_equal(actions, [[0.3, 0.4, 0.1], [0.06, 0.08, -0.2], [-1.0, 0.0, 3.0], [0.0, 0.0, 0.0],
                                            [0.6, -0.8, -1.0]])
    np.testing.assert_array_equal(genomes, [[0, 1], [4, 5], [6, 7], [8, 9], [10, 11]])
    # min_distance: |(dx, dy)| >= it stays (0.1 m exactly stays: 0.06, 0.08 is 0.1 m)
    actions, genomes, slots = load_actions(run, 0.1, with_slots=True)
    np.testing.assert_array_equal(slots, [0, 2, 3, 5])
    np.testing.assert_array_equal(actions[:, 2], [0.1, -0.2, 3.0, -1.0])
    np.testing.assert_array_equal(genomes[:, 0], [0, 4, 6, 10])
    actions, _, slots = load_actions(run, 0.5, with_slots=True)
    np.testing.assert_array_equal(slots, [0, 3, 5])  # 0.5 m exactly (0.3, 0.4) stays
    assert len(load_actions(run, 0.0, with_slots=False)) == 2


def test_load_repertoire_gives_floats_from_an_archive_of_integers(tmp_path):
    from qdframe_planning.repertoire import load_actions

    # a grid repertoire stored as integers (metres and radians rounded, a discrete genome)
    run = write_run(tmp_path / "run", [1, 1, 1], np.array([[1, 0], [0, 2], [-1, -1]]), np.array([0, 1, -2]),
                    genomes=np.array([[1, 2], [3, 4], [5, 6]]))
    actions, genomes = load_actions(run, 1.2)
    assert actions.dtype == float and genomes.dtype == float
    assert actions.tolist() == [[0.0, 2.0, 1.0], [-1.0, -1.0, -2.0]] and genomes.tolist() == [[3.0, 4.0], [5.0, 6.0]]


def test_load_repertoire_refusals_name_the_run(tmp_path):
    from qdframe_planning.plan import PlanError
    from qdframe_planning.repertoire import load_actions

    cases = [
        (write_run(tmp_path / "empty", [0, 0], [[0.3, 0.0], [0.1, 0.0]], [0.0, 0.0]), {},
         "the repertoire is empty (its final container has no controllers)"),
        (write_run(tmp_path / "noyaw", [1, 1], [[0.3, 0.0], [0.1, 0.0]]), {},
         "the archive has no 'yaw' extra (final yaw in the start frame); it is not a walking-controller repertoire"),
        (write_run(tmp_path / "three", [1], [[0.3, 0.0, 1.0]], [0.0]), {},
         "descriptors must be final (x, y), got shape (1, 3)"),
        (write_run(tmp_path / "short", [1, 1], [[0.3, 0.0], [0.0, 0.2]], [0.0, 0.0]), {"min_distance": 0.31},
         "no controller moves at least min_distance = 0.31 m"),
    ]
    for run, kw, message in cases:
        with pytest.raises(PlanError) as err:
            load_actions(run, **kw)
        assert str(err.value) == f"{run}: {message}"


# --------------------------------------------------------------------------------------------
# adaptations.py
# --------------------------------------------------------------------------------------------

def test_fixed_swings_and_their_range():
    from qdframe_planning.adapt.adaptations import FixedSwing, MaxSwing, MinSwing

    for value in (0.0, 0.4, 0.25, 0):
        s = FixedSwing(value)
        assert s.suggest() == value and type(s.suggest()) is float
        s.observe(0.1, 7)
        assert s.suggest() == value
    for value in (-0.01, 0.41, 1.0):
        with pytest.raises(ValueError) as err:
            FixedSwing(value)
        assert str(err.value) == f"swing parameter x must be in [0.0, 0.4], got {value}"
    assert MinSwing().suggest() == 0.4 and MaxSwing().suggest() == 0.0
    assert isinstance(MinSwing(), FixedSwing) and isinstance(MaxSwing(), FixedSwing)


def test_gp_ucb_passes_its_parameters_to_the_gp_and_the_loop():
    from qdframe_planning.adapt.adaptations import ADAPTATIONS, GPUCB, make_swing_policy

    default = GPUCB()
    assert (default.kappa, default.penalty, default._x.maxlen) == (0.2, 0.1, 5)
    assert (default.gp.length_scale, default.gp.signal_variance, default.gp.noise_variance) == (0.1, 0.04, 0.01)
    assert default.grid[0] == 0.0 and default.grid[-1] == 0.4
    p = GPUCB(window=3, kappa=0.5, penalty=0.3, length_scale=0.05, signal_variance=0.09, noise_variance=0.02)
    assert (p.kappa, p.penalty, p._x.maxlen) == (0.5, 0.3, 3)
    assert (p.gp.length_scale, p.gp.signal_variance, p.gp.noise_variance) == (0.05, 0.09, 0.02)
    p.observe(0.4, 2)
    assert p.observations[1].tolist() == [pytest.approx(0.4 - 0.3 * 2)]
    for bad, message in (({"kappa": -0.1}, "kappa and penalty must be >= 0, got -0.1, 0.1"),
                         ({"penalty": -1.0}, "kappa and penalty must be >= 0, got 0.2, -1.0")):
        with pytest.raises(ValueError) as err:
            GPUCB(**bad)
        assert str(err.value) == message
    GPUCB(kappa=0.0, penalty=0.0)  # zero is allowed
    assert set(ADAPTATIONS) == {"gp_ucb", "fixed", "min_swing", "max_swing"}
    assert type(make_swing_policy("bo")) is GPUCB and type(make_swing_policy("gp_ucb")) is GPUCB
    assert make_swing_policy("gp_ucb", kappa=0.7).kappa == 0.7
    assert make_swing_policy("fixed", value=0.3).suggest() == 0.3
    with pytest.raises(ValueError) as err:
        make_swing_policy("lowest")
    assert str(err.value) == "unknown swing policy 'lowest' (known: bo, gp_ucb, fixed, min_swing, max_swing)"


# --------------------------------------------------------------------------------------------
# arena.py: hand-drawn arenas, their terrain layout and every refusal's exact message
# --------------------------------------------------------------------------------------------

def arena_dict(**keys):
    d = {"size": [4.0, 3.0], "walls": [{"min": [1.8, 0.0], "max": [2.2, 2.0]}, {"min": [3.0, 2.5], "max": [3.5, 3.0],
                                                                               "height": 0.8}],
         "terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "seed": 3}], "start": [0.5, 0.5, 0.0],
         "goals": [[3.5, 0.5], [2.5, 2.5]]}
    d.update(keys)
    return {k: v for k, v in d.items() if v is not None}


def test_arena_fields_solids_and_occupancy_by_hand():
    from qdframe_planning.maps.arena import DEFAULT_GOAL_RADIUS, arena_from_dict

    arena = arena_from_dict(arena_dict(), source="a.yaml")
    assert arena.source == "a.yaml" and (arena.width, arena.height, arena.origin) == (4.0, 3.0, "corner")
    np.testing.assert_array_equal(arena.walls, [[1.8, 0.0, 2.2, 2.0], [3.0, 2.5, 3.5, 3.0]])
    np.testing.assert_array_equal(arena.wall_heights, [0.5, 0.8])
    np.testing.assert_array_equal(arena.start, [0.5, 0.5, 0.0])
    np.testing.assert_array_equal(arena.goals, [[3.5, 0.5], [2.5, 2.5]])
    assert arena.goal_radius == DEFAULT_GOAL_RADIUS == 0.25 and arena.bounds == (0.0, 0.0, 4.0, 3.0)
    assert arena.map_cells is None and arena.grid_map is None
    centres, half = arena.wall_solids()
    np.testing.assert_allclose(centres, [[2.0, 1.0, 0.25], [3.25, 2.75, 0.4]])
    np.testing.assert_allclose(half, [[0.2, 1.0, 0.25], [0.25, 0.25, 0.4]])
    grid = arena.occupancy((4, 3), 0.0)  # 1 m cells: the walls overlap cells (0..1, 1..2) and (2, 3)
    assert (grid.blocked == rows_to_blocked("...#", ".##.", ".##.")).all()
    assert arena.occupancy().shape == (10, 10)
    assert (arena.occupancy((8, 6)).blocked == OccupancyGrid.from_walls(arena.walls, arena.bounds, (8, 6), 0.2).blocked).all()
    with pytest.raises(Exception) as err:
        arena.map_occupancy()
    assert str(err.value) == "a.yaml: the arena has no map"
    centred = arena_from_dict(arena_dict(origin="centre", walls=[{"min": [-0.2, -1.5], "max": [0.2, 0.5]}],
                                         terrain=[], start=[-1.5, -1.0, 0.0], goals=[[1.5, -1.0]], goal_radius=0.4))
    assert centred.bounds == (-2.0, -1.5, 2.0, 1.5) and centred.goal_radius == 0.4 and centred.source == "<arena>"
    assert centred.terrain == ()
    c, h = centred.terrain_obstacles()
    assert c.shape == (0, 3) and h.shape == (0, 3)
    empty = arena_from_dict(arena_dict(walls=None, terrain=None))
    assert empty.walls.shape == (0, 4) and empty.wall_heights.shape == (0,)


def test_terrain_boxes_sit_one_per_cell_of_the_centred_grid():
    from qdframe_planning.maps.arena import TerrainRegion

    region = TerrainRegion((1.0, 2.0, 1.35, 2.2), spacing=0.1, size=(0.03, 0.07), height=(0.01, 0.05), fill=1.0, seed=4)
    centres, half = region.obstacles()
    # 3 x 2 cells of 0.1 m, the leftover 0.05 m of x split on both sides: cell centres by hand
    grid = [(x, y) for y in (2.05, 2.15) for x in (1.075, 1.175, 1.275)]
    assert centres.shape == half.shape == (6, 3)
    sides = 2 * half[:, :2]
    assert (sides >= 0.03).all() and (sides <= 0.07).all()
    heights = 2 * half[:, 2]
    assert (heights >= 0.01).all() and (heights <= 0.05).all()
    np.testing.assert_allclose(centres[:, 2], half[:, 2])  # standing on the floor
    for (x, y), c, s in zip(grid, centres, sides):  # each box inside its own cell
        assert abs(c[0] - x) <= (0.1 - s[0]) / 2 + 1e-12 and abs(c[1] - y) <= (0.1 - s[1]) / 2 + 1e-12
    # boxes as wide as the pitch have no room to move: they sit on the centred grid itself
    tight = TerrainRegion((1.0, 2.0, 1.35, 2.25), spacing=0.1, size=(0.1, 0.1), height=(0.01, 0.05), seed=2)
    c, h = tight.obstacles()
    np.testing.assert_allclose(c[:, :2], [[1.075, 2.075], [1.175, 2.075], [1.275, 2.075], [1.075, 2.175],
                                          [1.175, 2.175], [1.275, 2.175]], atol=1e-12)
    np.testing.assert_allclose(h[:, :2], 0.05)
    # over many cells: the sides, heights and jitter spread over their whole ranges
    big = TerrainRegion((0.0, 0.0, 2.0, 2.0), spacing=0.1, size=(0.02, 0.06), height=(0.01, 0.09), fill=1.0, seed=1)
    c, h = big.obstacles()
    assert len(c) == 400
    s, z = 2 * h[:, :2], 2 * h[:, 2]
    assert s.min() < 0.021 and s.max() > 0.059 and z.min() < 0.012 and z.max() > 0.088
    cells = np.floor(c[:, :2] / 0.1) * 0.1 + 0.05
    offset = np.abs(c[:, :2] - cells) / ((0.1 - s) / 2)
    assert offset.max() <= 1 + 1e-9 and offset.max() > 0.95 and offset.mean() == pytest.approx(0.5, abs=0.05)
    assert len(np.unique(np.round(cells, 6), axis=0)) == 400  # one box per cell
    sparse = TerrainRegion((0.0, 0.0, 2.0, 2.0), fill=0.3, seed=1).obstacles()[0]
    assert 0.25 * 400 < len(sparse) < 0.35 * 400
    defaults = TerrainRegion((0.0, 0.0, 1.0, 1.0))
    assert (defaults.spacing, defaults.size, defaults.height, defaults.fill, defaults.seed) == (
        0.1, (0.03, 0.07), (0.01, 0.05), 1.0, 0)
    np.testing.assert_array_equal(defaults.obstacles()[0], TerrainRegion((0.0, 0.0, 1.0, 1.0), seed=0).obstacles()[0])


def test_arena_terrain_regions_are_read_with_their_defaults_and_concatenated():
    from qdframe_planning.maps.arena import TerrainRegion, arena_from_dict

    arena = arena_from_dict(arena_dict(terrain=[
        {"min": [0.0, 2.2], "max": [1.5, 3.0], "seed": 3},
        {"min": [2.3, 0.0], "max": [3.9, 0.8], "spacing": 0.2, "size": [0.05, 0.15], "height": [0.02, 0.03],
         "fill": 0.5, "seed": 7}]))
    assert arena.terrain == (TerrainRegion((0.0, 2.2, 1.5, 3.0), 0.1, (0.03, 0.07), (0.01, 0.05), 1.0, 3),
                             TerrainRegion((2.3, 0.0, 3.9, 0.8), 0.2, (0.05, 0.15), (0.02, 0.03), 0.5, 7))
    c, h = arena.terrain_obstacles()
    c0, h0 = arena.terrain[0].obstacles()
    c1, h1 = arena.terrain[1].obstacles()
    np.testing.assert_array_equal(c, np.vstack([c0, c1]))
    np.testing.assert_array_equal(h, np.vstack([h0, h1]))
    assert len(c0) == 15 * 8  # fill 1 by default: every cell


ARENA_ERRORS = [  # (keys changed, the message after "a.yaml: ")
    ({"goal_raduis": 0.1}, "goal_raduis: unknown key; did you mean 'goal_radius'?"),
    ({"zzz": 1}, "zzz: unknown key; known keys: cell, goal_radius, goals, map, origin, size, start, terrain, walls"),
    ({"start": None}, "start: missing required key"),
    ({"goals": None}, "goals: missing required key"),
    ({"size": None}, "size: missing required key"),
    ({"size": "big"}, "size: must be a list of 2 numbers, got 'big'"),
    ({"size": [4.0]}, "size: must be a list of 2 numbers, got [4.0]"),
    ({"size": [4.0, -3.0]}, "size: width and height must be positive, got [4.0, -3.0]"),
    ({"size": [0, 3.0]}, "size: width and height must be positive, got [0.0, 3.0]"),
    ({"size": [4.0, True]}, "size: must be a number, got True"),
    ({"size": [4.0, float("inf")]}, "size: must be a number, got inf"),
    ({"origin": "middle"}, "origin: must be 'corner' or 'centre', got 'middle'"),
    ({"walls": {"min": [0, 0]}}, "walls: must be a list, got dict"),
    ({"walls": [[1, 2]]}, "walls[0]: must be a mapping, got list"),
    ({"walls": [{"min": [1.8, 0.0]}]}, "walls[0].max: missing required key"),
    ({"walls": [{"min": [1.8, 0.0], "max": [2.2, 2.0], "thick": 1}]},
     "walls[0].thick: unknown key; known keys: height, max, min"),
    ({"walls": [{"min": [1.8, 0.0], "max": [1.0, 2.0]}]},
     "walls[0]: max [1.0, 2.0] must be greater than min [1.8, 0.0] in x and y (a positive size)"),
    ({"walls": [{"min": [1.8, 0.0], "max": [2.2, 0.0]}]},
     "walls[0]: max [2.2, 0.0] must be greater than min [1.8, 0.0] in x and y (a positive size)"),
    ({"walls": [{"min": [1.8, 0.0], "max": [2.2, 3.5]}]},
     "walls[0]: [[1.8, 0.0], [2.2, 3.5]] is not inside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"walls": [{"min": [-0.1, 0.0], "max": [2.2, 1.0]}]},
     "walls[0]: [[-0.1, 0.0], [2.2, 1.0]] is not inside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"walls": [{"min": [1.0, -0.1], "max": [2.2, 1.0]}]},
     "walls[0]: [[1.0, -0.1], [2.2, 1.0]] is not inside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"walls": [{"min": [1.0, 0.0], "max": [4.1, 1.0]}]},
     "walls[0]: [[1.0, 0.0], [4.1, 1.0]] is not inside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"walls": [{"min": [1.8, 0.0], "max": [2.2, 2.0], "height": 0}]}, "walls[0].height: must be positive, got 0.0"),
    ({"walls": [{"min": [1.8, 0.0], "max": [2.2, 2.0], "height": "x"}]}, "walls[0].height: must be a number, got 'x'"),
    ({"walls": [{"min": [1.8, "0"], "max": [2.2, 2.0]}]}, "walls[0].min: must be a number, got '0'"),
    ({"walls": [{"min": [1.8, 0.0, 1.0], "max": [2.2, 2.0]}]}, "walls[0].min: must be a list of 2 numbers, got [1.8, 0.0, 1.0]"),
    ({"terrain": {"min": [0, 0]}}, "terrain: must be a list, got dict"),
    ({"terrain": [{"min": [0.0, 2.2]}]}, "terrain[0].max: missing required key"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "spacing": 0}]}, "terrain[0].spacing: must be positive, got 0.0"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "size": [0.05, 0.2]}]},
     "terrain[0].size: the largest box side 0.2 must not exceed spacing 0.1"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "size": [0.05, 0.01]}]},
     "terrain[0].size: must be [min, max] with 0 < min <= max, got [0.05, 0.01]"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "size": [0.0, 0.05]}]},
     "terrain[0].size: must be [min, max] with 0 < min <= max, got [0.0, 0.05]"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "height": [0.05, 0.01]}]},
     "terrain[0].height: must be [min, max] with 0 < min <= max, got [0.05, 0.01]"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "fill": 1.5}]}, "terrain[0].fill: must be in (0, 1], got 1.5"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "fill": 0}]}, "terrain[0].fill: must be in (0, 1], got 0.0"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "seed": -1}]},
     "terrain[0].seed: must be a non-negative integer, got -1"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "seed": 1.5}]},
     "terrain[0].seed: must be a non-negative integer, got 1.5"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "seed": True}]},
     "terrain[0].seed: must be a non-negative integer, got True"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 2.29]}]},
     "terrain[0]: the region is narrower than spacing 0.1, it would hold no obstacle"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [0.09, 3.0]}]},
     "terrain[0]: the region is narrower than spacing 0.1, it would hold no obstacle"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0]}, {"min": [1.0, 2.5], "max": [1.7, 3.0]}]},
     "terrain[1]: overlaps terrain[0]; terrain regions must not overlap"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0]}, {"min": [2.3, 0.0], "max": [3.0, 1.0]},
                  {"min": [0.5, 2.5], "max": [1.0, 3.0]}]}, "terrain[2]: overlaps terrain[0]; terrain regions must not overlap"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0]}, {"min": [1.0, 0.0], "max": [2.0, 1.0]}]},
     "terrain[1]: overlaps walls[0]; shrink the region to leave the wall out"),
    ({"terrain": [{"min": [2.9, 2.0], "max": [3.2, 3.0]}]},
     "terrain[0]: overlaps walls[1]; shrink the region to leave the wall out"),
    ({"size": [4.0, 0]}, "size: width and height must be positive, got [4.0, 0.0]"),
    ({"origin": "centre", "walls": None, "terrain": None, "start": [-2.5, 0.0, 0.0], "goals": [[1.0, 1.0]]},
     "start: (-2.5, 0.0) is outside the arena x in [-2.0, 2.0], y in [-1.5, 1.5]"),
    ({"origin": "centre", "walls": None, "terrain": None, "start": [0.0, 0.0, 0.0], "goals": [[0.0, 1.6]]},
     "goals[0]: (0.0, 1.6) is outside the arena x in [-2.0, 2.0], y in [-1.5, 1.5]"),
    ({"walls": [{"min": [1.8, 0.0], "max": [1.8, 2.0]}]},
     "walls[0]: max [1.8, 2.0] must be greater than min [1.8, 0.0] in x and y (a positive size)"),
    ({"walls": [{"min": [1.8, 0.0], "max": [2.0]}]}, "walls[0].max: must be a list of 2 numbers, got [2.0]"),
    ({"terrain": [{"min": [1.0, 2.2], "max": [0.5, 3.0]}]},
     "terrain[0]: max [0.5, 3.0] must be greater than min [1.0, 2.2] in x and y (a positive size)"),
    ({"terrain": [{"min": [1.0, 2.2], "max": [1.5, 3.5]}]},
     "terrain[0]: [[1.0, 2.2], [1.5, 3.5]] is not inside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "fill": "x"}]}, "terrain[0].fill: must be a number, got 'x'"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0], "size": "big"}]},
     "terrain[0].size: must be a list of 2 numbers, got 'big'"),
    ({"terrain": [{"min": [1.0, 2.2], "max": [1.09, 3.0]}]},
     "terrain[0]: the region is narrower than spacing 0.1, it would hold no obstacle"),
    ({"terrain": [{"min": [0.0, 2.2], "max": [1.5, 3.0]}, {"min": [1.0, 2.6], "max": [1.6, 3.0]},
                  {"min": [0.5, 2.3], "max": [1.2, 2.5]}]}, "terrain[1]: overlaps terrain[0]; terrain regions must not overlap"),
    ({"start": [1.0, 1.0]}, "start: must be a list of 3 numbers, got [1.0, 1.0]"),
    ({"start": [2.0, 1.0, 0.0]}, "start: (2.0, 1.0) is inside walls[0]"),
    ({"start": [3.2, 2.75, 0.0]}, "start: (3.2, 2.75) is inside walls[1]"),
    ({"start": [1.8, 1.0, 0.0]}, "start: (1.8, 1.0) is inside walls[0]"),  # on its border
    ({"start": [5.0, 1.0, 0.0]}, "start: (5.0, 1.0) is outside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"start": [0.0, 1.0, 0.0]}, "start: (0.0, 1.0) is outside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"start": [1.0, 3.0, 0.0]}, "start: (1.0, 3.0) is outside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"start": [1.0, 0.0, 0.0]}, "start: (1.0, 0.0) is outside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"start": [4.0, 1.0, 0.0]}, "start: (4.0, 1.0) is outside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"goals": []}, "goals: needs at least one goal [x, y]"),
    ({"goals": "arena"}, "goals: must be a list, got str"),
    ({"goals": [[3.0, 1.0], [4.5, 1.0]]}, "goals[1]: (4.5, 1.0) is outside the arena x in [0.0, 4.0], y in [0.0, 3.0]"),
    ({"goals": [[3.0, 1.0], [2.1, 1.9]]}, "goals[1]: (2.1, 1.9) is inside walls[0]"),
    ({"goals": [[3.0]]}, "goals[0]: must be a list of 2 numbers, got [3.0]"),
    ({"goal_radius": -0.1}, "goal_radius: must be positive, got -0.1"),
    ({"goal_radius": 0}, "goal_radius: must be positive, got 0.0"),
    ({"goal_radius": "big"}, "goal_radius: must be a number, got 'big'"),
    ({"cell": 1.0}, "cell: only an arena with a map has cells"),
    ({"map": ["....", "..#"], "cell": 1.0, "size": None, "walls": None, "terrain": None},
     "map: row 1 has 3 characters, row 0 has 4: rows must be of equal length"),
    ({"map": [], "cell": 1.0}, "map: the map is empty"),
    ({"map": "", "cell": 1.0, "size": None}, "map: the map is empty"),
    ({"map": ["...."], "size": None}, "cell: missing: an inline map needs cell (metres per map cell)"),
    ({"map": {"rows": ["...."]}, "size": None}, "map.cell: missing required key"),
    ({"map": {"rows": ["...."], "cell": 1.0}, "cell": 1.0, "size": None},
     "cell: give cell inside map: {..., cell: ...}, not beside it"),
    ({"map": {"rows": ["...."], "file": "x.map", "cell": 1.0}, "size": None},
     "map: give rows (the map's text) or file (a Moving AI .map file), one of them"),
    ({"map": {"cell": 1.0}, "size": None}, "map: give rows (the map's text) or file (a Moving AI .map file), one of them"),
    ({"map": {"row": ["...."], "cell": 1.0}, "size": None}, "map.row: unknown key; did you mean 'rows'?"),
    ({"map": {"rows": ["...."], "cell": -1}, "size": None}, "map.cell: must be positive, got -1.0"),
    ({"map": {"rows": ["...."], "cell": 1, "height": 0}, "size": None}, "map.height: must be positive, got 0.0"),
    ({"map": ["...."], "cell": 0, "size": None}, "cell: must be positive, got 0.0"),
    ({"map": {"file": 3, "cell": 1.0}, "size": None}, "map.file: must be a path to a Moving AI .map file, got 3"),
    ({"map": ["........"], "cell": 0.5, "size": [4.0, 2.0], "walls": None, "terrain": None},
     "size: [4, 2] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": ["........"], "cell": 0.5, "size": [4.1, 0.5], "walls": None, "terrain": None},
     "size: [4.1, 0.5] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": {"rows": ["....", ".."], "cell": 1.0}, "size": None},
     "map.rows: row 1 has 2 characters, row 0 has 4: rows must be of equal length"),
    ({"map": ["........"], "cell": 0.5, "size": "big"}, "size: must be a list of 2 numbers, got 'big'"),
    ({"map": ["........"], "cell": 0.5, "size": [4.0, 0.6], "walls": None, "terrain": None},
     "size: [4, 0.6] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": ["........"], "cell": 0.5, "size": [4.0000004, 0.5], "walls": None, "terrain": None},
     "size: [4, 0.5] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": ["........"], "cell": 0.5, "size": [4.0, 0.5000002], "walls": None, "terrain": None},
     "size: [4, 0.5] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": ["........"], "cell": 0.5, "size": [4.000000005, 0.5], "walls": None, "terrain": None},
     "size: [4, 0.5] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": ["........"], "cell": 0.5, "size": [4.0, 0.500000005], "walls": None, "terrain": None},
     "size: [4, 0.5] does not match the map: 8 columns x 1 rows of 0.5 m make 4 x 0.5 m"),
    ({"map": [["...."]], "cell": 1.0, "size": None}, "map: must be a list of strings or a block string, one map row "
                                                     "each, got [['....']]"),
    ({"map": ["........", "..####..", "........"], "cell": 0.5, "size": None, "walls": None,
      "terrain": [{"min": [0.0, 0.0], "max": [4.0, 0.5]}, {"min": [0.5, 0.5], "max": [2.5, 1.0]}], "goals": [[3.9, 1.4]],
      "start": [0.25, 0.25, 0.0]}, "terrain[1]: overlaps the map's wall cells rows 1-1, cols 2-5; shrink the region "
                                   "to leave the wall out"),
    ({"map": ["........", "..####..", "..####.."], "cell": 0.5, "size": None, "walls": [{"min": [3.5, 1.0], "max": [4.0, 1.5]}],
      "terrain": [{"min": [0.0, 0.0], "max": [4.0, 0.4]}], "goals": [[3.9, 0.7]], "start": [0.25, 1.25, 0.0]},
     "terrain[0]: overlaps the map's wall cells rows 1-2, cols 2-5; shrink the region to leave the wall out"),
    ({"map": ["..#.", "....", "...."], "cell": 1.0, "size": None, "walls": None, "terrain": None, "start": [2.5, 2.5, 0.0],
      "goals": [[3.5, 0.5]]}, "start: (2.5, 2.5) is in map cell (row 0, col 2), which is a wall ('#')"),
    ({"map": ["....", ".#..", "...."], "cell": 1.0, "size": None, "walls": None, "terrain": None, "start": [0.5, 0.5, 0.0],
      "goals": [[3.5, 0.5], [2.0, 1.0]]}, "goals[1]: (2, 1) is in map cell (row 1, col 1), which is a wall ('#')"),
]


@pytest.mark.parametrize("keys, message", ARENA_ERRORS, ids=[f"{i}" for i in range(len(ARENA_ERRORS))])
def test_arena_refusals_are_one_exact_message(keys, message):
    from qdframe.errors import UserError
    from qdframe_planning.maps.arena import ArenaError, arena_from_dict

    data = arena_dict(**keys) if not isinstance(keys, list) else keys
    with pytest.raises(ArenaError) as err:
        arena_from_dict(data, source="a.yaml")
    assert str(err.value) == f"a.yaml: {message}"
    assert isinstance(err.value, UserError)


def test_arena_edge_values_that_are_accepted():
    from qdframe_planning.maps.arena import arena_from_dict

    arena = arena_from_dict(arena_dict(
        walls=[{"min": [0.0, 0.0], "max": [1.0, 0.5]}, {"min": [3.5, 2.5], "max": [4.0, 3.0]}],  # on the bounds
        terrain=[{"min": [0.0, 0.5], "max": [0.1, 3.0], "size": [0.05, 0.1], "height": [0.02, 0.02], "fill": 1,
                  "seed": 0},  # exactly one spacing wide, touching the wall below it
                 {"min": [0.1, 0.5], "max": [1.0, 1.0], "size": [0.05, 0.05]}],  # touching the region beside it
        start=[0.001, 2.999, -3.0], goals=[[3.999, 0.001]], goal_radius=1e-6))
    assert len(arena.terrain) == 2 and arena.terrain[0].size == (0.05, 0.1) and arena.terrain[0].height == (0.02, 0.02)
    c, h = arena.terrain[0].obstacles()
    assert len(c) == 25 and np.allclose(2 * h[:, 2], 0.02)  # one column of 25 cells, all filled
    assert arena.terrain[1].seed == 0 and arena.terrain[1].fill == 1.0  # the defaults
    assert arena.goal_radius == 1e-6 and arena.start.tolist() == [0.001, 2.999, -3.0]


def test_arena_refusals_of_the_whole_document():
    from qdframe_planning.maps.arena import ArenaError, arena_from_dict

    for data, kind in (([1, 2], "list"), ("size: 3", "str"), (None, "NoneType")):
        with pytest.raises(ArenaError) as err:
            arena_from_dict(data, source="a.yaml")
        assert str(err.value) == f"a.yaml: the arena must be a mapping of keys, got {kind}"
    with pytest.raises(ArenaError) as err:
        arena_from_dict({"size": [1.0, 1.0], "start": [0.5, 0.5, 0], "goals": [[0.5, 0.5]], "walls": [
            {"min": [0.1, 0.1], "max": [0.2, 0.2]}, {"min": [0.4, 0.4], "max": [0.6, 0.6]}]}, source="a.yaml")
    assert str(err.value) == "a.yaml: start: (0.5, 0.5) is inside walls[1]"


def test_arena_walls_beside_a_map_keep_their_heights(tmp_path, monkeypatch):
    from qdframe_planning.maps.arena import arena_from_dict

    arena = arena_from_dict({"map": {"rows": ["#...", "....", "..##"], "cell": 1.0, "height": 0.8},
                             "walls": [{"min": [1.0, 1.0], "max": [2.0, 1.5], "height": 0.3}],
                             "start": [0.5, 0.5, 0.0], "goals": [[3.5, 2.5]]})
    np.testing.assert_array_equal(arena.walls, [[1.0, 1.0, 2.0, 1.5], [0.0, 2.0, 1.0, 3.0], [2.0, 0.0, 4.0, 1.0]])
    np.testing.assert_array_equal(arena.wall_heights, [0.3, 0.8, 0.8])
    # a map file with no base folder: relative to the working folder
    (tmp_path / "m.map").write_text("type octile\nheight 1\nwidth 3\nmap\n.@.\n")
    data = {"map": {"file": str(tmp_path / "m.map"), "cell": 1.0}, "start": [0.5, 0.5, 0.0], "goals": [[2.5, 0.5]]}
    assert arena_from_dict(data).map_cells == (3, 1)
    monkeypatch.chdir(tmp_path)
    assert arena_from_dict({**data, "map": {"file": "m.map", "cell": 2.0}, "goals": [[5.0, 1.0]]}).bounds == (
        0.0, 0.0, 6.0, 2.0)


def test_load_arena_and_map_file(tmp_path):
    import yaml

    from qdframe_planning.maps.arena import ArenaError, load_arena, map_file

    with pytest.raises(ArenaError) as err:
        load_arena(tmp_path / "missing.yaml")
    assert str(err.value) == f"{tmp_path / 'missing.yaml'}: cannot read arena file: No such file or directory"
    p = tmp_path / "a.yaml"
    p.write_text("size: [4, 3\n")
    with pytest.raises(ArenaError) as err:
        load_arena(p)
    assert str(err.value).startswith(f"{p}: not valid YAML: ")
    p.write_text(yaml.safe_dump(arena_dict()))
    arena = load_arena(p)
    assert arena.source == str(p) and arena.walls.shape == (2, 4)
    p.write_text("size: [4, 3]\nstart: [1, 1, 0]\ngoals: [[2, 2]]\ngoal_radius: 1e-1\n")
    assert load_arena(p).goal_radius == 0.1  # 1e-1 is a number (qdframe's YAML)
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "m.map").write_text("type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n")
    p.write_text(yaml.safe_dump({"map": {"file": "maps/m.map", "cell": 0.5}, "start": [0.25, 0.25, 0.0],
                                 "goals": [[1.25, 0.75]]}))
    assert map_file(p) == tmp_path / "maps" / "m.map"
    arena = load_arena(p)  # the map file relative to the arena file's folder
    assert arena.map_cells == (3, 2) and arena.bounds == (0.0, 0.0, 1.5, 1.0)
    assert np.argwhere(arena.map_occupancy().blocked).tolist() == [[0, 1]]
    assert (arena.map_occupancy(0.3).blocked == arena.occupancy((3, 2), 0.3).blocked).all()
    assert arena.map_occupancy(0.3).blocked.sum() > 1
    for text in ("map: ['...']\ncell: 1\n", "map: {rows: ['...'], cell: 1}\n", "size: [1, 1]\n", "- 1\n", "map: [1\n",
                 "map: {file: 3, cell: 1}\n"):
        p.write_text(text)
        assert map_file(p) is None, text
    assert map_file(tmp_path / "nothing.yaml") is None


# --------------------------------------------------------------------------------------------
# gridmap.py: rectangles and boxes of hand-drawn maps, the readers' messages
# --------------------------------------------------------------------------------------------

def test_grid_map_rectangles_of_a_hand_drawn_map():
    from qdframe_planning.maps.gridmap import GridMap

    m = GridMap(("##..#",
                 "##..#",
                 ".T.@@",
                 "GS...",
                 "O...."), 0.5)
    assert m.shape == (5, 5)
    assert (m.blocked == np.array([[1, 1, 0, 0, 1], [1, 1, 0, 0, 1], [0, 1, 0, 1, 1], [0, 0, 0, 0, 0],
                                   [1, 0, 0, 0, 0]], bool)).all()
    # (row0, col0, row1, col1), ends exclusive: runs merged down while the same run goes on
    assert m.rectangles().tolist() == [[0, 0, 2, 2], [0, 4, 2, 5], [2, 1, 3, 2], [2, 3, 3, 5], [4, 0, 5, 1]]
    xs, ys = m.edges((1.0, 2.0, 3.5, 4.5))
    np.testing.assert_allclose(xs, [1.0, 1.5, 2.0, 2.5, 3.0, 3.5])
    np.testing.assert_allclose(ys, [2.0, 2.5, 3.0, 3.5, 4.0, 4.5])
    # row 0 on top: rows 0-1 are y 3.5-4.5
    np.testing.assert_allclose(m.wall_boxes((1.0, 2.0, 3.5, 4.5)), [
        [1.0, 3.5, 2.0, 4.5], [3.0, 3.5, 3.5, 4.5], [1.5, 3.0, 2.0, 3.5], [2.5, 3.0, 3.5, 3.5], [1.0, 2.0, 1.5, 2.5]])
    assert GridMap(("....",), 1.0).rectangles().shape == (0, 4)
    assert GridMap(("....",), 1.0).wall_boxes((0, 0, 4, 1)).shape == (0, 4)
    assert GridMap(("####", "####"), 1.0).rectangles().tolist() == [[0, 0, 2, 4]]
    # a run that changes width starts a new rectangle; the same run below one that ended does too
    assert GridMap(("###.", "##..", "##..", "...."), 1.0).rectangles().tolist() == [[0, 0, 1, 3], [1, 0, 3, 2]]
    assert GridMap(("#.#", "#.#", "...", "#.."), 1.0).rectangles().tolist() == [[0, 0, 2, 1], [0, 2, 2, 3], [3, 0, 4, 1]]


def test_grid_map_blocked_cell_at_includes_the_borders():
    from qdframe_planning.maps.gridmap import GridMap

    m = GridMap(("...", ".#.", "..@"), 1.0)
    bounds = (0.0, 0.0, 3.0, 3.0)  # '#' is x 1-2, y 1-2; '@' is x 2-3, y 0-1
    assert m.blocked_cell_at((1.5, 1.5), bounds) == (1, 1, "#")
    for xy in ((1.0, 1.0), (2.0, 1.5), (1.5, 2.0), (1.0, 1.99)):
        assert m.blocked_cell_at(xy, bounds) == (1, 1, "#"), xy
    assert m.blocked_cell_at((2.5, 0.5), bounds) == (2, 2, "@")
    assert m.blocked_cell_at((3.0, 0.0), bounds) == (2, 2, "@")
    for xy in ((0.99, 1.5), (2.01, 1.5), (1.5, 0.99), (1.5, 2.01), (0.5, 2.5), (2.5, 1.01)):
        assert m.blocked_cell_at(xy, bounds) is None, xy
    r, c, ch = m.blocked_cell_at((1.5, 1.5), (-1.5, -1.5, 1.5, 1.5)) or (None, None, None)
    assert r is None  # with the map centred, x 1.5 is the right column, a free one
    assert m.blocked_cell_at((0.0, 0.0), (-1.5, -1.5, 1.5, 1.5)) == (1, 1, "#")
    assert type(m.blocked_cell_at((1.5, 1.5), bounds)[0]) is int


def test_map_rows_readers_and_their_messages(tmp_path):
    from qdframe_planning.maps.gridmap import MapError, check_rows, parse_rows, read_movingai

    assert parse_rows("..#\n.#.\n") == ("..#", ".#.") and parse_rows(["ab", "cd"]) == ("ab", "cd")
    assert check_rows(["x"]) == ("x",)
    for value, message in (([], "the map is empty"), ("", "the map is empty"), ([""], "the map is empty"),
                           (["...", ".."], "row 1 has 2 characters, row 0 has 3: rows must be of equal length"),
                           (["..", "..", "..."], "row 2 has 3 characters, row 0 has 2: rows must be of equal length"),
                           (3, "must be a list of strings or a block string, one map row each, got 3"),
                           (["..", 3], "must be a list of strings or a block string, one map row each, got ['..', 3]")):
        with pytest.raises(MapError) as err:
            parse_rows(value)
        assert str(err.value) == message and isinstance(err.value, ValueError)
    path = tmp_path / "m.map"
    path.write_text("type octile\nheight 2\nwidth 3\nmap\n.@.\r\n...\ncitation: someone\n")
    assert read_movingai(path) == (".@.", "...")  # carriage returns stripped, lines after the map ignored
    path.write_text("type octile\nheight 2\nwidth 3\nmap\n..X\n.. \n")  # 'X' and ' ' are wall characters too
    assert read_movingai(path) == ("..X", ".. ")
    for text in ("type octile\nheight 2\nwidth 3\nmap\n", "type octile\nheight 2\nwidth 3\n",
                 "type octile\nheight x\nwidth 3\nmap\n...\n", "type octile\nheight 1\nwidth -3\nmap\n...\n",
                 "type octile\nheight 1 2\nwidth 3\nmap\n...\n", "type octile\nheight 1\nwidth 3 4\nmap\n...\n",
                 "type octile\nrows 1\nwidth 3\nmap\n...\n", "type octile\nheight 1\ncols 3\nmap\n...\n",
                 "type octile\nheight 1\nwidth 3\ngrid\n...\n"):
        path.write_text(text)
        with pytest.raises(MapError) as err:
            read_movingai(path)
        lines = text.splitlines()
        if len(lines) >= 4 and lines[:4] == ["type octile", "height 2", "width 3", "map"]:
            assert str(err.value) == f"{path}: the header says height 2, the map has 0 rows"
        else:
            assert str(err.value) == (f"{path}: not a Moving AI octile map (expected the header lines 'type octile', "
                                      f"'height H', 'width W', 'map'; got {lines[:4]!r})")
    path.write_text("type  octile\nheight 1\nwidth 3 \nmap\n...\n")
    assert read_movingai(path) == ("...",)  # the header is read word by word
    path.write_text("type octile\nheight 1\nwidth 4\nmap\n...\n")
    with pytest.raises(MapError) as err:
        read_movingai(path)
    assert str(err.value) == f"{path}: the header says width 4, the rows have 3 characters"
    with pytest.raises(MapError) as err:
        read_movingai(tmp_path / "none.map")
    assert str(err.value) == f"cannot read map file {tmp_path / 'none.map'}: No such file or directory"


# --------------------------------------------------------------------------------------------
# outputs.py: the trajectory document and the summaries' statistics against scipy
# --------------------------------------------------------------------------------------------

def t_half(values):
    """Half width of the 95 % Student-t interval of the mean, from scipy's interval."""
    from scipy import stats

    v = np.asarray(values, float)
    if v.std() == 0:
        return 0.0
    lo, hi = stats.t.interval(0.95, len(v) - 1, loc=v.mean(), scale=stats.sem(v))
    return (hi - lo) / 2


def test_path_length_and_the_astar_optimum_by_hand():
    from qdframe_planning.mpc import Episode
    from qdframe_planning.outputs import astar_optimum, path_length

    assert path_length(np.array([[0.0, 0.0, 1.0], [3.0, 4.0, 2.0], [3.0, 0.0, 0.0]])) == 9.0  # yaw ignored
    assert path_length(np.array([[1.0, 1.0]])) == 0.0 and path_length(np.zeros((0, 2))) == 0.0
    ep = Episode("reached", "", np.array([0.2, 0.1, 0.0]), np.array([3.1, 3.9]),
                 np.array([[0.5, 0.5], [1.5, 0.5], [2.5, 1.5], [3.5, 3.5]]))
    # the path's first and last cells replaced by the real start and goal
    expected = math.hypot(1.3, 0.4) + math.hypot(1.0, 1.0) + math.hypot(0.6, 2.4)
    assert astar_optimum(ep) == pytest.approx(expected, rel=1e-12)
    assert astar_optimum(Episode("unreachable", "", ep.start, ep.goal, None)) is None
    two = Episode("reached", "", np.array([0.2, 0.1, 0.0]), np.array([1.0, 0.1]), np.array([[0.5, 0.5], [1.5, 0.5]]))
    assert astar_optimum(two) == pytest.approx(0.8)


def steps_of(poses, predicted, xs, collisions, energies):
    from qdframe_planning.mpc import Step

    return [Step(a, x, np.array(p, float), np.array(q, float), c, e, 0.01 * (a + 1))
            for a, (p, q, x, c, e) in enumerate(zip(poses, predicted, xs, collisions, energies))]


def test_trajectory_doc_rows_against_hand_computed_values():
    from qdframe_planning.mpc import Episode
    from qdframe_planning.outputs import trajectory_doc
    from qdframe_planning.plan import Variant

    variant = Variant("fast-seed2", {"type": "mcts", "iterations": 300, "expansion": "uniform", "alpha": 0.5},
                      {"type": "fixed", "value": 0.1}, 9, 2, np.array([[3.0, 4.0], [0.0, 0.0]]), group="fast")
    ep1 = Episode("reached", "goal reached in 3 controllers", np.array([0.0, 0.0, 0.0]), np.array([3.0, 4.0]),
                  np.array([[0.25, 0.25], [1.25, 1.25], [2.75, 3.75]]),
                  steps_of([[0.0, 4.0, 0.0], [3.0, 4.0, 0.5], [3.0, 3.9, 1.0]],
                           [[0.0, 3.0, 0.0], [3.0, 4.5, 0.4], [2.7, 3.5, 1.0]], [0.1, 0.1, 0.3], [1, 0, 2],
                           [0.9, 0.9, 0.7]))
    ep2 = Episode("unreachable", "no path", np.array([3.0, 3.9, 1.0]), np.array([0.5, 0.0]), None)
    recs = [[{"wall_contacts": 1, "valid": True, "sim_seconds": 2.0, "execute_seconds": 0.5},
             {"wall_contacts": 0, "valid": False, "sim_seconds": 2.5, "execute_seconds": 0.5},
             {"wall_contacts": 2, "valid": True, "sim_seconds": 1.0, "execute_seconds": 0.5}], []]
    slots = np.array([10, 20, 30, 40])
    doc = trajectory_doc(variant, [ep1, ep2], recs, 12.5, slots)
    assert (doc["variant"], doc["max_steps"], doc["seed"], doc["seconds"]) == ("fast-seed2", 9, 2, 12.5)
    assert doc["planner"] == variant.planner and doc["adaptation"] == {"type": "fixed", "value": 0.1}
    r1, r2 = doc["summary"]
    assert r1 == {
        "variant": "fast-seed2", "group": "fast", "seed": 2, "planner": "mcts", "iterations": 300,
        "expansion": "uniform", "adaptation": "fixed", "goal": [3.0, 4.0], "status": "reached", "steps": 3,
        "path_length": pytest.approx(4.0 + 3.0 + 0.1), "astar_length": pytest.approx(math.hypot(1.25, 1.25) + math.hypot(1.75, 2.75)),  # start, middle cell, goal
        "straight_line": 5.0, "collisions": 3, "wall_contacts": 3, "invalid": 1, "energy": pytest.approx(2.5),
        "mean_x": pytest.approx(0.5 / 3), "plan_seconds_mean": pytest.approx(0.02), "final_distance": pytest.approx(0.1),
        "sim_seconds": 5.5, "prediction_error": pytest.approx(0.5)}  # median of 1.0, 0.5, 0.5
    assert r2["status"] == "unreachable" and r2["steps"] == 0 and r2["astar_length"] is None
    assert r2["path_length"] == 0.0 and r2["mean_x"] is None and r2["plan_seconds_mean"] is None
    assert r2["sim_seconds"] is None and r2["prediction_error"] is None and r2["energy"] == 0.0
    assert r2["final_distance"] == pytest.approx(math.hypot(2.5, 3.9)) and r2["collisions"] == 0
    assert r2["invalid"] == 0 and r2["wall_contacts"] == 0 and r2["straight_line"] == pytest.approx(math.hypot(2.5, 3.9))
    g1, g2 = doc["goals"]
    assert g1["goal"] == [3.0, 4.0] and g1["start"] == [0.0, 0.0, 0.0] and g1["status"] == "reached"
    assert g1["message"] == "goal reached in 3 controllers" and g1["astar_path"] == ep1.astar_path.tolist()
    assert g2["astar_path"] is None and g2["steps"] == [] and g2["message"] == "no path"
    s = g1["steps"][1]
    assert s == {"action": 1, "slot": 20, "swing_x": 0.1, "pose": [3.0, 4.0, 0.5], "predicted_pose": [3.0, 4.5, 0.4],
                 "collisions": 0, "energy": 0.9, "plan_seconds": 0.02, "wall_contacts": 0, "valid": False,
                 "sim_seconds": 2.5, "execute_seconds": 0.5}
    assert [st["slot"] for st in g1["steps"]] == [10, 20, 30]
    # a robot that does not say its simulated time: None, not a partial sum
    recs[0][1]["sim_seconds"] = None
    assert trajectory_doc(variant, [ep1, ep2], recs, 1.0, slots)["summary"][0]["sim_seconds"] is None
    plain_variant = Variant("v", {"type": "astar_follow"}, {"type": "fixed", "value": 0.0}, 5, 0, np.zeros((1, 2)))
    row = trajectory_doc(plain_variant, [ep2], [[]], 1.0, slots)["summary"][0]
    assert "iterations" not in row and "expansion" not in row and row["group"] == "v"


def test_mean_interval_is_scipys_t_interval():
    from qdframe_planning.outputs import mean_interval

    for values in ([1.0, 2.0], [3.0, 5.0, 10.0, 2.0], list(np.random.default_rng(0).normal(5, 2, 9))):
        m, half = mean_interval(values)
        assert m == pytest.approx(np.mean(values), rel=1e-12) and half == pytest.approx(t_half(values), rel=1e-12)
    m, half = mean_interval([4.0])
    assert m == 4.0 and math.isnan(half)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "mean of an empty slice"
        m, half = mean_interval([])
    assert math.isnan(m) and math.isnan(half)
    assert mean_interval([2.0, 2.0]) == (2.0, 0.0)


def summary_row(group, seed, goal, steps, energy, status="reached", path=1.0, astar=1.0, sim=1.0, err=0.1, **kw):
    return {"variant": f"{group}-seed{seed}", "group": group, "seed": seed, "planner": "mcts", "adaptation": "fixed",
            "goal": [goal, 1.0], "status": status, "steps": steps, "path_length": path, "astar_length": astar,
            "straight_line": 1.0, "collisions": 0, "wall_contacts": 0, "energy": energy, "mean_x": 0.1,
            "plan_seconds_mean": 0.5, "sim_seconds": sim, "prediction_error": err, **kw}


def test_group_stats_per_run_sums_against_scipy():
    from qdframe_planning.outputs import group_stats

    # group a: 3 seeds x 2 goals; group b: 2 seeds x 1 goal; group c: one run (left out)
    a = [summary_row("a", 0, 1, 4, 2.0, path=2.0, astar=1.5, sim=3.0, err=0.1),
         summary_row("a", 0, 2, 6, 3.0, "step_cap", path=3.0, astar=2.0, sim=4.0, err=0.3),
         summary_row("a", 1, 1, 5, 2.5, path=2.5, astar=1.5, sim=2.0, err=0.2),
         summary_row("a", 1, 2, 2, 1.0, path=1.0, astar=2.0, sim=1.0, err=0.6),
         summary_row("a", 2, 1, 9, 4.5, "unreachable", path=4.0, astar=1.5, sim=5.0, err=0.5),
         summary_row("a", 2, 2, 1, 0.5, path=0.5, astar=2.0, sim=0.5, err=0.05)]
    b = [summary_row("b", 0, 1, 3, 1.0, astar=None, sim=None), summary_row("b", 1, 1, 5, 2.0, err=None)]
    c = [summary_row("c", 0, 1, 3, 1.0)]
    stats = group_stats(c + a + b)  # a group of one run first: left out, the others still counted
    assert list(stats) == ["a", "b"]
    g = stats["a"]
    assert (g["runs"], g["goals"], g["reached"]) == (3, 6, 4)
    per_run = {  # each seed's run: its two goals
        "reached_fraction": [0.5, 1.0, 0.5], "controllers": [10, 7, 10], "sim_seconds": [7.0, 3.0, 5.5],
        "path_length": [5.0, 3.5, 4.5], "path_ratio": [5.0 / 3.5, 3.5 / 3.5, 4.5 / 3.5], "energy": [5.0, 3.5, 5.0],
        "energy_per_step": [0.5, 0.5, 0.5], "prediction_error": [0.2, 0.4, 0.275]}
    for key, values in per_run.items():
        mean, half = g[key]
        assert mean == pytest.approx(np.mean(values), rel=1e-12), key
        assert half == pytest.approx(t_half(values), rel=1e-9, abs=1e-12), key
    gb = stats["b"]
    assert (gb["runs"], gb["goals"], gb["reached"]) == (2, 2, 2)
    assert gb["sim_seconds"] is None and gb["path_ratio"] is None and gb["prediction_error"] is None
    assert gb["controllers"][0] == 4.0 and gb["controllers"][1] == pytest.approx(t_half([3, 5]))
    # a row without a group is its variant's; no steps: energy per step over max(steps, 1)
    rows = [dict(summary_row("x", s, 1, 0, 2.0 * s)) for s in (1, 2)]
    assert group_stats(rows)["x"]["energy_per_step"][0] == pytest.approx(3.0)
    ungrouped = [{k: v for k, v in summary_row("z", s, 1, 2, 1.0).items() if k != "group"} for s in (0, 1)]
    assert group_stats(ungrouped) == {}  # each row its own variant: runs of one
    assert group_stats([]) == {}


def test_paired_tests_against_scipys_wilcoxon():
    from scipy import stats as sps

    from qdframe_planning.outputs import paired_tests

    rng = np.random.default_rng(9)
    steps_a, steps_b = rng.integers(3, 20, 7), rng.integers(3, 20, 7)
    energy_a, energy_b = rng.uniform(1, 5, 7), rng.uniform(1, 5, 7)
    reached_a, reached_b = [True, True, False, True, True, True, False], [True, False, False, True, False, True, False]
    rows = []
    for s in range(7):
        rows.append(summary_row("first", s, 1, int(steps_a[s]), float(energy_a[s]), "reached" if reached_a[s] else "step_cap"))
        rows.append(summary_row("second", s, 1, int(steps_b[s]), float(energy_b[s]), "reached" if reached_b[s] else "step_cap"))
    rows.append(summary_row("third", 0, 1, 3, 1.0))  # one shared run with the others: no test
    rows.append(summary_row("first", 7, 1, 3, 1.0))  # no partner
    (test,) = paired_tests(rows)
    assert test["groups"] == ["first", "second"] and test["pairs"] == 7
    for metric, a, b in (("controllers", steps_a, steps_b), ("energy", energy_a, energy_b),
                         ("reached", np.array(reached_a, float), np.array(reached_b, float))):
        d = np.asarray(a, float) - np.asarray(b, float)
        assert test[metric]["mean_difference"] == pytest.approx(d.mean(), rel=1e-12)
        assert test[metric]["first_lower"] == int((d < 0).sum())
        assert test[metric]["p"] == pytest.approx(sps.wilcoxon(d).pvalue, rel=1e-12)
    # the third group pairs with both once it shares two runs; groups in the order first seen
    rows.append(summary_row("third", 1, 1, 3, 1.0))
    tests = paired_tests(rows)
    assert [t["groups"] for t in tests] == [["first", "second"], ["first", "third"], ["second", "third"]]
    assert tests[1]["pairs"] == 2 and tests[1]["controllers"]["mean_difference"] == pytest.approx(
        np.mean([steps_a[0] - 3, steps_a[1] - 3]))


def test_paired_tests_fallbacks_and_the_pairs_after_an_unpaired_one():
    import warnings

    from qdframe_planning.outputs import paired_tests

    # rows of an older summary, without groups: each variant is its own group
    rows = [{k: v for k, v in summary_row(name, s, 1, n, 1.0).items() if k != "group"} | {"variant": name}
            for name, s, n in (("x", 0, 4), ("x", 1, 6), ("y", 0, 5), ("y", 1, 5))]
    (test,) = paired_tests(rows)
    assert test["groups"] == ["x", "y"] and test["pairs"] == 2 and test["controllers"]["mean_difference"] == 0.0
    assert test["controllers"]["first_lower"] == 1
    # A pairs with C although A and B share no run
    rows = ([summary_row("A", s, 1, 3 + s, 1.0) for s in (0, 1)] + [summary_row("B", 5, 1, 3, 1.0)]
            + [summary_row("C", s, 1, 5, 1.0) for s in (0, 1)])
    (test,) = paired_tests(rows)
    assert test["groups"] == ["A", "C"] and test["controllers"]["mean_difference"] == -1.5
    # every difference 0: p is 1, with no warning from the signed-rank test on nothing
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        (test,) = paired_tests([summary_row(g, s, 1, 4, 2.0) for g in ("u", "v") for s in (0, 1, 2)])
    assert test["controllers"] == {"mean_difference": 0.0, "first_lower": 0, "p": 1.0}


def test_the_markdown_tables_line_by_line():
    from qdframe_planning.outputs import group_table, summary_markdown

    rows = [summary_row("a", 0, 1, 4, 2.0, path=2.0, astar=1.5, sim=3.0, err=0.25),
            summary_row("a", 1, 1, 6, 3.0, "step_cap", path=3.0, astar=2.0, sim=5.0, err=0.75),
            summary_row("b", 0, 1, 5, 2.5), summary_row("b", 1, 1, 5, 2.5)]
    tests = [{"groups": ["a", "b"], "pairs": 2, "controllers": {"mean_difference": 0.0, "first_lower": 1, "p": 1.0},
              "energy": {"mean_difference": 0.0, "first_lower": 1, "p": 0.5},
              "reached": {"mean_difference": -0.5, "first_lower": 1, "p": 1.0}}]
    md = summary_markdown({"name": "demo", "plan": "p.yaml", "arena": "a.yaml", "repertoire": "r", "actions": 2,
                           "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": rows, "tests": tests})
    h = {k: t_half(v) for k, v in {"c": [4, 6], "s": [3, 5], "p": [2, 3], "r": [1.5, 1.5], "e": [2, 3],
                                   "eps": [0.5, 0.5], "err": [0.25, 0.75], "f": [1, 0]}.items()}
    expected = [
        "# demo", "",
        "plan `p.yaml`, arena `a.yaml`, repertoire `r` (2 controllers), robot `rover` (radius 0.100 m)", "",
        "| variant | planner | adaptation | goal | status | controllers | path m | A* m | straight m "
        "| collisions | wall contacts | energy | mean x | plan s / step |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        "| a-seed0 | mcts | fixed | (1, 1) | reached | 4 | 2.00 | 1.50 | 1.00 | 0 | 0 | 2.00 | 0.10 | 0.500 |",
        "| a-seed1 | mcts | fixed | (1, 1) | step_cap | 6 | 3.00 | 2.00 | 1.00 | 0 | 0 | 3.00 | 0.10 | 0.500 |",
        "| b-seed0 | mcts | fixed | (1, 1) | reached | 5 | 1.00 | 1.00 | 1.00 | 0 | 0 | 2.50 | 0.10 | 0.500 |",
        "| b-seed1 | mcts | fixed | (1, 1) | reached | 5 | 1.00 | 1.00 | 1.00 | 0 | 0 | 2.50 | 0.10 | 0.500 |",
        "", "| variant | reached | controllers | collisions | wall contacts | energy |", "|---|---|---|---|---|---|",
        "| a-seed0 | 1/1 | 4 | 0 | 0 | 2.00 |", "| a-seed1 | 0/1 | 6 | 0 | 0 | 3.00 |",
        "| b-seed0 | 1/1 | 5 | 0 | 0 | 2.50 |", "| b-seed1 | 1/1 | 5 | 0 | 0 | 2.50 |",
        "", "Over seeds (per run: all its goals; mean ± 95 % t-interval half width):", "",
        "| group | runs | goals reached | reached per run | controllers | simulated s | path m "
        "| path / A* | energy | energy per step | prediction error m |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
        f"| a | 2 | 1/2 | 0.50 ± {h['f']:.2f} | 5.0 ± {h['c']:.1f} | 4 ± {h['s']:.0f} | 2.50 ± {h['p']:.2f} "
        f"| 1.42 ± {t_half([2 / 1.5, 1.5]):.2f} | 2.5 ± {h['e']:.1f} | 0.50 ± 0.00 | 0.500 ± {h['err']:.3f} |",
        "| b | 2 | 2/2 | 1.00 ± 0.00 | 5.0 ± 0.0 | 1 ± 0 | 1.00 ± 0.00 | 1.00 ± 0.00 | 2.5 ± 0.0 | 0.50 ± 0.00 "
        "| 0.100 ± 0.000 |",
        "", "Variant against variant, run for run (the same repertoire and planner seed): mean difference first "
        "minus second, the pairs the first is lower on, two-sided Wilcoxon signed-rank p:", "",
        "| first | second | pairs | controllers | energy | goals reached (share) |", "|---|---|---|---|---|---|",
        "| a | b | 2 | +0.00, lower on 1, p 1 | +0.00, lower on 1, p 0.5 | -0.50, lower on 1, p 1 |"]
    assert md.splitlines() == expected
    assert group_table(rows, "Per seed")[1].startswith("Per seed (per run: ")
    # a metric that is not a number shows as nan
    odd = [summary_row("n", s, 1, 4, float("nan"), err=float("nan")) for s in (0, 1)]
    line = group_table(odd)[-1]
    assert line == "| n | 2 | 2/2 | 1.00 ± 0.00 | 4.0 ± 0.0 | 1 ± 0 | 1.00 ± 0.00 | 1.00 ± 0.00 | nan | nan | nan |"


def test_summary_markdown_lines_by_hand():
    from qdframe_planning.outputs import summary_markdown

    rows = [summary_row("a", 0, 1, 4, 2.0, path=2.0, astar=1.5),
            summary_row("a", 1, 1, 6, 3.5, "step_cap", path=3.25, astar=None, collisions=2, wall_contacts=1,
                        mean_x=None, plan_seconds_mean=0.1234)]
    md = summary_markdown({"name": "demo", "plan": "p.yaml", "arena": "a.yaml", "repertoire": "runs/x",
                           "actions": 12, "robot": {"type": "rover"}, "robot_radius": 0.15, "rows": rows,
                           "tests": []})
    lines = md.splitlines()
    assert lines[:4] == ["# demo", "", "plan `p.yaml`, arena `a.yaml`, repertoire `runs/x` (12 controllers), robot "
                         "`rover` (radius 0.150 m)", ""]
    assert "| a-seed0 | mcts | fixed | (1, 1) | reached | 4 | 2.00 | 1.50 | 1.00 | 0 | 0 | 2.00 | 0.10 | 0.500 |" in lines
    assert "| a-seed1 | mcts | fixed | (1, 1) | step_cap | 6 | 3.25 | - | 1.00 | 2 | 1 | 3.50 | - | 0.123 |" in lines
    assert "| a-seed0 | 1/1 | 4 | 0 | 0 | 2.00 |" in lines and "| a-seed1 | 0/1 | 6 | 2 | 1 | 3.50 |" in lines
    # the group over its two seeds, with scipy's interval
    group_line = f"| a | 2 | 1/2 | 0.50 ± {t_half([1, 0]):.2f} | 5.0 ± {t_half([4, 6]):.1f} | 1 ± 0 | "
    assert group_line in md and lines[-1].startswith(group_line) and lines[-1].endswith(" | 0.100 ± 0.000 |")
    assert md.endswith("\n") and "Variant against variant" not in md


def test_pooled_summary_between_repertoires_against_scipy():
    from qdframe_planning.outputs import between_repertoires, group_stats, pooled_markdown, pooled_summary

    def summary(name, steps):
        rows = [summary_row("g", s, 1, n, float(n)) for s, n in enumerate(steps)]
        return {"name": "plan", "plan": "p.yaml", "arena": "a.yaml", "repertoire": f"/runs/{name}", "actions": len(steps),
                "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": rows, "groups": group_stats(rows)}

    summaries = {"seed0": summary("seed0", [4, 6]), "seed1": summary("seed1", [10, 12, 14]),
                 "seed2": summary("seed2", [3, 5])}
    pooled = pooled_summary(summaries)
    assert pooled["repertoires"] == {"seed0": "/runs/seed0", "seed1": "/runs/seed1", "seed2": "/runs/seed2"}
    assert pooled["actions"] == {"seed0": 2, "seed1": 3, "seed2": 2} and pooled["name"] == "plan"
    assert [r["variant"] for r in pooled["rows"]] == ["seed0/g-seed0", "seed0/g-seed1", "seed1/g-seed0",
                                                      "seed1/g-seed1", "seed1/g-seed2", "seed2/g-seed0", "seed2/g-seed1"]
    assert [r["repertoire"] for r in pooled["rows"]] == ["seed0"] * 2 + ["seed1"] * 3 + ["seed2"] * 2
    all_steps = [4, 6, 10, 12, 14, 3, 5]
    g = pooled["groups"]["g"]
    assert g["runs"] == 7 and g["controllers"] == pytest.approx([np.mean(all_steps), t_half(all_steps)])
    assert pooled["per_repertoire"]["seed1"]["g"]["controllers"] == pytest.approx([12.0, t_half([10, 12, 14])])
    means = [5.0, 12.0, 4.0]  # each repertoire once, by its runs' mean
    between = pooled["between_repertoires"]["g"]
    assert between["repertoires"] == 3 and "runs" not in between and "goals" not in between and "reached" not in between
    assert between["controllers"] == pytest.approx([np.mean(means), t_half(means)])
    assert between["energy"] == pytest.approx([np.mean(means), t_half(means)])
    assert between["sim_seconds"] == (1.0, 0.0)  # every run simulated 1 s
    # the same seeds on different repertoires are different runs: no pairs between repertoires
    assert pooled["tests"] == []
    assert between_repertoires({"only": summaries["seed0"]["groups"]}) == {}
    partial = between_repertoires({"r0": {"g": {"runs": 2, "x": (1.0, 0.5)}, "h": {"x": (2.0, 0.1)}},
                                   "r1": {"g": {"runs": 2, "x": (3.0, 0.5)}}})
    assert partial == {"g": {"repertoires": 2, "x": pytest.approx((2.0, t_half([1.0, 3.0])))}}
    assert between_repertoires({"r0": {"g": {"x": None}}, "r1": {"g": {"x": (3.0, 0.5)}}}) == {
        "g": {"repertoires": 2, "x": None}}
    md = pooled_markdown(pooled)
    lines = md.splitlines()
    assert lines[0] == "# plan" and lines[2] == ("plan `p.yaml`, arena `a.yaml`, robot `rover` (radius 0.100 m), on 3 "
                                                 "repertoires (each run's rows in NAME/summary.md):")
    assert "- seed1: `/runs/seed1` (3 controllers)" in lines
    assert any(line.startswith("Over the 3 repertoires and their seeds (per run") for line in lines)
    assert f"| g | 3 | 1.00 ± 0.00 | 7.0 ± {t_half(means):.1f} | " in md  # between: 3 repertoires
    assert any(line.startswith("| seed1: g | 3 | 3/3 |") for line in lines) and md.endswith("\n")


def test_pooled_tests_pair_runs_within_each_repertoire():
    from scipy import stats as sps

    from qdframe_planning.outputs import group_stats, pooled_markdown, pooled_summary

    def summary(name, g_steps, h_steps):
        rows = ([summary_row("g", s, 1, n, 1.0) for s, n in enumerate(g_steps)]
                + [summary_row("h", s, 1, n, 2.0, "step_cap") for s, n in enumerate(h_steps)])
        return {"name": "plan", "plan": "p.yaml", "arena": "a.yaml", "repertoire": f"/runs/{name}", "actions": 5,
                "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": rows, "groups": group_stats(rows)}

    pooled = pooled_summary({"r0": summary("r0", [4, 6], [5, 9]), "r1": summary("r1", [7, 3], [8, 8])})
    (test,) = pooled["tests"]
    d = np.array([4 - 5, 6 - 9, 7 - 8, 3 - 8], float)  # (r0, seed 0), (r0, seed 1), (r1, seed 0), (r1, seed 1)
    assert test["groups"] == ["g", "h"] and test["pairs"] == 4
    assert test["controllers"] == {"mean_difference": pytest.approx(d.mean()), "first_lower": 4,
                                   "p": pytest.approx(sps.wilcoxon(d).pvalue)}
    assert test["reached"]["mean_difference"] == 1.0 and test["reached"]["first_lower"] == 0
    assert test["energy"] == {"mean_difference": -1.0, "first_lower": 4, "p": pytest.approx(sps.wilcoxon([-1.0] * 4).pvalue)}
    md = pooled_markdown(pooled)
    p = test["controllers"]["p"]
    assert (f"| g | h | 4 | {d.mean():+.2f}, lower on 4, p {p:.2g} | -1.00, lower on 4, p "
            f"{test['energy']['p']:.2g} | +1.00, lower on 0, p {test['reached']['p']:.2g} |") in md
    assert "Variant against variant, run for run (the same repertoire and planner seed)" in md
    between = pooled["between_repertoires"]
    assert set(between) == {"g", "h"} and between["h"]["reached_fraction"] == (0.0, 0.0)
    assert f"| h | 2 | 0.00 ± 0.00 | 7.5 ± {t_half([7.0, 8.0]):.1f} | 1.00 ± 0.00 | 2.0 ± 0.0 | " in md


def test_pooled_markdown_line_by_line():
    from qdframe_planning.outputs import between_repertoires, group_stats, pooled_markdown, pooled_summary

    def summary(name, g_steps, h_steps):
        rows = ([summary_row("g", s, 1, n, 1.0) for s, n in enumerate(g_steps)]
                + [summary_row("h", s, 1, n, 2.0, "step_cap") for s, n in enumerate(h_steps)])
        return {"name": "plan", "plan": "p.yaml", "arena": "a.yaml", "repertoire": f"/runs/{name}", "actions": 5,
                "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": rows, "groups": group_stats(rows)}

    steps = {("r0", "g"): [4, 6], ("r0", "h"): [5, 9], ("r1", "g"): [7, 3], ("r1", "h"): [8, 8]}
    pooled = pooled_summary({r: summary(r, steps[r, "g"], steps[r, "h"]) for r in ("r0", "r1")})

    def ci(values, fmt="{:.2f}"):
        return f"{fmt.format(np.mean(values))} ± {fmt.format(t_half(values))}"

    def group_line(name, runs, reached, c, energy):
        n = len(c)
        eps = [energy / k for k in c]
        return (f"| {name} | {n} | {reached}/{n} | {ci([reached / n] * n)} | {ci(c, '{:.1f}')} | 1 ± 0 | 1.00 ± 0.00 "
                f"| 1.00 ± 0.00 | {ci([energy] * n, '{:.1f}')} | {ci(eps)} | 0.100 ± 0.000 |")

    def between_line(name, reached, cs, energy):
        means = [np.mean(c) for c in cs]
        eps = [np.mean([energy / k for k in c]) for c in cs]
        return (f"| {name} | 2 | {ci([reached, reached])} | {ci(means, '{:.1f}')} | 1.00 ± 0.00 | "
                f"{ci([energy, energy], '{:.1f}')} | {ci(eps)} | 0.100 ± 0.000 |")

    header = ("| group | runs | goals reached | reached per run | controllers | simulated s | path m "
              "| path / A* | energy | energy per step | prediction error m |")
    t = pooled["tests"][0]
    expected = [
        "# plan", "", "plan `p.yaml`, arena `a.yaml`, robot `rover` (radius 0.100 m), on 2 repertoires (each run's rows "
        "in NAME/summary.md):", "", "- r0: `/runs/r0` (5 controllers)", "- r1: `/runs/r1` (5 controllers)",
        "", "Over the 2 repertoires and their seeds (per run: all its goals; mean ± 95 % t-interval half width):", "",
        header, "|---|---|---|---|---|---|---|---|---|---|---|",
        group_line("g", 4, 4, [4, 6, 7, 3], 1.0), group_line("h", 4, 0, [5, 9, 8, 8], 2.0),
        "", "Between the repertoires (each counted once, by the mean of its runs; mean ± 95 % t-interval half width "
        "over the repertoires):", "",
        "| group | repertoires | reached per run | controllers | path / A* | energy | energy per step "
        "| prediction error m |", "|---|---|---|---|---|---|---|---|",
        between_line("g", 1.0, [[4, 6], [7, 3]], 1.0), between_line("h", 0.0, [[5, 9], [8, 8]], 2.0),
        "", "Variant against variant, run for run (the same repertoire and planner seed): mean difference first "
        "minus second, the pairs the first is lower on, two-sided Wilcoxon signed-rank p:", "",
        "| first | second | pairs | controllers | energy | goals reached (share) |", "|---|---|---|---|---|---|",
        f"| g | h | 4 | -2.50, lower on 4, p {t['controllers']['p']:.2g} | -1.00, lower on 4, p {t['energy']['p']:.2g} "
        f"| +1.00, lower on 0, p {t['reached']['p']:.2g} |",
        "", "Per repertoire, over its seeds (per run: all its goals; mean ± 95 % t-interval half width):", "",
        header, "|---|---|---|---|---|---|---|---|---|---|---|",
        group_line("r0: g", 2, 2, [4, 6], 1.0), group_line("r0: h", 2, 0, [5, 9], 2.0),
        group_line("r1: g", 2, 2, [7, 3], 1.0), group_line("r1: h", 2, 0, [8, 8], 2.0)]
    assert pooled_markdown(pooled).splitlines() == expected
    # the groups in the first repertoire's order, its metrics' keys
    a = {"g": {"runs": 2, "x": (1.0, 0.1)}, "h": {"runs": 2, "x": (2.0, 0.1)}}
    b = {"h": {"runs": 2, "x": (4.0, 0.1)}, "g": {"runs": 2, "x": (3.0, 0.1)}}
    assert list(between_repertoires({"r0": a, "r1": b})) == ["g", "h"]
    assert list(between_repertoires({"r0": b, "r1": a})) == ["h", "g"]


def test_plain_makes_json_and_yaml_plain(tmp_path):
    from pathlib import Path

    from qdframe_planning.outputs import plain

    value = {1: np.arange(3), "t": (np.float64(1.5), np.int64(2), [np.array([[1.0]])]), "p": Path("a/b"), "s": "x",
             "n": None, "b": True}
    out = plain(value)
    assert out == {"1": [0, 1, 2], "t": [1.5, 2, [[[1.0]]]], "p": "a/b", "s": "x", "n": None, "b": True}
    assert type(out["t"][0]) is float and type(out["t"][1]) is int and type(out["t"]) is list
    assert json.loads(json.dumps(out)) == out


# --------------------------------------------------------------------------------------------
# runner.py: a plan's run with the rover's controllers executed exactly as the repertoire says
# --------------------------------------------------------------------------------------------

ROBOT_PLUGIN = '''
"""A test robot: the rover's controllers land exactly where the repertoire says; a swing above
trip_above trips 5 times (5 collisions); energy 1 - swing; 2 s simulated per controller."""
import numpy as np

from qdframe.plugins import hookimpl
from qdframe.storage.results import load_archive
from qdframe.robot import Robot, Step, run_task


class ExactRover(Robot):
    adaptable = {"swing_height": (0.0, 0.4), "speed": (0.0, 2.0)}
    built, closed = [], []

    def __init__(self, *, walks: str, radius: float = 0.15, trip_above: float = 0.25):
        run_task(walks, ["rover"])
        if radius <= 0:
            raise ValueError(f"radius must be > 0, got {radius}")
        self.radius, self.trip_above = radius, trip_above
        a = load_archive(walks)
        self.moves = {tuple(g): (d[0], d[1], y) for g, d, y in zip(a["genome"], a["descriptor"], a["yaw"])}

    def build(self, walls, obstacles):
        ExactRover.built.append((walls, obstacles))

    def execute(self, genome, pose, swing_height=0.0):
        dx, dy, dyaw = self.moves[tuple(genome)]
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        end = np.array([x + c * dx - s * dy, y + s * dx + c * dy, yaw + dyaw])
        return Step(pose=end, collisions=5 * int(swing_height > self.trip_above), wall_contacts=0, valid=True,
                    energy=1.0 - swing_height, seconds=2.0)

    def close(self):
        ExactRover.closed.append(True)


@hookimpl
def qdframe_register(registry):
    registry.add("robot", "exact_rover", ExactRover)
'''


@pytest.fixture(scope="module")
def rover_run(tmp_path_factory):
    import sys

    from rover_case import HERE, ROVER, make_rover_run

    folder = tmp_path_factory.mktemp("oracle_plugin")
    (folder / "oracle_rover.py").write_text(ROBOT_PLUGIN)
    added = [str(folder), str(HERE), str(ROVER)]
    sys.path[:0] = added
    yield make_rover_run(tmp_path_factory.mktemp("rover") / "run")
    for p in added:
        sys.path.remove(p)


def exact_plan(tmp_path, run, **keys):
    from rover_case import plan_file

    keys = {"plugins": ["rover_plugin", "astar_follower", "oracle_rover"],
            "robot": {"type": "exact_rover", "walks": "${repertoire}"}, "adaptation": {"type": "gp_ucb"}, **keys}
    return plan_file(tmp_path, run, **keys)


def compose(pose, move):
    """The pose after a move (dx, dy, dyaw) in the robot's frame, written out with cos and sin."""
    x, y, yaw = pose
    dx, dy, dyaw = move
    return [x + math.cos(yaw) * dx - math.sin(yaw) * dy, y + math.sin(yaw) * dx + math.cos(yaw) * dy, yaw + dyaw]


def test_border_solids_are_four_thin_boxes_just_outside_the_arena():
    from qdframe_planning.maps.arena import arena_from_dict
    from qdframe_planning.runner import BORDER_HEIGHT, BORDER_THICKNESS, border_solids

    assert (BORDER_THICKNESS, BORDER_HEIGHT) == (0.1, 0.5)
    arena = arena_from_dict({"size": [4.0, 3.0], "origin": "centre", "start": [0, 0, 0], "goals": [[1, 1]]})
    boxes = [(np.asarray(c), np.asarray(h)) for c, h in border_solids(arena)]
    expected = [([0, -1.55, 0.25], [2.1, 0.05, 0.25]), ([0, 1.55, 0.25], [2.1, 0.05, 0.25]),
                ([-2.05, 0, 0.25], [0.05, 1.6, 0.25]), ([2.05, 0, 0.25], [0.05, 1.6, 0.25])]
    for (c, h), (ec, eh) in zip(boxes, expected):
        np.testing.assert_allclose(c, ec, atol=1e-12)
        np.testing.assert_allclose(h, eh, atol=1e-12)
    corner = arena_from_dict({"size": [4.0, 3.0], "start": [1, 1, 0], "goals": [[2, 2]]})
    lo = np.array([c - h for c, h in border_solids(corner)])
    hi = np.array([c + h for c, h in border_solids(corner)])
    assert hi[0, 1] == pytest.approx(0.0) and lo[1, 1] == pytest.approx(3.0)
    assert hi[2, 0] == pytest.approx(0.0) and lo[3, 0] == pytest.approx(4.0)
    assert lo[:, 2] == pytest.approx([0.0] * 4) and hi[:, 2] == pytest.approx([0.5] * 4)


def test_recording_policy_keeps_a_copy_of_a_gp_model_before_each_suggestion():
    from qdframe_planning.adapt.adaptations import FixedSwing, GPUCB
    from qdframe_planning.runner import RecordingPolicy

    rec = RecordingPolicy(GPUCB())
    xs = []
    for hits in (0, 4, 4, 0):
        xs.append(rec.suggest())
        rec.observe(xs[-1], hits)
    assert len(rec.snapshots) == 4 and [len(s.observations[0]) for s in rec.snapshots] == [0, 1, 2, 3]
    assert rec.snapshots[1].observations[0].tolist() == [xs[0]]
    assert len(rec.inner.observations[0]) == 4 and [s.suggest() for s in rec.snapshots] == xs
    fixed = RecordingPolicy(FixedSwing(0.3))
    assert fixed.suggest() == 0.3 and fixed.snapshots == []
    fixed.observe(0.3, 1)


def test_adapted_parameter_and_its_refusals():
    from types import SimpleNamespace

    from qdframe_planning.plan import PlanError
    from qdframe_planning.runner import adapted_parameter

    def plan(*types):
        return SimpleNamespace(variants=[SimpleNamespace(adaptation={"type": t}) for t in types], source="p.yaml",
                               robot={"type": "bot"})

    robot = SimpleNamespace
    assert adapted_parameter(plan("gp_ucb"), robot(adaptable={"speed": (0, 1), "swing_height": (0.0, 0.4)})) == \
        "swing_height"
    assert adapted_parameter(plan("gp_ucb", "fixed"), robot(adaptable={"lift": (-1.0, 1.0)})) == "lift"
    assert adapted_parameter(plan("fixed"), robot(adaptable={})) is None
    assert adapted_parameter(plan("fixed"), robot()) is None and adapted_parameter(plan("fixed"), robot(adaptable=None)) is None
    for p, r, message in (
            (plan("fixed", "gp_ucb"), robot(adaptable={}),
             "p.yaml: adaptation: robot bot has no adaptable parameter; use adaptation: {type: fixed, value: 0}"),
            (plan("min_swing"), robot(), "p.yaml: adaptation: robot bot has no adaptable parameter; use adaptation: "
                                         "{type: fixed, value: 0}"),
            (plan("fixed"), robot(adaptable={"a": (0, 1), "b": (0, 1)}),
             "p.yaml: robot bot adapts a, b: the adaptations set one parameter, swing_height or a robot's only one"),
            (plan("fixed"), robot(adaptable={"lift": (0.1, 1.0)}),
             "p.yaml: robot bot's lift spans [0.1, 1.0]; the adaptations pick values in [0, 0.4]"),
            (plan("fixed"), robot(adaptable={"swing_height": (0.0, 0.39), "b": (0, 1)}),
             "p.yaml: robot bot's swing_height spans [0.0, 0.39]; the adaptations pick values in [0, 0.4]")):
        with pytest.raises(PlanError) as err:
            adapted_parameter(p, r)
        assert str(err.value) == message
    assert adapted_parameter(plan("fixed"), robot(adaptable={"lift": (0.0, 0.4)})) == "lift"


def test_make_robot_names_the_robot_key_in_its_refusals(tmp_path, rover_run):
    from qdframe_planning.plan import PlanError, load_plan
    from qdframe_planning.runner import make_robot

    plan = load_plan(exact_plan(tmp_path, rover_run))
    robot = make_robot(plan)
    assert robot.radius == 0.15 and robot.trip_above == 0.25 and len(robot.moves) > 100
    plan.robot = {**plan.robot, "radius": -1.0}
    with pytest.raises(PlanError) as err:
        make_robot(plan)
    assert str(err.value) == f"{plan.source}: robot: exact_rover refused its parameters: radius must be > 0, got -1.0"
    plan.robot = {"type": "exact_rover", "walks": str(tmp_path)}
    with pytest.raises(PlanError) as err:
        make_robot(plan)
    assert str(err.value) == f"{plan.source}: robot: {tmp_path}: not a qdframe run folder (no run.json)"


def test_run_plan_executes_the_repertoire_and_records_every_controller(tmp_path, rover_run, monkeypatch):
    import yaml

    from qdframe_planning import runner
    from qdframe_planning.plan import load_plan
    from qdframe_planning.repertoire import load_actions

    figures = []
    monkeypatch.setattr(runner, "write_figures", lambda *a: figures.append(a))
    from oracle_rover import ExactRover

    ExactRover.built.clear()
    ExactRover.closed.clear()
    plan = load_plan(exact_plan(tmp_path, rover_run, goals=[[3.3, 0.7], [3.3, 3.4]], max_steps=30))
    lines = []
    out = tmp_path / "out"
    summary = runner.run_plan(plan, out, log=lines.append)
    actions, _, slots = load_actions(rover_run, with_slots=True)
    by_slot = dict(zip(slots.tolist(), actions))
    traj = json.loads((out / "main" / "trajectory.json").read_text())
    assert traj["planner"] == {"type": "astar_follow", "lookahead": 1} and traj["adaptation"]["type"] == "gp_ucb"
    g1, g2 = traj["goals"]
    assert g1["start"] == [0.6, 0.6, 0.0] and g2["start"] == g1["steps"][-1]["pose"]  # on from where it ended
    n = 0
    for g in (g1, g2):
        assert g["status"] == "reached", g["message"]
        pose = g["start"]
        for s in g["steps"]:
            n += 1
            assert s["slot"] == int(slots[s["action"]])
            pose = compose(pose, by_slot[s["slot"]])
            assert s["pose"] == pytest.approx(pose, abs=1e-9)
            assert s["collisions"] == 5 * int(s["swing_x"] > 0.25) and s["energy"] == pytest.approx(1.0 - s["swing_x"])
            assert s["sim_seconds"] == 2.0 and s["wall_contacts"] == 0 and s["valid"] is True
            assert 0.0 <= s["execute_seconds"] < 60
    assert len({s["swing_x"] for g in (g1, g2) for s in g["steps"]}) > 1  # GP-UCB moved the swing
    # the world: the arena's wall and the four border boxes, no terrain; built once, closed once
    ((walls, obstacles),) = ExactRover.built
    assert obstacles == [] and len(walls) == 5 and ExactRover.closed == [True]
    assert np.allclose(walls[0][0], [2.0, 1.3, 0.25])
    assert np.allclose(walls[0][1], [0.2, 1.3, 0.25])
    assert np.allclose(walls[1][0], [2.0, -0.05, 0.25]) and np.allclose(walls[4][0], [4.05, 2.0, 0.25])
    # the summary, as returned and as written
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(runner.plain(summary)))
    assert summary["name"] == "plan" and summary["plan"] == plan.source and summary["arena"] == str(plan.arena_path)
    assert summary["repertoire"] == str(rover_run) and summary["actions"] == len(actions)
    assert summary["robot"] == {"type": "exact_rover", "walks": str(rover_run), "radius": 0.15, "trip_above": 0.25}
    assert summary["robot_radius"] == 0.15 and 0 <= summary["build_seconds"] < 60  # seconds it took
    assert isinstance(traj["seconds"], float) and 0 < traj["seconds"] < 60
    assert summary["rows"] == traj["summary"] and [r["steps"] for r in summary["rows"]] == [len(g1["steps"]),
                                                                                           len(g2["steps"])]
    assert [r["sim_seconds"] for r in summary["rows"]] == [2.0 * len(g1["steps"]), 2.0 * len(g2["steps"])]
    assert summary["groups"] == {} and summary["tests"] == []
    assert (out / "summary.md").read_text().startswith("# plan\n")
    written = yaml.safe_load((out / "plan.yaml").read_text())
    assert written == json.loads(json.dumps(runner.plain(plan.raw))) and list(written) == list(plan.raw)  # in order
    # the log: one line per controller and per goal
    first = g1["steps"][0]
    assert lines[0] == (f"plan/main: controller 1: action {first['action']}, x {first['swing_x']:.2f}, pose "
                        f"({first['pose'][0]:.2f}, {first['pose'][1]:.2f}, {first['pose'][2]:.2f}), "
                        f"{first['collisions']} collisions, 0 wall contacts")
    assert lines[len(g1["steps"])] == f"plan/main: goal (3.3, 0.7): reached, goal reached in {len(g1['steps'])} controllers"
    assert len(lines) == n + 2 and lines[-1].startswith("plan/main: goal (3.3, 3.4): reached")
    assert lines[n].startswith(f"plan/main: controller {n}: ")
    (fig,) = figures
    assert fig[0] is plan and set(fig[1]) == {"main"} and len(fig[1]["main"]) == 2 and fig[3] == out
    assert len(fig[2]["main"].snapshots) == n  # a GP model before every controller
    quiet = []
    runner.run_plan(plan, tmp_path / "quiet", progress=False, log=quiet.append)
    assert quiet == []


def test_run_plan_from_the_start_without_border_walls_over_seeds(tmp_path, rover_run, monkeypatch):
    from qdframe_planning import runner
    from qdframe_planning.plan import load_plan

    monkeypatch.setattr(runner, "write_figures", lambda *a: None)
    from oracle_rover import ExactRover

    ExactRover.built.clear()
    plan = load_plan(exact_plan(tmp_path, rover_run, goals=[[3.3, 0.7], [1.0, 3.0]], from_start=True,
                                border_walls=False, seed=None, seeds=[0, 1], max_steps=30,
                                adaptation={"type": "fixed", "value": 0.3},
                                variants=[{"name": "a"}, {"name": "b", "adaptation": {"type": "fixed", "value": 0.1}}]))
    summary = runner.run_plan(plan, tmp_path / "out", progress=False)
    ((walls, _),) = ExactRover.built
    assert len(walls) == 1  # the arena's wall only
    assert [r["variant"] for r in summary["rows"]] == ["a-seed0", "a-seed0", "a-seed1", "a-seed1", "b-seed0",
                                                       "b-seed0", "b-seed1", "b-seed1"]
    for name in ("a-seed0", "b-seed1"):
        traj = json.loads((tmp_path / "out" / name / "trajectory.json").read_text())
        assert [g["start"] for g in traj["goals"]] == [[0.6, 0.6, 0.0]] * 2  # every goal from the arena's start
    a = [r for r in summary["rows"] if r["group"] == "a"]
    assert all(r["collisions"] == 5 * r["steps"] for r in a)  # x = 0.3 trips every time
    assert all(r["collisions"] == 0 for r in summary["rows"] if r["group"] == "b")
    assert set(summary["groups"]) == {"a", "b"} and summary["groups"]["a"]["runs"] == 2
    (test,) = summary["tests"]
    assert test["groups"] == ["a", "b"] and test["pairs"] == 2
    assert test["energy"]["mean_difference"] == pytest.approx(-0.2 * np.mean(
        [sum(r["steps"] for r in a if r["seed"] == s) for s in (0, 1)]))


def test_run_plan_keeps_the_plan_as_written_caps_each_goal_and_reruns_in_place(tmp_path, rover_run, monkeypatch):
    from types import SimpleNamespace

    import yaml

    from qdframe_planning import runner
    from qdframe_planning.plan import load_plan

    monkeypatch.setattr(runner, "write_figures", lambda *a: None)
    plan_path = exact_plan(tmp_path, rover_run, max_steps=3, adaptation={"type": "fixed", "value": 0.0})
    raw = yaml.safe_load(plan_path.read_text())
    unsorted = {k: raw[k] for k in sorted(raw, reverse=True)}  # keys in the file's own order, not sorted
    plan_path.write_text(yaml.safe_dump(unsorted, sort_keys=False))
    plan = load_plan(plan_path)
    out = tmp_path / "out"
    summary = runner.run_plan(plan, out, progress=False)
    assert list(yaml.safe_load((out / "plan.yaml").read_text())) == list(unsorted)
    (row,) = summary["rows"]
    assert row["status"] == "step_cap" and row["steps"] == 3  # the variant's max_steps, not the default 50
    # a robot whose steps do not say their simulated time: None
    from oracle_rover import ExactRover

    real = ExactRover.execute

    def without_seconds(self, genome, pose, **kw):
        st = real(self, genome, pose, **kw)
        return SimpleNamespace(pose=st.pose, collisions=st.collisions, wall_contacts=st.wall_contacts, valid=st.valid,
                               energy=st.energy)

    monkeypatch.setattr(ExactRover, "execute", without_seconds)
    summary = runner.run_plan(plan, out, progress=False)  # again into the same folder: replaced
    assert summary["rows"][0]["sim_seconds"] is None
    traj = json.loads((out / "main" / "trajectory.json").read_text())
    assert [st["sim_seconds"] for st in traj["goals"][0]["steps"]] == [None] * 3


def test_run_plan_world_grid_repertoire_filter_and_seeds(tmp_path, rover_run, monkeypatch):
    import yaml

    from qdframe_planning import runner
    from qdframe_planning.maps.arena import load_arena
    from qdframe_planning.plan import load_plan
    from qdframe_planning.repertoire import load_actions

    monkeypatch.setattr(runner, "write_figures", lambda *a: None)
    from oracle_rover import ExactRover

    # the tutorial's arena with a strip of terrain, planned on 16 x 16 cells of 0.25 m: the cell
    # centres 0.175 m from the wall are free for the rover (radius 0.15 m), not for a 0.2 m robot
    arena = yaml.safe_load((ROVER_ARENA).read_text())
    arena["terrain"] = [{"min": [0.0, 3.5], "max": [1.0, 4.0], "seed": 1}]
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump(arena))
    ExactRover.built.clear()
    plan = load_plan(exact_plan(tmp_path, rover_run, arena=str(tmp_path / "arena.yaml"), grid=[16, 16],
                                min_distance=0.5, max_steps=30, adaptation={"type": "fixed", "value": 0.0}))
    summary = runner.run_plan(plan, tmp_path / "out", progress=False)
    actions, _ = load_actions(rover_run)
    assert summary["actions"] == int((np.hypot(actions[:, 0], actions[:, 1]) >= 0.5).sum()) < len(actions)
    ((walls, obstacles),) = ExactRover.built
    centres, half = load_arena(tmp_path / "arena.yaml").terrain_obstacles()
    assert len(obstacles) == len(centres) > 0 and len(walls) == 5
    for (c, h), ec, eh in zip(obstacles, centres, half):
        np.testing.assert_array_equal(c, ec)
        np.testing.assert_array_equal(h, eh)
    traj = json.loads((tmp_path / "out" / "main" / "trajectory.json").read_text())
    assert all(np.hypot(*by_slot_move(rover_run, st["slot"])[:2]) >= 0.5 for st in traj["goals"][0]["steps"])
    path = np.array(traj["goals"][0]["astar_path"])
    grid = OccupancyGrid.from_walls(plan.arena.walls, plan.arena.bounds, (16, 16), 0.15)
    assert not (OccupancyGrid.from_walls(plan.arena.walls, plan.arena.bounds, (16, 16), 0.2).blocked == grid.blocked).all()
    cells = [grid.cell_of(p) for p in path]
    assert not any(grid.blocked[c] for c in cells)
    length = np.sum(np.hypot(*np.diff(path, axis=0).T))
    start = grid.nearest_free(grid.cell_of(plan.arena.start[:2]))
    assert length == pytest.approx(dijkstra_to(grid.blocked, grid.cell_of(plan.arena.goals[0]), grid.cell_size)[start])
    # MCTS draws from a Generator seeded with the variant's seed: the same seed, the same run
    runs = []
    for seed in (3, 3, 4):
        p = load_plan(exact_plan(tmp_path, rover_run, seed=seed, max_steps=4, planner={"type": "mcts", "iterations": 15},
                                 adaptation={"type": "fixed", "value": 0.0}))
        runner.run_plan(p, tmp_path / f"seed{len(runs)}", progress=False)
        runs.append([st["action"] for st in json.loads((tmp_path / f"seed{len(runs)}" / "main" /
                                                        "trajectory.json").read_text())["goals"][0]["steps"]])
    assert runs[0] == runs[1] != runs[2]


ROVER_ARENA = __import__("pathlib").Path(__file__).resolve().parents[3] / "docs" / "tutorials" / "rover" / "arena.yaml"


def by_slot_move(run, slot):
    from qdframe_planning.repertoire import load_actions

    actions, _, slots = load_actions(run, with_slots=True)
    return actions[list(slots).index(slot)]


def test_write_figures_draws_each_variant_and_its_gp_models(tmp_path, rover_run, monkeypatch):
    from pathlib import Path

    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    from qdframe_planning import outputs, plot, runner
    from qdframe_planning.plan import load_plan

    captured = []
    monkeypatch.setattr(runner, "write_figures", lambda *a: captured.append(a))
    plan = load_plan(exact_plan(tmp_path, rover_run, max_steps=30, goals=[[1.2, 1.5]], variants=[
        {"name": "adapt"}, {"name": "steady", "adaptation": {"type": "fixed", "value": 0.1}}]))
    runner.run_plan(plan, tmp_path / "run", progress=False)
    ((_, episodes, recorders, _),) = captured
    n = len(recorders["adapt"].snapshots)
    assert n == len(episodes["adapt"][0].steps) >= 2 and recorders["steady"].snapshots == []
    plan.bo_figures = [1, n, n + 1]  # the last controller's model is drawn, none after it
    calls, saved = [], []
    real = {name: getattr(plot, name) for name in ("plot_episodes", "plot_bo", "plot_progress", "plot_prediction")}

    def recording(name):
        def call(*args, **kw):
            result = real[name](*args, **kw)
            calls.append((name, args, kw, result))
            return result
        return call

    for name in real:
        monkeypatch.setattr(plot, name, recording(name))

    def save(self, fname, **kw):  # what is saved where, without rendering (test_run_plan_writes_the_figures renders)
        saved.append((Path(fname).parent.name, Path(fname).name, kw))

    monkeypatch.setattr(Figure, "savefig", save)
    out = tmp_path / "figures"
    for v in ("adapt", "steady"):
        (out / v).mkdir(parents=True)
    outputs.write_figures(plan, episodes, recorders, out)
    assert [(d, f) for d, f, _ in saved] == [("adapt", "trajectories.png"), ("adapt", "bo-001.png"),
                                             ("adapt", f"bo-{n:03d}.png"), ("steady", "trajectories.png"),
                                             ("figures", "progress.png"), ("figures", "prediction.png")]
    assert all(kw == {"dpi": 120, "bbox_inches": "tight"} for _, _, kw in saved)
    (e1, e2) = [c for c in calls if c[0] == "plot_episodes"]
    assert e1[1] == (plan.arena, episodes["adapt"]) and e1[2] == {"swing_colours": True, "goal_radius": 0.3}
    assert e2[1] == (plan.arena, episodes["steady"]) and e2[2] == {"swing_colours": False, "goal_radius": 0.3}
    assert e1[3].get_title() == "Plan: adapt (1/1 goals reached)"
    assert e2[3].get_title() == "Plan: steady (1/1 goals reached)"
    (b1, b2) = [c for c in calls if c[0] == "plot_bo"]
    assert b1[1][0] is recorders["adapt"].snapshots[0] and b2[1][0] is recorders["adapt"].snapshots[n - 1]
    assert b2[3].get_title() == f"Plan: adapt: the GP before controller {n}"
    ((_, args, _, fig),) = [c for c in calls if c[0] == "plot_progress"]
    assert args == (episodes,) and fig.get_suptitle() == "Plan"
    ((_, args, _, _),) = [c for c in calls if c[0] == "plot_prediction"]
    assert args == (episodes, {"adapt": "adapt", "steady": "steady"})
    assert plt.get_fignums() == []  # every figure closed
    from qdframe_planning.mpc import Episode  # not run_mpc.__globals__: mutmut's trampoline has other globals

    unreached = {"adapt": [episodes["adapt"][0], Episode("unreachable", "no path", np.zeros(3), np.ones(2), None)]}
    calls.clear()
    plan.bo_figures = []
    outputs.write_figures(plan, unreached, recorders, out)
    assert calls[0][3].get_title() == "Plan: adapt (1/2 goals reached)"


def test_run_plan_writes_the_figures_and_closes_the_robot_on_an_error(tmp_path, rover_run, monkeypatch):
    from qdframe_planning import runner
    from qdframe_planning.plan import load_plan

    from oracle_rover import ExactRover

    plan = load_plan(exact_plan(tmp_path, rover_run, max_steps=30, goals=[[1.2, 1.5]], bo_figures=[1, 2, 500]))
    out = tmp_path / "out"
    runner.run_plan(plan, out, progress=False)
    for name in ("main/trajectories.png", "main/bo-001.png", "main/bo-002.png", "progress.png", "prediction.png"):
        assert (out / name).stat().st_size > 1000, name
    assert not (out / "main" / "bo-500.png").exists()
    ExactRover.closed.clear()

    def broken(*args, **kw):
        raise RuntimeError("the robot fell over")

    monkeypatch.setattr(ExactRover, "execute", broken)
    with pytest.raises(RuntimeError, match="the robot fell over"):
        runner.run_plan(plan, tmp_path / "broken", progress=False)
    assert ExactRover.closed == [True]


# --------------------------------------------------------------------------------------------
# plan.py: a plan file's defaults, variants over seeds and every refusal's exact message
# --------------------------------------------------------------------------------------------

def plan_data(run, **keys):
    from rover_case import ROVER

    data = {"plugins": ["rover_plugin", "astar_follower"], "arena": str(ROVER / "arena.yaml"), "repertoire": str(run),
            "robot": {"type": "rover", "walks": "${repertoire}"}, "adaptation": {"type": "fixed", "value": 0.0}}
    data.update(keys)
    return {k: v for k, v in data.items() if v is not None}


def test_plan_defaults_and_the_repertoire_substituted(tmp_path, rover_run):
    from rover_case import ROVER

    from qdframe_planning.plan import plan_from_dict

    data = plan_data(rover_run, robot={"type": "rover", "walks": "${repertoire}"})
    plan = plan_from_dict(data, source=str(tmp_path / "my-plan.yaml"), base_dir=tmp_path)
    assert plan.name == "my-plan" and plan.source == str(tmp_path / "my-plan.yaml") and plan.raw is data
    assert plan.arena_path == ROVER / "arena.yaml" and plan.arena.goals.tolist() == [[3.3, 0.7]]
    assert plan.repertoire == rover_run.resolve() and plan.plugins == ("rover_plugin", "astar_follower")
    assert plan.robot == {"type": "rover", "walks": str(rover_run.resolve()), "radius": 0.15}
    assert (plan.goal_radius, plan.grid, plan.border_walls, plan.from_start, plan.min_distance, plan.bo_figures) == (
        0.3, (10, 10), True, False, 0.0, [1, 6, 11])
    (v,) = plan.variants
    assert (v.name, v.group, v.max_steps, v.seed) == ("main", "main", 50, 0)
    assert v.planner["type"] == "mcts" and v.adaptation == {"type": "fixed", "value": 0.0}
    np.testing.assert_array_equal(v.goals, [[3.3, 0.7]])
    plan = plan_from_dict(plan_data(rover_run, name="named", goal_radius=0.5, grid=[7, 3], border_walls=False,
                                    from_start=True, min_distance=0.05, bo_figures=[2], max_steps=9, seed=4,
                                    goals=[[3.0, 3.0], [0.5, 3.5]],
                                    robot={"type": "rover", "walks": str(rover_run), "radius": 0.2}), source="p.yaml")
    assert (plan.name, plan.goal_radius, plan.grid, plan.border_walls, plan.from_start, plan.min_distance,
            plan.bo_figures) == ("named", 0.5, (7, 3), False, True, 0.05, [2])
    (v,) = plan.variants
    assert (v.max_steps, v.seed, v.goals.tolist()) == (9, 4, [[3.0, 3.0], [0.5, 3.5]])
    assert plan.robot == {"type": "rover", "walks": str(rover_run), "radius": 0.2}
    from qdframe_planning.plan import _substitute

    assert _substitute({"a": ["x${r}y", {"b": "${r}"}], "n": 3, "t": None}, "${r}", "R") == {
        "a": ["xRy", {"b": "R"}], "n": 3, "t": None}


def test_plan_defaults_of_the_source_plugins_grid_and_swing(tmp_path, rover_run):
    from qdframe_planning.plan import PlanError, plan_from_dict

    plan = plan_from_dict(plan_data(rover_run, grid=[2000, 2000]))  # 4,000,000 cells: the most A* is given
    assert plan.source == "<plan>" and plan.name == "<plan>" and plan.grid == (2000, 2000)
    with pytest.raises(PlanError) as err:
        plan_from_dict(plan_data(rover_run, max_steps=0))
    assert str(err.value) == "<plan>: max_steps: must be >= 1, got 0"
    plan = plan_from_dict(plan_data(rover_run, arena=str(HERE_ARENAS / "rooms.yaml")), source="p.yaml")
    assert plan.grid == (16, 12)  # a map arena: its own cells
    plan = plan_from_dict(plan_data(rover_run, adaptation=None, swing={"kappa": 0.3}), source="p.yaml")
    assert plan.variants[0].adaptation["type"] == "gp_ucb" and plan.variants[0].adaptation["kappa"] == 0.3
    pytest.importorskip("qdframe_hexapod")  # a robot registered by an installed plugin: no plugins key needed
    plan = plan_from_dict(plan_data(rover_run, plugins=None, robot="hexapod"), source="p.yaml")
    assert plan.plugins == () and plan.robot["type"] == "hexapod"


def test_plan_variants_over_seeds_name_their_folders(tmp_path, rover_run):
    from qdframe_planning.plan import plan_from_dict

    plan = plan_from_dict(plan_data(rover_run, seeds=[0, 1], max_steps=7, variants=[
        {"name": "a"}, {"name": "b", "seed": 5}, {"name": "c", "seeds": [2, 3], "max_steps": 3, "goals": [[3.0, 3.0]]},
        {"name": "d", "seed": None}]), source="p.yaml")
    got = [(v.name, v.group, v.seed, v.max_steps, v.goals.tolist()) for v in plan.variants]
    arena_goals = [[3.3, 0.7]]
    assert got == [("a-seed0", "a", 0, 7, arena_goals), ("a-seed1", "a", 1, 7, arena_goals), ("b", "b", 5, 7, arena_goals),
                   ("c-seed2", "c", 2, 3, [[3.0, 3.0]]), ("c-seed3", "c", 3, 3, [[3.0, 3.0]]),
                   ("d-seed0", "d", 0, 7, arena_goals), ("d-seed1", "d", 1, 7, arena_goals)]
    plan = plan_from_dict(plan_data(rover_run, seed=None, seeds=[4, 2]), source="p.yaml")  # --set seed=null
    assert [(v.name, v.seed) for v in plan.variants] == [("main-seed4", 4), ("main-seed2", 2)]
    plan = plan_from_dict(plan_data(rover_run, seed=3, variants=[{"name": "x", "seeds": [1, 2]}]), source="p.yaml")
    assert [v.name for v in plan.variants] == ["x-seed1", "x-seed2"]
    plan = plan_from_dict(plan_data(rover_run, variants=[]), source="p.yaml")
    assert [v.name for v in plan.variants] == ["main"]


PLAN_ERRORS = [  # (keys changed, message after "p.yaml: ")
    ({"varients": []}, "varients: unknown key; did you mean 'variants'?"),
    ({"robot": None}, "robot: missing required key"),
    ({"arena": None, "robot": None}, "arena: missing required key"),
    ({"name": ""}, "name: must be a non-empty string, got ''"),
    ({"name": 3}, "name: must be a non-empty string, got 3"),
    ({"arena": 3}, "arena: must be a path to an arena file, got 3"),
    ({"repertoire": 3}, "repertoire: must be a run folder path, got 3"),
    ({"plugins": "rover_plugin"}, "plugins: must be a list of plugin module names, got 'rover_plugin'"),
    ({"plugins": [3]}, "plugins: must be a list of plugin module names, got [3]"),
    ({"goal_radius": 0}, "goal_radius: must be >= 1e-09, got 0"),
    ({"goal_radius": "x"}, "goal_radius: must be a number, got 'x'"),
    ({"grid": 10}, "grid: must be [nx, ny], got 10"),
    ({"grid": [10]}, "grid: must be [nx, ny], got [10]"),
    ({"grid": [10, 0]}, "grid: must be >= 1, got 0"),
    ({"grid": [10, 2.5]}, "grid: must be an integer, got 2.5"),
    ({"grid": [True, 3]}, "grid: must be an integer, got True"),
    ({"grid": [2001, 2000]}, "grid: 2001 x 2000 cells is more than the 4,000,000 A* is given (its occupancy and costs "
                             "would not fit in memory); give a coarser grid"),
    ({"border_walls": "yes"}, "border_walls: must be true or false, got 'yes'"),
    ({"from_start": 1}, "from_start: must be true or false, got 1"),
    ({"min_distance": -0.1}, "min_distance: must be >= 0, got -0.1"),
    ({"min_distance": 5.0}, "repertoire: {run}: no controller moves at least min_distance = 5.0 m"),
    ({"bo_figures": 3}, "bo_figures: must be a list of controller numbers (1-based), got 3"),
    ({"bo_figures": [1, 0]}, "bo_figures: must be >= 1, got 0"),
    ({"bo_figures": [1.5]}, "bo_figures: must be an integer, got 1.5"),
    ({"max_steps": 0}, "max_steps: must be >= 1, got 0"),
    ({"max_steps": 2.0}, "max_steps: must be an integer, got 2.0"),
    ({"seed": -1}, "seed: must be >= 0, got -1"),
    ({"seed": 1, "seeds": [1]}, "seeds: give seed or seeds, not both"),
    ({"seeds": []}, "seeds: must be a non-empty list of seeds, got []"),
    ({"seeds": 3}, "seeds: must be a non-empty list of seeds, got 3"),
    ({"seeds": [1, 1]}, "seeds: has a seed twice: [1, 1]"),
    ({"seeds": [0, -2]}, "seeds[1]: must be >= 0, got -2"),
    ({"goals": "all"}, "goals: must be 'arena' or a non-empty list of [x, y], got 'all'"),
    ({"goals": []}, "goals: must be 'arena' or a non-empty list of [x, y], got []"),
    ({"goals": [[1.0, 1.0], [1]]}, "goals[1]: must be [x, y], got [1]"),
    ({"goals": [[1.0, "a"]]}, "goals[0]: must be a number, got 'a'"),
    ({"goals": [[2.0, 1.0]]}, "goals[0]: (2.0, 1.0) is inside walls[0]"),
    ({"goals": [[5, 1]]}, "goals[0]: (5.0, 1.0) is outside the arena x in [0.0, 4.0], y in [0.0, 4.0]"),
    ({"variants": {"name": "a"}}, "variants: must be a list of mappings with a name, got {'name': 'a'}"),
    ({"variants": [{"name": "a", "planer": {}}]}, "variants[0].planer: unknown key; did you mean 'planner'?"),
    ({"variants": [{"max_steps": 3}]}, "variants[0].name: missing required key"),
    ({"variants": [{"name": "a"}, {"name": "b", "max_steps": 0}]}, "variants[1].max_steps: must be >= 1, got 0"),
    ({"variants": [{"name": "a", "seed": 1, "seeds": [2]}]}, "variants[0].seeds: give seed or seeds, not both"),
    ({"variants": [{"name": "a", "seeds": [2, 2]}]}, "variants[0].seeds: has a seed twice: [2, 2]"),
    ({"variants": [{"name": "a", "goals": "none"}]},
     "variants[0].goals: must be 'arena' or a non-empty list of [x, y], got 'none'"),
    ({"variants": [{"name": "a"}, {"name": "a"}]}, "variants[1].name: 'a' is given twice (also at variants[0].name); "
                                                   "each names a folder and must be distinct"),
    ({"robot": "rover"}, "robot: missing required key 'walks' (a string)"),  # a name alone: {type: rover}
    ({"robot": {"type": "rover", "walks": "${repertoire}", "radius": "x"}}, "robot.radius: expected a number, got 'x'"),
    ({"variants": [{"name": "a", "max_steps": 2.5}]}, "variants[0].max_steps: must be an integer, got 2.5"),
    ({"variants": [{"name": "a", "planner": {"type": "mcts", "alpha": 2}}]},
     "variants[0].planner: mcts refused its parameters: discount and alpha must be in (0, 1]"),
    ({"variants": [{"name": "a", "seeds": [0, 1]}, {"name": "a-seed1"}]},
     "variants[1].name: 'a-seed1' is given twice (also at variants[0].name (seed 1: folder 'a-seed1')); each names a "
     "folder and must be distinct"),
    ({"planner": 3}, "planner: must be a mapping with type (a planner), got 3"),
    ({"mcts": 3}, "mcts: must be a mapping of MCTS parameters, got 3"),
    ({"adaptation": None, "swing": 3}, "swing: must be a policy name or a mapping with policy, got 3"),
    ({"adaptation": None, "swing": {"policy": "worst"}}, "swing.policy: must be one of bo, min_swing, max_swing, fixed, "
                                                         "got 'worst'"),
    ({"adaptation": {"type": "fixed", "value": 0.7}},
     "adaptation: fixed refused its parameters: swing parameter x must be in [0.0, 0.4], got 0.7"),
    ({"variants": [{"name": "a", "adaptation": {"value": 0.9}}]},
     "variants[0].adaptation: fixed refused its parameters: swing parameter x must be in [0.0, 0.4], got 0.9"),
]


@pytest.mark.parametrize("keys, message", PLAN_ERRORS, ids=[str(i) for i in range(len(PLAN_ERRORS))])
def test_plan_refusals_are_one_exact_message(rover_run, keys, message):
    from qdframe_planning.plan import PlanError, plan_from_dict

    with pytest.raises(PlanError) as err:
        plan_from_dict(plan_data(rover_run, **keys), source="p.yaml")
    assert str(err.value) == "p.yaml: " + message.replace("{run}", str(rover_run.resolve()))


def test_plan_refusals_of_paths_and_plugins(tmp_path, rover_run):
    from qdframe.errors import UserError
    from qdframe_planning.plan import PlanError, plan_from_dict

    with pytest.raises(PlanError) as err:
        plan_from_dict(plan_data(rover_run, arena="nowhere.yaml"), source="p.yaml", base_dir=tmp_path)
    assert str(err.value) == f"p.yaml: arena: nowhere.yaml does not exist (relative paths start at {tmp_path})"
    with pytest.raises(PlanError) as err:  # a PlanError, as every problem of a plan
        plan_from_dict(plan_data(tmp_path / "norun"), source="p.yaml")
    assert str(err.value) == f"p.yaml: repertoire: {tmp_path / 'norun'} does not exist"
    assert isinstance(err.value, UserError)
    with pytest.raises(PlanError) as err:
        plan_from_dict(plan_data(rover_run, plugins=["no_such_plugin_module"]), source="p.yaml")
    assert str(err.value).startswith("p.yaml: plugins: cannot import plugin module 'no_such_plugin_module'")


def test_reading_plan_files_and_overrides(tmp_path, rover_run):
    import yaml

    from qdframe_planning.plan import PlanError, load_plan, read_plan_dict, resolve_arena_path

    with pytest.raises(PlanError) as err:
        read_plan_dict(tmp_path / "none.yaml")
    assert str(err.value) == f"{tmp_path / 'none.yaml'}: no such plan file"
    with pytest.raises(PlanError) as err:
        read_plan_dict(tmp_path)
    assert str(err.value) == f"{tmp_path}: cannot read (Is a directory)"
    p = tmp_path / "p.yaml"
    p.write_text("a: [1\n")
    with pytest.raises(PlanError) as err:
        read_plan_dict(p)
    assert str(err.value).startswith(f"{p}: not valid YAML: ")
    p.write_text("- 1\n")
    with pytest.raises(PlanError) as err:
        read_plan_dict(p)
    assert str(err.value) == f"{p}: a plan must be a mapping of keys, got list"
    p.write_text(yaml.safe_dump(plan_data(rover_run, max_steps=5)))
    assert read_plan_dict(p, ["max_steps=7", "planner.iterations=20"])["max_steps"] == 7
    with pytest.raises(PlanError) as err:
        read_plan_dict(p, ["max_steps"])
    assert str(err.value).startswith(f"{p}: ") and "\n" not in str(err.value)
    plan = load_plan(p, ["max_steps=7"])
    assert plan.variants[0].max_steps == 7 and plan.name == "p" and plan.source == str(p)
    other = tmp_path / "other"
    from shutil import copytree

    copytree(rover_run, other)
    assert load_plan(p, repertoire=str(other)).repertoire == other.resolve()
    # the arena: relative to the plan's folder when it is there, else as given
    (tmp_path / "a.yaml").write_text("x")
    assert resolve_arena_path("a.yaml", tmp_path) == tmp_path / "a.yaml"
    from pathlib import Path

    assert resolve_arena_path("b.yaml", tmp_path) == Path("b.yaml")
    assert resolve_arena_path(str(tmp_path / "a.yaml"), Path("/elsewhere")) == tmp_path / "a.yaml"


# --------------------------------------------------------------------------------------------
# commands.py: the plan command and the plan pipeline stage
# --------------------------------------------------------------------------------------------

def test_plan_command_arguments_and_what_it_claims():
    import argparse

    from qdframe_planning.commands import PlanCommand, _is_arena

    cmd = PlanCommand()
    assert cmd.name == "plan" and cmd.help.startswith("run a planning recipe")
    parser = argparse.ArgumentParser()
    cmd.add_arguments(parser)
    args = parser.parse_args(["p.yaml", "--set", "a=1", "--set", "b=2", "--check", "--quiet", "--overwrite"])
    assert (args.plan, args.overrides, args.check, args.quiet, args.overwrite, args.out) == (
        "p.yaml", ["a=1", "b=2"], True, True, True, None)
    args = parser.parse_args(["p.yaml", "--out", "o"])
    assert (args.overrides, args.check, args.quiet, args.overwrite, args.out) == ([], False, False, False, "o")
    text = " ".join(parser.format_help().split())  # the help, whitespace as one space
    for line in ("--set KEY=VALUE override a plan value, e.g. --set mcts.iterations=500 or --set "
                 "repertoire=runs/hexapod-quick/layer2",
                 "--out OUT output folder (required unless --check)",
                 "--check validate the plan (and its arena, repertoire and robot parameters) without running it",
                 "--quiet no line per controller", "--overwrite replace an existing output folder"):
        assert line in text, line
    for raw, claimed in (({"arena": "a"}, True), ({"repertoire": "r"}, True), ({"robot": "x"}, True),
                         ({"variants": []}, True), ({"swing": "bo"}, True), ({"task": {}, "arena": "a"}, False),
                         ({"size": [1, 1], "start": [0, 0, 0], "goals": []}, True),
                         ({"map": [], "start": [0, 0, 0], "goals": []}, True),
                         ({"start": [0, 0, 0], "goals": []}, False), ({"size": [1, 1], "goals": []}, False),
                         ({"name": "x"}, False), ({}, False)):
        assert cmd.claims(raw) is claimed, raw
    assert _is_arena({"size": 1, "start": 1, "goals": 1}) and not _is_arena({"size": 1, "start": 1, "goals": 1, "robot": 1})
    assert not _is_arena({"size": 1, "start": 1, "goals": 1, "arena": 1})
    assert not _is_arena({"size": 1, "start": 1, "goals": 1, "repertoire": 1})


def test_plan_command_check_and_run(tmp_path, rover_run, capsys, monkeypatch):
    import argparse

    import yaml

    from qdframe.errors import UserError
    from qdframe_planning import runner
    from qdframe_planning.commands import PlanCommand
    from rover_case import ROVER

    monkeypatch.setattr(runner, "write_figures", lambda *a: None)
    cmd = PlanCommand()
    arena = ROVER / "arena.yaml"
    assert cmd.check_file(str(arena), []) == f"{arena}: ok (arena 4 x 4 m, 1 wall(s), 1 goal(s))"
    rooms = HERE_ARENAS / "rooms.yaml"
    from qdframe_planning.maps.arena import load_arena

    n = len(load_arena(rooms).walls)
    assert cmd.check_file(str(rooms), []) == f"{rooms}: ok (arena 4 x 3 m, map 16 x 12 cells, {n} wall(s), 1 goal(s))"
    with pytest.raises(UserError) as err:
        cmd.check_file(str(arena), ["goal_radius=1"])
    assert str(err.value) == f"{arena}: an arena file takes no --set"
    plan = exact_plan(tmp_path, rover_run, adaptation={"type": "fixed", "value": 0.1}, max_steps=30)
    assert cmd.check_file(str(plan), []) == (f"{plan}: ok (1 variant(s), 1 arena goal(s), robot exact_rover, "
                                             f"repertoire {rover_run.resolve()})")
    assert cmd.check_file(str(plan), ["variants=[{name: a}, {name: b}]"]).startswith(f"{plan}: ok (2 variant(s), ")
    from oracle_rover import ExactRover

    ExactRover.closed.clear()
    parser = argparse.ArgumentParser()
    cmd.add_arguments(parser)
    assert cmd.run(parser.parse_args([str(plan), "--check"])) == 0
    assert capsys.readouterr().out == f"{plan}: ok (1 variant(s), 1 arena goal(s), robot exact_rover, " \
                                      f"repertoire {rover_run.resolve()})\n"
    assert ExactRover.closed == [True]  # --check builds the robot's parameters and closes it
    with pytest.raises(UserError) as err:
        cmd.run(parser.parse_args([str(plan)]))
    assert str(err.value) == "qdframe plan: --out DIR is required (or --check to validate only)"
    out = tmp_path / "out"
    assert cmd.run(parser.parse_args([str(plan), "--out", str(out), "--quiet", "--set", "max_steps=25"])) == 0
    assert capsys.readouterr().out == f"plan complete: {out} (summary: {out / 'summary.md'})\n"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["rows"][0]["status"] == "reached"
    assert yaml.safe_load((out / "plan.yaml").read_text())["max_steps"] == 25
    assert json.loads((out / "qdframe-output.json").read_text())["kind"] == "plan"
    with pytest.raises(UserError, match="use --overwrite to replace it"):
        cmd.run(parser.parse_args([str(plan), "--out", str(out)]))
    capsys.readouterr()
    assert cmd.run(parser.parse_args([str(plan), "--out", str(out), "--overwrite"])) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("plan/main: controller 1: action ") and lines[-1].startswith("plan complete: ")


HERE_ARENAS = __import__("pathlib").Path(__file__).resolve().parents[1] / "arenas"


def test_plan_stage_digest_files_and_inputs(tmp_path, rover_run, monkeypatch):
    import yaml

    from qdframe.errors import UserError
    from qdframe_planning import runner
    from qdframe_planning.commands import PlanStage

    monkeypatch.setattr(runner, "write_figures", lambda *a: None)
    assert PlanStage.context_params == ("base_dir",)
    plan = exact_plan(tmp_path, rover_run, adaptation={"type": "fixed", "value": 0.0}, max_steps=30)
    monkeypatch.chdir(tmp_path)
    stage = PlanStage(plan="plan.yaml")
    assert stage.base_dir == tmp_path and stage.plan == tmp_path / "plan.yaml" and stage.overrides == []
    from rover_case import ROVER

    assert stage.digest_files() == [tmp_path / "plan.yaml", ROVER / "arena.yaml"]
    # a map arena beside the plan: plan, arena and map files
    (tmp_path / "m.map").write_text("type octile\nheight 2\nwidth 4\nmap\n....\n....\n")
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump({"map": {"file": "m.map", "cell": 1.0}, "start": [0.5, 0.5, 0],
                                                         "goals": [[3.5, 1.5]]}))
    stage = PlanStage(plan="plan.yaml", set=["arena=arena.yaml"], base_dir=tmp_path)
    assert stage.overrides == ["arena=arena.yaml"]
    assert stage.digest_files() == [tmp_path / "plan.yaml", tmp_path / "arena.yaml", tmp_path / "m.map"]
    (tmp_path / "m.map").unlink()
    assert stage.digest_files() == [tmp_path / "plan.yaml", tmp_path / "arena.yaml"]  # load_arena will say
    inline = yaml.safe_load(plan.read_text())
    stage = PlanStage(plan=inline, set=["max_steps=20"], base_dir=tmp_path / "sub")
    assert stage.plan is inline and stage.digest_files() == [ROVER / "arena.yaml"]
    assert inline["max_steps"] == 30  # the overrides apply to a copy
    with pytest.raises(UserError) as err:
        stage.run({"repertoires": []}, tmp_path / "x", progress=False)
    assert str(err.value) == "plan stage: unknown input 'repertoires' (inputs: repertoire)"
    stage.run({}, tmp_path / "own", progress=False)  # no input: the plan's own repertoire
    summary = json.loads((tmp_path / "own" / "summary.json").read_text())
    assert summary["plan"] == "plan stage: params.plan" and summary["repertoire"] == str(rover_run.resolve())
    assert json.loads((tmp_path / "own" / "main" / "trajectory.json").read_text())["max_steps"] == 20
    from shutil import copytree

    copytree(rover_run, tmp_path / "runs" / "seed0")
    copytree(rover_run, tmp_path / "runs" / "seed1")
    PlanStage(plan="plan.yaml", base_dir=tmp_path).run({"repertoire": str(tmp_path / "runs" / "seed1")},
                                                       tmp_path / "one", progress=False)
    one = json.loads((tmp_path / "one" / "summary.json").read_text())
    assert one["repertoire"] == str((tmp_path / "runs" / "seed1").resolve()) and one["plan"] == str(tmp_path / "plan.yaml")
    runs = [str(tmp_path / "runs" / "seed0"), str(tmp_path / "runs" / "seed1")]
    stage = PlanStage(plan=inline, set=["max_steps=20"], base_dir=tmp_path)
    stage.run({"repertoire": runs}, tmp_path / "pooled", progress=False)
    pooled = json.loads((tmp_path / "pooled" / "summary.json").read_text())
    assert pooled["repertoires"] == {"seed0": str(Path_(runs[0]).resolve()), "seed1": str(Path_(runs[1]).resolve())}
    assert [r["variant"] for r in pooled["rows"]] == ["seed0/main", "seed1/main"]
    assert (tmp_path / "pooled" / "seed0" / "main" / "trajectory.json").exists()
    assert (tmp_path / "pooled" / "summary.md").read_text().startswith("# plan stage: params\n")  # the source's stem
    with pytest.raises(UserError) as err:
        stage.run({"repertoire": [runs[0], runs[0]]}, tmp_path / "twice", progress=False)
    assert str(err.value) == ("plan stage: inputs.repertoire: two run folders share a name (['seed0', 'seed0']); "
                              "the runs are written to one folder per name")
    assert not (tmp_path / "twice").exists()


Path_ = __import__("pathlib").Path
