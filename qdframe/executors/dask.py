"""Evaluation on a dask.distributed cluster: a LocalCluster of processes, or a running scheduler.

Each worker process keeps its task in a module-level cache keyed by a per-``start`` token: built
and set up once, reused for every later job, closed at ``close``. Workers present at ``start`` set
up there; a worker that joins later or replaces a dead one sets up when it receives its first job
and hands that job back unrun, so setup time never counts against a job's deadline. The executor
gives each idle worker thread one job pinned to it, so a deadline starts about when its job starts
running and no job waits behind (and dies with) another; a job past its deadline has its worker
process killed, and its nanny starts a new one. Jobs never wait for ever on a cluster without
workers: the executor's own LocalCluster gets a fresh set after ``no_worker_grace`` s (30), and a
cluster of the user's is given up with a RuntimeError after NO_WORKER_LIMIT s (300). A job that
dask keeps waiting for a worker that has left is handed out again (``_stranded``).
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
import traceback
import uuid
import warnings

import numpy as np

from ..task import Evaluation, Task, TaskSpec
from .base import Batch, Executor, Failure, run_job

NO_WORKER_LIMIT = 300.0  # s with jobs waiting and no worker before a user's cluster is given up
STRANDED_CHECK = 1.0  # s between looks for running jobs whose worker has left (see _stranded)

# Scheduler setting the fault tolerance relies on: no dask-side re-runs of a job whose worker
# died (the executor retries individually instead; dask's default re-runs it 3 more times).
# Applied to the LocalCluster the executor starts; give a cluster you start yourself the same.
SCHEDULER_CONFIG = {
    "distributed.scheduler.allowed-failures": 0,
}

_TASKS: dict[str, tuple[Task, threading.Lock]] = {}  # in each worker process: token -> task
_TASKS_LOCK = threading.Lock()


def _setup(token: str, spec: TaskSpec) -> str:
    """On a worker: build and set up the task for token unless done; return the worker's address."""
    from distributed import get_worker

    with _TASKS_LOCK:
        if token not in _TASKS:
            task = spec.build()
            task.setup()
            _TASKS[token] = (task, threading.Lock())
    return get_worker().address


def _evaluate(
    token: str, spec: TaskSpec, genomes: np.ndarray, seeds: np.ndarray
) -> tuple[str, Evaluation | Failure | None]:
    """On a worker: (its address, the job's outcome).

    A worker without the task sets it up instead and answers None: the job was not run. A failed
    setup answers Failure('setup', traceback).
    """
    entry = _TASKS.get(token)
    if entry is None:
        try:
            return _setup(token, spec), None
        except Exception:
            return "", Failure("setup", traceback.format_exc())
    task, lock = entry
    from distributed import get_worker

    with lock:  # one task object per process: never evaluated by two threads at once
        return get_worker().address, run_job(task, genomes, seeds)


def _teardown(token: str) -> None:
    with _TASKS_LOCK:
        entry = _TASKS.pop(token, None)
    if entry is not None:
        entry[0].close()


def _kill_worker_process(dask_worker=None) -> None:
    """On a nanny: SIGKILL its worker process (hung, maybe holding the GIL); the nanny restarts it."""
    os.kill(dask_worker.pid, signal.SIGKILL)


def _allowed_failures(dask_scheduler=None) -> int:
    return dask_scheduler.allowed_failures


def _has_worker(address: str, dask_scheduler=None) -> bool:
    return address in dask_scheduler.workers


def _stranded(keys: list, dask_scheduler=None) -> list:
    """On the scheduler: the keys waiting for a worker ('no-worker'). A job pinned, loosely, to a
    worker that left while no worker was there stays so even after new workers join (the
    scheduler offers them only tasks they are listed for), so the executor hands it out again."""
    return [key for key in keys if (ts := dask_scheduler.tasks.get(key)) is not None and ts.state == "no-worker"]


def _processing_on(keys: list, dask_scheduler=None) -> dict:
    """On the scheduler: key -> address of the worker running it, for keys that are running."""
    out = {}
    for key in keys:
        ts = dask_scheduler.tasks.get(key)
        if ts is not None and ts.processing_on is not None:
            out[key] = ts.processing_on.address
    return out


