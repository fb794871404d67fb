"""Planners and adaptations from outside the planning package (astar_follower.py, a test plugin):
listed by `qdframe plugins`, named by a plan file, run end to end with the rover robot."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from qdframe.cli import main as cli_main
from qdframe.errors import UserError
from rover_case import HERE, ROVER, make_rover_run, plan_file



@pytest.fixture
def on_path(monkeypatch):
    monkeypatch.syspath_prepend(str(HERE))
    monkeypatch.syspath_prepend(str(ROVER))


@pytest.fixture(scope="module")
def rover_run(tmp_path_factory) -> Path:
    return make_rover_run(tmp_path_factory.mktemp("rover") / "run")


def test_qdframe_plugins_lists_the_outside_planner_and_adaptation(tmp_path):
    dist = tmp_path / "astar_follower-0.1.dist-info"  # installed as a distribution would be
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: astar-follower\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[qdframe.plugins]\nastar_follower = astar_follower\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), str(HERE), os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-m", "qdframe.cli", "plugins"], env=env, capture_output=True,
                         text=True, check=True).stdout
    section = {}
    kind = None
    for line in out.splitlines():
        if not line.startswith(" "):
            kind = line.rstrip(":")
        else:
            section.setdefault(kind, {})[line.split()[0]] = line
    assert "astar-follower 0.1" in section["planners"]["astar_follow"]
    assert "mcts" in section["planners"]
    assert "astar-follower 0.1" in section["adaptations"]["collision_step"]
    assert {"gp_ucb", "fixed", "min_swing", "max_swing"} <= set(section["adaptations"])


def test_a_plan_file_runs_the_outside_planner_to_its_goal(tmp_path, rover_run, on_path):
    out = tmp_path / "out"
    assert cli_main(["plan", str(plan_file(tmp_path, rover_run)), "--out", str(out), "--quiet"]) == 0
    (row,) = json.loads((out / "summary.json").read_text())["rows"]
    assert row["planner"] == "astar_follow" and row["adaptation"] == "fixed"
    assert "iterations" not in row and "expansion" not in row  # the planner has no such parameters
    assert row["status"] == "reached", row
    assert row["wall_contacts"] == 0  # the rover's own test along its arcs: it never touched the wall
    traj = json.loads((out / "main" / "trajectory.json").read_text())
    assert traj["planner"] == {"type": "astar_follow", "lookahead": 1}
    poses = np.array([traj["goals"][0]["start"]] + [s["pose"] for s in traj["goals"][0]["steps"]])
    # the wall x 1.8-2.2, y 0-2.6 was passed above its end: every crossing of x = 2 is at y > 2.6
    crossing = (poses[:-1, 0] < 2.0) != (poses[1:, 0] < 2.0)
    assert crossing.any()
    t = (2.0 - poses[:-1, 0]) / (poses[1:, 0] - poses[:-1, 0] + 1e-300)
    y_cross = poses[:-1, 1] + t * (poses[1:, 1] - poses[:-1, 1])
    assert (y_cross[crossing] > 2.6).all(), y_cross[crossing]
    assert np.hypot(*(poses[-1, :2] - [3.3, 0.7])) <= 0.3


def test_the_outside_planner_takes_its_parameters_from_the_plan(tmp_path, rover_run, on_path):
    from qdframe_planning.plan import load_plan

    plan = load_plan(plan_file(tmp_path, rover_run, planner={"type": "astar_follow", "lookahead": 2}))
    assert plan.variants[0].planner == {"type": "astar_follow", "lookahead": 2}
    with pytest.raises(UserError, match=r"plan.yaml: planner: unknown key 'lookahed'; did you mean 'lookahead'"):
        load_plan(plan_file(tmp_path, rover_run, planner={"type": "astar_follow", "lookahed": 2}))
    with pytest.raises(UserError, match=r"plan.yaml: planner: astar_follow refused its parameters: lookahead must"):
        load_plan(plan_file(tmp_path, rover_run, planner={"type": "astar_follow", "lookahead": 0}))
    from qdframe_planning.runner import run_plan

    with pytest.raises(UserError, match=r"plan.yaml: adaptation: robot rover has no adaptable parameter"):
        run_plan(load_plan(plan_file(tmp_path, rover_run, adaptation={"type": "collision_step"})), tmp_path / "o",
                 progress=False)


def test_an_unknown_planner_or_adaptation_is_one_line_with_close_matches(tmp_path, rover_run, on_path, capsys):
    plan = plan_file(tmp_path, rover_run)
    for setting, expected in (("planner.type=astar_folow", "plan.yaml: planner.type: unknown planner "
                               "'astar_folow'; did you mean 'astar_follow'?"),
                              ("adaptation.type=collision_stp", "plan.yaml: adaptation.type: unknown adaptation "
                               "'collision_stp'; did you mean 'collision_step'?"),
                              ("mcts={iterations: 10}", "plan.yaml: planner: give planner or mcts (its older "
                               "form), not both")):
        assert cli_main(["plan", str(plan), "--check", "--set", setting]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and expected in err[0], err


def test_an_outside_adaptation_runs_from_plan_parameters(tmp_path, rover_run, on_path):
    """collision_step, its step from the plan file, drives the swing of an MPC run over boxes: each
    x follows the rule from the collisions of the controller before it."""
    from qdframe_planning.mpc import run_mpc
    from qdframe_planning.plan import load_plan
    from qdframe_planning.runner import make_adaptation, make_planner
    from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire

    (tmp_path / "strip.yaml").write_text(yaml.safe_dump({
        "size": [6, 2], "start": [0.5, 1.0, 0.0], "goals": [[5.5, 1.0]], "terrain": [
            {"min": [1.5, 0.0], "max": [4.5, 2.0], "spacing": 0.1, "size": [0.05, 0.08], "height": [0.03, 0.07],
             "fill": 0.9, "seed": 0}]}))
    plan = load_plan(plan_file(tmp_path, rover_run, arena="strip.yaml",
                               adaptation={"type": "collision_step", "step": 0.15}))
    assert plan.variants[0].adaptation == {"type": "collision_step", "step": 0.15}
    arena = plan.arena
    actions = arc_repertoire(800, seed=0)
    executor = KinematicExecutor(actions, arena.walls, arena.start, noise=(0.01, 0.01), seed=0,
                                 terrain=arena.terrain_obstacles())
    ep = run_mpc(make_planner(plan, plan.variants[0].planner, actions, 0.2), arena.occupancy(), arena.start,
                 arena.goals[0], arena.goal_radius, executor, swing=make_adaptation(plan, plan.variants[0].adaptation),
                 max_steps=30)
    xs, hits = ep.swing, [s.collisions for s in ep.steps]
    assert xs[0] == 0.4 and sum(hits) > 0
    expected = [0.4]
    for x, h in zip(xs[:-1], hits[:-1]):
        expected.append(min(max(x - 0.15 if h else x + 0.15, 0.0), 0.4))
    np.testing.assert_allclose(xs, expected)
    assert xs.min() < 0.4  # it did raise the swing


def test_the_outside_planner_gets_round_the_walls_of_a_map_arena(tmp_path, rover_run, on_path):
    """rooms.yaml (a grid map): the rover, planning on the map's 16 x 12 cells, reaches the goal
    behind the map's wall without touching it or the pillar."""
    arena = HERE.parent / "arenas" / "rooms.yaml"
    out = tmp_path / "out"
    assert cli_main(["plan", str(plan_file(tmp_path, rover_run, arena=str(arena), max_steps=60)), "--out",
                     str(out), "--quiet"]) == 0
    (row,) = json.loads((out / "summary.json").read_text())["rows"]
    assert row["status"] == "reached" and row["wall_contacts"] == 0, row
    traj = json.loads((out / "main" / "trajectory.json").read_text())
    path = np.array(traj["goals"][0]["astar_path"])
    assert path[:, 1].max() > 2.0  # the grid path goes over the wall's top end (y = 2 m)


