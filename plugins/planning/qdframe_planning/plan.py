"""Planning runs from a YAML "plan" recipe: MCTS (+ A*) MPC with a qdframe robot and a repertoire.

A plan file (all keys but arena and repertoire optional)::

    name: planning-wall                  # default: the file's stem
    arena: arenas/wall.yaml              # relative to the plan file
    repertoire: runs/hexapod/layer2      # a complete layer-2 run folder (relative to the working dir)
    robot: {type: hexapod, walks: "${repertoire}"}   # kind "robot"; "${repertoire}" is replaced
    plugins: []                          # extra plugin modules (a robot of your own), as in recipes
    mcts: {iterations: 1000, exploration: 200 (or C: 200), alpha: 0.5, expansion: astar, leaf: rollout,
           discount: 0.9, rollout_depth: 20, candidates: 100, r_goal: 1000, r_collision: -1}
    swing: bo                            # or {policy: bo|min_swing|max_swing|fixed, value: 0.2,
                                         #     penalty: 0.1, window: 5, kappa: 0.2, length_scale: 0.1,
                                         #     signal_variance: 0.04, noise_variance: 0.01}
    goals: arena                         # or [[x, y], ...]; visited in order, each from the last pose
    from_start: false                    # true: every goal from the arena's start (thesis figure 4.6)
    goal_radius: null                    # null: the arena's
    max_steps: 50                        # controllers per goal (the step cap)
    seed: 0
    grid: [10, 10]                       # occupancy cells (nx, ny) for A*
    border_walls: true                   # the arena border as walls in the robot's world
    min_distance: 0.0                    # drop repertoire actions moving less than this (m)
    bo_figures: [1, 6, 11]               # controllers whose GP model and acquisition are drawn
    variants:                            # runs compared in one folder; each overrides mcts / swing /
      - {name: mcts, mcts: {iterations: 10000, expansion: uniform}}   # max_steps / seed / goals
      - {name: mcts_astar}

The repertoire (qdframe.results.load_archive of the run folder): actions (dx, dy) = descriptor, dyaw =
the "yaw" extra, genome = the controller the robot executes. The planner knows the robot only through
qdframe.robot (radius, build, execute, close).

Output folder: plan.yaml (resolved), summary.md and summary.json (per variant and goal: status,
controllers, path length, A* optimum, straight-line distance, collisions, wall contacts, energy,
planning time), VARIANT/trajectory.json (per goal, per controller: action (index in the repertoire), its container
slot, swing x, pose after it,
predicted pose, collisions, wall contacts, valid, energy, planning seconds), VARIANT/trajectories.png
(thesis figures 4.6, 4.7, 4.9a), VARIANT/bo-NNN.png (figure 4.9b), and progress.png comparing the
variants (figure 4.8b, c: distance to the goal and total energy per controller).
"""

from __future__ import annotations

import copy
import json
import time
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from qdframe.errors import UserError

from .arena import Arena, Validator, load_arena
from .mcts import MCTSConfig, MCTSPlanner
from .mpc import Episode, run_mpc
from .swing import FixedSwing, make_swing_policy

PLAN_KEYS = {"name", "description", "plugins", "arena", "repertoire", "robot", "mcts", "swing", "goals", "goal_radius",
             "max_steps", "seed", "grid", "border_walls", "from_start", "min_distance", "bo_figures", "variants"}
VARIANT_KEYS = {"name", "mcts", "swing", "max_steps", "seed", "goals"}
MCTS_KEYS = {f.name for f in fields(MCTSConfig)}
SWING_KEYS = {"policy", "value", "penalty", "window", "kappa", "length_scale", "signal_variance",
              "noise_variance"}
POLICIES = ("bo", "min_swing", "max_swing", "fixed")
BORDER_THICKNESS = 0.1
BORDER_HEIGHT = 0.5


class PlanError(UserError):
    """A plan recipe that cannot run; the message names the file and key."""


@dataclass
class Variant:
    name: str
    mcts: MCTSConfig
    swing: dict
    max_steps: int
    seed: int
    goals: np.ndarray


