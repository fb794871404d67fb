"""Arenas described in YAML: size, walls (boxes or a grid map), uneven-terrain regions, start pose, goals.

All lengths are metres, yaw is radians (counter-clockwise from +x). Example::

    size: [4.0, 3.0]          # width (x), height (y)
    origin: corner            # corner: the arena is [0, w] x [0, h]; centre: [-w/2, w/2] x [-h/2, h/2]
    walls:                    # axis-aligned rectangles; height (default 0.5) is for the physics plugin
      - {min: [1.8, 0.0], max: [2.2, 2.0], height: 0.5}
    terrain:                  # rectangles filled with small static boxes of irregular heights
      - {min: [0.0, 2.2], max: [4.0, 3.0], spacing: 0.1, size: [0.03, 0.07],
         height: [0.01, 0.05], fill: 0.8, seed: 1}
    start: [0.5, 0.5, 0.0]    # x, y, yaw
    goals: [[3.5, 0.5]]
    goal_radius: 0.25

Walls may overlap each other (to build L or T shapes); terrain regions may not overlap each other or a
wall. Starts and goals must lie inside the arena and outside every wall. Any problem raises ArenaError
naming the file and the key.

Walls may also come from a grid map (gridmap.py), instead of or beside ``walls``::

    map:
      cell: 0.5               # metres per map cell
      height: 0.5             # wall height (default 0.5)
      rows: |
        ..........
        ...####...
        ..........

'.', 'G' and 'S' are passable, any other character is a wall; row 0 is the top of the arena.
rows may also be a list of strings; ``file: some.map`` (a Moving AI octile file, relative to the
arena file) replaces rows. Or in short ``map: [rows...]`` (or a block string) with ``cell: 0.5`` beside it. ``size`` is then
optional (columns * cell by rows * cell; if given it must match); ``origin`` places the map as it
places a sized arena. Blocked cells become walls (merged into rectangles, after the ``walls``
boxes in ``Arena.walls``); a start or goal in one is refused naming the cell (row, col) and its
character. ``Arena.map_cells`` is the map's (cols, rows), the default grid of a plan, and
``Arena.map_occupancy()`` the occupancy grid at the map's resolution (its blocked cells, with
robot radius 0).

Length: the arena schema's example and its checks, key by key, as plan.py's; the geometry is in geometry.py.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from qdframe import yamlfile
from qdframe.errors import UserError

from qdframe_planning.maps.geometry import boxes_overlap, points_in_boxes
from qdframe_planning.maps.grid import OccupancyGrid
from qdframe_planning.maps.gridmap import GridMap, MapError, parse_rows, read_movingai

DEFAULT_WALL_HEIGHT = 0.5
DEFAULT_GOAL_RADIUS = 0.25


class ArenaError(UserError):
    """An arena description that cannot be used; the message names the file and key."""


@dataclass(frozen=True)
class TerrainRegion:
    """A rectangle (xmin, ymin, xmax, ymax) filled with boxes on a jittered grid of pitch spacing.

    Each grid cell holds a box with probability fill; its sides are uniform in size (m), its height
    uniform in height (m), its centre jittered so that it stays inside its cell (boxes never overlap).
    """

    box: tuple[float, float, float, float]
    spacing: float = 0.1
    size: tuple[float, float] = (0.03, 0.07)
    height: tuple[float, float] = (0.01, 0.05)
    fill: float = 1.0
    seed: int = 0

    def obstacles(self) -> tuple[np.ndarray, np.ndarray]:
        """(centres (m, 3), half_extents (m, 3)) of the boxes, z up from the floor; same seed, same boxes."""
        rng = np.random.default_rng(self.seed)
        x0, y0, x1, y1 = self.box
        # whole cells of the pitch: 2.0 m of 0.1 m holds 20 (2.0 // 0.1 is 19.0 in floating point)
        nx, ny = (int(math.floor(extent / self.spacing + 1e-9)) for extent in (x1 - x0, y1 - y0))
        ox = x0 + ((x1 - x0) - nx * self.spacing) / 2 + (np.arange(nx) + 0.5) * self.spacing
        oy = y0 + ((y1 - y0) - ny * self.spacing) / 2 + (np.arange(ny) + 0.5) * self.spacing
        gx, gy = (a.ravel() for a in np.meshgrid(ox, oy))
        n = gx.size
        keep = rng.random(n) < self.fill
        sides = rng.uniform(self.size[0], self.size[1], size=(n, 2))
        heights = rng.uniform(self.height[0], self.height[1], size=n)
        slack = (self.spacing - sides) / 2
        jitter = rng.uniform(-1.0, 1.0, size=(n, 2)) * slack
        centres = np.column_stack([gx + jitter[:, 0], gy + jitter[:, 1], heights / 2])[keep]
        half = np.column_stack([sides / 2, heights / 2])[keep]
        return centres, half


@dataclass(frozen=True)
class Arena:
    """A validated arena. walls: (w, 4) boxes; wall_heights: (w,); start: (3,); goals: (g, 2)."""

    source: str
    width: float
    height: float
    origin: str
    walls: np.ndarray
    wall_heights: np.ndarray
    terrain: tuple[TerrainRegion, ...]
    start: np.ndarray
    goals: np.ndarray
    goal_radius: float
    grid_map: GridMap | None = None

    @property
    def map_cells(self) -> tuple[int, int] | None:
        """(cols, rows) of the arena's grid map, or None without one."""
        return None if self.grid_map is None else self.grid_map.shape[::-1]

    def map_occupancy(self, robot_radius: float = 0.0) -> OccupancyGrid:
        """The occupancy grid whose cells are the map's (robot_radius 0: exactly its blocked cells,
        in grid order, row 0 at the lowest y); ArenaError for an arena without a map."""
        if self.grid_map is None:
            raise ArenaError(f"{self.source}: the arena has no map")
        return self.occupancy(self.map_cells, robot_radius)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) in metres."""
        if self.origin == "centre":
            return (-self.width / 2, -self.height / 2, self.width / 2, self.height / 2)
        return (0.0, 0.0, self.width, self.height)

    def terrain_obstacles(self) -> tuple[np.ndarray, np.ndarray]:
        """(centres (m, 3), half_extents (m, 3)) of every terrain box, for a physics plugin to build."""
        parts = [r.obstacles() for r in self.terrain]
        if not parts:
            return np.zeros((0, 3)), np.zeros((0, 3))
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])

    def wall_solids(self) -> tuple[np.ndarray, np.ndarray]:
        """(centres (w, 3), half_extents (w, 3)) of the walls as boxes standing on the floor."""
        c = (self.walls[:, :2] + self.walls[:, 2:]) / 2
        h = (self.walls[:, 2:] - self.walls[:, :2]) / 2
        z = self.wall_heights[:, None] / 2
        return np.hstack([c, z]), np.hstack([h, z])

    def occupancy(self, cells=(10, 10), robot_radius: float = 0.2) -> OccupancyGrid:
        """Occupancy grid of cells = (nx, ny) with walls inflated by robot_radius (m); see grid.py."""
        return OccupancyGrid.from_walls(self.walls, self.bounds, cells, robot_radius)


def load_arena(path: str | Path) -> Arena:
    """Read and validate an arena YAML file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ArenaError(f"{path}: cannot read arena file: {exc.strerror}") from None
    try:
        data = yamlfile.load(text)
    except yaml.YAMLError as exc:
        raise ArenaError(f"{path}: not valid YAML: {exc}") from None
    return arena_from_dict(data, source=str(path), base_dir=path.parent)


