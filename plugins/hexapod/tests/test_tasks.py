import inspect
import math
import pickle
import subprocess
import sys

import numpy as np
import pytest

from hexapod_cases import BACKWARD, FORWARD, TURN_LEFT
from qdframe.plugins import load_registry
from qdframe.task import TaskSpec
from qdframe_hexapod import primitives as P
from qdframe_hexapod.tasks import HexapodPrimitiveTask, HexapodSingleLayerTask, HexapodWalkTask

NAMES = {"hexapod_primitive": HexapodPrimitiveTask, "hexapod_walk": HexapodWalkTask,
         "hexapod_single_layer": HexapodSingleLayerTask}


@pytest.mark.parametrize("name", sorted(NAMES))
def test_registered_with_keyword_only_typed_parameters(name):
    cls = load_registry().get("task", name)
    assert cls is NAMES[name]
    for param in list(inspect.signature(cls.__init__).parameters.values())[1:]:
        assert param.kind is inspect.Parameter.KEYWORD_ONLY, param
        assert param.annotation is not inspect.Parameter.empty, param
        assert param.default is not inspect.Parameter.empty, param


def test_primitive_task():
    task = TaskSpec("hexapod_primitive", {"leg": 4}).build()
    g = np.array([[0.5, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.2, -0.4]])
    ev = task.evaluate(g, np.zeros(3, dtype=np.uint64))
    assert ev.descriptors.shape == (3, 3) and ev.fitness.shape == (3,)
    assert (ev.fitness == 0).all()
    assert ev.valid.tolist() == [True, False, True]
    np.testing.assert_allclose(ev.descriptors[0], [0.5, 1.0, 1.0])
    assert task.genome_dim == 3 and task.descriptor_dim == 3
    with pytest.raises(ValueError):
        HexapodPrimitiveTask(leg=6)


@pytest.fixture(scope="module")
def walk_task():
    task = HexapodWalkTask()
    task.setup()
    yield task
    task.close()


def test_walk_task(walk_task):
    g = np.stack([FORWARD, TURN_LEFT, FORWARD])
    ev = walk_task.evaluate(g, np.zeros(3, dtype=np.uint64))
    assert ev.descriptors.shape == (3, 2) and ev.fitness.shape == (3,) and ev.valid.all()
    for key in ("yaw", "orientation_error", "max_tilt", "flipped", "launched"):
        assert ev.extras[key].shape == (3,)
    assert ev.descriptors[0, 0] > 0.5
    assert ev.fitness[0] > -0.15  # a straight walk keeps its heading
    assert ev.extras["yaw"][1] > 1.5
    assert np.array_equal(ev.descriptors[0], ev.descriptors[2])
    assert ((ev.fitness <= 0) & (ev.fitness >= -math.pi)).all()


def test_walk_task_from_npz_repertoires(tmp_path, walk_task):
    rng = np.random.default_rng(0)
    paths = []
    for leg in range(6):
        g = rng.uniform(-1, 1, (4000, 3))
        g = g[P.is_valid(g)]
        path = tmp_path / f"leg{leg}.npz"
        np.savez(path, genome=g, descriptor=P.descriptors(g), fitness=np.zeros(len(g)))
        paths.append(str(path))
    task = HexapodWalkTask(repertoires=paths)
    try:
        task.setup()
        assert len(task.repertoires) == 6
        ev = task.evaluate(FORWARD[None], np.zeros(1, dtype=np.uint64))
    finally:
        task.close()
    exact = walk_task.evaluate(FORWARD[None], np.zeros(1, dtype=np.uint64))
    assert ev.valid[0] and ev.descriptors[0, 0] > 0.4
    assert np.linalg.norm(ev.descriptors[0] - exact.descriptors[0]) < 0.1


def test_walk_task_rejects_bad_parameters():
    with pytest.raises(ValueError):
        HexapodWalkTask(swing_height=0.6)
    with pytest.raises(ValueError):
        HexapodWalkTask(coupling="both")
    with pytest.raises(ValueError):
        HexapodWalkTask(repertoires=["a.npz"])
    with pytest.raises(ValueError):
        HexapodWalkTask(timestep=1 / 7)


def test_single_layer_task():
    task = HexapodSingleLayerTask()
    try:
        task.setup()
        g = np.zeros((2, 18))
        g[0, 0::3] = 0.5  # every leg swings its yaw, no lift: shuffles in place
        g[1] = np.random.default_rng(3).uniform(-1, 1, 18)
        ev = task.evaluate(g, np.zeros(2, dtype=np.uint64))
    finally:
        task.close()
    assert task.genome_dim == 18
    assert ev.descriptors.shape == (2, 2) and ev.valid.shape == (2,)
    assert ev.valid[0] and np.hypot(*ev.descriptors[0]) < 0.1
    assert np.isfinite(ev.fitness).all() and (ev.fitness <= 0).all()


