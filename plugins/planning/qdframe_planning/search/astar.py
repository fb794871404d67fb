"""A* and cost-to-go on an occupancy grid.

8-connected moves between free cells: straight moves cost the cell width (columns) or height (rows),
diagonals cost their hypotenuse (sqrt(2) on unit cells), and a diagonal is allowed only when both
orthogonal neighbours are free (no corner cutting). The heuristic is the Euclidean distance, which is
admissible and consistent under these costs, so A* returns optimal paths.
Cells are (row, col); blocked has shape (rows, cols); cell_size = (width, height) of a cell.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

# (d_row, d_col) of the 8 moves.
MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1))


@dataclass(frozen=True)
class GridPath:
    """cells: (k, 2) int (row, col) from start to goal inclusive; length in cell_size units."""

    cells: np.ndarray
    length: float


def move_costs(cell_size=(1.0, 1.0)) -> tuple[float, ...]:
    """Cost of each move in MOVES for cells of (width, height)."""
    cx, cy = cell_size
    return tuple(math.hypot(dc * cx, dr * cy) for dr, dc in MOVES)


def astar(blocked: np.ndarray, start, goal, cell_size=(1.0, 1.0)) -> GridPath | None:
    """Optimal path from start to goal (row, col), or None when a cell is blocked or no path exists."""
    blocked = np.asarray(blocked, dtype=bool)
    rows, cols = blocked.shape
    start, goal = (int(start[0]), int(start[1])), (int(goal[0]), int(goal[1]))
    for c in (start, goal):
        if not (0 <= c[0] < rows and 0 <= c[1] < cols):
            raise ValueError(f"cell {c} is outside the grid of shape {blocked.shape}")
    if blocked[start] or blocked[goal]:
        return None
    free = (~blocked).tolist()
    cx, cy = float(cell_size[0]), float(cell_size[1])
    costs = move_costs(cell_size)
    gr, gc = goal

    def h(r: int, c: int) -> float:
        return math.hypot((c - gc) * cx, (r - gr) * cy)

    g = {start: 0.0}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    closed = set()
    heap = [(h(*start), 0.0, start)]
    while heap:
        _, gs, cell = heapq.heappop(heap)
        if cell in closed:
            continue
        if cell == goal:
            out = [cell]
            while cell in parent:
                cell = parent[cell]
                out.append(cell)
            return GridPath(np.array(out[::-1], dtype=int), gs)
        closed.add(cell)
        r, c = cell
        for (dr, dc), step in zip(MOVES, costs):
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or not free[nr][nc]:
                continue
            if dr and dc and not (free[r][nc] and free[nr][c]):
                continue
            ng = gs + step
            nxt = (nr, nc)
            if ng < g.get(nxt, math.inf):
                g[nxt] = ng
                parent[nxt] = cell
                heapq.heappush(heap, (ng + h(nr, nc), ng, nxt))
    return None


def allowed_moves(blocked: np.ndarray) -> np.ndarray:
    """(8, rows, cols) bool: move MOVES[m] from a cell lands on a free cell without cutting a corner.

    The source cell itself may be blocked (a robot can stand near a wall); only the move is checked.
    """
    blocked = np.asarray(blocked, dtype=bool)
    rows, cols = blocked.shape
    free = np.zeros((rows + 2, cols + 2), dtype=bool)
    free[1:-1, 1:-1] = ~blocked

    def shifted(dr: int, dc: int) -> np.ndarray:
        return free[1 + dr: 1 + dr + rows, 1 + dc: 1 + dc + cols]

    out = np.empty((len(MOVES), rows, cols), dtype=bool)
    for m, (dr, dc) in enumerate(MOVES):
        ok = shifted(dr, dc)
        if dr and dc:
            ok = ok & shifted(dr, 0) & shifted(0, dc)
        out[m] = ok
    return out


def cost_to_go(blocked: np.ndarray, goal, cell_size=(1.0, 1.0)) -> np.ndarray:
    """(rows, cols) optimal path length from every cell to goal (inf when unreachable or blocked).

    A Dijkstra from the goal over the same moves as astar (the moves are symmetric).
    """
    blocked = np.asarray(blocked, dtype=bool)
    rows, cols = blocked.shape
    goal = (int(goal[0]), int(goal[1]))
    if blocked[goal]:
        return np.full((rows, cols), np.inf)
    ok = allowed_moves(blocked).tolist()
    costs = move_costs(cell_size)
    d = np.full((rows, cols), np.inf).tolist()
    d[goal[0]][goal[1]] = 0.0
    heap = [(0.0, goal)]
    while heap:
        dc_, (r, c) = heapq.heappop(heap)
        if dc_ > d[r][c]:
            continue
        for m, (dr, dc) in enumerate(MOVES):
            if not ok[m][r][c]:
                continue
            nr, nc = r + dr, c + dc
            nd = dc_ + costs[m]
            if nd < d[nr][nc]:
                d[nr][nc] = nd
                heapq.heappush(heap, (nd, (nr, nc)))
    return np.array(d)