def map_file(path: str | Path) -> Path | None:
    """The Moving AI map file an arena file names (``map: {file: ...}``), resolved; None if none
    (or the arena file cannot be read: load_arena reports that)."""
    path = Path(path)
    try:
        data = yamlfile.load(path.read_text())
    except (OSError, yaml.YAMLError):
        return None
    m = data.get("map") if isinstance(data, dict) else None
    return path.parent / m["file"] if isinstance(m, dict) and isinstance(m.get("file"), str) else None


_TOP_KEYS = {"size", "origin", "walls", "map", "cell", "terrain", "start", "goals", "goal_radius"}
_WALL_KEYS = {"min", "max", "height"}
_MAP_KEYS = {"rows", "file", "cell", "height"}
_TERRAIN_KEYS = {"min", "max", "spacing", "size", "height", "fill", "seed"}


def _grid_map(v: "Validator", data: dict, base_dir: Path | None) -> tuple[GridMap | None, float]:
    """The arena's map (or None) and its wall height, from the keys map and cell."""
    raw = data.get("map")
    if raw is None:
        if "cell" in data:
            v.fail("cell", "only an arena with a map has cells")
        return None, DEFAULT_WALL_HEIGHT
    if isinstance(raw, dict):
        if "cell" in data:
            v.fail("cell", "give cell inside map: {..., cell: ...}, not beside it")
        v.keys("map", raw, _MAP_KEYS, required={"cell"})
        if ("rows" in raw) == ("file" in raw):
            v.fail("map", "give rows (the map's text) or file (a Moving AI .map file), one of them")
        cell = v.positive("map.cell", raw["cell"])
        wall_height = v.positive("map.height", raw.get("height", DEFAULT_WALL_HEIGHT))
        key, text = ("map.rows", raw["rows"]) if "rows" in raw else ("map.file", raw["file"])
    else:
        if "cell" not in data:
            v.fail("cell", "missing: an inline map needs cell (metres per map cell)")
        cell, wall_height = v.positive("cell", data["cell"]), DEFAULT_WALL_HEIGHT
        key, text = "map", raw
    try:
        if key == "map.file":
            if not isinstance(text, str):
                v.fail(key, f"must be a path to a Moving AI .map file, got {text!r}")
            rows = read_movingai(Path(text) if base_dir is None else base_dir / text)
        else:
            rows = parse_rows(text)
    except MapError as exc:
        v.fail(key, str(exc))
    return GridMap(rows, cell), wall_height


