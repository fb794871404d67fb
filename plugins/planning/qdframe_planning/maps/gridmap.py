"""Grid maps: an arena's walls given as cells, an ASCII map or a Moving AI octile ``.map`` file.

Characters: '.', 'G' and 'S' are passable (Moving AI's passable set), every other character is a
wall ('#', '@', 'T', 'O', 'W', ...). Row 0 of the text is the top of the arena (highest y) and
column 0 its left (lowest x); with edges xs = linspace(xmin, xmax, cols + 1) and ys =
linspace(ymin, ymax, rows + 1), text row r, column c is the box [xs[c], xs[c + 1]] x
[ys[rows - 1 - r], ys[rows - r]]: the same edges as an occupancy grid of the map's own shape, so
walls end exactly on its cell borders. Runs of blocked cells are merged into rectangles
(``rectangles``), a few dozen boxes for a 49 x 49 map instead of one per cell.

A Moving AI file: ``type octile``, ``height H``, ``width W``, ``map``, then H rows of W characters;
lines after them (some copies append a citation block) are ignored.
Problems raise MapError (a ValueError) with the message alone; arena.py adds the file and key.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

PASSABLE = frozenset(".GS")


class MapError(ValueError):
    """A map that cannot be read; the message says why (arena.py names the file and key)."""


@dataclass(frozen=True)
class GridMap:
    """rows: the map's text, row 0 on top; cell: metres per cell."""

    rows: tuple[str, ...]
    cell: float

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of the text."""
        return len(self.rows), len(self.rows[0])

    @property
    def blocked(self) -> np.ndarray:
        """(rows, cols) bool in text order (row 0 on top): True for a wall character."""
        return np.array([[ch not in PASSABLE for ch in row] for row in self.rows], dtype=bool)

    def rectangles(self) -> np.ndarray:
        """(k, 4) int (row0, col0, row1, col1), row1 and col1 exclusive: the blocked cells as
        horizontal runs merged down over rows with the same run; disjoint, together all blocked cells."""
        out, open_runs = [], {}  # (col0, col1) -> first row
        for r, line in enumerate(list(self.blocked) + [np.zeros(self.shape[1], dtype=bool)]):
            padded = np.concatenate([[False], line, [False]])
            edges = np.flatnonzero(padded[1:] != padded[:-1])
            runs = set(zip(edges[::2].tolist(), edges[1::2].tolist()))
            for run in [k for k in open_runs if k not in runs]:
                out.append((open_runs.pop(run), run[0], r, run[1]))
            for run in runs - set(open_runs):
                open_runs[run] = r
        return np.array(sorted(out), dtype=int).reshape(-1, 4)

    def edges(self, bounds) -> tuple[np.ndarray, np.ndarray]:
        """(xs (cols + 1,), ys (rows + 1,)) cell edges in metres over bounds (xmin, ymin, xmax, ymax)."""
        rows, cols = self.shape
        return np.linspace(bounds[0], bounds[2], cols + 1), np.linspace(bounds[1], bounds[3], rows + 1)

    def wall_boxes(self, bounds) -> np.ndarray:
        """(k, 4) boxes (xmin, ymin, xmax, ymax) in metres of the merged rectangles."""
        xs, ys = self.edges(bounds)
        n = self.shape[0]
        r = self.rectangles()
        return np.column_stack([xs[r[:, 1]], ys[n - r[:, 2]], xs[r[:, 3]], ys[n - r[:, 0]]]).reshape(-1, 4)

    def blocked_cell_at(self, xy, bounds) -> tuple[int, int, str] | None:
        """(row, col, character) of a blocked cell holding point xy (m, borders included), or None."""
        xs, ys = self.edges(bounds)
        n = self.shape[0]
        for r, c in np.argwhere(self.blocked):
            if xs[c] <= xy[0] <= xs[c + 1] and ys[n - 1 - r] <= xy[1] <= ys[n - r]:
                return int(r), int(c), self.rows[r][c]
        return None


def parse_rows(value) -> tuple[str, ...]:
    """The rows of an inline map: a list of strings or one block string (lines); MapError otherwise."""
    if isinstance(value, str):
        rows = value.splitlines()
    elif isinstance(value, list) and all(isinstance(r, str) for r in value):
        rows = list(value)
    else:
        raise MapError(f"must be a list of strings or a block string, one map row each, got {value!r}")
    return check_rows(rows)


def check_rows(rows: list[str]) -> tuple[str, ...]:
    """rows unchanged if they form a non-empty rectangle; MapError naming the first ragged row."""
    if not rows or not rows[0]:
        raise MapError("the map is empty")
    for i, row in enumerate(rows):
        if len(row) != len(rows[0]):
            raise MapError(f"row {i} has {len(row)} characters, row 0 has {len(rows[0])}: rows must be "
                           "of equal length")
    return tuple(rows)


def read_movingai(path: Path) -> tuple[str, ...]:
    """The rows of a Moving AI octile map file; MapError for an unreadable file, an unknown header,
    or rows that do not match its height and width."""
    try:
        lines = Path(path).read_text().splitlines()
    except OSError as exc:
        raise MapError(f"cannot read map file {path}: {exc.strerror}") from None
    header = [line.split() for line in lines[:4]]
    if (len(header) < 4 or header[0] != ["type", "octile"] or len(header[1]) != 2 or header[1][0] != "height"
            or len(header[2]) != 2 or header[2][0] != "width" or header[3] != ["map"]
            or not header[1][1].isdigit() or not header[2][1].isdigit()):
        raise MapError(f"{path}: not a Moving AI octile map (expected the header lines 'type octile', "
                       f"'height H', 'width W', 'map'; got {lines[:4]!r})")
    height, width = int(header[1][1]), int(header[2][1])
    rows = [line.rstrip("\r") for line in lines[4:4 + height]]  # what follows (a citation block) is ignored
    if len(rows) != height:
        raise MapError(f"{path}: the header says height {height}, the map has {len(rows)} rows")
    rows = check_rows(rows)
    if len(rows[0]) != width:
        raise MapError(f"{path}: the header says width {width}, the rows have {len(rows[0])} characters")
    return rows