class DaskExecutor(Executor):
    """Evaluates on dask.distributed workers, each with its own task set up once.

    address: scheduler to connect to ("tcp://host:8786"); None starts a LocalCluster of worker
      processes (one thread each) that ``close()`` shuts down. A cluster of your own needs
      SCHEDULER_CONFIG, nannies (to restart hung workers) and the plugin modules importable.
    workers: worker processes of the LocalCluster (ignored with an address).
    chunk_size: individuals per job (default: the batch split into about 4 jobs per worker thread).
    timeout: seconds per individual (a job of k gets k * timeout, counted from when it is handed
      to an idle worker thread, and again if the scheduler then reports it not running on a set-up
      worker); the worker process of a job past it is killed (its nanny starts a new one).
      None: no limit.
    retries: extra attempts per individual after a failure.
    """

    def __init__(
        self,
        *,
        address: str | None = None,
        workers: int = 2,
        chunk_size: int | None = None,
        timeout: float | None = None,
        retries: int = 2,
    ) -> None:
        super().__init__(chunk_size=chunk_size, timeout=timeout, retries=retries)
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.address = address
        self.workers = workers
        self._requested = workers  # the LocalCluster's size, restored when its workers are gone
        self.no_worker_grace = 30.0  # s with jobs waiting and no worker before that
        self._cluster = None
        self._client = None
        self._token: str | None = None

    def _start(self, spec: TaskSpec) -> None:
        import dask
        from distributed import Client, LocalCluster

        if self.address is None:
            with dask.config.set(SCHEDULER_CONFIG):
                self._cluster = LocalCluster(
                    # the scheduler's HTTP server on a free port: never a "port 8787 is in use"
                    # warning in the progress output when another cluster runs
                    n_workers=self.workers, threads_per_worker=1, processes=True, dashboard_address=":0"
                )
            self._client = Client(self._cluster)
        else:
            self._client = Client(self.address)
            allowed = self._client.run_on_scheduler(_allowed_failures)
            if allowed:
                warnings.warn(
                    f"the scheduler at {self.address} re-runs a job whose worker died {allowed} more "
                    "times (distributed.scheduler.allowed-failures) before the executor retries it alone;"
                    " set it to 0 (SCHEDULER_CONFIG)"
                )
        self._spec, self._token = spec, uuid.uuid4().hex
        nthreads = self._client.nthreads()
        self.workers = sum(nthreads.values()) or 1
        self._workers, self._workers_at = nthreads, time.monotonic()  # address -> threads, when seen
        setups = [
            self._client.submit(_setup, self._token, spec, workers=[a], allow_other_workers=False, pure=False)
            for a in nthreads
        ]
        self._ready = set(self._client.gather(setups))  # workers with the task set up

    def _run(self, batch: Batch) -> None:
        from distributed import wait
        from distributed.scheduler import KilledWorker

        inflight: dict = {}  # future -> (job, worker address, deadline in monotonic s or None)
        idle_since = None  # when jobs last waited with none running (no worker to take them)
        while batch.pending or inflight:
            self._submit(batch, inflight)
            if not inflight:
                idle_since = self._no_workers(idle_since)
                time.sleep(0.2)  # look again soon for workers that joined or came back
                continue
            idle_since = None
            deadlines = [d for _, _, d in inflight.values() if d is not None]
            timeout = max(0.0, min(deadlines) - time.monotonic()) if deadlines else None
            # look again soon for workers that joined or came back (pending jobs), or left (their jobs)
            poll = 0.2 if batch.pending else STRANDED_CHECK
            timeout = min(timeout, poll) if timeout is not None else poll
            try:
                done = wait(list(inflight), timeout=timeout, return_when="FIRST_COMPLETED").done
            except TimeoutError:
                done = set()
            for future in done:
                job, _, _ = inflight.pop(future)
                if future.status == "finished":
                    address, outcome = future.result()
                    self._ready.add(address)
                else:
                    exc = future.exception() if future.status == "error" else None
                    kind = "death" if isinstance(exc, KilledWorker) else "error"
                    self._workers_at = -math.inf  # look up the workers again before the next job
                    outcome = Failure(kind, f"dask job {future.status}: {exc!r}")
                future.release()  # else dask would recompute it if its worker died later
                if outcome is None:  # a new worker set up instead of running it
                    batch.pending.appendleft(job)
                elif isinstance(outcome, Failure) and outcome.kind == "setup":
                    raise RuntimeError(f"task setup failed on a dask worker:\n{outcome.message}")
                else:
                    batch.settle(job, outcome)
            self._expire(batch, inflight)
            if not done:
                self._requeue_stranded(batch, inflight)

    def _no_workers(self, since: float | None) -> float:
        """Jobs are waiting and no worker takes them (since: monotonic s, None the first time).
        The executor's own LocalCluster gets a fresh set of workers after ``no_worker_grace`` s
        (its nannies restart a dead worker within seconds, but were seen not to under heavy
        load); a cluster of the user's raises after NO_WORKER_LIMIT s rather than wait for ever."""
        now = time.monotonic()
        if since is None:
            return now
        self._workers_at = -math.inf  # look up the workers again
        if self._cluster is not None and now - since > self.no_worker_grace:
            warnings.warn(f"the local dask cluster had no worker for {now - since:.0f} s; starting "
                          f"{self._requested} new ones")
            self._cluster.scale(0)
            self._cluster.scale(self._requested)
            return now
        if self._cluster is None and now - since > NO_WORKER_LIMIT:
            raise RuntimeError(f"no dask worker at {self.address} took a job for {NO_WORKER_LIMIT:.0f} s: "
                               "the cluster has no workers left")
        return since

    def _submit(self, batch: Batch, inflight: dict) -> None:
        """Give each idle worker thread one pending job, pinned to that worker, so no job waits
        behind another one (and dies with it) and a deadline starts about when its job starts.
        A job whose worker vanished before starting it may run elsewhere."""
        busy: dict[str, int] = {}
        for _, address, _ in inflight.values():
            busy[address] = busy.get(address, 0) + 1
        for address, nthreads in self._current_workers().items():
            for _ in range(nthreads - busy.get(address, 0)):
                if not batch.pending:
                    return
                job = batch.pending.popleft()
                future = self._client.submit(
                    _evaluate, self._token, self._spec, batch.genomes[job], batch.seeds[job],
                    workers=[address], allow_other_workers=True, pure=False,
                )
                limit = batch.deadline(job)
                inflight[future] = (job, address, None if limit is None else time.monotonic() + limit)

    def _current_workers(self) -> dict:
        """address -> threads, asked of the scheduler at most every 0.5 s (a round trip)."""
        if time.monotonic() - self._workers_at > 0.5:
            self._workers, self._workers_at = self._client.nthreads(), time.monotonic()
        return self._workers

    def _requeue_stranded(self, batch: Batch, inflight: dict) -> None:
        """Hand out again the jobs whose worker has left and that dask keeps waiting for it."""
        workers = self._current_workers()
        orphans = {f.key: f for f, (_, address, _) in inflight.items() if address not in workers}
        if not orphans:
            return
        for key in self._client.run_on_scheduler(_stranded, list(orphans)):
            future = orphans[key]
            job, _, _ = inflight.pop(future)
            future.cancel()
            batch.pending.appendleft(job)

    def _expire(self, batch: Batch, inflight: dict) -> None:
        """Kill the workers of jobs running past their deadline; restart the clock of the others."""
        now = time.monotonic()
        late = {f.key: f for f, (_, _, d) in inflight.items() if d is not None and now >= d}
        if not late:
            return
        running = self._client.run_on_scheduler(_processing_on, list(late))
        for key, future in late.items():
            job, address, _ = inflight[future]
            if running.get(key) not in self._ready:  # queued, or a new worker setting up
                inflight[future] = (job, address, now + batch.deadline(job))
                continue
            del inflight[future]
            self._kill(running[key])
            future.cancel()
            message = f"worker {running[key]} killed after {batch.deadline(job):g} s"
            batch.settle(job, Failure("timeout", message))

    def _kill(self, address: str) -> None:
        """Kill a worker process through its nanny and wait until the scheduler has dropped it
        (else the scheduler could hand the next job to the dying worker)."""
        self._ready.discard(address)
        self._workers_at = -math.inf
        try:
            killed = self._client.run(_kill_worker_process, workers=[address], nanny=True)
        except KeyError:  # the scheduler had dropped it already
            return
        if not killed:
            warnings.warn(f"dask worker {address} hung past its deadline but has no nanny to kill it")
            return
        end = time.monotonic() + 10.0
        while time.monotonic() < end and self._client.run_on_scheduler(_has_worker, address):
            time.sleep(0.02)

    def _close(self) -> None:
        if self._client is not None:
            if self._token is not None:
                self._client.run(_teardown, self._token, on_error="ignore")
                self._token = None
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None
