"""The quadruped plugin: a second robot from its own installed package, layers 1 and 2 from recipes."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("qdframe_quadruped", reason="needs the quadruped plugin (pip install -e plugins/quadruped)")
pytest.importorskip("qdframe_planning", reason="needs the planning plugin (pip install -e plugins/planning)")  # the pipeline's last stage

from qdframe.errors import UserError  # noqa: E402
from qdframe.runs.pipeline import run_pipeline  # noqa: E402
from qdframe.storage.results import load_archive, read_metrics  # noqa: E402
from qdframe_hexapod import gait  # noqa: E402
from qdframe_hexapod.robot import urdf_text  # noqa: E402
from qdframe_hexapod.engines.pybullet_engine import PybulletSimulator  # noqa: E402
from qdframe_quadruped.robot import QUADRUPED, TROT_SWING_FIRST  # noqa: E402
from qdframe_quadruped.tasks import QuadrupedPrimitiveTask, QuadrupedRobot, QuadrupedWalkTask  # noqa: E402

RECIPES = Path(__file__).resolve().parents[1] / "recipes"
CORE = Path(__file__).resolve().parents[3] / "qdframe"


def test_registered_through_its_own_distribution_entry_point():
    out = subprocess.run([sys.executable, "-m", "qdframe.cli", "plugins"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    lines = [line.split() for line in out.stdout.splitlines()]
    ours = {words[0] for words in lines if "(qdframe-quadruped" in " ".join(words)}
    assert ours == {"quadruped_primitive", "quadruped_walk", "quadruped_single_layer", "quadruped"}


def test_the_core_knows_no_robot():
    for path in CORE.rglob("*.py"):
        text = path.read_text().lower()
        assert "quadruped" not in text and "hexapod" not in text, path


def test_urdf_has_four_three_joint_legs_and_stands_still():
    root = ET.fromstring(urdf_text(QUADRUPED))
    joints = [j.get("name") for j in root.iter("joint")]
    assert root.get("name") == "quadruped" and len(joints) == 12
    assert joints[:3] == ["leg0_yaw", "leg0_elevation", "leg0_extension"]
    with PybulletSimulator(spec=QUADRUPED) as sim:
        assert sim.client.getNumJoints(sim.robot) == 12
        still = sim.run(np.zeros((600, 12)))  # 2.5 s at the zero pose
    assert still.valid and np.hypot(*still.pose[:2]) < 1e-3 and abs(still.pose[2]) < 1e-3


def test_trot_swings_the_diagonal_pairs_in_turn():
    genome = np.array([[0.2] * 4 + [0.8] * 4])  # every leg strides 0.2 -> 0.8
    traj = gait.walk_trajectories(genome, 1 / 100, swing_first=TROT_SWING_FIRST, cycles=1)[0]
    elevation = traj[:, 1::3]  # (100, 4); < 0 lifts the leg (a swing)
    first, second = elevation[:50].min(axis=0), elevation[50:].min(axis=0)
    assert list(first < -0.1) == [True, False, False, True]
    assert list(second < -0.1) == [False, True, True, False]


def test_tasks_check_the_leg_count():
    assert QuadrupedWalkTask().genome_dim == 8
    with pytest.raises(ValueError, match=r"leg must be in 0..3, got 4"):
        QuadrupedPrimitiveTask(leg=4)
    with pytest.raises(ValueError, match="repertoires must list 4 legs, got 6"):
        QuadrupedWalkTask(repertoires=["a"] * 6)


PIPELINE = f"""
name: tiny-quadruped
stages:
  - name: layer1
    recipe: {RECIPES / 'quadruped-layer1.yaml'}
    foreach: {{task.leg: [0, 1, 2, 3], seed: [0, 1, 2, 3]}}
    set: [population.size=100, batch_size=100, budget.generations=10]
  - name: layer2
    recipe: {RECIPES / 'quadruped-layer2.yaml'}
    inputs: {{repertoires: layer1}}
    set: [init_size=40, batch_size=20, budget.generations=2, executor.workers=2]
  - name: goals
    stage: plan
    params: {{plan: {RECIPES / 'quadruped-goals.yaml'}, set: [max_steps=6, mcts.iterations=200]}}
    inputs: {{repertoire: layer2}}
"""


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("quadruped")
    (folder / "tiny.yaml").write_text(PIPELINE)
    return run_pipeline(folder / "tiny.yaml", folder / "out", progress=False, log=lambda s: None)


def test_layer1_and_layer2_run_from_the_recipes(runs):
    for leg in range(4):
        prim = load_archive(runs / "layer1" / f"leg{leg}")
        assert len(prim["descriptor"]) > 100 and prim["genome"].shape[1] == 3
    walks = load_archive(runs / "layer2")
    assert read_metrics(runs / "layer2")[-1]["evaluations"] == 80
    assert walks["genome"].shape[1] == 8 and len(walks["fitness"]) >= 15
    assert np.all(np.abs(walks["descriptor"]) <= 0.6)
    assert np.ptp(walks["descriptor"][:, 0]) > 0.2  # the controllers go to different places


def test_the_planning_plugin_walks_the_quadruped_to_its_goals(runs):
    import json

    rows = json.loads((runs / "goals" / "summary.json").read_text())["rows"]
    assert len(rows) == 4 and all(r["collisions"] == 0 for r in rows)
    assert sum(r["status"] == "reached" for r in rows) >= 2, rows


def test_planners_execute_the_walks_with_the_quadruped(runs):
    walks = load_archive(runs / "layer2")
    robot = QuadrupedRobot(walks=str(runs / "layer2"))
    assert len(robot.repertoire_sources) == 4 and robot.timestep == pytest.approx(1 / 120)
    best = int(np.argmax(np.hypot(*walks["descriptor"].T)))
    step = robot.execute(walks["genome"][best], (1.0, 2.0, np.pi / 2), 0.0)
    robot.close()
    # the start frame's x is the world's y here: the walk lands where the repertoire predicts
    dx, dy = walks["descriptor"][best]
    assert step.valid and np.hypot(step.pose[0] - (1.0 - dy), step.pose[1] - (2.0 + dx)) < 0.1
    with pytest.raises(UserError, match="not a quadruped_walk run"):
        QuadrupedRobot(walks=str(runs / "layer1" / "leg0"))
