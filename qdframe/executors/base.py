"""The executor contract and the fault-tolerance bookkeeping every executor shares.

An executor builds a task once per worker (``start``), evaluates batches with it (``evaluate``)
and releases the workers (``close``). Work is sent as *jobs*: arrays of indices into the batch.
A batch starts as consecutive chunks; a failed job (the task raised, returned NaN or an infinity for a
valid individual, hung past its deadline, or its worker died) is retried one individual per job, so one
bad individual never takes others with it and nothing is silently dropped:

- a failed job of several individuals is split into single-individual jobs (the culprit is
  unknown, so no individual is charged an attempt);
- a failed single-individual job, or a non-finite result (the culprit is known), charges that
  individual one attempt; after ``1 + retries`` attempts it is recorded FAILED (fitness and
  descriptors NaN, valid False) and the batch goes on.

Results are bit-identical across executors, worker counts and chunk sizes provided the task keeps
its contract: an individual's result depends only on its genome and seed, not on the batch.
"""

from __future__ import annotations

import math
import traceback
from collections import deque
from dataclasses import asdict, dataclass

import numpy as np

from qdframe.task import Evaluation, Status, Task, TaskSpec


@dataclass
class Counters:
    """Cumulative counts since the executor was made; individuals unless said otherwise."""

    evaluated: int = 0  # individuals that received a final status
    ok: int = 0
    invalid: int = 0
    failed: int = 0
    retried: int = 0  # individual re-evaluations after a failed job
    errors: int = 0  # jobs in which the task raised (or returned a malformed Evaluation)
    non_finite: int = 0  # valid individuals returned with NaN or infinite fitness or descriptors
    timeouts: int = 0  # jobs killed for running past their deadline
    worker_deaths: int = 0  # jobs lost because their worker process died

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


@dataclass(frozen=True)
class Failure:
    """Why a job produced no usable result: kind is 'error', 'nan', 'timeout' or 'death'."""

    kind: str
    message: str


def run_job(task: Task, genomes: np.ndarray, seeds: np.ndarray) -> Evaluation | Failure:
    """Evaluate one job in a worker; an exception becomes a Failure carrying its traceback."""
    try:
        return task.evaluate(genomes, seeds)
    except Exception:
        return Failure("error", traceback.format_exc())


class Batch:
    """One ``evaluate`` call in flight: pending jobs, results so far and per-individual attempts.

    Executors loop ``while batch.pending or <jobs in flight>``: pop a job (index array), run it on
    ``batch.genomes[job], batch.seeds[job]``, and hand the outcome to ``settle``, which may queue
    retries on ``pending``.
    """

    def __init__(
        self,
        genomes: np.ndarray,
        seeds: np.ndarray,
        chunk_size: int,
        retries: int,
        timeout: float | None,
        descriptor_dim: int,
        extras_template: dict[str, tuple[np.dtype, tuple[int, ...]]],
        counters: Counters,
    ) -> None:
        n = len(genomes)
        self.genomes, self.seeds = genomes, seeds
        self.pending: deque[np.ndarray] = deque(
            np.arange(i, min(i + chunk_size, n)) for i in range(0, n, chunk_size)
        )
        self.retries, self.timeout, self.counters = retries, timeout, counters
        self.fitness = np.full(n, np.nan)
        self.descriptors = np.full((n, descriptor_dim), np.nan)
        self.valid = np.zeros(n, dtype=bool)
        self.status = np.full(n, Status.FAILED, dtype=np.int8)
        self.attempts = np.zeros(n, dtype=int)
        self.failures: dict[int, str] = {}  # batch index -> message of the last failed attempt
        self.template = extras_template
        self.extras = {k: _filled((n, *shape), dtype) for k, (dtype, shape) in extras_template.items()}

    def deadline(self, job: np.ndarray) -> float | None:
        """Seconds a job may run: ``timeout`` per individual, or None for no limit."""
        return None if self.timeout is None else self.timeout * len(job)

    def settle(self, job: np.ndarray, outcome: Evaluation | Failure) -> None:
        """Record a job's outcome; queue single-individual retries for what failed."""
        if isinstance(outcome, Evaluation):
            problem = self._malformed(outcome, len(job))
            if problem:
                outcome = Failure("error", problem)
        c = self.counters
        if isinstance(outcome, Failure):
            c.errors += outcome.kind == "error"
            c.timeouts += outcome.kind == "timeout"
            c.worker_deaths += outcome.kind == "death"
            self._failed(job, outcome.message, charge=len(job) == 1)
            return
        nan = outcome.valid & ~(
            np.isfinite(outcome.fitness) & np.isfinite(outcome.descriptors).all(axis=1)
        )
        good = job[~nan]
        if not self.template and outcome.extras:
            self.template.update({k: (v.dtype, v.shape[1:]) for k, v in outcome.extras.items()})
            self.extras = {k: _filled((len(self.fitness), *s), d) for k, (d, s) in self.template.items()}
        self.fitness[good] = outcome.fitness[~nan]
        self.descriptors[good] = outcome.descriptors[~nan]
        self.valid[good] = outcome.valid[~nan]
        for k, v in outcome.extras.items():
            self.extras[k][good] = v[~nan]
        self.status[good] = np.where(outcome.valid[~nan], Status.OK, Status.INVALID)
        for i in good:
            self.failures.pop(int(i), None)
        if nan.any():
            c.non_finite += int(nan.sum())
            self._failed(job[nan], "valid individual with NaN or infinite fitness or descriptors",
                         charge=True)

    def _failed(self, indices: np.ndarray, message: str, charge: bool) -> None:
        """Charge an attempt if the culprits are known; queue each one alone if it has retries left."""
        if charge:
            self.attempts[indices] += 1
        for i in indices:
            self.failures[int(i)] = message
            if self.attempts[i] <= self.retries:
                self.counters.retried += 1
                self.pending.append(np.array([i]))

    def _malformed(self, ev: Evaluation, n: int) -> str | None:
        if len(ev) != n:
            return f"task returned {len(ev)} results for {n} genomes"
        if ev.descriptors.shape[1] != self.descriptors.shape[1]:
            expected = self.descriptors.shape[1]
            return f"task returned {ev.descriptors.shape[1]} descriptors, expected {expected}"
        if self.template and set(ev.extras) != set(self.template):
            return f"task returned extras {sorted(ev.extras)}, expected {sorted(self.template)}"
        return None

    def result(self) -> tuple[Evaluation, np.ndarray]:
        """The batch's Evaluation and status (n,) int8; updates the final-status counters."""
        c = self.counters
        c.evaluated += len(self.status)
        c.ok += int((self.status == Status.OK).sum())
        c.invalid += int((self.status == Status.INVALID).sum())
        c.failed += int((self.status == Status.FAILED).sum())
        ev = Evaluation(self.fitness, self.descriptors, self.valid, self.extras)
        return ev, self.status


