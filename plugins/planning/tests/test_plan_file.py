"""Plan files: the planner and adaptation keys, their older forms (mcts:, swing:), variants' overrides
and the one-line errors; checked with the rover (docs/tutorials/rover), which costs no physics."""

import json

import pytest

from qdframe.errors import UserError
from qdframe_planning.plan import load_plan
from qdframe_planning.runner import run_plan
from rover_case import HERE, ROVER, make_rover_run, plan_file

MCTS_DEFAULTS = {"type": "mcts", "iterations": 1000, "exploration": 200.0, "alpha": 0.5, "discount": 0.9,
                 "rollout_depth": 20, "r_goal": 1000.0, "r_collision": -1.0, "candidates": 100,
                 "expansion": "astar", "leaf": "rollout"}
GP_UCB_DEFAULTS = {"type": "gp_ucb", "window": 5, "kappa": 0.2, "penalty": 0.1, "length_scale": 0.1,
                   "signal_variance": 0.04, "noise_variance": 0.01}


@pytest.fixture(autouse=True)
def on_path(monkeypatch):
    monkeypatch.syspath_prepend(str(HERE))
    monkeypatch.syspath_prepend(str(ROVER))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return make_rover_run(tmp_path_factory.mktemp("rover") / "run")


def variants(tmp_path, run, **keys):
    return load_plan(plan_file(tmp_path, run, **keys)).variants


def test_defaults_are_mcts_and_gp_ucb(tmp_path, run):
    (v,) = variants(tmp_path, run, planner=None, adaptation=None)
    assert v.planner == MCTS_DEFAULTS and v.adaptation == GP_UCB_DEFAULTS


def test_the_older_keys_name_the_same_components(tmp_path, run):
    old = variants(tmp_path, run, planner=None, adaptation=None, mcts={"iterations": 300, "C": 150},
                   swing={"policy": "bo", "kappa": 0.3})
    new = variants(tmp_path, run, planner={"type": "mcts", "iterations": 300, "exploration": 150},
                   adaptation={"type": "gp_ucb", "kappa": 0.3})
    assert old[0].planner == new[0].planner == {**MCTS_DEFAULTS, "iterations": 300, "exploration": 150.0}
    assert old[0].adaptation == new[0].adaptation == {**GP_UCB_DEFAULTS, "kappa": 0.3}
    for swing, adaptation in (("bo", GP_UCB_DEFAULTS), ("min_swing", {"type": "min_swing"}),
                              ("max_swing", {"type": "max_swing"}),
                              ({"policy": "fixed", "value": 0.2}, {"type": "fixed", "value": 0.2})):
        (v,) = variants(tmp_path, run, adaptation=None, swing=swing)
        assert v.adaptation == adaptation, swing
    (v,) = variants(tmp_path, run, planner={"type": "mcts", "C": 50})  # the alias in the new form too
    assert v.planner["exploration"] == 50.0 and "C" not in v.planner


def test_variants_override_what_they_name(tmp_path, run):
    vs = variants(tmp_path, run, planner=None, adaptation=None, mcts={"iterations": 300},
                  swing={"policy": "bo", "window": 3}, variants=[
                      {"name": "base"},
                      {"name": "uniform", "mcts": {"expansion": "uniform"}},
                      {"name": "follow", "planner": {"type": "astar_follow", "lookahead": 2}},
                      {"name": "more", "planner": {"iterations": 900}},
                      {"name": "swing", "swing": {"policy": "bo", "kappa": 0.5}},
                      {"name": "adapt", "adaptation": {"kappa": 0.5}},
                      {"name": "other", "adaptation": {"type": "collision_step"}}])
    by = {v.name: v for v in vs}
    assert by["base"].planner == {**MCTS_DEFAULTS, "iterations": 300}
    assert by["uniform"].planner == {**MCTS_DEFAULTS, "iterations": 300, "expansion": "uniform"}
    assert by["follow"].planner == {"type": "astar_follow", "lookahead": 2}
    assert by["more"].planner == {**MCTS_DEFAULTS, "iterations": 900}
    assert by["base"].adaptation == {**GP_UCB_DEFAULTS, "window": 3}
    assert by["swing"].adaptation == {**GP_UCB_DEFAULTS, "kappa": 0.5}  # swing replaces: window back to 5
    assert by["adapt"].adaptation == {**GP_UCB_DEFAULTS, "window": 3, "kappa": 0.5}  # adaptation merges
    assert by["other"].adaptation == {"type": "collision_step", "step": 0.1}