def test_a_plan_stage_on_a_foreach_stage_runs_each_repertoire_and_pools_them(tmp_path, rover_run, on_path):
    """Two repertoires (a foreach stage's runs) x two planner seeds: a run per repertoire in its
    folder, and the pooled groups over the four runs (mean and t-interval computed here from the
    runs' own rows)."""
    import shutil

    from scipy import stats

    from qdframe.plugins import load_registry

    runs = []
    for name in ("seed0", "seed1"):
        runs.append(tmp_path / "layer2" / name)
        shutil.copytree(rover_run, runs[-1])
    plan = plan_file(tmp_path, tmp_path / "not-a-run", seed=None, seeds=[0, 1], max_steps=30,
                     planner={"type": "mcts", "iterations": 60})
    stage = load_registry().get("stage", "plan")(plan=str(plan))
    out = tmp_path / "stage"
    stage.run({"repertoire": [str(r) for r in runs]}, out, progress=False)
    pooled = json.loads((out / "summary.json").read_text())
    assert pooled["repertoires"] == {"seed0": str(runs[0].resolve()), "seed1": str(runs[1].resolve())}
    per_run = {}
    for name in ("seed0", "seed1"):
        own = json.loads((out / name / "summary.json").read_text())
        assert own["repertoire"] == str((tmp_path / "layer2" / name).resolve())
        assert (out / name / "main-seed1" / "trajectory.json").exists()
        for r in own["rows"]:
            per_run[f"{name}/{r['variant']}"] = r
    assert {r["variant"]: r["repertoire"] for r in pooled["rows"]} == {
        "seed0/main-seed0": "seed0", "seed0/main-seed1": "seed0", "seed1/main-seed0": "seed1",
        "seed1/main-seed1": "seed1"}
    g = pooled["groups"]["main"]
    steps = [per_run[r["variant"]]["steps"] for r in pooled["rows"]]
    energy = [per_run[r["variant"]]["energy"] for r in pooled["rows"]]
    half = stats.t.ppf(0.975, 3) * np.std(steps, ddof=1) / 2
    assert g["runs"] == 4 and g["goals"] == 4
    assert g["controllers"] == pytest.approx([np.mean(steps), half])
    assert g["energy"][0] == pytest.approx(np.mean(energy))
    assert g["reached"] == sum(r["status"] == "reached" for r in per_run.values())
    assert set(pooled["per_repertoire"]) == {"seed0", "seed1"}
    assert pooled["per_repertoire"]["seed1"]["main"]["controllers"][0] == pytest.approx(np.mean(steps[2:]))
    means = [np.mean(steps[:2]), np.mean(steps[2:])]  # each repertoire once, by its seeds' mean
    between = pooled["between_repertoires"]["main"]
    assert between["repertoires"] == 2
    assert between["controllers"] == pytest.approx([np.mean(means), stats.t.ppf(0.975, 1) * np.std(means, ddof=1)
                                                    / np.sqrt(2)])
    md = (out / "summary.md").read_text()
    assert "Over the 2 repertoires and their seeds" in md and "| seed1: main | 2 |" in md
    assert "Between the repertoires" in md and "| main | 2 | " in md


def test_a_plan_stage_refuses_repertoires_that_share_a_folder_name(tmp_path, rover_run, on_path):
    from qdframe.plugins import load_registry

    stage = load_registry().get("stage", "plan")(plan=str(plan_file(tmp_path, rover_run)))
    with pytest.raises(UserError, match=r"plan stage: inputs.repertoire: two run folders share a name"):
        stage.run({"repertoire": [str(rover_run), str(rover_run)]}, tmp_path / "stage", progress=False)
    assert not (tmp_path / "stage").exists()  # refused before anything ran
