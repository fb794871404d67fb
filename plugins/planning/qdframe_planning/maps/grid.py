"""Occupancy grid of an arena: the graph A* searches.

Cells are indexed (row, col) = (iy, ix); row 0 is the lowest y. A cell is blocked when a wall overlaps
it, or when its centre is closer than robot_radius to a wall. The first rule keeps every A* path (which
moves between centres of free cells, diagonals only between four free cells) from crossing a wall; the
second keeps the robot's clearance at the centres. The arena border blocks nothing by itself.

Overlap means the open interiors intersect by more than OVERLAP_TOLERANCE (1e-9) of a cell side in
both x and y: a wall that only touches a cell's edge, up to rounding (2.1 computed as 0.7 * 3 =
2.0999999999999996 on 0.3 m cells), does not block the neighbour. So a grid with a map's own cells
blocks exactly the map's wall cells (robot radius 0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from qdframe_planning.maps.geometry import boxes_overlap, point_box_distance

OVERLAP_TOLERANCE = 1e-9  # of a cell side


@dataclass(frozen=True)
class OccupancyGrid:
    """blocked: (rows, cols) bool; bounds: (xmin, ymin, xmax, ymax) in metres."""

    blocked: np.ndarray
    bounds: tuple[float, float, float, float]

    @classmethod
    def from_walls(cls, walls: np.ndarray, bounds, cells=(10, 10), robot_radius: float = 0.2):
        """Grid of cells = (nx, ny) over bounds; walls (w, 4) boxes; robot_radius in metres."""
        nx, ny = int(cells[0]), int(cells[1])
        if nx < 1 or ny < 1:
            raise ValueError(f"cells must be positive, got {cells}")
        xmin, ymin, xmax, ymax = (float(b) for b in bounds)
        xs = np.linspace(xmin, xmax, nx + 1)
        ys = np.linspace(ymin, ymax, ny + 1)
        gx, gy = np.meshgrid(xs, ys)  # (ny+1, nx+1)
        cell_boxes = np.stack([gx[:-1, :-1], gy[:-1, :-1], gx[1:, 1:], gy[1:, 1:]], axis=-1).reshape(-1, 4)
        walls = np.asarray(walls, dtype=float).reshape(-1, 4)
        centres = (cell_boxes[:, :2] + cell_boxes[:, 2:]) / 2
        tol = OVERLAP_TOLERANCE * max(xs[1] - xs[0], ys[1] - ys[0])
        blocked = boxes_overlap(cell_boxes, walls + np.array([tol, tol, -tol, -tol])).any(axis=1)
        blocked |= (point_box_distance(centres, walls) < robot_radius).any(axis=1)
        return cls(blocked.reshape(ny, nx), (xmin, ymin, xmax, ymax))

    @property
    def shape(self) -> tuple[int, int]:
        return self.blocked.shape

    @property
    def cell_size(self) -> tuple[float, float]:
        """(width, height) of one cell in metres."""
        rows, cols = self.blocked.shape
        return ((self.bounds[2] - self.bounds[0]) / cols, (self.bounds[3] - self.bounds[1]) / rows)

    def cell_of(self, xy) -> tuple[int, int]:
        """(row, col) of the cell holding point xy (m), clipped to the grid."""
        cx, cy = self.cell_size
        rows, cols = self.blocked.shape
        col = min(max(int((xy[0] - self.bounds[0]) // cx), 0), cols - 1)
        row = min(max(int((xy[1] - self.bounds[1]) // cy), 0), rows - 1)
        return row, col

    def centres(self) -> np.ndarray:
        """(rows, cols, 2) cell centres in metres."""
        cx, cy = self.cell_size
        rows, cols = self.blocked.shape
        x = self.bounds[0] + (np.arange(cols) + 0.5) * cx
        y = self.bounds[1] + (np.arange(rows) + 0.5) * cy
        gx, gy = np.meshgrid(x, y)
        return np.stack([gx, gy], axis=-1)

    def nearest_free(self, cell) -> tuple[int, int] | None:
        """The free cell whose centre is nearest cell's centre (cell itself when free); None if all blocked."""
        free = np.argwhere(~self.blocked)
        if len(free) == 0:
            return None
        cx, cy = self.cell_size
        d = np.hypot((free[:, 0] - cell[0]) * cy, (free[:, 1] - cell[1]) * cx)
        r, c = free[int(np.argmin(d))]
        return int(r), int(c)