@pytest.mark.parametrize("engine", ["mujoco"])
def test_walk_and_baseline_tasks_on_another_engine(engine):
    """The tasks give the same kind of results on MuJoCo: straight walks forward and back, a left
    turn, the same extras; the baseline shuffle stays in place."""
    walk = HexapodWalkTask(engine=engine)
    base = HexapodSingleLayerTask(engine=engine)
    try:
        ev = walk.evaluate(np.stack([FORWARD, TURN_LEFT, BACKWARD]))
        shuffle = np.zeros((1, 18))
        shuffle[0, 0::3] = 0.5
        still = base.evaluate(shuffle)
    finally:
        walk.close()
        base.close()
    assert ev.valid.all() and ev.descriptors[0, 0] > 0.5 and ev.descriptors[2, 0] < -0.5
    assert ev.extras["yaw"][1] > 1.5 and ev.fitness[0] > -0.15
    assert set(ev.extras) == {"yaw", "orientation_error", "max_tilt", "flipped", "launched"}
    assert still.valid[0] and np.hypot(*still.descriptors[0]) < 0.1


def test_engine_is_a_validated_choice_and_hash_neutral_at_its_default(tmp_path):
    from qdframe.errors import RecipeError
    from qdframe.recipes.recipe import load_recipe, recipe_hash

    path = tmp_path / "walk.yaml"
    path.write_text("task: {type: hexapod_walk}\ncontainer: {type: grid, shape: [10, 10]}\n"
                    "selector: {type: uniform}\nbatch_size: 4\nbudget: {generations: 1}\n")
    with pytest.raises(RecipeError, match=r"task.engine: expected one of 'pybullet', 'mujoco', got 'ode'"):
        load_recipe(path, ["task.engine=ode"])
    default = load_recipe(path)
    assert default["task"]["engine"] == "pybullet"  # the saved recipe says which engine
    plain = recipe_hash(default)
    assert recipe_hash(load_recipe(path, ["task.engine=pybullet"])) == plain
    assert recipe_hash(load_recipe(path, ["task.engine=mujoco"])) != plain
    without = {**default, "task": {k: v for k, v in default["task"].items() if k != "engine"}}
    assert recipe_hash(without) == plain  # runs made before the key existed keep their hash


def test_walk_task_pickles_and_reproduces(walk_task):
    clone = pickle.loads(pickle.dumps(walk_task))
    assert clone.simulator is None and walk_task.simulator is not None
    try:
        a = clone.evaluate(TURN_LEFT[None])
    finally:
        clone.close()
    b = walk_task.evaluate(TURN_LEFT[None])
    assert np.array_equal(a.descriptors, b.descriptors) and np.array_equal(a.fitness, b.fitness)


def test_loading_the_plugin_prints_nothing():
    """pybullet prints a banner on import; the core's CLI must stay quiet when it loads plugins."""
    code = "from qdframe.plugins import load_registry\nload_registry().get('task', 'hexapod_walk')\n"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == "" and out.stderr == ""


def test_load_repertoire_accepts_arrays_and_objects(tmp_path):
    from qdframe_hexapod.gait import Repertoire
    from qdframe_hexapod.tasks import load_leg_repertoire

    d = np.random.default_rng(1).random((50, 3))
    arrays = {"genome": P.genotypes_from_descriptors(d), "descriptor": d}
    rep = load_leg_repertoire(arrays)
    assert isinstance(rep, Repertoire) and rep.genotypes.shape == (50, 3)
    assert load_leg_repertoire(rep) is rep
    np.savez(tmp_path / "r.npz", **arrays)
    np.testing.assert_array_equal(load_leg_repertoire(str(tmp_path / "r.npz")).descriptors, d)
    with pytest.raises(ValueError):
        load_leg_repertoire({"genome": np.zeros((3, 3)), "descriptor": np.zeros((2, 3))})


def test_layer2_refuses_repertoires_that_are_not_layer1_runs(tmp_path):
    """A layer-2 run given where leg repertoires are expected is refused before anything starts."""
    import json
    import subprocess
    import sys

    from pathlib import Path

    from qdframe.storage import checkpoint

    run = tmp_path / "layer2"
    run.mkdir()
    n = 5
    checkpoint.save(run / "container", {"generation": 0}, {
        "container/occupied": np.ones(n, dtype=bool), "container/genome": np.full((n, 12), 0.5),
        "container/descriptor": np.zeros((n, 2)), "container/fitness": np.zeros(n),
        "container/id": np.arange(n), "container/parent_id": -np.ones(n, int)})
    (run / "run.json").write_text(json.dumps({"status": "complete", "recipe_hash": "x"}))
    recipe = Path(__file__).resolve().parents[3] / "recipes" / "hexapod-layer2-quick.yaml"
    legs = json.dumps([str(run)] * 6)
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(recipe), "--set", f"inputs.repertoires={legs}",
                        "--out", str(tmp_path / "out"), "--quiet"], capture_output=True, text=True)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert "task (hexapod_walk): repertoires[0]:" in lines[0] and "is not a layer-1 leg repertoire" in lines[0]
    assert "genomes have 12 values and its descriptors 2" in lines[0]
    assert not (tmp_path / "out").exists()
