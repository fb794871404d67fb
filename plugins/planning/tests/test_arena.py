"""Arena loading, validation messages, terrain obstacles and the occupancy grid."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from qdframe.errors import UserError
from qdframe_planning.maps.arena import ArenaError, arena_from_dict, load_arena

ARENAS = Path(__file__).resolve().parents[1] / "arenas"


def base():
    return {
        "size": [4.0, 3.0],
        "walls": [{"min": [1.8, 0.0], "max": [2.2, 2.0]}],
        "terrain": [{"min": [0.0, 2.2], "max": [4.0, 3.0], "seed": 3, "fill": 0.8}],
        "start": [0.5, 0.5, 0.0],
        "goals": [[3.5, 0.5]],
    }


def test_example_arenas_load():
    for path in sorted(ARENAS.glob("*.yaml")):
        arena = load_arena(path)
        assert arena.source == str(path)
        assert arena.goals.shape[1] == 2
    arena = load_arena(ARENAS / "wall_uneven.yaml")
    centres, half = arena.terrain_obstacles()
    assert len(centres) > 200 and centres.shape == half.shape == (len(centres), 3)


def test_defaults_and_bounds():
    arena = arena_from_dict(base())
    assert arena.origin == "corner" and arena.bounds == (0.0, 0.0, 4.0, 3.0)
    assert arena.goal_radius == 0.25 and arena.wall_heights.tolist() == [0.5]
    d = base()
    d["origin"] = "centre"
    d["walls"] = [{"min": [-0.2, -1.5], "max": [0.2, 0.5]}]
    d["terrain"] = []
    d["start"] = [-1.5, -1.0, 0.0]
    d["goals"] = [[1.5, -1.0]]
    assert arena_from_dict(d).bounds == (-2.0, -1.5, 2.0, 1.5)


def test_terrain_is_deterministic_inside_region_and_non_overlapping():
    arena = arena_from_dict(base())
    c1, h1 = arena.terrain_obstacles()
    c2, h2 = arena_from_dict(base()).terrain_obstacles()
    np.testing.assert_array_equal(c1, c2)
    np.testing.assert_array_equal(h1, h2)
    region = arena.terrain[0]
    lo, hi = c1[:, :2] - h1[:, :2], c1[:, :2] + h1[:, :2]
    assert (lo >= np.array(region.box[:2]) - 1e-12).all() and (hi <= np.array(region.box[2:]) + 1e-12).all()
    assert np.allclose(c1[:, 2], h1[:, 2])  # standing on the floor
    heights = 2 * h1[:, 2]
    assert heights.min() >= region.height[0] and heights.max() <= region.height[1] and heights.std() > 0.005
    # about fill * number of cells, and no two boxes overlap
    n_cells = 40 * 8  # the region 4 x 0.8 m on a 0.1 m pitch
    assert 0.7 * n_cells < len(c1) < 0.9 * n_cells
    from qdframe_planning.maps.geometry import boxes_overlap
    boxes = np.hstack([lo, hi])
    over = boxes_overlap(boxes, boxes)
    assert not (over & ~np.eye(len(boxes), dtype=bool)).any()
    d = base()
    d["terrain"][0]["seed"] = 4
    assert not np.array_equal(arena_from_dict(d).terrain_obstacles()[0], c1)


def test_wall_solids():
    centres, half = arena_from_dict(base()).wall_solids()
    np.testing.assert_allclose(centres, [[2.0, 1.0, 0.25]])
    np.testing.assert_allclose(half, [[0.2, 1.0, 0.25]])


def edit(path, value):
    """base() with the key at path (a tuple of keys/indices) set to value, or deleted when value is DEL."""
    d = base()
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is DEL:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


DEL = object()

BAD = [
    (("start",), [1.0, 1.0], "start: must be a list of 3 numbers"),
    (("start",), [2.0, 1.0, 0.0], "start: (2.0, 1.0) is inside walls[0]"),
    (("start",), [5.0, 1.0, 0.0], "start: (5.0, 1.0) is outside the arena"),
    (("start",), ["a", 1.0, 0.0], "start: must be a number, got 'a'"),
    (("goals",), [[2.1, 1.9]], "goals[0]: (2.1, 1.9) is inside walls[0]"),
    (("goals",), [[3.0, 1.0], [4.5, 1.0]], "goals[1]: (4.5, 1.0) is outside the arena"),
    (("goals",), [], "goals: needs at least one goal"),
    (("goals",), [[True, 1.0]], "goals[0]: must be a number, got True"),
    (("size",), [4.0, -3.0], "size: width and height must be positive"),
    (("size",), "big", "size: must be a list of 2 numbers"),
    (("walls", 0, "max"), [1.0, 2.0], "walls[0]: max [1.0, 2.0] must be greater than min"),
    (("walls", 0, "max"), [2.2, 3.5], "walls[0]: [[1.8, 0.0], [2.2, 3.5]] is not inside the arena"),
    (("walls", 0, "height"), 0, "walls[0].height: must be positive"),
    (("walls", 0, "thickness"), 1, "walls[0].thickness: unknown key"),
    (("walls", 0, "min"), DEL, "walls[0].min: missing required key"),
    (("walls",), {"min": [0, 0]}, "walls: must be a list"),
    (("terrain", 0, "min"), [0.0, 1.5], "terrain[0]: overlaps walls[0]"),
    (("terrain", 0, "size"), [0.05, 0.2], "terrain[0].size: the largest box side 0.2 must not exceed spacing"),
    (("terrain", 0, "size"), [0.05, 0.01], "terrain[0].size: must be [min, max] with 0 < min <= max"),
    (("terrain", 0, "fill"), 1.5, "terrain[0].fill: must be in (0, 1]"),
    (("terrain", 0, "seed"), -1, "terrain[0].seed: must be a non-negative integer"),
    (("goal_radius",), -0.1, "goal_radius: must be positive"),
    (("goal_raduis",), 0.1, "goal_raduis: unknown key; did you mean 'goal_radius'?"),
    (("origin",), "middle", "origin: must be 'corner' or 'centre'"),
    (("start",), DEL, "start: missing required key"),
]


@pytest.mark.parametrize("path,value,message", BAD, ids=[m.split(":")[0] + str(i) for i, (_, _, m) in enumerate(BAD)])
def test_bad_arenas_are_refused_with_a_clear_message(path, value, message):
    with pytest.raises(ArenaError) as info:
        arena_from_dict(edit(path, value), source="bad.yaml")
    assert str(info.value).startswith("bad.yaml: ")
    assert message in str(info.value)
    assert isinstance(info.value, UserError)


def test_overlapping_terrain_regions_are_refused():
    d = base()
    d["terrain"].append({"min": [3.0, 2.5], "max": [4.0, 3.0]})
    with pytest.raises(ArenaError, match=r"terrain\[1\]: overlaps terrain\[0\]"):
        arena_from_dict(d, source="x.yaml")


def test_load_arena_file_errors(tmp_path):
    with pytest.raises(ArenaError, match="cannot read arena file"):
        load_arena(tmp_path / "missing.yaml")
    p = tmp_path / "a.yaml"
    p.write_text("size: [4, 3\n")
    with pytest.raises(ArenaError, match=f"{p}: not valid YAML"):
        load_arena(p)
    p.write_text("- 1\n- 2\n")
    with pytest.raises(ArenaError, match=f"{p}: the arena must be a mapping"):
        load_arena(p)
    d = base()
    d["goals"] = [[2.0, 2.5]]  # on the terrain: allowed
    p.write_text(yaml.safe_dump(d))
    assert load_arena(p).goals.tolist() == [[2.0, 2.5]]
    d["goals"] = [[2.0, 1.0]]  # in the wall
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(ArenaError, match=rf"{p}: goals\[0\]: \(2.0, 1.0\) is inside walls\[0\]"):
        load_arena(p)


def test_occupancy_grid_inflates_walls():
    arena = arena_from_dict(base())
    grid = arena.occupancy(cells=(10, 10), robot_radius=0.2)
    assert grid.shape == (10, 10) and grid.cell_size == pytest.approx((0.4, 0.3))
    # wall x in [1.8, 2.2], y in [0, 2]: columns 4 (1.6-2.0) and 5 (2.0-2.4) overlap it on rows 0..6
    assert grid.blocked[:7, 4:6].all()
    # column 3 has centres at x = 1.4: 0.4 from the wall, free with r = 0.2, blocked with r = 0.45
    assert not grid.blocked[:, 3].any()
    assert arena.occupancy(robot_radius=0.45).blocked[:6, 3].all()
    # above the wall (y > 2.0) the centres of row 7 (y = 2.25) are 0.25 away: free at r = 0.2
    assert not grid.blocked[7:, :].any()
    assert grid.cell_of((2.1, 0.1)) == (0, 5)
    assert grid.cell_of((9.0, -1.0)) == (0, 9)
    np.testing.assert_allclose(grid.centres()[0, 0], [0.2, 0.15])
    assert grid.nearest_free((0, 4)) == (0, 3)
    finer = arena.occupancy(cells=(40, 30), robot_radius=0.2)
    assert finer.shape == (30, 40)
