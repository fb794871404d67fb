"""A plan's run: the robot, the parameter the adaptation sets, and every variant's MPC runs.

``run_plan(plan, out)`` constructs the plan's robot (kind "robot", qdframe.robot: radius, build,
execute, close), builds its world once (the arena's walls, with ``border_walls`` four 0.1 m boxes
just outside the border, and the terrain boxes as obstacles), and per variant builds the planner
(planners.py) from the repertoire (repertoire.py) and the adaptation (adaptations.py), then runs
mpc.run_mpc for each goal; it writes the documents and figures of outputs.py into out.
"""

from __future__ import annotations

import copy
import json
import time
from pathlib import Path

import numpy as np
import yaml

from qdframe.runs import interrupts
from qdframe.errors import UserError

from qdframe_planning.maps.arena import Arena
from qdframe_planning.mpc import run_mpc
from qdframe_planning.outputs import group_stats, paired_tests, plain, summary_markdown, trajectory_doc, write_figures
from qdframe_planning.errors import PlanError
from qdframe_planning.plan import Plan
from qdframe_planning.repertoire import load_actions

BORDER_THICKNESS = 0.1
BORDER_HEIGHT = 0.5


def border_solids(arena: Arena) -> list[tuple[np.ndarray, np.ndarray]]:
    """Four thin boxes just outside the arena (centre (3,), half extents (3,))."""
    x0, y0, x1, y1 = arena.bounds
    t, h = BORDER_THICKNESS / 2, BORDER_HEIGHT / 2
    w, d = (x1 - x0) / 2 + 2 * t, (y1 - y0) / 2 + 2 * t
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return [(np.array([cx, y0 - t, h]), np.array([w, t, h])), (np.array([cx, y1 + t, h]), np.array([w, t, h])),
            (np.array([x0 - t, cy, h]), np.array([t, d, h])), (np.array([x1 + t, cy, h]), np.array([t, d, h]))]


class RecordingPolicy:
    """An adaptation that keeps a copy of itself (its model) before every suggestion when it has a
    GP model (``gp``), for the bo-NNN.png figures."""

    def __init__(self, inner):
        self.inner = inner
        self.snapshots: list = []

    def suggest(self) -> float:
        if getattr(self.inner, "gp", None) is not None:
            self.snapshots.append(copy.deepcopy(self.inner))
        return self.inner.suggest()

    def observe(self, x: float, collisions: float) -> None:
        self.inner.observe(x, collisions)


def _registry(plan: Plan):
    from qdframe.plugins import load_registry

    return load_registry(plan.plugins)


def make_adaptation(plan: Plan, spec: dict):
    """The adaptation of spec ({"type", **parameters}, validated by plan.py)."""
    return _registry(plan).get("adaptation", spec["type"])(**{k: v for k, v in spec.items() if k != "type"})


def make_planner(plan: Plan, spec: dict, actions: np.ndarray, radius: float):
    """The run planner of spec ({"type", **parameters}) for actions (n, 3) in the plan's arena."""
    component = _registry(plan).get("planner", spec["type"])(**{k: v for k, v in spec.items() if k != "type"})
    return component.build(actions, plan.arena.walls, plan.arena.bounds, radius)


def adapted_parameter(plan: Plan, robot) -> str | None:
    """The robot parameter the plan's adaptations set per controller: ``swing_height`` (x in
    [0, 0.4], the thesis's swing parameter) among the robot's ``adaptable`` ones, else the only
    one, within whose range the adaptations' [0, 0.4] must lie; None for a robot with none, which
    only the fixed adaptation fits (PlanError otherwise)."""
    adaptable = dict(getattr(robot, "adaptable", {}) or {})
    types = {v.adaptation["type"] for v in plan.variants}
    if not adaptable:
        if types - {"fixed"}:
            raise PlanError(f"{plan.source}: adaptation: robot {plan.robot['type']} has no adaptable parameter; "
                            f"use adaptation: {{type: fixed, value: 0}}")
        return None
    name = "swing_height" if "swing_height" in adaptable else next(iter(adaptable)) if len(adaptable) == 1 else None
    if name is None:
        raise PlanError(f"{plan.source}: robot {plan.robot['type']} adapts {', '.join(adaptable)}: the "
                        f"adaptations set one parameter, swing_height or a robot's only one")
    low, high = adaptable[name]
    if low > 0.0 or high < 0.4:
        raise PlanError(f"{plan.source}: robot {plan.robot['type']}'s {name} spans [{low}, {high}]; the "
                        f"adaptations pick values in [0, 0.4]")
    return name


def make_robot(plan: Plan):
    """The plan's robot, constructed (not built); its refusals become PlanErrors naming the robot key."""
    params = {k: v for k, v in plan.robot.items() if k != "type"}
    try:
        return _registry(plan).get("robot", plan.robot["type"])(**params)
    except UserError as exc:
        raise PlanError(f"{plan.source}: robot: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise PlanError(f"{plan.source}: robot: {plan.robot['type']} refused its parameters: {exc}") from None


def run_plan(plan: Plan, out: str | Path, progress: bool = True, log=print) -> dict:
    """Run every variant of plan into out; returns the summary (also written to out)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "plan.yaml").write_text(yaml.safe_dump(plain(plan.raw), sort_keys=False))
    actions, genomes, slots = load_actions(plan.repertoire, plan.min_distance, with_slots=True)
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
    rows, episodes_by_variant, recorders = [], {}, {}
    try:
        for variant in plan.variants:
            planner = make_planner(plan, variant.planner, actions, robot.radius)
            policy = RecordingPolicy(make_adaptation(plan, variant.adaptation))
            recorders[variant.name] = policy
            records: list[dict] = []
            state = {"pose": arena.start.astype(float).copy()}

            def execute(i: int, x: float, _records=records, _state=state):
                interrupts.check()  # a Ctrl-C that Python lost on the way
                t0 = time.perf_counter()
                step = robot.execute(genomes[i], _state["pose"], **({adapted: x} if adapted else {}))
                _state["pose"] = np.asarray(step.pose, dtype=float)
                _records.append({"wall_contacts": int(step.wall_contacts), "valid": bool(step.valid),
                                 "sim_seconds": getattr(step, "seconds", None),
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
            traj = trajectory_doc(variant, episodes, per_goal, seconds, slots)
            (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), indent=1))
            rows += traj["summary"]
    finally:
        robot.close()
    summary = {"name": plan.name, "plan": plan.source, "arena": str(plan.arena_path),
               "repertoire": str(plan.repertoire), "actions": int(len(actions)), "robot": plan.robot,
               "robot_radius": float(robot.radius), "build_seconds": build_seconds, "rows": rows,
               "groups": group_stats(rows), "tests": paired_tests(rows)}
    (out / "summary.json").write_text(json.dumps(plain(summary), indent=1))
    (out / "summary.md").write_text(summary_markdown(summary))
    write_figures(plan, episodes_by_variant, recorders, out)
    return summary