def arena_from_dict(data: Any, source: str = "<arena>", base_dir: Path | None = None) -> Arena:
    """Validate a parsed arena description (see the module docstring); source names it in errors,
    base_dir is where a map file's relative path starts (the working directory when None)."""
    v = Validator(source)
    if not isinstance(data, dict):
        v.fail("", f"the arena must be a mapping of keys, got {type(data).__name__}")
    v.keys("", data, _TOP_KEYS, required={"start", "goals"} | (set() if data.get("map") is not None else {"size"}))
    grid_map, map_wall_height = _grid_map(v, data, base_dir)
    if grid_map is not None:
        rows, cols = grid_map.shape
        mw, mh = cols * grid_map.cell, rows * grid_map.cell
        if "size" in data:
            w, h = v.vector("size", data["size"], 2)
            if not (np.isclose(w, mw, rtol=1e-9, atol=0) and np.isclose(h, mh, rtol=1e-9, atol=0)):
                v.fail("size", f"[{w:g}, {h:g}] does not match the map: {cols} columns x {rows} rows of "
                               f"{grid_map.cell:g} m make {mw:g} x {mh:g} m")
        width, height = mw, mh
    else:
        width, height = v.vector("size", data["size"], 2)
    if width <= 0 or height <= 0:
        v.fail("size", f"width and height must be positive, got [{width}, {height}]")
    origin = data.get("origin", "corner")
    if origin not in ("corner", "centre"):
        v.fail("origin", f"must be 'corner' or 'centre', got {origin!r}")
    bounds = (0.0, 0.0, width, height) if origin == "corner" else (-width / 2, -height / 2, width / 2, height / 2)
    v.bounds = bounds

    walls, wall_heights = [], []
    for i, w in enumerate(v.sequence("walls", data.get("walls", []) or [])):
        key = f"walls[{i}]"
        v.keys(key, w, _WALL_KEYS, required={"min", "max"})
        walls.append(v.box(key, w))
        wall_heights.append(v.positive(f"{key}.height", w.get("height", DEFAULT_WALL_HEIGHT)))
    n_boxes = len(walls)
    if grid_map is not None:
        map_walls = grid_map.wall_boxes(bounds)
        walls += map_walls.tolist()
        wall_heights += [map_wall_height] * len(map_walls)
    walls_arr = np.array(walls, dtype=float).reshape(-1, 4)

    def wall_name(j: int) -> str:
        if j < n_boxes:
            return f"walls[{j}]"
        r0, c0, r1, c1 = grid_map.rectangles()[j - n_boxes]
        return f"the map's wall cells rows {r0}-{r1 - 1}, cols {c0}-{c1 - 1}"

    regions = []
    for i, t in enumerate(v.sequence("terrain", data.get("terrain", []) or [])):
        key = f"terrain[{i}]"
        v.keys(key, t, _TERRAIN_KEYS, required={"min", "max"})
        box = v.box(key, t)
        spacing = v.positive(f"{key}.spacing", t.get("spacing", TerrainRegion.spacing))
        size = v.range(f"{key}.size", t.get("size", list(TerrainRegion.size)))
        if size[1] > spacing:
            v.fail(f"{key}.size", f"the largest box side {size[1]} must not exceed spacing {spacing}")
        hrange = v.range(f"{key}.height", t.get("height", list(TerrainRegion.height)))
        fill = v.number(f"{key}.fill", t.get("fill", TerrainRegion.fill))
        if not 0 < fill <= 1:
            v.fail(f"{key}.fill", f"must be in (0, 1], got {fill}")
        seed = t.get("seed", 0)
        if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
            v.fail(f"{key}.seed", f"must be a non-negative integer, got {seed!r}")
        if min(box[2] - box[0], box[3] - box[1]) < spacing:
            v.fail(key, f"the region is narrower than spacing {spacing}, it would hold no obstacle")
        regions.append(TerrainRegion(tuple(box), spacing, tuple(size), tuple(hrange), fill, seed))
    if regions:
        tboxes = np.array([r.box for r in regions])
        over = boxes_overlap(tboxes, tboxes) & ~np.eye(len(regions), dtype=bool)
        if over.any():
            i, j = sorted(np.argwhere(over)[0])
            v.fail(f"terrain[{j}]", f"overlaps terrain[{i}]; terrain regions must not overlap")
        if len(walls_arr):
            over = boxes_overlap(tboxes, walls_arr)
            if over.any():
                i, j = np.argwhere(over)[0]
                v.fail(f"terrain[{i}]", f"overlaps {wall_name(j)}; shrink the region to leave the wall out")

    def free_point(key: str, xy) -> None:
        v.free_point(key, xy, walls_arr[:n_boxes])
        hit = grid_map.blocked_cell_at(xy, bounds) if grid_map is not None else None
        if hit is not None:
            v.fail(key, f"({xy[0]:g}, {xy[1]:g}) is in map cell (row {hit[0]}, col {hit[1]}), which is a wall "
                        f"({hit[2]!r})")

    start = v.vector("start", data["start"], 3)
    free_point("start", start[:2])
    goals_raw = v.sequence("goals", data["goals"])
    if not goals_raw:
        v.fail("goals", "needs at least one goal [x, y]")
    goals = np.array([v.vector(f"goals[{i}]", g, 2) for i, g in enumerate(goals_raw)], dtype=float)
    for i, g in enumerate(goals):
        free_point(f"goals[{i}]", g)
    goal_radius = v.positive("goal_radius", data.get("goal_radius", DEFAULT_GOAL_RADIUS))

    return Arena(
        source=source, width=width, height=height, origin=origin, walls=walls_arr,
        wall_heights=np.array(wall_heights, dtype=float), terrain=tuple(regions),
        start=np.array(start, dtype=float), goals=goals, goal_radius=goal_radius, grid_map=grid_map,
    )