@dataclass
class Plan:
    """A validated plan recipe."""

    source: str
    name: str
    arena: Arena
    arena_path: Path
    repertoire: Path
    robot: dict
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

    def goals(self, key: str, value: Any, arena: Arena) -> np.ndarray:
        if value == "arena":
            return arena.goals.copy()
        if not isinstance(value, list) or not value:
            self.fail(key, f"must be 'arena' or a non-empty list of [x, y], got {value!r}")
        out = []
        x0, y0, x1, y1 = arena.bounds
        for i, g in enumerate(value):
            if not isinstance(g, list) or len(g) != 2:
                self.fail(f"{key}[{i}]", f"must be [x, y], got {g!r}")
            x, y = (self.number(f"{key}[{i}]", v) for v in g)
            if not (x0 < x < x1 and y0 < y < y1):
                self.fail(f"{key}[{i}]", f"({x}, {y}) is outside the arena x in [{x0}, {x1}], y in [{y0}, {y1}]")
            out.append((x, y))
        return np.array(out, dtype=float)

    def mcts(self, key: str, value: Any, base: dict) -> tuple[dict, MCTSConfig]:
        self.keys(key, value, MCTS_KEYS | {"C"})
        if "C" in value:  # the thesis's name of the exploration constant
            if "exploration" in value:
                self.fail(f"{key}.C", "give C or exploration, not both")
            value = {("exploration" if k == "C" else k): x for k, x in value.items()}
        merged = {**base, **value}
        for k, v in value.items():
            if k in ("expansion", "leaf"):
                allowed = ("astar", "uniform") if k == "expansion" else ("rollout", "astar")
                if v not in allowed:
                    self.fail(f"{key}.{k}", f"must be one of {', '.join(allowed)}, got {v!r}")
            else:
                self.number(f"{key}.{k}", v, integer=k in ("iterations", "rollout_depth", "candidates"))
        try:
            return merged, MCTSConfig(**merged)
        except (TypeError, ValueError) as exc:
            self.fail(key, str(exc))

    def swing(self, key: str, value: Any, base: dict | None = None) -> dict:
        if isinstance(value, str):
            value = {"policy": value}
        self.keys(key, value, SWING_KEYS)
        merged = {**(base or {}), **value}
        policy = merged.get("policy", "bo")
        if policy not in POLICIES:
            self.fail(f"{key}.policy", f"must be one of {', '.join(POLICIES)}, got {policy!r}")
        merged["policy"] = policy
        for k, v in merged.items():
            if k != "policy":
                self.number(f"{key}.{k}", v, integer=k == "window", low=0)
        if policy == "fixed":
            if "value" not in merged:
                self.fail(f"{key}.value", "missing: the fixed policy needs value (x in [0, 0.4])")
            if not 0 <= merged["value"] <= 0.4:
                self.fail(f"{key}.value", f"must be in [0, 0.4], got {merged['value']}")
        elif "value" in merged:
            self.fail(f"{key}.value", f"only the fixed policy takes a value (policy is {policy!r})")
        if policy != "bo":
            extra = sorted(set(merged) - {"policy", "value"})
            if extra:
                self.fail(f"{key}.{extra[0]}", f"is a bo parameter; policy is {policy!r}")
        return merged


