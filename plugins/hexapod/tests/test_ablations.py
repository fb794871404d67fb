"""The ablations' task parameters: the readings of the arrival-orientation fitness against the
circle's tangent computed here from its centre, the baseline's yaw limit against the periodic
functions written out, and the recipe hashes of the shipped recipes unchanged at the defaults
(their hashes as computed before the parameters existed)."""

import math
from pathlib import Path

import numpy as np
import pytest

from qdframe.recipes.recipe import load_recipe, recipe_hash
from qdframe_hexapod import baseline
from qdframe_hexapod.fitness import orientation_fitness

RECIPES = Path(__file__).resolve().parents[3] / "recipes"
REPERTOIRES = ["inputs.repertoires=[a, b, c, d, e, f]"]


def tangent(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Direction of travel (rad) at (x, y) on the circle through the origin tangent to +x there:
    centre (0, r), r = (x^2 + y^2) / (2 y); the velocity is sign(r) z x (P - C)."""
    r = (x ** 2 + y ** 2) / (2 * y)
    return np.arctan2(np.sign(r) * x, np.sign(r) * -(y - r))


@pytest.fixture
def poses():
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-1.2, 1.2, 4000), rng.uniform(-0.8, 0.8, 4000)
    keep = (np.abs(y) > 0.01) & (np.hypot(x, y) > 0.1)
    return x[keep], y[keep], rng.uniform(-np.pi, np.pi, keep.sum())


def test_the_three_readings_against_the_tangent(poses):
    x, y, yaw = poses
    beta = tangent(x, y)
    diff = yaw - beta
    wrapped = np.abs((diff + np.pi) % (2 * np.pi) - np.pi)
    np.testing.assert_allclose(orientation_fitness(x, y, yaw, "direction"), -wrapped, atol=1e-9)
    np.testing.assert_allclose(orientation_fitness(x, y, yaw, "unwrapped"), -np.abs(diff), atol=1e-9)
    to_line = np.min([np.abs(diff - k * np.pi) for k in range(-3, 4)], axis=0)
    np.testing.assert_allclose(orientation_fitness(x, y, yaw, "axis"), -to_line, atol=1e-9)
    assert orientation_fitness(x, y, yaw, "unwrapped").min() < -np.pi  # the literal reading reaches -2 pi
    assert orientation_fitness(x, y, yaw, "axis").min() >= -np.pi / 2
    with pytest.raises(ValueError, match="orientation must be one of direction, unwrapped, axis"):
        orientation_fitness(x, y, yaw, "line")


def test_the_tasks_score_with_the_reading_they_are_given():
    from qdframe_hexapod.tasks import HexapodSingleLayerTask, HexapodWalkTask

    genomes = np.random.default_rng(0).uniform(-1, 1, (3, 18))
    for orientation, lowest in (("direction", -math.pi), ("unwrapped", -2 * math.pi), ("axis", -math.pi / 2)):
        task = HexapodSingleLayerTask(engine="mujoco", timestep=1 / 300, orientation=orientation)
        try:
            ev = task.evaluate(genomes)
        finally:
            task.close()
        x, y, yaw = ev.descriptors[:, 0], ev.descriptors[:, 1], ev.extras["yaw"]
        far = np.hypot(x, y) > 0.1
        diff = yaw - np.where(far, tangent(x, y), 0.0)
        expected = {"direction": -np.abs((diff + np.pi) % (2 * np.pi) - np.pi), "unwrapped": -np.abs(diff),
                    "axis": -np.min([np.abs(diff - k * np.pi) for k in range(-3, 4)], axis=0)}[orientation]
        assert ev.valid.all()
        np.testing.assert_allclose(ev.fitness, expected, atol=1e-9)
        assert task.fitness_low == pytest.approx(lowest)
    assert HexapodWalkTask(orientation="axis").fitness_low == pytest.approx(-math.pi / 2)


def test_the_yaw_limit_against_the_periodic_functions():
    rng = np.random.default_rng(1)
    g = rng.uniform(-1, 1, (4, 18))
    g[0, :3] = [1.0, 0.0, -1.0]  # a1 = 1, phi = -1: the yaw reaches 3 pi/8 at t = 0.5 s
    t = np.arange(600) / 120
    a1, phi = g[:, 0::3], g[:, 2::3]  # (n, legs)
    free = -math.pi / 8 * (a1[:, None, :] * (np.cos(2 * np.pi * t)[None, :, None] - 1) + phi[:, None, :])
    for limit, expected in ((math.pi / 8, np.clip(free, -math.pi / 8, math.pi / 8)), (3 * math.pi / 8, free)):
        yaw = baseline.baseline_trajectories(g, 1 / 120, 5.0, yaw_limit=limit)[:, :, 0::3]
        np.testing.assert_allclose(yaw, expected, atol=1e-12)
    assert np.abs(free).max() == pytest.approx(3 * math.pi / 8)
    np.testing.assert_allclose(baseline.baseline_trajectories(g, 1 / 120), baseline.baseline_trajectories(
        g, 1 / 120, yaw_limit=math.pi / 8))  # the default is today's clip


@pytest.mark.parametrize("name, overrides, digest", [
    ("hexapod-layer2", REPERTOIRES, "a0a98ed53912455c5c33d39bd28059bec7caf49d3c37577dfd06c2feb84f061e"),
    ("hexapod-layer2-quick", REPERTOIRES, "e078290c8fa781aea765eb0247a68c1cd98948e327db99decfe19df0ab9b2160"),
    ("hexapod-single-layer", [], "1aa1c2035fed1255e8beecb7b8671502aeeec09d97318212e1b71525cafc315d"),
    ("hexapod-single-layer-quick", [], "fe093c9f1eac57ca1d2c0f250dc60997c76cb174d4ab7b396d638521fe87f031"),
])
def test_the_shipped_recipes_keep_their_hashes(name, overrides, digest):
    path = RECIPES / f"{name}.yaml"
    recipe = load_recipe(path, overrides, check_inputs=False)
    assert recipe_hash(recipe) == digest  # as computed before orientation and yaw_limit existed
    same = ["task.orientation=direction"] + (["task.yaw_limit=0.39269908169872414"] if "single" in name else [])
    assert recipe_hash(load_recipe(path, overrides + same, check_inputs=False)) == digest
    assert recipe_hash(load_recipe(path, overrides + ["task.orientation=axis"], check_inputs=False)) != digest
    if "single" in name:
        assert recipe_hash(load_recipe(path, ["task.yaw_limit=1.1780972450961724"])) != digest


def test_bad_readings_and_limits_are_one_line_each():
    import subprocess
    import sys

    path = RECIPES / "hexapod-single-layer.yaml"
    for override, message in (("task.orientation=line", "task.orientation: expected one of 'direction', "
                               "'unwrapped', 'axis'"), ("task.yaw_limit=0", "yaw_limit must be > 0 rad")):
        r = subprocess.run([sys.executable, "-m", "qdframe.cli", "validate", str(path), "--set", override],
                           capture_output=True, text=True)
        assert r.returncode == 2 and message in r.stderr, r.stderr
        assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_the_study_pipeline_with_its_ablations_at_a_tiny_budget(tmp_path):
    """recipes/dllm-study-mujoco.yaml runs end to end (2 walks a generation, 1 generation; its
    compare stages read generation 1 instead of 1,000); each ablation's runs carry its setting,
    each compare stage holds its arms, and the stages at a generation say so."""
    import json

    from qdframe.runs.pipeline import run_pipeline
    from qdframe.storage.results import RunDir

    import yaml

    text = (RECIPES / "dllm-study-mujoco.yaml").read_text()
    assert text.count("generation: 1000}") == 3 and text.count("params: {generation: 250}") == 1
    assert text.count("params: {allow_mismatch: true, generation: 1000}") == 1  # the fitted grids only
    engines = next(s for s in yaml.safe_load(text)["stages"] if s["name"] == "compare_engines")
    assert engines["params"] == {"generation": 250}  # the tie-back, read where its runs end
    raw = yaml.safe_load(text.replace("generation: 1000}", "generation: 1}")
                         .replace("params: {generation: 250}", "params: {generation: 1}"))
    for stage in raw["stages"]:
        if "recipe" in stage:
            stage["recipe"] = str(RECIPES / stage["recipe"])
        if stage.get("stage") == "plan":  # one controller per goal, two planner seeds
            stage["params"]["plan"] = str(RECIPES / stage["params"]["plan"])
            stage["params"]["set"] += ["max_steps=1", "seeds=[0, 1]"]
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    out = run_pipeline(tmp_path / "study.yaml", tmp_path / "out", progress=False, log=lambda s: None,
                       overrides=["budget.generations=1", "init_size=4", "batch_size=2", "executor={type: serial}"])
    task = lambda stage: RunDir(out / stage / "seed1").read_recipe()["task"]  # noqa: E731
    assert task("layer2")["orientation"] == "direction" and task("single_layer")["yaw_limit"] == pytest.approx(math.pi / 8)
    assert task("single_servo")["yaw_limit"] == pytest.approx(3 * math.pi / 8) and task("single_servo")["self_collision"]
    assert task("layer2_unwrapped")["orientation"] == task("single_unwrapped")["orientation"] == "unwrapped"
    assert task("layer2_axis")["orientation"] == task("single_axis")["orientation"] == "axis"
    assert task("layer2_no_near_start")["min_distance"] == task("single_no_near_start")["min_distance"] == 0.0
    assert RunDir(out / "layer2_fitted" / "seed0").read_recipe()["container"]["bounds"] == [[-1.05, 0.95], [-0.55, 0.55]]
    assert RunDir(out / "single_fitted" / "seed0").read_recipe()["container"]["bounds"] == [[-1.15, 1.15], [-0.8, 0.75]]
    for stage in ("layer2", "single_layer", "single_servo", "layer2_axis", "single_fitted"):
        assert task(stage)["engine"] == "mujoco" and task(stage)["timestep"] == pytest.approx(1 / 300)
    assert len(list((out / "layer2").iterdir())) == 5 and len(list((out / "single_servo").iterdir())) == 3
    for stage in ("layer2_pybullet", "single_pybullet"):  # the tie-back: one seed, pybullet at 240 Hz
        tie = RunDir(out / stage / "seed0").read_recipe()
        assert tie["task"]["engine"] == "pybullet" and tie["task"]["timestep"] == pytest.approx(1 / 240)
        assert tie["recheck"] is None and [p.name for p in (out / stage).iterdir()] == ["seed0"]
    ties = [s for s in raw["stages"] if s["name"].endswith("_pybullet")]  # 250 generations
    assert len(ties) == 2 and all("budget.generations=250" in s["set"] for s in ties)

    arms = {"compare": ["hierarchical", "single_layer"], "compare_1000": ["hierarchical", "single_layer"],
            "compare_bounds": ["hierarchical", "single_layer", "single_layer_servo_range"],
            **{f"compare_{v}": ["hierarchical", "single_layer"] for v in ("unwrapped", "axis", "no_near_start")},
            "compare_fitted": ["hierarchical", "single_layer", "hierarchical_shared_grid", "single_layer_shared_grid"],
            "compare_engines": ["hierarchical_mujoco", "single_layer_mujoco", "hierarchical_pybullet",
                                "single_layer_pybullet"]}
    for scenario, groups in (("goals", ["main"]), ("wall", ["mcts_astar"]), ("uneven", ["min_swing", "max_swing", "bo"]),
                             ("changing", ["main"])):  # each on the 5 repertoires, pooled
        plan = json.loads((out / scenario / "summary.json").read_text())
        assert list(plan["repertoires"]) == [f"seed{i}" for i in range(5)]
        assert list(plan["groups"]) == groups and {g["runs"] for g in plan["groups"].values()} == {10}
    from scipy import stats

    rows = json.loads((out / "uneven" / "summary.json").read_text())["rows"]
    energy = np.array([[sum(r["energy"] for r in rows if r["variant"] == f"seed{i}/bo-seed{j}") for j in (0, 1)]
                       for i in range(5)])  # (repertoire, planner seed)
    half = stats.t.ppf(0.975, 9) * np.std(energy, ddof=1) / np.sqrt(10)
    means = energy.mean(axis=1)  # each repertoire once
    between = stats.t.ppf(0.975, 4) * np.std(means, ddof=1) / np.sqrt(5)
    md = (out / "report" / "report.md").read_text()
    assert "| eight goals, main | " in md and "| wall, mcts_astar | " in md
    assert f"| uneven terrain, bo | " in md and f"energy {energy.mean():.1f} ± {half:.1f} (" in md
    assert f"between the 5 repertoires (each by its runs' mean): " in md
    assert f"energy {means.mean():.1f} ± {between:.1f} |" in md
    test = next(t for t in json.loads((out / "uneven" / "summary.json").read_text())["tests"]
                if t["groups"] == ["max_swing", "bo"])
    bo = {(r["repertoire"], r["seed"]): r["energy"] for r in rows if r["group"] == "bo"}
    diffs = [r["energy"] - bo[r["repertoire"], r["seed"]] for r in rows if r["group"] == "max_swing"]
    assert test["pairs"] == 10 and test["energy"]["mean_difference"] == pytest.approx(np.mean(diffs))
    assert (f"uneven terrain: max_swing against bo, run for run over 10 pairs (the same repertoire and planner "
            f"seed): controllers ") in md and f"energy {np.mean(diffs):+.2f} (lower on {sum(d < 0 for d in diffs)}," in md
    seeds = {"compare_engines": [5, 5, 1, 1], "compare_fitted": [3, 3, 5, 5]}
    for stage, labels in arms.items():
        summary = json.loads((out / stage / "comparison.json").read_text())
        assert list(summary["groups"]) == labels
        at_1000 = ("compare_1000", "compare_bounds", "compare_fitted", "compare_engines")
        assert summary["generation"] == (1 if stage in at_1000 else None)
        main = stage in ("compare", "compare_1000", "compare_bounds")  # the main arms: 5 seeds
        assert [len(g["runs"]) for g in summary["groups"].values()] == seeds.get(stage, [
            5 if main and label != "single_layer_servo_range" else 3 for label in labels])
        tested = sum(len(g["runs"]) > 1 for g in summary["groups"].values())  # a rank test needs 2 runs a side
        assert len(summary["tests"]) == tested * (tested - 1) // 2
