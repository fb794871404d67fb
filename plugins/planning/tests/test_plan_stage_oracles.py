"""commands.py: the plan command's arguments and input protection, and the plan stage's files,
overrides and runs, each against what its docstring says, with the messages written out."""

import argparse
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from qdframe.errors import UserError
from qdframe_planning import runner
from qdframe_planning.commands import PlanCommand, PlanStage
from qdframe_planning.plan import PlanError

ARENA = {"size": [4, 4], "start": [1, 1, 0], "goals": [[3, 3]]}


def test_the_plan_argument_has_its_help():
    parser = argparse.ArgumentParser()
    PlanCommand().add_arguments(parser)
    (plan,) = [a for a in parser._actions if a.dest == "plan"]
    assert plan.help == "the plan YAML file" and plan.option_strings == []


def test_a_bad_override_is_named_by_the_stage_and_the_plan_is_never_changed(tmp_path):
    plan = {"arena": "arena.yaml", "repertoire": str(tmp_path / "no-run"), "robot": {"type": "rover", "radius": 0.1}}
    for call in ("digest_files", "_load"):
        stage = PlanStage(plan=plan, set=["robot.radius"], base_dir=tmp_path)
        with pytest.raises(PlanError) as err:
            getattr(stage, call)(*([None] if call == "_load" else []))
        assert str(err.value) == "plan stage: params.plan: --set 'robot.radius': expected KEY.PATH=VALUE", call
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump(ARENA))
    stage = PlanStage(plan=plan, set=["robot.radius=0.5", "robot.walks=x"], base_dir=tmp_path)
    assert stage.digest_files() == [tmp_path / "arena.yaml"]
    with pytest.raises(PlanError):
        stage._load(None)  # the repertoire does not exist; the overrides were applied to a copy
    assert plan["robot"] == {"type": "rover", "radius": 0.1} and stage.plan["robot"] == {"type": "rover", "radius": 0.1}


def test_an_inline_plans_relative_arena_starts_at_the_stages_folder(tmp_path, monkeypatch):
    base = tmp_path / "pipeline"
    base.mkdir()
    (base / "arena.yaml").write_text(yaml.safe_dump(ARENA))
    missing = tmp_path / "no-run"
    monkeypatch.chdir(tmp_path)  # no arena.yaml here
    stage = PlanStage(plan={"arena": "arena.yaml", "repertoire": str(missing), "robot": "rover"}, base_dir=base)
    assert stage.digest_files() == [base / "arena.yaml"]
    with pytest.raises(PlanError) as err:  # the arena was found: the repertoire is what is missing
        stage._load(None)
    assert str(err.value) == f"plan stage: params.plan: repertoire: {missing} does not exist"


def test_a_plan_files_overrides_reach_the_plan_it_loads(tmp_path):
    (tmp_path / "arena.yaml").write_text(yaml.safe_dump(ARENA))
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump({"arena": "arena.yaml", "repertoire": str(tmp_path / "no-run"), "robot": "rover"}))
    stage = PlanStage(plan="plan.yaml", set=["arena=elsewhere.yaml"], base_dir=tmp_path)
    assert stage.digest_files() == [path, Path("elsewhere.yaml")]
    with pytest.raises(PlanError) as err:
        stage._load(None)
    assert str(err.value) == f"{path}: arena: elsewhere.yaml does not exist (relative paths start at {tmp_path})"


def test_a_plan_without_an_arena_digests_no_folder(tmp_path):
    """The digest lists files only: a plan naming no arena lists none for it (not the plan's folder,
    which the pipeline cannot read), and running the plan refuses it with the plan's own message."""
    path = tmp_path / "plan.yaml"
    for arena in (None, "", 3):
        data = {"repertoire": "r", "robot": "rover", **({} if arena is None else {"arena": arena})}
        path.write_text(yaml.safe_dump(data))
        assert PlanStage(plan="plan.yaml", base_dir=tmp_path).digest_files() == [path], arena
        assert PlanStage(plan=data, base_dir=tmp_path).digest_files() == [], arena
    assert all(f.is_file() for f in PlanStage(plan="plan.yaml", base_dir=tmp_path).digest_files())


def fake_summary(name):
    return {"name": "plan", "plan": "p.yaml", "arena": "a.yaml", "repertoire": f"/runs/{name}", "actions": 3,
            "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": [], "groups": {}}


@pytest.mark.parametrize("progress", [True, False])
def test_the_stage_runs_each_repertoires_plan_with_its_progress_setting(tmp_path, monkeypatch, progress):
    calls = []

    def run_plan(plan, out, progress=True):  # run_plan's own default: True
        calls.append((plan, Path(out), progress))
        Path(out).mkdir(parents=True, exist_ok=True)  # as run_plan does
        return fake_summary(Path(out).name)

    monkeypatch.setattr(runner, "run_plan", run_plan)
    stage = PlanStage(plan="plan.yaml", base_dir=tmp_path)
    monkeypatch.setattr(stage, "_load", lambda repertoire: SimpleNamespace(repertoire=repertoire))
    stage.run({}, tmp_path / "one", progress=progress)
    ((plan, out, shown),) = calls
    assert plan.repertoire is None and out == tmp_path / "one" and shown is progress
    calls.clear()
    stage.run({"repertoire": "/runs/r1"}, tmp_path / "two", progress=progress)
    assert [(c[0].repertoire, c[1], c[2]) for c in calls] == [("/runs/r1", tmp_path / "two", progress)]
    calls.clear()
    stage.run({"repertoire": ["/runs/seed0", "/runs/seed1"]}, tmp_path / "many", progress=progress)
    assert [(c[0].repertoire, c[1], c[2]) for c in calls] == [("/runs/seed0", tmp_path / "many" / "seed0", progress),
                                                             ("/runs/seed1", tmp_path / "many" / "seed1", progress)]
    pooled = yaml.safe_load((tmp_path / "many" / "summary.json").read_text())
    assert pooled["repertoires"] == {"seed0": "/runs/seed0", "seed1": "/runs/seed1"}


def test_the_plan_command_never_replaces_a_folder_holding_its_repertoire(tmp_path, monkeypatch):
    from qdframe.storage.outputs import OutputFolder
    from rover_case import HERE, ROVER, make_rover_run, plan_file

    monkeypatch.syspath_prepend(str(HERE))
    monkeypatch.syspath_prepend(str(ROVER))
    out = tmp_path / "out"
    with OutputFolder(out, "plan"):
        pass
    run = make_rover_run(out / "run")  # the repertoire lives inside the output folder
    path = plan_file(tmp_path, run)
    args = SimpleNamespace(plan=str(path), overrides=[], out=str(out), check=False, quiet=True, overwrite=True)
    with pytest.raises(UserError) as err:
        PlanCommand().run(args)
    assert str(err.value) == f"{out}: holds this command's input {run.resolve()}; choose another output folder"
    assert (run / "run.json").exists()


def test_check_file_reports_an_arena_s_width_and_height(tmp_path):
    # centred, so the bounds are (-3, -1.5, 3, 1.5): width xmax - xmin, height ymax - ymin
    path = tmp_path / "arena.yaml"
    path.write_text(yaml.safe_dump({"size": [6, 3], "origin": "centre", "start": [0, 0, 0], "goals": [[2, 1]],
                                    "walls": [{"min": [-1, -1], "max": [-0.5, 1]}]}))
    assert PlanCommand().check_file(str(path), []) == f"{path}: ok (arena 6 x 3 m, 1 wall(s), 1 goal(s))"