def read_plan_dict(path: str | Path, overrides: list[str] = ()) -> dict:
    """The plan file's mapping with --set overrides (KEY.PATH=YAML) applied."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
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
    from qdframe.recipe import apply_override, parse_override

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
    from qdframe.recipe import component
    from qdframe.results import check_complete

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
    repertoire = check_complete(Path(data["repertoire"]), f"{source}: repertoire")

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
    robot = component(registry, "robot", robot_raw, f"{source}: robot")

    goal_radius = data.get("goal_radius")
    goal_radius = arena.goal_radius if goal_radius is None else v.number("goal_radius", goal_radius, low=1e-9)
    grid = data.get("grid", [10, 10])
    if not isinstance(grid, list) or len(grid) != 2:
        v.fail("grid", f"must be [nx, ny], got {grid!r}")
    grid = tuple(v.number("grid", g, integer=True, low=1) for g in grid)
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

    base_mcts, _ = v.mcts("mcts", data.get("mcts", {}) or {}, {})
    base_swing = v.swing("swing", data.get("swing", "bo"))
    base_steps = v.number("max_steps", data.get("max_steps", 50), integer=True, low=1)
    base_seed = v.number("seed", data.get("seed", 0), integer=True, low=0)
    base_goals = v.goals("goals", data.get("goals", "arena"), arena)

    raw_variants = data.get("variants") or [{"name": "main"}]
    if not isinstance(raw_variants, list):
        v.fail("variants", f"must be a list of mappings with a name, got {raw_variants!r}")
    variants, names = [], set()
    for i, rv in enumerate(raw_variants):
        key = f"variants[{i}]"
        v.keys(key, rv, VARIANT_KEYS, required={"name"})
        vname = rv["name"]
        if not isinstance(vname, str) or not vname or "/" in vname:
            v.fail(f"{key}.name", f"must be a non-empty string without '/', got {vname!r}")
        if vname in names:
            v.fail(f"{key}.name", f"variant {vname!r} defined twice")
        names.add(vname)
        _, cfg = v.mcts(f"{key}.mcts", rv.get("mcts", {}) or {}, base_mcts)
        swing = v.swing(f"{key}.swing", rv["swing"]) if "swing" in rv else base_swing
        steps = v.number(f"{key}.max_steps", rv["max_steps"], integer=True, low=1) if "max_steps" in rv else base_steps
        seed = v.number(f"{key}.seed", rv["seed"], integer=True, low=0) if "seed" in rv else base_seed
        goals = v.goals(f"{key}.goals", rv["goals"], arena) if "goals" in rv else base_goals
        variants.append(Variant(vname, cfg, swing, steps, seed, goals))
    try:  # a repertoire that cannot be planned with is refused before anything runs
        load_repertoire(repertoire, min_distance)
    except UserError as exc:
        raise PlanError(f"{source}: repertoire: {exc}") from None
    return Plan(source=source, name=name, arena=arena, arena_path=arena_path, repertoire=repertoire, robot=robot,
                goal_radius=goal_radius, grid=grid, border_walls=border, from_start=from_start, min_distance=min_distance,
                bo_figures=bo_figures, variants=variants, raw=data)


def _substitute(value: Any, token: str, replacement: str) -> Any:
    if isinstance(value, dict):
        return {k: _substitute(x, token, replacement) for k, x in value.items()}
    if isinstance(value, list):
        return [_substitute(x, token, replacement) for x in value]
    if isinstance(value, str):
        return value.replace(token, replacement)
    return value


def load_repertoire(run_dir: Path, min_distance: float = 0.0, with_slots: bool = False):
    """(actions (n, 3) = (dx, dy, dyaw), genomes (n, g)) of a complete run folder's archive, and the
    members' container slots (n,) when with_slots."""
    from qdframe.results import load_archive

    archive = load_archive(run_dir)
    if len(archive["genome"]) == 0:
        raise PlanError(f"{run_dir}: the repertoire is empty (its final container has no controllers)")
    if "yaw" not in archive:
        raise PlanError(f"{run_dir}: the archive has no 'yaw' extra (final yaw in the start frame); "
                        "it is not a walking-controller repertoire")
    desc = np.asarray(archive["descriptor"], dtype=float)
    if desc.ndim != 2 or desc.shape[1] != 2:
        raise PlanError(f"{run_dir}: descriptors must be final (x, y), got shape {desc.shape}")
    actions = np.column_stack([desc, np.asarray(archive["yaw"], dtype=float)])
    genomes = np.asarray(archive["genome"], dtype=float)
    keep = np.hypot(actions[:, 0], actions[:, 1]) >= min_distance
    if not keep.any():
        raise PlanError(f"{run_dir}: no controller moves at least min_distance = {min_distance} m")
    if with_slots:
        return actions[keep], genomes[keep], np.asarray(archive["slot"])[keep]
    return actions[keep], genomes[keep]


