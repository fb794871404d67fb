"""Arenas from grid maps: an inline ASCII map against oracles written here (its characters, a
Dijkstra over them), the errors, and the Moving AI arena map loaded through the arena loader
(skipped without the external data)."""

import heapq
import math

import numpy as np
import pytest
import yaml

from qdframe_planning.maps.arena import ArenaError, arena_from_dict, load_arena
from qdframe_planning.search.astar import astar
from qdframe_planning.maps.geometry import points_in_boxes
from qdframe_planning.maps.grid import OccupancyGrid
from test_astar import MOVINGAI, load_movingai

# 12 columns x 7 rows; G and S are passable (Moving AI), every other character a wall
ROWS = [
    "............",
    "..####...T..",
    "..#..G...T..",
    "..#..@@@.T..",
    "..#.S..O....",
    "..WWWW......",
    "............",
]
WALLS = set("#TW@O")


def oracle_blocked():
    """(rows, cols) bool in text order, from the characters alone."""
    return np.array([[ch in WALLS for ch in row] for row in ROWS])


def centre_of(r, c, cell, origin="corner"):
    """(x, y) m of text cell (row r from the top, column c), the map being 12 x 7 cells."""
    x0, y1 = (0.0, 7 * cell) if origin == "corner" else (-6 * cell, 3.5 * cell)
    return [x0 + (c + 0.5) * cell, y1 - (r + 0.5) * cell]


def map_arena(cell=0.3, origin="corner", **extra):
    """The map above (as a block string) with the start in the bottom-left cell, the goal top right."""
    return arena_from_dict({"map": {"rows": "\n".join(ROWS) + "\n", "cell": cell}, "origin": origin,
                            "start": centre_of(6, 0, cell, origin) + [0.0], "goals": [centre_of(0, 11, cell, origin)],
                            **extra}, source="arena.yaml")


