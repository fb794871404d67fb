"""A planning run in the real simulator: plan recipe -> qdframe plan command -> a near goal reached.

The repertoire is made here (about 8 s): 24 structured layer-2 genomes (left and right tripod
amplitudes on a 5 x 5 grid, the standstill left out) evaluated by hexapod_walk with the exact inverse
map, written as a complete run folder in the layout qdframe.storage.results.load_archive reads.
"""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from qdframe.storage import checkpoint
from qdframe.cli import main as cli_main
from qdframe.errors import UserError
from qdframe.storage.results import load_archive

pytest.importorskip("qdframe_hexapod", reason="needs the hexapod plugin (pip install -e plugins/hexapod)")

TIMESTEP = 1 / 120


def structured_genomes() -> np.ndarray:
    rows = []
    for a_left in (-0.6, -0.3, 0.0, 0.3, 0.6):
        for a_right in (-0.6, -0.3, 0.0, 0.3, 0.6):
            if a_left == a_right == 0.0:
                continue
            amp = np.array([a_left] * 3 + [a_right] * 3)
            rows.append(np.concatenate([0.5 - amp / 2, 0.5 + amp / 2]))
    return np.array(rows)


def write_fake_run(folder: Path, genomes, descriptors, fitness, yaw) -> Path:
    """A complete run folder holding these members (container.npz/json, run.json, recipe.yaml)."""
    folder.mkdir(parents=True)
    n = len(genomes)
    arrays = {"container/occupied": np.ones(n, dtype=bool), "container/genome": genomes,
              "container/descriptor": descriptors, "container/fitness": fitness,
              "container/extra/yaw": yaw, "container/id": np.arange(n), "container/parent_id": -np.ones(n, int)}
    checkpoint.save(folder / "container", {"generation": 0}, arrays)
    (folder / "run.json").write_text(json.dumps({"status": "complete"}))
    (folder / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "hexapod_walk", "timestep": TIMESTEP}}))
    return folder


@pytest.fixture(scope="module")
def repertoire(tmp_path_factory) -> Path:
    from qdframe_hexapod.tasks import HexapodWalkTask

    genomes = structured_genomes()
    task = HexapodWalkTask(timestep=TIMESTEP)
    ev = task.evaluate(genomes)
    task.close()
    keep = ev.valid
    return write_fake_run(tmp_path_factory.mktemp("rep") / "layer2", genomes[keep], ev.descriptors[keep],
                          ev.fitness[keep], ev.extras["yaw"][keep])


def test_fake_run_reads_back(repertoire):
    archive = load_archive(repertoire)
    assert archive["genome"].shape[1] == 12 and len(archive["genome"]) >= 20
    assert np.hypot(*archive["descriptor"].T).max() > 0.4  # some controllers walk


def _plan_file(tmp_path, repertoire, **extra) -> Path:
    arena = tmp_path / "arena.yaml"
    arena.write_text(yaml.safe_dump({"size": [3.0, 2.0], "origin": "corner", "start": [0.5, 1.0, 0.0],
                                     "goals": [[1.6, 1.2]], "goal_radius": 0.3}))
    plan = {"arena": "arena.yaml", "repertoire": str(repertoire),
            "robot": {"type": "hexapod", "timestep": TIMESTEP},
            "mcts": {"iterations": 300}, "swing": "max_swing", "max_steps": 6, "seed": 0, **extra}
    plan = {k: v for k, v in plan.items() if v is not None}  # extra's None: leave the key out
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(plan))
    return path


