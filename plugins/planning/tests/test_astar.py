"""A* optimality: against scipy's Dijkstra on random grids and the Moving AI benchmark lengths."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.sparse import lil_matrix
from scipy.sparse.csgraph import dijkstra

from qdframe_planning.astar import astar, cost_to_go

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
        pytest.skip(f"Moving AI data not found in {MOVINGAI}")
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
