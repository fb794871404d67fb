"""load_plan resolves a plan's relative arena path from the plan file's folder, not the working one."""

import pytest
import yaml

from qdframe_planning.plan import PlanError, load_plan


def test_a_relative_arena_path_starts_at_the_plan_files_folder(tmp_path, monkeypatch):
    sub = tmp_path / "plans" / "sub"
    sub.mkdir(parents=True)
    (sub / "arena.yaml").write_text(yaml.safe_dump({"size": [4, 4], "start": [1, 1, 0], "goals": [[3, 3]]}))
    missing = tmp_path / "no-run"
    for name, arena in (("plan.yaml", "arena.yaml"), ("lost.yaml", "elsewhere.yaml")):
        (sub / name).write_text(yaml.safe_dump({"arena": arena, "repertoire": str(missing), "robot": "rover"}))
    monkeypatch.chdir(tmp_path)  # no arena.yaml here: only the plan's folder has one
    # the arena is found beside the plan: the next check, the repertoire's, is the one that fails
    with pytest.raises(PlanError) as err:
        load_plan(sub / "plan.yaml")
    assert str(err.value) == f"{sub / 'plan.yaml'}: repertoire: {missing} does not exist"
    with pytest.raises(PlanError) as err:
        load_plan("plans/sub/lost.yaml")
    assert str(err.value) == ("plans/sub/lost.yaml: arena: elsewhere.yaml does not exist (relative paths start at "
                              "plans/sub)")