def dijkstra_length(blocked_text, start_rc, goal_rc, cell):
    """Shortest 8-connected path length (m) over the text grid, no corner cutting: written for the test."""
    rows, cols = blocked_text.shape
    dist = {start_rc: 0.0}
    heap = [(0.0, start_rc)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == goal_rc:
            return d
        if d > dist[(r, c)]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                nr, nc = r + dr, c + dc
                if (dr, dc) == (0, 0) or not (0 <= nr < rows and 0 <= nc < cols) or blocked_text[nr, nc]:
                    continue
                if dr and dc and (blocked_text[r + dr, c] or blocked_text[r, c + dc]):
                    continue
                nd = d + cell * (math.sqrt(2) if dr and dc else 1.0)
                if nd < dist.get((nr, nc), math.inf):
                    dist[(nr, nc)] = nd
                    heapq.heappush(heap, (nd, (nr, nc)))
    return None


@pytest.mark.parametrize("origin", ["corner", "centre"])
@pytest.mark.parametrize("cell", [0.3, 0.5, 1.0])
def test_map_cells_become_walls_covering_exactly_the_blocked_cells(cell, origin):
    arena = map_arena(cell, origin)
    rows, cols = len(ROWS), len(ROWS[0])
    assert (arena.width, arena.height) == pytest.approx((cols * cell, rows * cell))
    x0, y0, x1, y1 = arena.bounds
    assert (x0, y1) == pytest.approx((0.0, rows * cell) if origin == "corner" else (-cols * cell / 2, rows * cell / 2))
    # every cell centre (text row r from the top, column c) is inside a wall exactly when its character is a wall
    r, c = np.indices((rows, cols))
    centres = np.stack([x0 + (c + 0.5) * cell, y1 - (r + 0.5) * cell], axis=-1)
    inside = points_in_boxes(centres, arena.walls).any(axis=-1)
    assert (inside == oracle_blocked()).all()
    # the walls are disjoint rectangles of whole cells: their areas add up to the blocked cells'
    sides = arena.walls[:, 2:] - arena.walls[:, :2]
    assert np.sum(sides[:, 0] * sides[:, 1]) == pytest.approx(oracle_blocked().sum() * cell ** 2)
    assert np.allclose(np.round(sides / cell), sides / cell)
    assert len(arena.walls) < oracle_blocked().sum()  # runs were merged
    assert arena.wall_heights.tolist() == [0.5] * len(arena.walls)


@pytest.mark.parametrize("origin", ["corner", "centre"])
@pytest.mark.parametrize("cell", [0.3, 0.5, 0.7])
def test_the_grid_at_the_map_resolution_is_the_map(cell, origin):
    arena = map_arena(cell, origin)
    grid = arena.map_occupancy()
    assert arena.map_cells == (12, 7) and grid.shape == (7, 12)
    assert (grid.blocked == oracle_blocked()[::-1]).all()  # grid row 0 is the lowest y, text row 0 the top
    same = arena.occupancy((12, 7), 0.0)
    assert (same.blocked == grid.blocked).all()


def test_a_wall_touching_a_cell_edge_does_not_block_the_neighbour():
    """0.7 * 3 = 2.0999999999999996: a wall meant to end on the edge 2.1 of 0.3 m cells."""
    for lo, hi in ((0.3, 0.6), (0.7 * 3, 0.8 * 3), (0.1 * 3, 0.2 * 3)):
        grid = OccupancyGrid.from_walls(np.array([[lo, 0.9, hi, 1.2]]), (0, 0, 3.0, 3.0), (10, 10), 0.0)
        assert np.argwhere(grid.blocked).tolist() == [[3, round(lo / 0.3)]], (lo, hi)


def test_astar_on_the_map_grid_matches_a_dijkstra_over_the_characters():
    blocked = oracle_blocked()
    free = [tuple(rc) for rc in np.argwhere(~blocked)]
    rng = np.random.default_rng(0)
    for cell in (0.3, 1.0):
        grid = map_arena(cell).map_occupancy()
        for _ in range(40):
            (sr, sc), (gr, gc) = (free[i] for i in rng.choice(len(free), 2, replace=False))
            expected = dijkstra_length(blocked, (sr, sc), (gr, gc), cell)
            rows = len(ROWS)
            got = astar(grid.blocked, (rows - 1 - sr, sc), (rows - 1 - gr, gc), grid.cell_size)
            if expected is None:
                assert got is None
            else:
                assert got.length == pytest.approx(expected, rel=1e-12)


def test_map_forms_and_walls_beside_a_map():
    as_list = arena_from_dict({"map": ROWS, "cell": 0.5, "start": [0.25, 0.25, 0], "goals": [[5.75, 3.25]]})
    as_block = arena_from_dict({"map": "\n".join(ROWS), "cell": 0.5, "size": [6, 3.5], "start": [0.25, 0.25, 0],
                                "goals": [[5.75, 3.25]]})
    assert np.array_equal(as_list.walls, as_block.walls) and as_list.bounds == (0.0, 0.0, 6.0, 3.5)
    both = arena_from_dict({"map": {"rows": ROWS, "cell": 0.5, "height": 0.8}, "walls": [
        {"min": [5.0, 0.0], "max": [5.5, 1.0]}], "start": [0.25, 0.25, 0], "goals": [[5.75, 3.25]]})
    assert both.walls[0].tolist() == [5.0, 0.0, 5.5, 1.0] and len(both.walls) == len(as_list.walls) + 1
    assert both.wall_heights.tolist() == [0.5] + [0.8] * len(as_list.walls)
    assert both.map_occupancy().blocked[:2, 10].all()  # the box blocks its cells too


def test_a_start_or_goal_in_a_wall_cell_names_the_cell():
    # cell 0.5, corner origin, 7 rows: y = 3.5 - (row + 0.5) * 0.5; text row 1, col 9 is 'T'
    with pytest.raises(ArenaError, match=r"^arena.yaml: start: \(4.75, 2.75\) is in map cell \(row 1, col 9\), "
                                         r"which is a wall \('T'\)$"):
        map_arena(0.5, start=[4.75, 2.75, 0.0])
    with pytest.raises(ArenaError, match=r"^arena.yaml: goals\[1\]: \(3.6, 1.6\) is in map cell \(row 3, col 7\), "
                                         r"which is a wall \('@'\)$"):
        map_arena(0.5, goals=[[0.25, 0.25], [3.6, 1.6]])
    map_arena(0.5, goals=[[2.75, 2.25], [2.25, 1.25]])  # the 'G' and 'S' cells are free


@pytest.mark.parametrize("data, message", [
    ({"map": ["....", "..#"], "cell": 1.0}, "map: row 1 has 3 characters, row 0 has 4: rows must be of equal length"),
    ({"map": [], "cell": 1.0}, "map: the map is empty"),
    ({"map": "", "cell": 1.0}, "map: the map is empty"),
    ({"map": ["...."]}, "cell: missing: an inline map needs cell"),
    ({"map": {"rows": ["...."]}}, "map.cell: missing required key"),
    ({"map": {"rows": ["...."], "cell": 1.0}, "cell": 1.0}, "cell: give cell inside map"),
    ({"map": {"rows": ["...."], "file": "x.map", "cell": 1.0}}, "map: give rows (the map's text) or file"),
    ({"map": {"row": ["...."], "cell": 1.0}}, "map.row: unknown key; did you mean 'rows'?"),
    ({"map": {"rows": ["...."], "cell": -1}}, "map.cell: must be positive"),
    ({"map": ["...."], "cell": 1.0, "size": [4, 2]}, "size: [4, 2] does not match the map: 4 columns x 1 rows of 1 m "
                                                      "make 4 x 1 m"),
    ({"map": [["...."]], "cell": 1.0}, "map: must be a list of strings or a block string"),
    ({"cell": 1.0, "size": [4, 1]}, "cell: only an arena with a map has cells"),
    ({"terrain": [{"min": [0, 0], "max": [4, 1]}], "map": [".#.."], "cell": 1.0},
     "terrain[0]: overlaps the map's wall cells rows 0-0, cols 1-1"),
])
def test_bad_maps_are_one_clear_error(data, message):
    data = {"start": [0.5, 0.5, 0], "goals": [[3.5, 0.5]], **data}
    with pytest.raises(ArenaError) as err:
        arena_from_dict(data, source="arena.yaml")
    text = str(err.value)
    assert text.startswith("arena.yaml: ") and message in text and "\n" not in text, text


MOVINGAI_TEXT = "type octile\nheight 3\nwidth 4\nmap\n....\n.@T.\n....\n"


@pytest.mark.parametrize("text, message", [
    ("type octile\nheight 2\nwidth 4\nmap\n....\n...\n", "row 1 has 3 characters"),
    ("type square\nheight 1\nwidth 4\nmap\n....\n", "not a Moving AI octile map"),
    ("height 1\nwidth 4\nmap\n....\n", "not a Moving AI octile map"),
    ("type octile\nheight 2\nwidth 4\nmap\n....\n", "the header says height 2, the map has 1 rows"),
    ("type octile\nheight 1\nwidth 5\nmap\n....\n", "the header says width 5, the rows have 4 characters"),
    ("type octile\nheight 0\nwidth 0\nmap\n", "the map is empty"),
])
def test_bad_moving_ai_files_are_one_clear_error(tmp_path, text, message):
    (tmp_path / "bad.map").write_text(text)
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump({"map": {"file": "bad.map", "cell": 1.0},
                                                         "start": [0.5, 0.5, 0], "goals": [[3.5, 0.5]]}))
    with pytest.raises(ArenaError) as err:
        load_arena(tmp_path / "arena.yaml")
    assert f"{tmp_path / 'arena.yaml'}: map.file: " in str(err.value) and message in str(err.value)
    assert "\n" not in str(err.value)


