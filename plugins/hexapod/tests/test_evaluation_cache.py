"""The evaluation cache on the shipped robot recipes: the archive with the cache (on the recipe's own
process pool) is the archive without it (serial), the reused count is the number of exact copies
among the offspring (np.unique over every genome the cache-off run evaluated), and the tasks
declared deterministic do ignore the seed and what was walked before."""

from pathlib import Path

import numpy as np
import pytest

from qdframe.executors import SerialExecutor
from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import RunDir, read_metrics
from qdframe.runs.run import start_run
from qdframe.task import TaskSpec

REPO = Path(__file__).resolve().parents[3]
MUJOCO = ["task.engine=mujoco", "task.timestep=0.0125"]  # coarse, for time: the cache does not care


def containers(run: Path) -> dict:
    with np.load(RunDir(run).final.with_suffix(".npz")) as data:
        return {k: data[k] for k in data.files if k.startswith("container/")}


SMALL = ["budget.generations=3", "batch_size=30", "init_size=40"]
CASES = {
    "layer1": ("hexapod-layer1-quick.yaml", ["budget.generations=8", "batch_size=100", "init_size=40"]),
    "layer2": ("hexapod-layer2-quick.yaml", ["task.repertoires=null", *SMALL, *MUJOCO]),
    "single_layer": ("hexapod-single-layer-quick.yaml", [*SMALL, *MUJOCO]),
    "layer2_pybullet": ("hexapod-layer2-quick.yaml", ["task.repertoires=null", *SMALL, "task.timestep=0.025"]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_shipped_recipe_gives_the_same_archive_with_the_cache(case, tmp_path, monkeypatch):
    name, sets = CASES[case]
    sets = [*sets, "outputs.progress=false"]
    on = start_run(load_recipe(REPO / "recipes" / name, sets), tmp_path / "on").path  # the recipe's executor
    offered = []
    evaluate = SerialExecutor.evaluate

    def recording(self, genomes, seeds):
        offered.append(np.array(genomes))
        return evaluate(self, genomes, seeds)

    monkeypatch.setattr(SerialExecutor, "evaluate", recording)
    off = start_run(load_recipe(REPO / "recipes" / name, [*sets, "executor.type=serial", "evaluation.cache=false"]),
                    tmp_path / "off").path
    a, b = containers(on), containers(off)
    assert a.keys() == b.keys() and len(a["container/fitness"]) > 0
    for k in a:
        assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k], equal_nan=a[k].dtype.kind == "f"), k
    every = np.concatenate(offered)
    last, plain = read_metrics(on)[-1], read_metrics(off)[-1]
    assert last["evaluations"] == plain["evaluations"] == len(every)
    copies = len(every) - len(np.unique(every, axis=0))
    assert last["reused"] == copies > 0.3 * (len(every) - 40)  # most offspring are their parent
    assert last["simulated"] == len(every) - copies and plain["reused"] == 0
    for x, y in zip(read_metrics(on), read_metrics(off)):
        skip = {"simulated", "reused", "evals_per_s", "elapsed_s", "checkpoint_s"}
        assert {k: v for k, v in x.items() if k not in skip} == {k: v for k, v in y.items() if k not in skip}


@pytest.mark.parametrize("name,params", [
    ("hexapod_walk", {"timestep": 1 / 120}),
    ("hexapod_walk", {"timestep": 0.0125, "engine": "mujoco"}),
    ("hexapod_single_layer", {"timestep": 0.0125, "engine": "mujoco"}),
    ("hexapod_primitive", {"leg": 2}),
])
def test_a_task_declared_deterministic_ignores_seed_and_history(name, params):
    """The declaration's oracle: the same genomes with other seeds, in another order after other
    walks, give the same bits."""
    task = TaskSpec(name, params).build()
    assert task.deterministic is True
    rng = np.random.default_rng(4)
    g = rng.uniform(task.genome_low, task.genome_high, size=(3, task.genome_dim))
    other = rng.uniform(task.genome_low, task.genome_high, size=(2, task.genome_dim))
    try:
        a = task.evaluate(g, np.arange(3, dtype=np.uint64))
        task.evaluate(other, np.arange(2, dtype=np.uint64) + 99)
        b = task.evaluate(g[::-1], np.array([2**62, 17, 5], dtype=np.uint64))
    finally:
        task.close()
    assert a.fitness.tobytes() == b.fitness[::-1].tobytes()
    assert a.descriptors.tobytes() == b.descriptors[::-1].tobytes()
    assert a.valid.tobytes() == b.valid[::-1].tobytes()
    for k in a.extras:
        assert a.extras[k].tobytes() == b.extras[k][::-1].tobytes(), k


def test_the_quadruped_inherits_the_declaration():
    pytest.importorskip("qdframe_quadruped")
    from qdframe.plugins import load_registry

    registry = load_registry(())
    for name in registry.names("task"):
        if name.startswith("quadruped") or name.startswith("hexapod"):
            assert registry.get("task", name).deterministic is True, name


def test_shipped_recipe_resumed_and_on_dask_gives_the_uninterrupted_serial_run(tmp_path):
    """Layer 1 (kinematic, so quick; 91 % of its offspring are copies): a run interrupted after a
    checkpoint and resumed, and a run on Dask, end with the uninterrupted serial run's container
    and counts."""
    import json
    import shutil

    from qdframe.runs.run import resume_run

    pytest.importorskip("distributed", reason="needs dask.distributed (the test extra)")
    sets = ["budget.generations=12", "batch_size=100", "init_size=40", "outputs.progress=false",
            "checkpoint.every=3", "checkpoint.min_seconds=0", "checkpoint.keep=10"]
    recipe = REPO / "recipes" / "hexapod-layer1-quick.yaml"
    ref = start_run(load_recipe(recipe, sets), tmp_path / "ref").path
    cut = tmp_path / "cut"
    shutil.copytree(ref, cut)
    d = RunDir(cut)
    for stem in d.checkpoint_stems():
        if int(stem.name.removeprefix("checkpoint-")) > 7:
            stem.with_suffix(".json").unlink()
            stem.with_suffix(".npz").unlink()
    for suffix in (".npz", ".json"):
        d.final.with_suffix(suffix).unlink()
    status = json.loads(d.status.read_text())
    d.status.write_text(json.dumps({**status, "status": "interrupted"}))
    resume_run(cut, progress=False)
    dask = start_run(load_recipe(recipe, [*sets, "executor.type=dask", "executor.workers=2"]), tmp_path / "dask").path
    want = containers(ref)
    skip = {"evals_per_s", "elapsed_s", "checkpoint_s"}
    rows = [{k: v for k, v in r.items() if k not in skip} for r in read_metrics(ref)]
    assert rows[-1]["reused"] > 0.5 * rows[-1]["evaluations"]
    for run in (cut, dask):
        got = containers(run)
        assert got.keys() == want.keys()
        for k in want:
            assert np.array_equal(got[k], want[k], equal_nan=want[k].dtype.kind == "f"), (run.name, k)
        assert [{k: v for k, v in r.items() if k not in skip} for r in read_metrics(run)] == rows, run.name
