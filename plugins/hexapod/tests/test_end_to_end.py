"""Layer 1 -> layer 2 through the real pipeline, on tiny budgets: a non-trivial repertoire."""

from pathlib import Path

import numpy as np
import pytest

from qdframe.runs.metrics import reach_fill
from qdframe.runs.pipeline import run_pipeline
from qdframe.storage.results import RunDir, load_archive, read_metrics

RECIPES = Path(__file__).resolve().parents[3] / "recipes"

PIPELINE = f"""
name: tiny
stages:
  - name: layer1
    recipe: {RECIPES / 'hexapod-layer1-quick.yaml'}
    foreach: {{task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}}
    set: [population.size=100, batch_size=100, budget.generations=10]
  - name: layer2
    recipe: {RECIPES / 'hexapod-layer2-quick.yaml'}
    inputs: {{repertoires: layer1}}
    set: [init_size=40, batch_size=20, budget.generations=2, executor.workers=2,
          "recheck={{task: {{timestep: 0.004166666666666667}}}}"]
  - name: refined
    recipe: {RECIPES / 'hexapod-layer2-refine.yaml'}
    inputs: {{repertoires: layer1, init: layer2}}
    set: [batch_size=10, budget.generations=1, executor.workers=2]
"""


def test_layer1_to_layer2_gives_a_walking_repertoire(tmp_path):
    (tmp_path / "tiny.yaml").write_text(PIPELINE)
    out = run_pipeline(tmp_path / "tiny.yaml", tmp_path / "out", progress=False, log=lambda s: None)
    sizes = set()
    for leg in range(6):
        prim = load_archive(out / "layer1" / f"leg{leg}")
        assert len(prim["descriptor"]) > 100
        assert prim["descriptor"].min() >= 0 and prim["descriptor"].max() <= 1
        sizes.add(len(prim["descriptor"]))
    assert len(sizes) > 1  # each leg's repertoire is its own run
    walk = load_archive(out / "layer2")
    rows = read_metrics(out / "layer2")
    evolved = load_archive(out / "layer2", unchecked=True)
    assert rows[-1]["evaluations"] == 80 + len(evolved["fitness"])  # the re-check counts too
    # refined at 240 Hz from layer 2's members: they are re-evaluated first, then 10 offspring
    refined = read_metrics(out / "refined")
    assert [r["evaluations"] for r in refined] == [len(walk["fitness"]), len(walk["fitness"]) + 10]
    assert RunDir(out / "refined").read_recipe()["task"]["timestep"] == pytest.approx(1 / 240)
    assert set(map(tuple, load_archive(out / "refined")["genome"])) & set(map(tuple, walk["genome"]))
    assert len(walk["fitness"]) >= 15  # distinct cells of the 100 x 100 grid
    distance = np.linalg.norm(walk["descriptor"], axis=1)
    assert distance.max() > 0.2  # some controllers really walk
    assert np.all(walk["fitness"] <= 0) and np.all(walk["fitness"] >= -np.pi)
    assert walk["yaw"].shape == walk["fitness"].shape
    from qdframe_hexapod.study.versatility import face_queries, versatility

    v = versatility(out / "layer2", resolution=50)
    assert len(v["legs"]) == 6 and v["controllers"] == len(walk["fitness"])
    for leg in v["legs"]:
        # 2 primitives per controller at most, and only reachable ones count
        assert 0 < leg["used"] <= min(leg["candidates"], 2 * v["controllers"])
        assert leg["versatility"] == leg["used"] / leg["candidates"]
    faces = face_queries(4)
    assert faces.shape == (32, 3) and set(faces[:, 2]) == {0.0, 1.0}

    from qdframe.cli import main

    # replay, headless: PNG frames and a GIF of the chosen controller
    from qdframe_hexapod.replay import replay

    done = replay(out / "layer2", index=0, gui=False, out=tmp_path / "frames", every=60)
    assert len(done["frames"]) >= 10 and Path(done["gif"]).read_bytes()[:6] == b"GIF89a"
    assert done["pose"][:2] == pytest.approx(walk["descriptor"][0].tolist(), abs=0.05)
    assert main(["replay", str(out / "layer2"), "--cell", "-5", "--headless"]) == 2  # empty cell

    # thesis figure 4.2 from a layer-1 run
    assert main(["layer1-study", str(out / "layer1" / "leg0"), "--out", str(tmp_path / "l1")]) == 0
    study = __import__("json").loads((tmp_path / "l1" / "layer1_study.json").read_text())
    final = study["final"]
    assert final["archive"]["size"] == len(load_archive(out / "layer1" / "leg0")["fitness"])
    assert final["population"]["size"] == final["random"]["size"] <= 100
    assert study["archive_size"][-1] == final["archive"]["size"]
    assert (tmp_path / "l1" / "layer1_evolution.png").exists()

    # the reproduction report over these stages (planning summaries as the plan stage writes them)
    from qdframe_hexapod.study.report import DllmReport

    plans = {}
    for key, variants in (("goals", ["main"]), ("wall", ["mcts", "mcts_astar"]),
                          ("uneven", ["min_swing", "max_swing", "bo"]), ("changing", ["main"])):
        folder = tmp_path / "plans" / key
        (folder / variants[0]).mkdir(parents=True)
        (folder / variants[0] / "trajectories.png").write_bytes((tmp_path / "l1" / "layer1_evolution.png").read_bytes())
        rows = [{"variant": v, "status": "reached", "steps": 10, "path_length": 4.4, "astar_length": 4.0,
                 "collisions": 3, "wall_contacts": 0, "energy": 7.6, "mean_x": 0.24,
                 "iterations": 1000 if "astar" in v else 10000, "expansion": "astar" if "astar" in v else "uniform"}
                for v in variants]
        (folder / "summary.json").write_text(__import__("json").dumps({"rows": rows}))
        plans[key] = str(folder)
    report_dir = tmp_path / "report"
    report_dir.mkdir()
    layer1 = [str(out / "layer1" / f"leg{leg}") for leg in range(6)]
    DllmReport().run({"layer1": layer1, "layer2": str(out / "layer2"), "refined": str(out / "refined"),
                      **plans}, report_dir, False)
    md = (report_dir / "report.md").read_text()
    assert f"| leg 5 | {len(load_archive(out / 'layer1' / 'leg5')['fitness']):,} |" in md
    # the physics column: the engine and timestep each version's members were evaluated with
    for label, a, physics in (("as evolved", evolved, "pybullet, 120 Hz"), ("re-checked", walk, "pybullet, 240 Hz")):
        fill = reach_fill(a["slot"], (100, 100))
        qd = np.sum(a["fitness"] + np.pi)  # the QD score with offset -pi, from the archive itself
        assert (f"| hierarchical, {label} | {physics} | {len(a['fitness']):,} | {fill:.0%} | "
                f"{a['fitness'].mean():.3f} | {qd:.0f} |") in md
    refined = len(load_archive(out / "refined")["fitness"])
    assert f"| hierarchical, refined | pybullet, 240 Hz | {refined:,} |" in md
    assert "As evolved: " in md and "Refined: evolved on at 240 Hz" in md and "Reach fill: " in md
    assert "path / A* optimum 1.10" in md and "energy 7.6 (0.76 per step)" in md
    assert "| wall, mcts (uniform expansion, 10,000 iterations) |" in md
    assert "| wall, mcts_astar (A*-guided expansion, 1,000 iterations) |" in md
    assert "<table>" in (report_dir / "report.html").read_text()
    for image in __import__("re").findall(r"\]\((figures/[^)]+)\)", md):
        assert (report_dir / image).exists()