class Validator:
    """Type and range checks that raise ``error('<source>: <key>: <problem>')`` (ArenaError here;
    the plan recipes reuse it with PlanError)."""

    error: type = ArenaError

    def __init__(self, source: str):
        self.source = source
        self.bounds = (0.0, 0.0, 0.0, 0.0)

    def fail(self, key: str, message: str):
        where = f"{self.source}: {key}" if key else self.source
        raise self.error(f"{where}: {message}")

    def keys(self, key: str, mapping: Any, allowed: set[str], required: set[str] = frozenset()) -> dict:
        if not isinstance(mapping, dict):
            self.fail(key, f"must be a mapping, got {type(mapping).__name__}")
        for k in mapping:
            if k not in allowed:
                close = difflib.get_close_matches(str(k), sorted(allowed), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else f"; known keys: {', '.join(sorted(allowed))}"
                self.fail(f"{key}.{k}" if key else str(k), f"unknown key{hint}")
        for k in sorted(set(required) - set(mapping)):
            self.fail(f"{key}.{k}" if key else k, "missing required key")
        return mapping

    def number(self, key: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
            self.fail(key, f"must be a number, got {value!r}")
        return float(value)

    def positive(self, key: str, value: Any) -> float:
        x = self.number(key, value)
        if x <= 0:
            self.fail(key, f"must be positive, got {x}")
        return x

    def sequence(self, key: str, value: Any) -> list:
        if not isinstance(value, list):
            self.fail(key, f"must be a list, got {type(value).__name__}")
        return value

    def vector(self, key: str, value: Any, n: int) -> list[float]:
        if not isinstance(value, list) or len(value) != n:
            self.fail(key, f"must be a list of {n} numbers, got {value!r}")
        return [self.number(key, x) for x in value]

    def range(self, key: str, value: Any) -> list[float]:
        lo, hi = self.vector(key, value, 2)
        if not 0 < lo <= hi:
            self.fail(key, f"must be [min, max] with 0 < min <= max, got {value!r}")
        return [lo, hi]

    def box(self, key: str, mapping: dict) -> list[float]:
        lo = self.vector(f"{key}.min", mapping["min"], 2)
        hi = self.vector(f"{key}.max", mapping["max"], 2)
        if hi[0] <= lo[0] or hi[1] <= lo[1]:
            self.fail(key, f"max {hi} must be greater than min {lo} in x and y (a positive size)")
        x0, y0, x1, y1 = self.bounds
        if lo[0] < x0 or lo[1] < y0 or hi[0] > x1 or hi[1] > y1:
            self.fail(key, f"[{lo}, {hi}] is not inside the arena {self._bounds_text()}")
        return [lo[0], lo[1], hi[0], hi[1]]

    def free_point(self, key: str, xy, walls: np.ndarray) -> None:
        x0, y0, x1, y1 = self.bounds
        if not (x0 < xy[0] < x1 and y0 < xy[1] < y1):
            self.fail(key, f"({xy[0]}, {xy[1]}) is outside the arena {self._bounds_text()}")
        if len(walls):
            inside = points_in_boxes(np.asarray(xy), walls)
            if inside.any():
                self.fail(key, f"({xy[0]}, {xy[1]}) is inside walls[{int(np.argmax(inside))}]")

    def _bounds_text(self) -> str:
        x0, y0, x1, y1 = self.bounds
        return f"x in [{x0}, {x1}], y in [{y0}, {y1}]"
