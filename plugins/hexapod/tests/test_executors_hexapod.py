"""Walking controllers give bit-identical results on every executor (serial, process pool, Dask)."""

import numpy as np
import pytest

from qdframe.executors import DaskExecutor, ProcessExecutor, SerialExecutor
from qdframe.task import TaskSpec

pytest.importorskip("distributed")


def test_hexapod_walk_identical_on_every_executor():
    spec = TaskSpec("hexapod_walk", {"timestep": 1 / 120})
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