def test_a_moving_ai_file_is_relative_to_the_arena_file(tmp_path, monkeypatch):
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "small.map").write_text(MOVINGAI_TEXT)
    (tmp_path / "arenas").mkdir()
    (tmp_path / "arenas" / "a.yaml").write_text(yaml.safe_dump({"map": {"file": "../maps/small.map", "cell": 0.5},
                                                                "start": [0.25, 0.25, 0], "goals": [[1.75, 1.25]]}))
    monkeypatch.chdir(tmp_path / "maps")
    arena = load_arena(tmp_path / "arenas" / "a.yaml")
    assert arena.bounds == (0.0, 0.0, 2.0, 1.5)
    assert np.argwhere(arena.map_occupancy().blocked).tolist() == [[1, 1], [1, 2]]
    with pytest.raises(ArenaError, match=r"map.file: cannot read map file .*nothing.map"):
        arena_from_dict({"map": {"file": "nothing.map", "cell": 1.0}, "start": [0.5, 0.5, 0], "goals": [[1, 1]]},
                        source="arena.yaml")


def test_a_plan_on_a_map_arena_plans_on_the_map_cells(tmp_path, monkeypatch):
    """The plan's grid defaults to the map's cells; a plan stage digests the map file too."""
    from qdframe_planning.commands import PlanStage
    from qdframe_planning.plan import load_plan
    from rover_case import HERE, ROVER, make_rover_run, plan_file

    monkeypatch.syspath_prepend(str(HERE))
    monkeypatch.syspath_prepend(str(ROVER))
    (tmp_path / "small.map").write_text(MOVINGAI_TEXT)
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump({"map": {"file": "small.map", "cell": 0.5},
                                                         "start": [0.25, 0.25, 0], "goals": [[1.75, 1.25]]}))
    run = make_rover_run(tmp_path / "run")
    plan = load_plan(plan_file(tmp_path, run, arena="arena.yaml"))
    assert plan.grid == (4, 3)
    assert load_plan(plan_file(tmp_path, run, arena="arena.yaml", grid=[8, 6])).grid == (8, 6)
    files = PlanStage(plan=str(tmp_path / "plan.yaml")).digest_files()
    assert [f.name for f in files] == ["plan.yaml", "arena.yaml", "small.map"]


