"""The executor contract and bookkeeping of qdframe/executors/base.py, in this process.

With the ``scripted`` task of tests/support/qdtest_tasks.py (fitness -x^2, descriptors
(x, (seed mod 1000) / 1000), extras seed, pid, twice = 2x, positive, inherited, pair) and a
minimal executor written here on the base class (its jobs run in this process and are recorded),
so the base class's own default chunk is measured without a pool. The expected values are written
here, from the module docstring and Counters' comments.
"""

from __future__ import annotations

import numpy as np
import pytest

from qdframe.executors import SerialExecutor, Status
from qdframe.executors.base import Batch, Counters, Executor, Failure, _filled, run_job
from qdframe.task import Evaluation, TaskSpec


def scripted(tmp_path, **params) -> TaskSpec:
    return TaskSpec("scripted", {"log_dir": str(tmp_path), **params}, ("qdtest_tasks",))


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


class Recording(Executor):
    """The base class with ``workers`` slots that runs its jobs here, one after the other, and
    records each job's indices."""

    def __init__(self, workers: int, **options):
        super().__init__(**{"chunk_size": None, "timeout": None, "retries": 0, **options})
        self.workers = workers
        self.jobs: list[list[int]] = []

    def _start(self, spec):
        self.task = spec.build()

    def _run(self, batch):
        while batch.pending:
            job = batch.pending.popleft()
            self.jobs.append(job.tolist())
            batch.settle(job, run_job(self.task, batch.genomes[job], batch.seeds[job]))

    def _close(self):
        pass


@pytest.mark.parametrize("workers, n, sizes", [
    (2, 17, [3, 3, 3, 3, 3, 2]),  # ceil(17 / 8) = 3
    (2, 3, [1, 1, 1]),  # ceil(3 / 8) = 1
    (1, 9, [3, 3, 3]),  # ceil(9 / 4) = 3
    (3, 25, [3] * 8 + [1]),  # ceil(25 / 12) = 3
    (2, 0, []),
])
def test_the_default_chunk_is_about_four_jobs_per_worker(tmp_path, workers, n, sizes):
    ex = Recording(workers)
    ex.start(scripted(tmp_path))
    g = np.zeros((n, 4))
    g[:, 0] = (np.arange(n) % 16 - 8) / 16
    ev, status = ex.evaluate(g, np.arange(n, dtype=np.uint64))
    assert [len(j) for j in ex.jobs] == sizes
    assert [i for j in ex.jobs for i in j] == list(range(n))  # consecutive chunks, in order
    assert same_bits(ev.fitness, -g[:, 0] ** 2) and same_bits(status, np.zeros(n, np.int8))


def test_integer_genomes_reach_the_task_as_floats(tmp_path):
    """Genomes are converted to float before the task sees them: the task's 2x extra is float."""
    with SerialExecutor() as ex:
        ex.start(scripted(tmp_path))
        ev, status = ex.evaluate(np.array([[0, 0, 0, 0], [1, 0, 0, 0], [-1, 0, 0, 0]]), np.array([1, 2, 3]))
    assert same_bits(ev.extras["twice"], np.array([0.0, 2.0, -2.0]))
    assert same_bits(ev.fitness, np.array([-0.0, -1.0, -1.0]))


def test_last_failures_is_an_empty_mapping_before_any_batch(tmp_path):
    ex = SerialExecutor()
    assert ex.last_failures == {} and isinstance(ex.last_failures, dict)
    assert ex.counters == Counters()


def batch_of(n: int, counters: Counters, retries: int = 0, extras=None) -> Batch:
    g = np.zeros((n, 4))
    return Batch(g, np.arange(n, dtype=np.uint64), 1, retries, None, 2, {} if extras is None else extras, counters)


def test_each_failure_kind_adds_one_to_its_own_counter():
    """Counters are cumulative: settling adds to what was there."""
    start = dict(errors=10, timeouts=20, worker_deaths=30, invalid=40, ok=50, failed=60, evaluated=70)
    c = Counters(**start)
    b = batch_of(4, c)
    b.pending.clear()
    b.settle(np.array([0]), Failure("death", "worker 1 died (exit code 3)"))
    b.settle(np.array([1]), Failure("timeout", "worker 2 killed after 1 s"))
    b.settle(np.array([2]), Failure("error", "boom"))
    b.settle(np.array([3]), Evaluation(np.array([-1.0]), np.zeros((1, 2)), np.array([False])))
    ev, status = b.result()
    assert (c.worker_deaths, c.timeouts, c.errors) == (31, 21, 11)
    assert (c.invalid, c.ok, c.failed, c.evaluated) == (41, 50, 63, 74)
    assert same_bits(status, np.array([Status.FAILED] * 3 + [Status.INVALID], np.int8))
    assert b.failures == {0: "worker 1 died (exit code 3)", 1: "worker 2 killed after 1 s", 2: "boom"}


def test_a_death_of_a_job_of_several_charges_no_one_and_queues_each_alone():
    c = Counters()
    b = batch_of(3, c, retries=0)
    b.pending.clear()
    b.settle(np.array([0, 1, 2]), Failure("death", "gone"))
    assert [j.tolist() for j in b.pending] == [[0], [1], [2]]
    assert b.attempts.tolist() == [0, 0, 0] and c.retried == 3 and c.worker_deaths == 1


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.complex64, np.complex128])
def test_placeholders_of_float_and_complex_extras_are_nan_of_their_own_dtype(dtype):
    out = _filled((2, 3), np.dtype(dtype))
    assert out.dtype == dtype and out.shape == (2, 3)
    expected = np.full((2, 3), complex(np.nan, 0) if np.dtype(dtype).kind == "c" else np.nan, dtype)
    assert same_bits(out, expected)  # nan + 0j for complex, not nan + nan j


@pytest.mark.parametrize("dtype", [bool, np.int8, np.int64, np.uint64])
def test_placeholders_of_other_extras_are_zero_of_their_own_dtype(dtype):
    assert same_bits(_filled((3,), np.dtype(dtype)), np.zeros(3, dtype))


def test_a_failed_individual_keeps_the_dtype_of_a_float32_extra():
    """Extras of dtype float32 (found in the first result) get float32 NaN placeholders."""
    c = Counters()
    b = batch_of(2, c)
    b.pending.clear()
    ok = Evaluation(np.array([-1.0]), np.zeros((1, 2)), extras={"speed": np.array([1.5], np.float32),
                                                               "phase": np.array([0.5 + 1j], np.complex64)})
    b.settle(np.array([0]), ok)
    b.settle(np.array([1]), Failure("error", "boom"))
    ev, status = b.result()
    assert same_bits(ev.extras["speed"], np.array([1.5, np.nan], np.float32))
    assert same_bits(ev.extras["phase"], np.array([0.5 + 1j, complex(np.nan, 0)], np.complex64))
