"""Plan files: the YAML schema of a planning run and its checks (``load_plan`` -> ``Plan``).

A plan file (all keys but arena, repertoire and robot optional)::

    name: planning-wall                  # default: the file's stem
    arena: arenas/wall.yaml              # relative to the plan file
    repertoire: runs/hexapod/layer2      # a complete layer-2 run folder (relative to the working dir)
    robot: {type: hexapod, walks: "${repertoire}"}   # kind "robot"; "${repertoire}" is replaced
    plugins: []                          # extra plugin modules (a robot or planner of your own)
    planner: {type: mcts, iterations: 1000, exploration: 200 (or C: 200), alpha: 0.5, expansion: astar,
              leaf: rollout, discount: 0.9, rollout_depth: 20, candidates: 100, r_goal: 1000,
              r_collision: -1}           # kind "planner" (planners.py); default {type: mcts}
    adaptation: {type: gp_ucb, penalty: 0.1, window: 5, kappa: 0.2, length_scale: 0.1,
                 signal_variance: 0.04, noise_variance: 0.01}   # kind "adaptation" (adaptations.py):
                                         # gp_ucb (default) | min_swing | max_swing | fixed (value: x)
    goals: arena                         # or [[x, y], ...]; visited in order, each from the last pose
    from_start: false                    # true: every goal from the arena's start (thesis figure 4.6)
    goal_radius: null                    # null: the arena's
    max_steps: 50                        # controllers per goal (the step cap)
    seed: 0                              # or seeds: [0, 1, 2]: every variant once per seed, as
                                         # variants NAME-seedK of the group NAME (summaries pool them)
    grid: [10, 10]                       # occupancy cells (nx, ny) for A*; default the map's cells
                                         # for an arena given as a map, else 10 x 10
    border_walls: true                   # the arena border as walls in the robot's world
    min_distance: 0.0                    # drop repertoire actions moving less than this (m)
    bo_figures: [1, 6, 11]               # controllers whose GP model and acquisition are drawn
    variants:                            # runs compared in one folder; each may override planner,
      - {name: mcts, planner: {iterations: 10000, expansion: uniform}}   # adaptation, max_steps,
      - {name: mcts_astar}                                               # seed or seeds, goals

The older keys stay valid: ``mcts: {...}`` is ``planner: {type: mcts, ...}``, and ``swing: bo`` or
``swing: {policy: bo|min_swing|max_swing|fixed, value, penalty, ...}`` is ``adaptation`` of type
gp_ucb, min_swing, max_swing or fixed with the same parameters; giving both forms is an error. A
variant's planner (or mcts) without a type, or with the top level's type, overrides only the
parameters it names; its adaptation likewise, while a variant's ``swing`` replaces the adaptation.
Every problem is a PlanError (a UserError) ``<file>: <key>: <problem>``.

Length: the plan schema's example above is a third of it; the checks follow the keys one by one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from qdframe import yamlfile
from qdframe.errors import UserError
from qdframe.storage.names import check_folder_names

from qdframe_planning.errors import PlanError
from qdframe_planning.maps.arena import Arena, Validator, load_arena

PLAN_KEYS = {"name", "description", "plugins", "arena", "repertoire", "robot", "planner", "mcts", "adaptation",
             "swing", "goals", "goal_radius", "max_steps", "seed", "seeds", "grid", "border_walls", "from_start",
             "min_distance", "bo_figures", "variants"}
VARIANT_KEYS = {"name", "planner", "mcts", "adaptation", "swing", "max_steps", "seed", "seeds", "goals"}
MAX_GRID_CELLS = 4_000_000  # A*'s occupancy grid: 2,000 x 2,000 cells (a Moving AI map is at most 1,024^2)
# the files a plan run writes beside its variants' folders (outputs.py, runner.py)
PLAN_OUTPUT_FILES = ("plan.yaml", "summary.json", "summary.md", "progress.png", "prediction.png",
                     "qdframe-output.json")
SWING_POLICIES = {"bo": "gp_ucb", "min_swing": "min_swing", "max_swing": "max_swing", "fixed": "fixed"}


@dataclass
class Variant:
    """One run of a plan: planner and adaptation as {"type": name, **parameters} (defaults filled in);
    group: the variant's name in the plan file (its runs over ``seeds`` share it)."""

    name: str
    planner: dict
    adaptation: dict
    max_steps: int
    seed: int
    goals: np.ndarray
    group: str = ""

    def __post_init__(self):
        self.group = self.group or self.name