def test_moving_ai_arena_through_the_arena_loader_gives_the_optimal_lengths(tmp_path):
    """The benchmark's arena.map as an arena file (cell 1 m): A* on the arena's own grid between
    every scenario's start and goal (x = column, y = row from the top) has the scenario's length."""
    blocked, scen = load_movingai()  # skips without the external data
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump({
        "map": {"file": str(MOVINGAI / "arena.map"), "cell": 1.0},
        "start": [float(scen[0][4]) + 0.5, 49 - float(scen[0][5]) - 0.5, 0.0],
        "goals": [[float(scen[0][6]) + 0.5, 49 - float(scen[0][7]) - 0.5]]}))
    arena = load_arena(tmp_path / "arena.yaml")
    assert arena.bounds == (0.0, 0.0, 49.0, 49.0) and arena.map_cells == (49, 49)
    assert len(arena.walls) < blocked.sum() / 3  # merged: far fewer boxes than wall cells
    grid = arena.map_occupancy()
    assert (grid.blocked == blocked[::-1]).all()
    assert len(scen) == 130
    for s in scen:
        sx, sy, gx, gy = (int(v) for v in s[4:8])
        # Moving AI (x, y): column x, row y from the top; the arena's point at that cell's centre
        start = grid.cell_of((sx + 0.5, 49 - sy - 0.5))
        goal = grid.cell_of((gx + 0.5, 49 - gy - 0.5))
        assert start == (48 - sy, sx) and goal == (48 - gy, gx)
        result = astar(grid.blocked, start, goal, grid.cell_size)
        assert result is not None, s
        assert result.length == pytest.approx(float(s[8]), abs=1e-6), s
