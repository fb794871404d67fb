"""A* guidance for MCTS expansion: the next waypoint of the optimal grid path from any position.

One Dijkstra from the goal cell (astar.cost_to_go) gives the optimal cost-to-go of every cell, so the
next cell of the optimal path from a cell is its neighbour minimising move cost + cost-to-go: the same
next step an A* search from that cell would return, for every cell at once. Near the goal (in the goal
cell or one move from it) the waypoint is the goal point itself.
"""

from __future__ import annotations

import numpy as np

from qdframe_planning.search.astar import MOVES, allowed_moves, cost_to_go, move_costs
from qdframe_planning.maps.grid import OccupancyGrid


class AStarGuide:
    """Waypoints towards goal (x, y) in metres on grid; built once per goal and grid."""

    def __init__(self, grid: OccupancyGrid, goal):
        self.grid = grid
        self.goal = np.asarray(goal, dtype=float).reshape(2)
        self.goal_cell = grid.cell_of(self.goal)
        self.cost = cost_to_go(grid.blocked, self.goal_cell, grid.cell_size)  # (rows, cols)
        rows, cols = grid.shape
        padded = np.full((rows + 2, cols + 2), np.inf)
        padded[1:-1, 1:-1] = self.cost
        ok = allowed_moves(grid.blocked)
        through = np.stack([
            np.where(ok[m], step + padded[1 + dr: 1 + dr + rows, 1 + dc: 1 + dc + cols], np.inf)
            for m, ((dr, dc), step) in enumerate(zip(MOVES, move_costs(grid.cell_size)))
        ])  # (8, rows, cols) cost of going through each neighbour
        best = through.argmin(axis=0)
        moves = np.array(MOVES)
        r, c = np.indices((rows, cols))
        nr, nc = r + moves[best, 0], c + moves[best, 1]
        self._centres = grid.centres()
        waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]
        at_goal = (
            ((nr == self.goal_cell[0]) & (nc == self.goal_cell[1]))
            | ((r == self.goal_cell[0]) & (c == self.goal_cell[1]))
            | ~np.isfinite(through.min(axis=0))
        )
        waypoints[at_goal] = self.goal
        self.waypoints = waypoints  # (rows, cols, 2)

    def reachable(self, xy) -> bool:
        """The goal can be reached on the grid from the free cell nearest to xy (m)."""
        cell = self.grid.nearest_free(self.grid.cell_of(xy))
        return cell is not None and bool(np.isfinite(self.cost[cell]))

    def distance(self, xy) -> float:
        """Estimated path length (m) from xy to the goal: the goal distance in the goal cell, else the
        minimum over the 3 x 3 cells around xy of |xy - centre| + cost-to-go (inf when unreachable)."""
        r, c = self.grid.cell_of(xy)
        if (r, c) == self.goal_cell:
            return float(np.hypot(*(np.asarray(xy) - self.goal)))
        rows, cols = self.grid.shape
        r0, r1, c0, c1 = max(r - 1, 0), min(r + 2, rows), max(c - 1, 0), min(c + 2, cols)
        near = self._centres[r0:r1, c0:c1] - np.asarray(xy)
        return float((np.hypot(near[..., 0], near[..., 1]) + self.cost[r0:r1, c0:c1]).min())

    def waypoint(self, xy) -> np.ndarray:
        """(2,) next waypoint (m) from position xy (m)."""
        return self.waypoints[self.grid.cell_of(xy)]