@dataclass
class Plan:
    """A validated plan recipe."""

    source: str
    name: str
    arena: Arena
    arena_path: Path
    repertoire: Path
    robot: dict
    plugins: tuple[str, ...]
    goal_radius: float
    grid: tuple[int, int]
    border_walls: bool
    from_start: bool
    min_distance: float
    bo_figures: list[int]
    variants: list[Variant] = field(default_factory=list)
    raw: dict = field(default_factory=dict)


class _Check(Validator):
    """The arena's checks, raising PlanError, plus the plan's own."""

    error = PlanError

    def number(self, key: str, value: Any, integer: bool = False, low: float | None = None) -> float:
        ok = isinstance(value, int) if integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok or not np.isfinite(value):
            self.fail(key, f"must be {'an integer' if integer else 'a number'}, got {value!r}")
        if low is not None and value < low:
            self.fail(key, f"must be >= {low}, got {value!r}")
        return int(value) if integer else float(value)

    def seeds(self, prefix: str, mapping: dict, base: list[int]) -> list[int]:
        """mapping's seed (one) or seeds (a list of distinct ones), else base; a null one is not given
        (so ``--set seed=null --set "seeds=[0, 1]"`` runs a plan file's variants over seeds)."""
        mapping = {k: mapping[k] for k in ("seed", "seeds") if mapping.get(k) is not None}
        if "seed" in mapping and "seeds" in mapping:
            self.fail(f"{prefix}seeds", "give seed or seeds, not both")
        if "seed" in mapping:
            return [self.number(f"{prefix}seed", mapping["seed"], integer=True, low=0)]
        if "seeds" in mapping:
            value = mapping["seeds"]
            if not isinstance(value, list) or not value:
                self.fail(f"{prefix}seeds", f"must be a non-empty list of seeds, got {value!r}")
            out = [self.number(f"{prefix}seeds[{i}]", x, integer=True, low=0) for i, x in enumerate(value)]
            if len(set(out)) != len(out):
                self.fail(f"{prefix}seeds", f"has a seed twice: {value!r}")
            return out
        return base

    def goals(self, key: str, value: Any, arena: Arena) -> np.ndarray:
        if value == "arena":
            return arena.goals.copy()
        if not isinstance(value, list) or not value:
            self.fail(key, f"must be 'arena' or a non-empty list of [x, y], got {value!r}")
        out = []
        self.bounds = arena.bounds
        for i, g in enumerate(value):
            if not isinstance(g, list) or len(g) != 2:
                self.fail(f"{key}[{i}]", f"must be [x, y], got {g!r}")
            x, y = (self.number(f"{key}[{i}]", v) for v in g)
            self.free_point(f"{key}[{i}]", (x, y), arena.walls)  # inside the arena, in no wall
            out.append((x, y))
        return np.array(out, dtype=float)

    def component(self, registry, kind: str, prefix: str, mapping: dict, new: str, old: str,
                  translate, base: dict | None, default: str, merge_old: bool) -> dict:
        """mapping's planner or adaptation, checked and constructed once, as {"type", **params}.

        new / old: the key and its older form (translate turns the old value into a component
        mapping); base: the top level's, which a variant's value without a type (or with the same
        type) overrides, as does the old form when merge_old; default: the type when none is given."""
        from qdframe.recipes.recipe import component

        if new in mapping and old in mapping:
            self.fail(f"{prefix}{new}", f"give {new} or {old} (its older form), not both")
        key = f"{prefix}{new}" if new in mapping or old not in mapping else f"{prefix}{old}"
        if new in mapping:
            value, merge = mapping[new], True
            if isinstance(value, str):
                value = {"type": value}
            if not isinstance(value, dict):
                self.fail(key, f"must be a mapping with type (a {kind}), got {value!r}")
        elif old in mapping:
            value, merge = translate(key, mapping[old]), merge_old
        elif base is not None:
            return base
        else:
            value, merge = {"type": default}, False
        if base is not None and value.get("type", base["type"]) != base["type"]:
            merge = False
        value = dict(value)
        if base is not None and merge:
            value.setdefault("type", base["type"])
        cls = None
        if "type" in value:
            try:
                cls = registry.get(kind, value["type"], where=f"{self.source}: {key}.type")
            except UserError as exc:
                raise PlanError(str(exc)) from None
        for alias, name in (getattr(cls, "aliases", None) or {}).items():
            if alias in value:
                if name in value:
                    self.fail(f"{key}.{alias}", f"give {alias} or {name}, not both")
                value = {(name if k == alias else k): x for k, x in value.items()}
        if base is not None and merge:
            value = {**base, **value}
        try:
            resolved = component(registry, kind, value, f"{self.source}: {key}")
        except UserError as exc:
            raise PlanError(str(exc)) from None
        try:  # the component's own range checks, before anything runs
            cls(**{k: x for k, x in resolved.items() if k != "type"})
        except (TypeError, ValueError) as exc:
            self.fail(key, f"{resolved['type']} refused its parameters: {exc}")
        return resolved

    def mcts(self, key: str, value: Any) -> dict:
        """The older ``mcts:`` mapping as a planner mapping."""
        if not isinstance(value, (dict, type(None))):
            self.fail(key, f"must be a mapping of MCTS parameters, got {value!r}")
        return {"type": "mcts", **(value or {})}

    def swing(self, key: str, value: Any) -> dict:
        """The older ``swing:`` policy name or mapping as an adaptation mapping."""
        if isinstance(value, str):
            value = {"policy": value}
        if not isinstance(value, dict):
            self.fail(key, f"must be a policy name or a mapping with policy, got {value!r}")
        policy = value.get("policy", "bo")
        if policy not in SWING_POLICIES:
            self.fail(f"{key}.policy", f"must be one of {', '.join(SWING_POLICIES)}, got {policy!r}")
        return {"type": SWING_POLICIES[policy], **{k: x for k, x in value.items() if k != "policy"}}