@pytest.mark.parametrize("keys, message", [
    ({"mcts": {"iterations": 5}}, "plan.yaml: planner: give planner or mcts (its older form), not both"),
    ({"adaptation": None, "swing": "bo", "variants": [{"name": "a", "swing": "bo", "adaptation": "fixed"}]},
     "plan.yaml: variants[0].adaptation: give adaptation or swing (its older form), not both"),
    ({"planner": None, "mcts": {"C": 5, "exploration": 5}}, "plan.yaml: mcts.C: give C or exploration, not both"),
    ({"planner": {"type": "mcts", "expansion": "greedy"}},
     "plan.yaml: planner.expansion: expected one of 'astar', 'uniform', got 'greedy'"),
    ({"planner": {"type": "mcts", "alpha": 2}}, "plan.yaml: planner: mcts refused its parameters: discount and alpha"),
    ({"planner": {"iterations": 5}}, "plan.yaml: planner: missing required key 'type'"),
    ({"planner": "mtcs"}, "plan.yaml: planner.type: unknown planner 'mtcs'; did you mean 'mcts'?"),
    ({"adaptation": None, "swing": "lowest"}, "plan.yaml: swing.policy: must be one of bo, min_swing, max_swing, fixed"),
    ({"adaptation": {"type": "gp_ucb", "kapa": 1}}, "plan.yaml: adaptation: unknown key 'kapa'; did you mean 'kappa'?"),
    ({"adaptation": {"type": "fixed"}}, "plan.yaml: adaptation: missing required key 'value'"),
    ({"adaptation": {"type": "gp_ucb", "length_scale": 0}}, "plan.yaml: adaptation: gp_ucb refused its parameters"),
    ({"adaptation": {"type": "gp_ucb", "window": 2.5}}, "plan.yaml: adaptation.window: expected an integer, got 2.5"),
])
def test_bad_planner_or_adaptation_is_one_line(tmp_path, run, capsys, keys, message):
    from qdframe.cli import main

    with pytest.raises(UserError) as err:
        load_plan(plan_file(tmp_path, run, **keys))
    assert message in str(err.value) and "\n" not in str(err.value)
    assert main(["plan", str(tmp_path / "plan.yaml"), "--check"]) == 2
    assert message in capsys.readouterr().err


def test_older_and_newer_keys_run_the_same(tmp_path, run):
    """The same seed gives the same trajectory with mcts: and with planner: (MCTS, rover, 200 iterations)."""
    docs = []
    for form, keys in (("old", {"planner": None, "mcts": {"iterations": 200, "C": 150}, "adaptation": None,
                                "swing": {"policy": "fixed", "value": 0.0}}),
                       ("new", {"planner": {"type": "mcts", "iterations": 200, "exploration": 150}})):
        (tmp_path / form).mkdir()
        summary = run_plan(load_plan(plan_file(tmp_path / form, run, max_steps=12, seed=4, **keys)),
                           tmp_path / form / "out", progress=False)
        (row,) = summary["rows"]
        assert row["planner"] == "mcts" and row["iterations"] == 200 and row["expansion"] == "astar"
        traj = json.loads((tmp_path / form / "out" / "main" / "trajectory.json").read_text())
        docs.append([{k: s[k] for k in ("action", "pose", "predicted_pose", "swing_x")}
                     for s in traj["goals"][0]["steps"]])
    assert docs[0] == docs[1] and len(docs[0]) >= 3


@pytest.mark.parametrize("keys, where, why", [
    ({"variants": [{"name": "../up"}]}, "variants[0].name: '../up'", "'/'"),
    ({"variants": [{"name": ""}]}, "variants[0].name: ''", "empty"),
    ({"variants": [{"name": ".."}]}, "variants[0].name: '..'", "'.' or '..'"),
    ({"variants": [{"name": ".hidden"}]}, "variants[0].name: '.hidden'", "start with '.'"),
    ({"variants": [{"name": "summary.json"}]}, "variants[0].name: 'summary.json'", "a file the command writes"),
    ({"variants": [{"name": 7}]}, "variants[0].name: 7", "must be a string"),
    ({"variants": [{"name": "a"}, {"name": "A"}]}, "variants[1].name: 'A'", "differ only in case"),
    # a variant over seeds runs as NAME-seedK: a variant of that name would share its folder
    ({"variants": [{"name": "a", "seeds": [0, 1]}, {"name": "a-seed1"}]}, "variants[1].name: 'a-seed1'",
     "given twice"),
])
def test_variant_names_and_seeds_name_folders_inside_the_plans(tmp_path, run, capsys, keys, where, why):
    """Each run of a plan writes OUT/VARIANT (or OUT/VARIANT-seedK): the name must be one plain folder
    name, its own, and none of the plan's own files; refused by --check and by a run, nothing written."""
    from qdframe.cli import main

    path = plan_file(tmp_path, run, **keys)
    for args in (["--check"], ["--out", str(tmp_path / "out")]):
        assert main(["plan", str(path), *args]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith(f"qdframe: error: {path}: {where}") and why in err and "\n" not in err, err
    assert not (tmp_path / "out").exists()
