"""A* optimality: against scipy's Dijkstra on random grids and the Moving AI benchmark lengths."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.sparse import lil_matrix
from scipy.sparse.csgraph import dijkstra

from qdframe_planning.search.astar import astar, cost_to_go

MOVINGAI = Path(__file__).resolve().parents[3].parent / "shared" / "data" / "movingai"


def reference_graph(blocked, cx=1.0, cy=1.0):
    """Independent construction of the 8-connected, no-corner-cutting graph as a sparse matrix."""
    rows, cols = blocked.shape
    g = lil_matrix((rows * cols, rows * cols))
    for r in range(rows):
        for c in range(cols):
            if blocked[r, c]:
                continue
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    nr, nc = r + dr, c + dc
                    if (dr, dc) == (0, 0) or not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr, nc]:
                        continue
                    if dr and dc and (blocked[r, nc] or blocked[nr, c]):
                        continue
                    g[r * cols + c, nr * cols + nc] = math.hypot(dr * cy, dc * cx)
    return g.tocsr()


def path_cost(cells, cx=1.0, cy=1.0):
    d = np.diff(cells, axis=0)
    return float(np.hypot(d[:, 0] * cy, d[:, 1] * cx).sum())


@pytest.mark.parametrize("seed", range(6))
def test_astar_matches_dijkstra_on_random_grids(seed):
    rng = np.random.default_rng(seed)
    rows, cols = 14, 17
    blocked = rng.random((rows, cols)) < 0.3
    cx, cy = (1.0, 1.0) if seed % 2 == 0 else (0.4, 0.25)
    dist = dijkstra(reference_graph(blocked, cx, cy), directed=True)
    free = np.argwhere(~blocked)
    reach = np.isfinite(dist[free[:, 0] * cols + free[:, 1]]).sum(axis=1)
    start = tuple(free[int(np.argmax(reach))])  # a start in the largest connected region
    s = start[0] * cols + start[1]
    field = cost_to_go(blocked, start, (cx, cy))
    n_reached = 0
    for goal in free[rng.choice(len(free), 25, replace=False)]:
        goal = tuple(goal)
        expected = dist[s, goal[0] * cols + goal[1]]
        result = astar(blocked, start, goal, (cx, cy))
        assert field[goal] == pytest.approx(expected) if np.isfinite(expected) else field[goal] == np.inf
        if not np.isfinite(expected):
            assert result is None
            continue
        n_reached += 1
        assert result.length == pytest.approx(expected, abs=1e-9)
        cells = result.cells
        assert tuple(cells[0]) == start and tuple(cells[-1]) == goal
        assert not blocked[cells[:, 0], cells[:, 1]].any()
        steps = np.abs(np.diff(cells, axis=0))
        assert steps.max() <= 1 and (steps.sum(axis=1) > 0).all()
        diag = np.flatnonzero(steps.sum(axis=1) == 2)
        for i in diag:  # no corner cutting
            (r, c), (nr, nc) = cells[i], cells[i + 1]
            assert not blocked[r, nc] and not blocked[nr, c]
        assert path_cost(cells, cx, cy) == pytest.approx(result.length)
    assert n_reached > 5


def test_no_corner_cutting_makes_detour():
    blocked = np.array([[0, 1], [0, 0]], dtype=bool)
    # (1, 1) -> (0, 0) diagonally would cut the corner at (0, 1): must go via (1, 0).
    result = astar(blocked, (1, 1), (0, 0))
    assert result.length == pytest.approx(2.0)
    assert [tuple(c) for c in result.cells] == [(1, 1), (1, 0), (0, 0)]
    same = astar(blocked, (1, 0), (1, 0))
    assert same.length == 0.0 and same.cells.tolist() == [[1, 0]]


def test_unreachable_goal_returns_none():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[:, 2] = True
    assert astar(blocked, (0, 0), (4, 4)) is None
    assert np.isinf(cost_to_go(blocked, (4, 4))[0, 0])
    # a diagonal gap is closed too (corner cutting forbidden)
    blocked = np.array([[0, 1], [1, 0]], dtype=bool)
    assert astar(blocked, (0, 0), (1, 1)) is None
    assert astar(blocked, (0, 0), (0, 1)) is None  # goal blocked


def load_movingai():
    map_path, scen_path = MOVINGAI / "arena.map", MOVINGAI / "arena.map.scen"
    if not map_path.exists() or not scen_path.exists():
        pytest.skip(f"needs external data, not shipped: a Moving AI benchmark map and its scenarios (with the "
                    f"published optimal lengths) in {MOVINGAI}")
    lines = map_path.read_text().splitlines()
    start = lines.index("map") + 1
    height = int(lines[1].split()[1])
    grid = lines[start: start + height]
    blocked = np.array([[ch not in ".GS" for ch in row] for row in grid])
    rows = [l.split("\t") for l in scen_path.read_text().splitlines()[1:]]
    scen = [r for r in rows if len(r) == 9]  # the file ends with a citation block
    return blocked, scen


def test_movingai_optimal_lengths():
    blocked, scen = load_movingai()
    assert len(scen) == 130 and blocked.shape == (49, 49)
    for s in scen:
        sx, sy, gx, gy = (int(v) for v in s[4:8])
        result = astar(blocked, (sy, sx), (gy, gx))
        assert result is not None, s
        assert result.length == pytest.approx(float(s[8]), abs=1e-6), s


@pytest.mark.parametrize("seed", range(3))
def test_astar_is_optimal_on_cells_taller_than_wide(seed):
    """Cells 0.25 wide and 0.4 tall: every start and goal of a small grid against scipy's Dijkstra."""
    rng = np.random.default_rng(100 + seed)
    blocked = rng.random((8, 9)) < 0.3
    dist = dijkstra(reference_graph(blocked, 0.25, 0.4), directed=True)
    free = [tuple(int(v) for v in c) for c in np.argwhere(~blocked)]
    for s in free:
        for g in free:
            expected = dist[s[0] * 9 + s[1], g[0] * 9 + g[1]]
            result = astar(blocked, s, g, (0.25, 0.4))
            if np.isfinite(expected):
                assert result is not None and result.length == pytest.approx(expected, abs=1e-9)
            else:
                assert result is None