def test_a_mujoco_run_says_its_engine_and_replays_on_it(tmp_path, monkeypatch):
    """A tiny layer-2 run on MuJoCo: `qdframe status` names the engine, and replay plays the member
    on MuJoCo (headless: frames and a GIF; the replayed pose is the archived descriptor, bit for bit)."""
    import os

    from qdframe.cli import main
    from qdframe.runs.status import status_lines
    from qdframe_hexapod.replay import replay

    monkeypatch.setenv("MUJOCO_GL", os.environ.get("MUJOCO_GL", "egl"))
    (tmp_path / "walk.yaml").write_text(
        "task: {type: hexapod_walk, engine: mujoco, timestep: 0.0033333333333333335}\n"
        "container: {type: grid, shape: [100, 100], bounds: [[-1.25, 1.25], [-0.8, 0.8]]}\n"
        "selector: {type: uniform}\nvariation: [{type: polynomial, eta: 15, rate: 0.03}]\n"
        "batch_size: 4\ninit_size: 8\nbudget: {generations: 1}\noutputs: {progress: false}\n")
    assert main(["run", str(tmp_path / "walk.yaml"), "--out", str(tmp_path / "run")]) == 0
    line = status_lines(tmp_path / "run")[0]
    assert line.startswith(f"{tmp_path / 'run'}: complete, generations 1/1") and ", engine mujoco," in line
    archive = load_archive(tmp_path / "run")
    try:
        done = replay(tmp_path / "run", index=0, gui=False, out=tmp_path / "frames", every=100)
    except Exception as exc:  # no EGL / OSMesa here: the one-line reason
        assert "cannot render offscreen" in str(exc)
        pytest.skip(f"needs a system GL library for offscreen rendering (EGL or OSMesa), absent here: {exc}")
    assert done["engine"] == "mujoco" and Path(done["gif"]).read_bytes()[:6] == b"GIF89a"
    assert len(done["frames"]) == 15  # 1,500 steps, every 100th from step 0
    assert done["pose"][:2] == archive["descriptor"][0].tolist()