def border_solids(arena: Arena) -> list[tuple[np.ndarray, np.ndarray]]:
    """Four thin boxes just outside the arena (centre (3,), half extents (3,))."""
    x0, y0, x1, y1 = arena.bounds
    t, h = BORDER_THICKNESS / 2, BORDER_HEIGHT / 2
    w, d = (x1 - x0) / 2 + 2 * t, (y1 - y0) / 2 + 2 * t
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return [(np.array([cx, y0 - t, h]), np.array([w, t, h])), (np.array([cx, y1 + t, h]), np.array([w, t, h])),
            (np.array([x0 - t, cy, h]), np.array([t, d, h])), (np.array([x1 + t, cy, h]), np.array([t, d, h]))]


class RecordingPolicy:
    """A swing policy that keeps a copy of itself (its model) before every suggestion."""

    def __init__(self, inner):
        self.inner = inner
        self.snapshots: list = []

    def suggest(self) -> float:
        self.snapshots.append(copy.deepcopy(self.inner))
        return self.inner.suggest()

    def observe(self, x: float, collisions: float) -> None:
        self.inner.observe(x, collisions)


def make_policy(swing: dict):
    from .bo import GaussianProcess, SwingHeightBO

    policy = swing["policy"]
    if policy == "fixed":
        return FixedSwing(swing["value"])
    if policy != "bo":
        return make_swing_policy(policy)
    gp = GaussianProcess(**{k: swing[k] for k in ("length_scale", "signal_variance", "noise_variance") if k in swing})
    return SwingHeightBO(gp=gp, **{k: swing[k] for k in ("window", "kappa", "penalty") if k in swing})


def path_length(points: np.ndarray) -> float:
    p = np.asarray(points, dtype=float)[:, :2]
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) > 1 else 0.0


def astar_optimum(episode: Episode) -> float | None:
    """Length of the A* grid path with its end cells replaced by the real start and goal (m)."""
    if episode.astar_path is None:
        return None
    pts = np.vstack([episode.start[:2], episode.astar_path[1:-1], episode.goal])
    return path_length(pts)


def adapted_parameter(plan: Plan, robot) -> str | None:
    """The robot parameter the plan's swing policies set per controller: ``swing_height`` (x in
    [0, 0.4], the thesis's swing parameter) among the robot's ``adaptable`` ones, else the only
    one, within whose range the policies' [0, 0.4] must lie; None for a robot with none, which
    only a fixed swing policy fits (PlanError otherwise)."""
    adaptable = dict(getattr(robot, "adaptable", {}) or {})
    policies = {v.swing["policy"] for v in plan.variants}
    if not adaptable:
        if policies - {"fixed"}:
            raise PlanError(f"{plan.source}: swing: robot {plan.robot['type']} has no adaptable parameter; "
                            f"use swing: {{policy: fixed, value: 0}}")
        return None
    name = "swing_height" if "swing_height" in adaptable else next(iter(adaptable)) if len(adaptable) == 1 else None
    if name is None:
        raise PlanError(f"{plan.source}: robot {plan.robot['type']} adapts {', '.join(adaptable)}: the swing "
                        f"policies set one parameter, swing_height or a robot's only one")
    low, high = adaptable[name]
    if low > 0.0 or high < 0.4:
        raise PlanError(f"{plan.source}: robot {plan.robot['type']}'s {name} spans [{low}, {high}]; the swing "
                        f"policies pick values in [0, 0.4]")
    return name