def test_grids_given_as_integers_and_cells_outside():
    """0/1 integer grids mean the same as booleans; a cell outside the grid is an error naming it;
    a blocked start or goal has no path."""
    from qdframe_planning.search.astar import allowed_moves

    ints = np.array([[0, 1, 0], [0, 1, 0], [0, 0, 0]])
    path = astar(ints, (0, 0), (0, 2))
    assert path is not None and path.length == 6.0  # round the wall, no corner cut: 6 straight moves
    np.testing.assert_array_equal(allowed_moves(ints), allowed_moves(ints.astype(bool)))
    np.testing.assert_array_equal(cost_to_go(ints, (0, 2)), cost_to_go(ints.astype(bool), (0, 2)))
    for cell in ((3, 0), (0, 3), (-1, 0), (0, -1)):
        with pytest.raises(ValueError, match=rf"^cell \({cell[0]}, {cell[1]}\) is outside the grid of shape \(3, 3\)$"):
            astar(ints, cell, (0, 0))
        with pytest.raises(ValueError, match=r"is outside the grid"):
            astar(ints, (0, 0), cell)
    assert astar(ints, (0, 1), (2, 2)) is None and astar(ints, (2, 2), (0, 1)) is None


def test_allowed_moves_from_a_blocked_cell():
    """The documented rule, written out: a move lands on a free cell, a diagonal also needs both
    orthogonal neighbours free, and the source may be blocked (a robot beside a wall)."""
    from qdframe_planning.search.astar import MOVES, allowed_moves

    blocked = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=bool)
    ok = allowed_moves(blocked)
    assert ok.dtype == bool and ok.shape == (8, 3, 3)
    free = lambda r, c: 0 <= r < 3 and 0 <= c < 3 and not blocked[r, c]  # noqa: E731
    for m, (dr, dc) in enumerate(MOVES):
        for r in range(3):
            for c in range(3):
                want = free(r + dr, c + dc) and (not (dr and dc) or (free(r + dr, c) and free(r, c + dc)))
                assert ok[m, r, c] == want, (m, r, c)
    assert ok[MOVES.index((0, 1)), 1, 1] and ok[MOVES.index((1, 0)), 1, 1]  # out of the blocked centre


def test_cost_to_go_at_and_to_a_blocked_goal():
    blocked = np.zeros((3, 4), dtype=bool)
    field = cost_to_go(blocked, (1, 2))
    assert field[1, 2] == 0.0 and field[1, 3] == 1.0 and field[0, 0] == pytest.approx(1 + math.sqrt(2))
    blocked[1, 2] = True
    field = cost_to_go(blocked, (1, 2))
    assert field.shape == (3, 4) and field.dtype == float and np.isinf(field).all()