def test_quick_mpc_reaches_a_near_goal_in_the_simulator(tmp_path, repertoire, capsys):
    plan = _plan_file(tmp_path, repertoire)
    out = tmp_path / "out"
    assert cli_main(["plan", str(plan), "--out", str(out), "--quiet", "--set", "mcts.C=200"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    (row,) = summary["rows"]
    assert row["status"] == "reached", row
    assert 1 <= row["steps"] <= 6 and row["wall_contacts"] == 0
    assert row["iterations"] == 300 and row["expansion"] in ("astar", "uniform")  # what searched
    traj = json.loads((out / "main" / "trajectory.json").read_text())
    steps = traj["goals"][0]["steps"]
    assert len(steps) == row["steps"]
    last = np.array(steps[-1]["pose"])
    assert np.hypot(*(last[:2] - [1.6, 1.2])) <= 0.3
    for s in steps:  # the executed pose is near the repertoire's prediction: the frames agree
        assert np.hypot(*(np.array(s["pose"][:2]) - s["predicted_pose"][:2])) < 0.25
    assert (out / "summary.md").read_text().count("| main |") == 2
    assert (out / "main" / "trajectories.png").stat().st_size > 0 and (out / "progress.png").exists()


def test_a_damage_plan_over_seeds_pools_its_runs_and_the_report_shows_them(tmp_path, repertoire):
    """A leg removed, mcts and rte over two seeds: variants NAME-seedK, each run's rows, the pooled
    group figures (mean and t-interval, computed here from the rows) and the DLLM report's section."""
    from scipy import stats

    from qdframe_hexapod.study.report import DllmReport

    plan = _plan_file(tmp_path, repertoire, seed=None, seeds=[0, 1], max_steps=3,
                      robot={"type": "hexapod", "timestep": TIMESTEP, "damage": [{"leg": 1, "kind": "removed"}]},
                      variants=[{"name": "mcts"}, {"name": "rte", "planner": {"type": "rte", "iterations": 100}}])
    out = tmp_path / "out"
    assert cli_main(["plan", str(plan), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["name"] == "plan"  # the file's stem, not a variant's
    assert [r["variant"] for r in summary["rows"]] == ["mcts-seed0", "mcts-seed1", "rte-seed0", "rte-seed1"]
    assert [(r["group"], r["seed"], r["planner"]) for r in summary["rows"]] == [
        ("mcts", 0, "mcts"), ("mcts", 1, "mcts"), ("rte", 0, "rte"), ("rte", 1, "rte")]
    for r in summary["rows"]:
        steps = json.loads((out / r["variant"] / "trajectory.json").read_text())["goals"][0]["steps"]
        assert r["sim_seconds"] == pytest.approx(sum(s["sim_seconds"] for s in steps))
        assert r["sim_seconds"] == pytest.approx(5.0 * r["steps"])  # 5 tripod cycles of 1 s, no transition
        errors = [np.hypot(*(np.array(s["pose"][:2]) - s["predicted_pose"][:2])) for s in steps]
        assert r["prediction_error"] == pytest.approx(np.median(errors))
    for group in ("mcts", "rte"):
        rows = [r for r in summary["rows"] if r["group"] == group]
        g = summary["groups"][group]
        steps = [r["steps"] for r in rows]
        half = stats.t.ppf(0.975, 1) * np.std(steps, ddof=1) / np.sqrt(2)
        assert g["runs"] == 2 and g["controllers"] == pytest.approx([np.mean(steps), half])
        assert g["reached"] == sum(r["status"] == "reached" for r in rows)
        ratios = [r["path_length"] / r["astar_length"] for r in rows]  # one goal per run
        assert g["path_ratio"][0] == pytest.approx(np.mean(ratios))
        assert g["energy_per_step"][0] == pytest.approx(np.mean([r["energy"] / r["steps"] for r in rows]))
    assert "Over seeds" in (out / "summary.md").read_text()
    report = tmp_path / "report"
    report.mkdir()
    DllmReport().run({"damage_goal": str(out)}, report, False)
    md = (report / "report.md").read_text()
    g = summary["groups"]["rte"]
    assert "## Damage recovery" in md
    assert (f"| one goal (leg 1 removed) | rte | {g['reached']}/2 | {g['controllers'][0]:.1f} ± "
            f"{g['controllers'][1]:.1f} |") in md


def test_plan_seed_and_seeds_are_exclusive_and_seeds_distinct(tmp_path, repertoire):
    from qdframe_planning.plan import PlanError, load_plan

    with pytest.raises(PlanError, match="seeds: give seed or seeds, not both"):
        load_plan(_plan_file(tmp_path, repertoire, seeds=[0, 1]))
    with pytest.raises(PlanError, match=r"seeds: has a seed twice"):
        load_plan(_plan_file(tmp_path, repertoire, seed=None, seeds=[1, 1]))
    plan = load_plan(_plan_file(tmp_path, repertoire, seeds=[3, 4]), ["seed=null"])  # as --set seed=null
    assert [(v.name, v.seed, v.group) for v in plan.variants] == [("main-seed3", 3, "main"), ("main-seed4", 4, "main")]
    with pytest.raises(PlanError, match=r"variants\[0\]\.seeds: must be a non-empty list"):
        load_plan(_plan_file(tmp_path, repertoire, variants=[{"name": "a", "seeds": []}]))


def test_plan_errors_name_file_and_key(tmp_path, repertoire):
    from qdframe_planning.plan import load_plan

    plan = _plan_file(tmp_path, repertoire, mcts={"iteratons": 10})
    with pytest.raises(UserError, match=r"plan.yaml: mcts: unknown key 'iteratons'; did you mean 'iterations'"):
        load_plan(plan)
    with pytest.raises(UserError, match=r"plan.yaml: swing.policy: must be one of"):
        load_plan(_plan_file(tmp_path, repertoire), ["swing=lowest"])
    with pytest.raises(UserError, match=r"plan.yaml: swing: missing required key 'value'"):
        load_plan(_plan_file(tmp_path, repertoire), ["swing={policy: fixed}"])
    with pytest.raises(UserError, match=r"plan.yaml: robot"):
        load_plan(_plan_file(tmp_path, repertoire), ["robot.type=hexapod_wrld"])
    with pytest.raises(UserError, match=r"plan.yaml: goals\[0\]: .* outside the arena"):
        load_plan(_plan_file(tmp_path, repertoire), ["goals=[[9, 9]]"])
    with pytest.raises(UserError, match=r"plan.yaml: repertoire"):
        load_plan(_plan_file(tmp_path, repertoire), [f"repertoire={tmp_path / 'nothing'}"])
    with pytest.raises(UserError, match=r"variants\[1\].name: 'a' is given twice"):
        load_plan(_plan_file(tmp_path, repertoire), ["variants=[{name: a}, {name: a}]"])


def test_plans_that_cannot_run_are_refused_before_they_run(tmp_path, repertoire, capsys):
    """An impossible goal (inside a wall), an A* grid too large to hold, a robot with no leg that can
    move, a controller of no cycles: each one line from --check (and validate), exit code 2."""
    from qdframe.cli import main as cli_main

    path = _plan_file(tmp_path, repertoire)
    arena = yaml.safe_load((tmp_path / "arena.yaml").read_text())
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump({**arena, "walls": [{"min": [1.0, 0.0], "max": [1.2, 1.5],
                                                                              "height": 0.5}]}))
    every_leg = [{"leg": leg, "kind": "removed" if leg % 2 else "stuck"} for leg in range(6)]
    for override, message in (
            ("goals=[[1.1, 0.5]]", "goals[0]: (1.1, 0.5) is inside walls[0]"),
            ("variants=[{name: a, goals: [[1.1, 1.0]]}]", "variants[0].goals[0]: (1.1, 1.0) is inside walls[0]"),
            ("grid=[3000, 2000]", "grid: 3000 x 2000 cells is more than the 4,000,000 A* is given"),
            (f"robot.damage={json.dumps(every_leg)}", "robot: damage: every one of the 6 legs is removed or stuck"),
            ("robot.cycles=0", "robot: cycles: must be a whole number >= 1")):
        for command in (["plan", str(path), "--check"], ["validate", str(path)]):
            assert cli_main([*command, "--set", override]) == 2
            err = capsys.readouterr().err
            assert f"plan.yaml: {message}" in err and len(err.strip().splitlines()) == 1, err
    assert cli_main(["plan", str(path), "--check", "--set", "goals=[[1.6, 1.7]]"]) == 0  # beside the wall: fine


def test_plan_stage_takes_the_repertoire_from_its_input(tmp_path, repertoire):
    from qdframe.plugins import load_registry

    plan = _plan_file(tmp_path, tmp_path / "not-a-run", goals=[[1.2, 1.0]], from_start=True,
                      variants=[{"name": "astar"}, {"name": "fixed", "swing": {"policy": "fixed", "value": 0.2}}])
    stage = load_registry().get("stage", "plan")(plan=str(plan), set=["max_steps=4"])
    stage.run({"repertoire": str(repertoire)}, tmp_path / "stage", progress=False)
    summary = json.loads((tmp_path / "stage" / "summary.json").read_text())
    assert summary["repertoire"] == str(repertoire.resolve())
    assert [r["variant"] for r in summary["rows"]] == ["astar", "fixed"]
    assert all(r["steps"] <= 4 for r in summary["rows"])
    fixed = json.loads((tmp_path / "stage" / "fixed" / "trajectory.json").read_text())
    assert {s["swing_x"] for s in fixed["goals"][0]["steps"]} == {0.2}


def test_check_validates_robot_parameters_without_running(tmp_path, repertoire, capsys):
    plan = _plan_file(tmp_path, repertoire)
    assert cli_main(["plan", str(plan), "--check"]) == 0
    assert "ok (1 variant(s)" in capsys.readouterr().out
    assert cli_main(["plan", str(plan), "--check", "--set", "robot.timestep=0.015"]) == 2
    err = capsys.readouterr().err
    assert "plan.yaml: robot: hexapod refused its parameters: timestep 0.015 s must divide" in err
    for value, message in (("0", "timestep must be > 0 s, got 0"),
                           ("0.3", "timestep 0.3 s is above the 0.025 s (40 Hz) that pybullet integrates stably")):
        assert cli_main(["plan", str(plan), "--check", "--set", f"robot.timestep={value}"]) == 2
        assert f"plan.yaml: robot: hexapod refused its parameters: {message}" in capsys.readouterr().err
    assert cli_main(["plan", str(plan)]) == 2
    assert "--out DIR is required" in capsys.readouterr().err


def test_validate_checks_a_plan_file_as_a_plan(tmp_path, repertoire, capsys):
    plan = _plan_file(tmp_path, repertoire)
    assert cli_main(["validate", str(plan)]) == 0
    assert "plan.yaml: ok (1 variant(s)" in capsys.readouterr().out
    assert cli_main(["validate", str(plan), "--set", "robot.timestep=0.3"]) == 2
    assert "robot: hexapod refused its parameters: timestep 0.3 s" in capsys.readouterr().err
    assert cli_main(["validate", str(plan), "--set", "mcts.iteratons=5"]) == 2
    assert "unknown key" in capsys.readouterr().err


def test_plan_stage_takes_an_inline_plan(tmp_path, repertoire, monkeypatch):
    from qdframe.plugins import load_registry
    from qdframe.recipes.schema import check_params

    monkeypatch.chdir(tmp_path)
    _plan_file(tmp_path, repertoire)  # writes arena.yaml
    inline = {"arena": "arena.yaml", "repertoire": "unused", "robot": {"type": "hexapod", "timestep": TIMESTEP},
              "mcts": {"iterations": 200}, "swing": "max_swing", "max_steps": 2}
    cls = load_registry().get("stage", "plan")
    params = check_params(cls, {"plan": inline, "set": ["max_steps=1"]}, "pipe.yaml: s.params")
    cls(**params).run({"repertoire": str(repertoire)}, tmp_path / "inline", progress=False)
    (row,) = json.loads((tmp_path / "inline" / "summary.json").read_text())["rows"]
    assert row["steps"] == 1 and row["status"] == "step_cap"


def test_pipeline_plan_paths_are_relative_to_the_pipeline_file(tmp_path, repertoire, monkeypatch):
    from qdframe.runs.pipeline import run_pipeline, validate_pipeline

    folder = tmp_path / "pipes"
    folder.mkdir()
    _plan_file(folder, repertoire)  # pipes/plan.yaml naming pipes/arena.yaml
    pipe = folder / "pipe.yaml"
    pipe.write_text(yaml.safe_dump({"name": "p", "stages": [
        {"name": "near", "stage": "plan", "params": {"plan": "plan.yaml", "set": ["max_steps=1"]}}]}))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # neither the plan nor the arena is here
    assert validate_pipeline(pipe) == ["near: ok"]
    said = []
    run_pipeline(pipe, tmp_path / "out", progress=False, log=said.append)
    assert (tmp_path / "out" / "near" / "summary.json").exists() and said[-1].endswith("near ran")
    run_pipeline(pipe, tmp_path / "out", progress=False, log=said.append)
    assert said[-1].endswith("near reused")
    arena = folder / "arena.yaml"  # the arena is one of the stage's digest files: an edit reruns it
    arena.write_text(arena.read_text().replace("goal_radius: 0.3", "goal_radius: 0.35"))
    run_pipeline(pipe, tmp_path / "out", progress=False, log=said.append)
    assert said[-1].endswith("near ran")
    (folder / "plan.yaml").unlink()
    with pytest.raises(UserError, match=r"pipes/plan.yaml: no such plan file"):
        validate_pipeline(pipe)


RECIPES = Path(__file__).resolve().parents[3] / "recipes"
SHIPPED_PLANS = sorted(p for p in RECIPES.glob("planning-*.yaml") if "arena" in yaml.safe_load(p.read_text()))


def test_the_shipped_scenarios_are_there():
    names = {p.stem for p in SHIPPED_PLANS}
    for scenario in ("goals", "wall", "uneven", "changing", "damage", "damage-goals"):
        assert {f"planning-{scenario}", f"planning-{scenario}-quick"} <= names


@pytest.mark.parametrize("path", SHIPPED_PLANS, ids=lambda p: p.name)
def test_every_shipped_plan_validates(path, repertoire):
    from qdframe_planning.plan import load_plan

    plan = load_plan(path, repertoire=str(repertoire))
    assert plan.robot["type"] == "hexapod" and plan.robot["walks"] == str(repertoire.resolve())
    assert plan.variants and all(len(v.goals) for v in plan.variants)


def test_a_repertoire_that_cannot_be_planned_with_is_refused_up_front(tmp_path, repertoire, capsys):
    """Empty, or not walking controllers (no 'yaw' extra): `plan --check` and `validate` say so."""
    arrays = load_archive(repertoire)
    empty = write_fake_run(tmp_path / "empty", arrays["genome"][:0], arrays["descriptor"][:0],
                           arrays["fitness"][:0], arrays["yaw"][:0])
    plan = _plan_file(tmp_path, repertoire)
    for command in (["plan", str(plan), "--check"], ["validate", str(plan)]):
        assert cli_main(command + ["--set", f"repertoire={empty}"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "repertoire:" in err[0] and "is empty" in err[0], err
    no_yaw = tmp_path / "no-yaw"
    write_fake_run(no_yaw, arrays["genome"], arrays["descriptor"], arrays["fitness"], arrays["yaw"])
    _meta, stored = checkpoint.load(no_yaw / "container")
    del stored["container/extra/yaw"]
    checkpoint.save(no_yaw / "container", {"generation": 0}, stored)
    assert cli_main(["plan", str(plan), "--check", "--set", f"repertoire={no_yaw}"]) == 2
    assert "not a walking-controller repertoire" in capsys.readouterr().err


def test_validate_recognises_an_arena(tmp_path, capsys):
    arena = Path(__file__).resolve().parents[1] / "arenas" / "wall.yaml"
    assert cli_main(["validate", str(arena)]) == 0
    assert capsys.readouterr().out.strip() == f"{arena}: ok (arena 8 x 8 m, 1 wall(s), 1 goal(s))"
    bad = tmp_path / "arena.yaml"
    bad.write_text("size: [4, 4]\nstart: [0, 0, 0]\ngoals: [[1, 1]]\nwalls: [{min: [1, 1]}]\n")
    assert cli_main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0] and "walls[0]" in err[0], err


def test_plan_refuses_a_run_folder_and_its_own_finished_output(tmp_path, repertoire, capsys, monkeypatch):
    plan = _plan_file(tmp_path, repertoire)
    before = sorted(p.name for p in repertoire.iterdir())
    assert cli_main(["plan", str(plan), "--out", str(repertoire), "--quiet"]) == 2
    assert "holds a qdframe run" in capsys.readouterr().err and sorted(p.name for p in repertoire.iterdir()) == before
    import qdframe_planning.runner as runner_module

    def broken(*args, **kwargs):
        raise RuntimeError("the planner broke")

    monkeypatch.setattr(runner_module, "run_mpc", broken)  # a plan that fails leaves no folder
    with pytest.raises(RuntimeError, match="the planner broke"):
        cli_main(["plan", str(plan), "--out", str(tmp_path / "fails"), "--quiet"])
    assert not (tmp_path / "fails").exists()
