"""Walking controllers give bit-identical results on every executor (serial, process pool, Dask)."""

import numpy as np
import pytest

from qdframe.executors import DaskExecutor, ProcessExecutor, SerialExecutor
from qdframe.task import TaskSpec

pytest.importorskip("distributed", reason="needs dask.distributed: the dask or test extra (pip install -e \".[test]\")")


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_hexapod_walk_identical_on_every_executor(engine):
    """Serial, a 2-worker process pool and Dask give bit-identical results, and a genome's result
    does not depend on the genome evaluated before it in the same worker."""
    spec = TaskSpec("hexapod_walk", {"timestep": 1 / 120, "engine": engine})
    genomes = np.random.default_rng(5).random((6, 12))
    seeds = np.zeros(6, dtype=np.uint64)
    results = []
    for executor in (SerialExecutor(), ProcessExecutor(workers=2), DaskExecutor(workers=2)):
        with executor:
            executor.start(spec)
            ev, status = executor.evaluate(genomes, seeds)
        assert (status == 0).all()
        results.append(ev)
    for ev in results[1:]:
        assert np.array_equal(ev.descriptors, results[0].descriptors)
        assert np.array_equal(ev.fitness, results[0].fitness)
        assert np.array_equal(ev.extras["yaw"], results[0].extras["yaw"])
    alone = spec.build()
    try:
        last = alone.evaluate(genomes[-1:])  # a fresh world: nothing evaluated before it
    finally:
        alone.close()
    assert np.array_equal(last.descriptors[0], results[0].descriptors[-1])


def test_workers_print_no_pybullet_banner(tmp_path):
    """pybullet prints its build time from C when imported; no worker may put it in the
    progress output (the simulator imports it with standard error closed)."""
    import subprocess
    import sys
    from pathlib import Path

    recipe = Path(__file__).resolve().parents[3] / "recipes" / "hexapod-single-layer-quick.yaml"
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(recipe), "--set", "budget.generations=0",
                        "--set", "init_size=4", "--set", "executor={type: process, workers: 2}",
                        "--set", "outputs.progress_every=0", "--out", str(tmp_path / "run")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "generation 0/0" in r.stderr  # the progress lines are there
    assert "pybullet build time" not in r.stderr + r.stdout