def make_robot(plan: Plan):
    """The plan's robot, constructed (not built); its refusals become PlanErrors naming the robot key."""
    from qdframe.plugins import load_registry

    params = {k: v for k, v in plan.robot.items() if k != "type"}
    try:
        return load_registry(tuple(plan.raw.get("plugins", []))).get("robot", plan.robot["type"])(**params)
    except UserError as exc:
        raise PlanError(f"{plan.source}: robot: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise PlanError(f"{plan.source}: robot: {plan.robot['type']} refused its parameters: {exc}") from None


def run_plan(plan: Plan, out: str | Path, progress: bool = True, log=print) -> dict:
    """Run every variant of plan into out; returns the summary (also written to out)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "plan.yaml").write_text(yaml.safe_dump(_plain(plan.raw), sort_keys=False))
    actions, genomes, slots = load_repertoire(plan.repertoire, plan.min_distance, with_slots=True)
    robot = make_robot(plan)
    adapted = adapted_parameter(plan, robot)
    arena = plan.arena
    walls = [tuple(b) for b in zip(*arena.wall_solids())]
    if plan.border_walls:
        walls += border_solids(arena)
    obstacles = list(zip(*arena.terrain_obstacles()))
    t_build = time.perf_counter()
    robot.build(walls, obstacles)
    build_seconds = time.perf_counter() - t_build
    grid = arena.occupancy(plan.grid, robot.radius)
    rows, episodes_by_variant, policies = [], {}, {}
    try:
        for variant in plan.variants:
            planner = MCTSPlanner(actions, arena.walls, arena.bounds, robot.radius, variant.mcts)
            policy = RecordingPolicy(make_policy(variant.swing))
            policies[variant.name] = policy
            records: list[dict] = []
            state = {"pose": arena.start.astype(float).copy()}

            def execute(i: int, x: float, _records=records, _state=state):
                t0 = time.perf_counter()
                step = robot.execute(genomes[i], _state["pose"], **({adapted: x} if adapted else {}))
                _state["pose"] = np.asarray(step.pose, dtype=float)
                _records.append({"wall_contacts": int(step.wall_contacts), "valid": bool(step.valid),
                                 "execute_seconds": time.perf_counter() - t0})
                if progress:
                    log(f"{plan.name}/{variant.name}: controller {len(_records)}: action {i}, x {x:.2f}, "
                        f"pose ({step.pose[0]:.2f}, {step.pose[1]:.2f}, {step.pose[2]:.2f}), "
                        f"{step.collisions} collisions, {step.wall_contacts} wall contacts")
                return _state["pose"], int(step.collisions), step.energy

            rng = np.random.default_rng(variant.seed)
            episodes, per_goal = [], []
            t_variant = time.perf_counter()
            for goal in variant.goals:
                if plan.from_start:
                    state["pose"] = arena.start.astype(float).copy()
                first = len(records)
                ep = run_mpc(planner, grid, state["pose"], goal, plan.goal_radius, execute, swing=policy,
                             max_steps=variant.max_steps, seed=rng)
                episodes.append(ep)
                per_goal.append(records[first:])
                if ep.steps:
                    state["pose"] = ep.poses[-1].copy()
                if progress:
                    log(f"{plan.name}/{variant.name}: goal ({goal[0]:g}, {goal[1]:g}): {ep.status}, {ep.message}")
            seconds = time.perf_counter() - t_variant
            episodes_by_variant[variant.name] = episodes
            (out / variant.name).mkdir(exist_ok=True)
            traj = _trajectory_doc(plan, variant, episodes, per_goal, seconds, slots)
            (out / variant.name / "trajectory.json").write_text(json.dumps(traj, indent=1))
            rows += traj["summary"]
    finally:
        robot.close()
    summary = {"name": plan.name, "plan": plan.source, "arena": str(plan.arena_path),
               "repertoire": str(plan.repertoire), "actions": int(len(actions)), "robot": plan.robot,
               "robot_radius": float(robot.radius), "build_seconds": build_seconds, "rows": rows}
    (out / "summary.json").write_text(json.dumps(_plain(summary), indent=1))
    (out / "summary.md").write_text(summary_markdown(summary))
    _figures(plan, episodes_by_variant, policies, out)
    return summary


def _trajectory_doc(plan: Plan, variant: Variant, episodes: list[Episode], per_goal: list[list[dict]],
                    seconds: float, slots: np.ndarray) -> dict:
    goals, summary = [], []
    for ep, recs in zip(episodes, per_goal):
        steps = [{"action": s.action, "slot": int(slots[s.action]), "swing_x": s.swing_x, "pose": s.pose.tolist(),
                  "predicted_pose": s.predicted_pose.tolist(), "collisions": s.collisions,
                  "energy": s.energy, "plan_seconds": s.plan_seconds, **r}
                 for s, r in zip(ep.steps, recs)]
        optimum = astar_optimum(ep)
        length = path_length(ep.poses)
        row = {"variant": variant.name, "iterations": variant.mcts.iterations, "expansion": variant.mcts.expansion,
               "goal": ep.goal.tolist(), "status": ep.status, "steps": len(ep.steps),
               "path_length": length, "astar_length": optimum,
               "straight_line": float(np.hypot(*(ep.goal - ep.start[:2]))),
               "collisions": ep.collisions, "wall_contacts": int(sum(r["wall_contacts"] for r in recs)),
               "invalid": int(sum(not r["valid"] for r in recs)), "energy": ep.energy,
               "mean_x": float(ep.swing.mean()) if ep.steps else None,
               "plan_seconds_mean": float(np.mean([s.plan_seconds for s in ep.steps])) if ep.steps else None,
               "final_distance": float(np.hypot(*(ep.poses[-1, :2] - ep.goal)))}
        summary.append(row)
        goals.append({"goal": ep.goal.tolist(), "start": ep.start.tolist(), "status": ep.status,
                      "message": ep.message,
                      "astar_path": None if ep.astar_path is None else ep.astar_path.tolist(), "steps": steps})
    return {"variant": variant.name, "mcts": {f.name: getattr(variant.mcts, f.name) for f in fields(MCTSConfig)},
            "swing": variant.swing, "max_steps": variant.max_steps, "seed": variant.seed, "seconds": seconds,
            "goals": goals, "summary": summary}


def summary_markdown(summary: dict) -> str:
    lines = [f"# {summary['name']}", "",
             f"plan `{summary['plan']}`, arena `{summary['arena']}`, repertoire `{summary['repertoire']}` "
             f"({summary['actions']} controllers), robot `{summary['robot']['type']}` (radius "
             f"{summary['robot_radius']:.3f} m)", "",
             "| variant | goal | status | controllers | path m | A* m | straight m | collisions | wall contacts "
             "| energy | mean x | plan s / step |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def f(v, fmt="{:.2f}"):
        return "-" if v is None else fmt.format(v)

    for r in summary["rows"]:
        lines.append(f"| {r['variant']} | ({r['goal'][0]:g}, {r['goal'][1]:g}) | {r['status']} | {r['steps']} | "
                     f"{f(r['path_length'])} | {f(r['astar_length'])} | {f(r['straight_line'])} | {r['collisions']} | "
                     f"{r['wall_contacts']} | {f(r['energy'])} | {f(r['mean_x'])} | {f(r['plan_seconds_mean'], '{:.3f}')} |")
    by = {}
    for r in summary["rows"]:
        by.setdefault(r["variant"], []).append(r)
    lines += ["", "| variant | reached | controllers | collisions | wall contacts | energy |", "|---|---|---|---|---|---|"]
    for name, rs in by.items():
        lines.append(f"| {name} | {sum(r['status'] == 'reached' for r in rs)}/{len(rs)} | {sum(r['steps'] for r in rs)} | "
                     f"{sum(r['collisions'] for r in rs)} | {sum(r['wall_contacts'] for r in rs)} | "
                     f"{sum(r['energy'] for r in rs):.2f} |")
    return "\n".join(lines) + "\n"


def _figures(plan: Plan, episodes_by_variant: dict, policies: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plot import display_title, plot_bo, plot_episodes, plot_progress

    for name, episodes in episodes_by_variant.items():
        swing_colours = policies[name].inner.__class__.__name__ == "SwingHeightBO"
        ax = plot_episodes(plan.arena, episodes, swing_colours=swing_colours, goal_radius=plan.goal_radius)
        reached = sum(ep.status == "reached" for ep in episodes)
        ax.set_title(f"{display_title(plan.name, name)} ({reached}/{len(episodes)} goals reached)")
        ax.figure.savefig(out / name / "trajectories.png", dpi=120, bbox_inches="tight")
        plt.close(ax.figure)
        snaps = policies[name].snapshots
        for i in plan.bo_figures:
            if swing_colours and i <= len(snaps):
                ax = plot_bo(snaps[i - 1])
                ax.set_title(f"{display_title(plan.name, name)}: the GP before controller {i}")
                ax.figure.savefig(out / name / f"bo-{i:03d}.png", dpi=120, bbox_inches="tight")
                plt.close(ax.figure)
    fig = plot_progress(episodes_by_variant)
    fig.suptitle(display_title(plan.name, "main"))
    fig.savefig(out / "progress.png", dpi=120, bbox_inches="tight")
    plt.close(fig)


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return value