def _filled(shape: tuple[int, ...], dtype: np.dtype) -> np.ndarray:
    """Placeholder extras for failed individuals: NaN for float kinds, zero otherwise."""
    dtype = np.dtype(dtype)
    return np.full(shape, np.nan, dtype) if dtype.kind in "fc" else np.zeros(shape, dtype)


class Executor:
    """Evaluates batches of genomes with a task built once per worker.

    Subclasses implement ``_start(spec)``, ``_run(batch)`` and ``_close()``. ``counters`` holds
    cumulative Counters; ``last_failures`` maps the batch index of each FAILED individual of the
    last batch to the message of its last failed attempt.
    """

    workers: int = 1  # parallel evaluation slots

    def __init__(self, *, chunk_size: int | None, timeout: float | None, retries: int) -> None:
        if chunk_size is not None and chunk_size < 1:
            raise ValueError(f"chunk_size must be >= 1, got {chunk_size}")
        if timeout is not None and timeout <= 0:
            raise ValueError(f"timeout must be > 0 seconds, got {timeout}")
        if retries < 0:
            raise ValueError(f"retries must be >= 0, got {retries}")
        self.chunk_size, self.timeout, self.retries = chunk_size, timeout, retries
        self.counters = Counters()
        self.last_failures: dict[int, str] = {}
        self._info: Task | None = None
        self._extras_template: dict[str, tuple[np.dtype, tuple[int, ...]]] = {}

    def start(self, spec: TaskSpec) -> None:
        """Build the task (``spec.build()`` then ``setup()``) once in every worker."""
        if self._info is not None:
            raise RuntimeError(f"{type(self).__name__} already started")
        info = spec.build()  # cheap by contract; gives the dimensions, fails early on a bad name
        try:
            self._start(spec)
        except BaseException:
            self._close()
            raise
        self._info = info

    def evaluate(self, genomes: np.ndarray, seeds: np.ndarray) -> tuple[Evaluation, np.ndarray]:
        """Evaluate genomes (n, genome_dim) with seeds (n,) uint64.

        Returns the Evaluation (FAILED individuals: fitness and descriptors NaN, valid False,
        float extras NaN) and status (n,) int8 of Status codes, in the order of the genomes.
        """
        if self._info is None:
            raise RuntimeError(f"{type(self).__name__}.evaluate() before start()")
        genomes = np.asarray(genomes, dtype=float)
        seeds = np.asarray(seeds).reshape(-1)
        negative = seeds.dtype.kind == "i" and (seeds < 0).any()
        if seeds.size and (seeds.dtype.kind not in "ui" or negative):
            raise ValueError(f"seeds must be non-negative integers, got dtype {seeds.dtype}")
        seeds = seeds.astype(np.uint64)
        if genomes.ndim != 2 or genomes.shape[1] != self._info.genome_dim:
            raise ValueError(f"genomes have shape {genomes.shape}, expected (n, {self._info.genome_dim})")
        if len(seeds) != len(genomes):
            raise ValueError(f"{len(seeds)} seeds for {len(genomes)} genomes")
        chunk = self.chunk_size or self._default_chunk(len(genomes))
        batch = Batch(
            genomes, seeds, chunk, self.retries, self.timeout, self._info.descriptor_dim,
            self._extras_template, self.counters,
        )
        if len(genomes):
            self._run(batch)
        self.last_failures = batch.failures
        return batch.result()

    def close(self) -> None:
        """Release the workers and their tasks. Safe to call twice."""
        if self._info is not None:
            self._info = None
            self._close()

    def __enter__(self) -> "Executor":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _default_chunk(self, n: int) -> int:
        """Chunk size when none is given: about four jobs per worker, for load balance."""
        return max(1, math.ceil(n / (4 * self.workers)))

    def _start(self, spec: TaskSpec) -> None:
        raise NotImplementedError

    def _run(self, batch: Batch) -> None:
        raise NotImplementedError

    def _close(self) -> None:
        raise NotImplementedError