def read_plan_dict(path: str | Path, overrides: list[str] = ()) -> dict:
    """The plan file's mapping with --set overrides (KEY.PATH=YAML) applied."""
    path = Path(path)
    try:
        data = yamlfile.load(path.read_text())
    except FileNotFoundError:
        raise PlanError(f"{path}: no such plan file") from None
    except OSError as exc:
        raise PlanError(f"{path}: cannot read ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise PlanError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise PlanError(f"{path}: a plan must be a mapping of keys, got {type(data).__name__}")
    return apply_overrides(data, overrides, str(path))


def apply_overrides(data: dict, overrides, source: str) -> dict:
    """data with --set overrides (KEY.PATH=YAML) applied in place; errors name source."""
    from qdframe.errors import RecipeError
    from qdframe.recipes.recipe import apply_override, parse_override

    for text in overrides:
        try:
            apply_override(data, *parse_override(text))
        except RecipeError as exc:
            raise PlanError(f"{source}: {exc}") from None
    return data


def resolve_arena_path(arena: str, base_dir: Path) -> Path:
    """The arena file a plan names: relative to the plan's folder if it exists there, else as given."""
    path = Path(arena)
    if not path.is_absolute() and (base_dir / path).exists():
        return base_dir / path
    return path


def load_plan(path: str | Path, overrides: list[str] = (), repertoire: str | None = None) -> Plan:
    """Read and validate a plan file; repertoire (a run folder) replaces the file's when given."""
    path = Path(path)
    data = read_plan_dict(path, overrides)
    if repertoire is not None:
        data["repertoire"] = str(repertoire)
    return plan_from_dict(data, source=str(path), base_dir=path.parent)


def plan_from_dict(data: dict, source: str = "<plan>", base_dir: Path = Path(".")) -> Plan:
    from qdframe.plugins import load_registry
    from qdframe.recipes.recipe import component
    from qdframe.storage.results import check_complete

    from qdframe_planning.repertoire import load_actions

    v = _Check(source)
    v.keys("", data, PLAN_KEYS, required={"arena", "repertoire", "robot"})
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str) or not name:
        v.fail("name", f"must be a non-empty string, got {name!r}")
    if not isinstance(data["arena"], str):
        v.fail("arena", f"must be a path to an arena file, got {data['arena']!r}")
    arena_path = resolve_arena_path(data["arena"], base_dir)
    if not arena_path.exists():
        v.fail("arena", f"{data['arena']} does not exist (relative paths start at {base_dir})")
    arena = load_arena(arena_path)
    if not isinstance(data["repertoire"], str):
        v.fail("repertoire", f"must be a run folder path, got {data['repertoire']!r}")
    try:
        repertoire = check_complete(Path(data["repertoire"]), f"{source}: repertoire")
    except UserError as exc:
        raise PlanError(str(exc)) from None

    robot_raw = data["robot"]
    if isinstance(robot_raw, str):
        robot_raw = {"type": robot_raw}
    robot_raw = _substitute(robot_raw, "${repertoire}", str(repertoire))
    plugins = data.get("plugins", [])
    if not isinstance(plugins, list) or not all(isinstance(p, str) for p in plugins):
        v.fail("plugins", f"must be a list of plugin module names, got {plugins!r}")
    try:
        registry = load_registry(tuple(plugins))
    except UserError as exc:
        raise PlanError(f"{source}: {exc}") from None
    try:
        robot = component(registry, "robot", robot_raw, f"{source}: robot")
    except UserError as exc:
        raise PlanError(str(exc)) from None

    goal_radius = data.get("goal_radius")
    goal_radius = arena.goal_radius if goal_radius is None else v.number("goal_radius", goal_radius, low=1e-9)
    grid = data.get("grid", list(arena.map_cells) if arena.map_cells else [10, 10])
    if not isinstance(grid, list) or len(grid) != 2:
        v.fail("grid", f"must be [nx, ny], got {grid!r}")
    grid = tuple(v.number("grid", g, integer=True, low=1) for g in grid)
    if grid[0] * grid[1] > MAX_GRID_CELLS:
        v.fail("grid", f"{grid[0]} x {grid[1]} cells is more than the {MAX_GRID_CELLS:,} A* is given "
                       f"(its occupancy and costs would not fit in memory); give a coarser grid")
    border = data.get("border_walls", True)
    if not isinstance(border, bool):
        v.fail("border_walls", f"must be true or false, got {border!r}")
    from_start = data.get("from_start", False)
    if not isinstance(from_start, bool):
        v.fail("from_start", f"must be true or false, got {from_start!r}")
    min_distance = v.number("min_distance", data.get("min_distance", 0.0), low=0)
    bo_figures = data.get("bo_figures", [1, 6, 11])
    if not isinstance(bo_figures, list):
        v.fail("bo_figures", f"must be a list of controller numbers (1-based), got {bo_figures!r}")
    bo_figures = [v.number("bo_figures", b, integer=True, low=1) for b in bo_figures]

    def planner(mapping, prefix, base):
        return v.component(registry, "planner", prefix, mapping, "planner", "mcts", v.mcts, base, "mcts",
                           merge_old=True)

    def adaptation(mapping, prefix, base):
        return v.component(registry, "adaptation", prefix, mapping, "adaptation", "swing", v.swing, base,
                           "gp_ucb", merge_old=False)

    base_planner = planner(data, "", None)
    base_adaptation = adaptation(data, "", None)
    base_steps = v.number("max_steps", data.get("max_steps", 50), integer=True, low=1)
    base_seeds = v.seeds("", data, [0])
    base_goals = v.goals("goals", data.get("goals", "arena"), arena)

    raw_variants = data.get("variants") or [{"name": "main"}]
    if not isinstance(raw_variants, list):
        v.fail("variants", f"must be a list of mappings with a name, got {raw_variants!r}")
    variants, folders = [], []
    for i, rv in enumerate(raw_variants):
        key = f"variants[{i}]"
        v.keys(key, rv, VARIANT_KEYS, required={"name"})
        vname = rv["name"]
        steps = v.number(f"{key}.max_steps", rv["max_steps"], integer=True, low=1) if "max_steps" in rv else base_steps
        seeds = v.seeds(f"{key}.", rv, base_seeds)
        goals = v.goals(f"{key}.goals", rv["goals"], arena) if "goals" in rv else base_goals
        run_planner, run_adaptation = planner(rv, f"{key}.", base_planner), adaptation(rv, f"{key}.", base_adaptation)
        several = rv.get("seeds") is not None or (data.get("seeds") is not None and rv.get("seed") is None)
        for seed in seeds:
            run_name = f"{vname}-seed{seed}" if several and isinstance(vname, str) else vname
            folders.append((f"{key}.name" + (f" (seed {seed}: folder {run_name!r})" if several else ""), run_name))
            variants.append(Variant(run_name, run_planner, run_adaptation, steps, seed, goals, group=vname))
    try:  # each run's folder: one plain name, its own, beside the plan's own files
        check_folder_names(folders, reserved=PLAN_OUTPUT_FILES)
    except UserError as exc:
        raise PlanError(f"{source}: {exc}") from None
    try:  # a repertoire that cannot be planned with is refused before anything runs
        load_actions(repertoire, min_distance)
    except UserError as exc:
        raise PlanError(f"{source}: repertoire: {exc}") from None
    return Plan(source=source, name=name, arena=arena, arena_path=arena_path, repertoire=repertoire, robot=robot,
                plugins=tuple(plugins), goal_radius=goal_radius, grid=grid, border_walls=border,
                from_start=from_start, min_distance=min_distance, bo_figures=bo_figures, variants=variants, raw=data)


def _substitute(value: Any, token: str, replacement: str) -> Any:
    if isinstance(value, dict):
        return {k: _substitute(x, token, replacement) for k, x in value.items()}
    if isinstance(value, list):
        return [_substitute(x, token, replacement) for x in value]
    if isinstance(value, str):
        return value.replace(token, replacement)
    return value
