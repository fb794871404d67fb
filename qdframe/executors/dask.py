"""Evaluation on a dask.distributed cluster: a LocalCluster of processes, or a running scheduler.

Each worker process keeps its task in a module-level cache keyed by a per-``start`` token: built
and set up once, reused for every later job, closed at ``close``. Workers present at ``start`` set
up there; a worker that joins later or replaces a dead one sets up when it receives its first job
and hands that job back unrun, so setup time never counts against a job's deadline. The executor
gives each idle worker thread one job pinned to it, so a deadline starts about when its job starts
running and no job waits behind (and dies with) another; a job past its deadline has its worker
process killed, and its nanny starts a new one (the executor's own LocalCluster starts again a
nanny that the cluster closed because that took too long). Jobs never wait for ever on a cluster without
workers: the executor's own LocalCluster gets a fresh set after ``no_worker_grace`` s (30), at most
``no_worker_restarts`` times in a row (3) before a RuntimeError, and a cluster of the user's is
given up with a RuntimeError after NO_WORKER_LIMIT s (300). A job that dask keeps waiting for a
worker that has left is handed out again (``_stranded``).

Every other wait is bounded too, by the limits below, and past its limit raises a RuntimeError
saying what it waited for: starting the LocalCluster's workers, connecting, each request to the
scheduler, a worker's task setup (``setup_limit``, at ``start`` and on a replacement worker),
and each step of ``close``. Only a running evaluation waits as long as it takes when no
``timeout`` is set.

Length: its fault tolerance (deadlines, retries, dead and replaced workers, setup on join) is one state machine over one client and its workers.
"""

from __future__ import annotations

import asyncio
import math
import os
import signal
import sys
import threading
import time
import traceback
import uuid
import warnings

import numpy as np

from qdframe.task import Evaluation, Task, TaskSpec
from qdframe.executors.base import Batch, Executor, Failure, run_job

# Bounds on what the executor waits for besides a running evaluation (issue 31, section 8).
# Each is far above what the wait takes even on a loaded machine, so that only a wait that
# would never end reaches it.
START_LIMIT = 120.0  # s for the LocalCluster's workers to start (and a fresh set's first one):
#                     2-5 s each, ~15 s on 2 loaded cores
CONNECT_LIMIT = 60.0  # s to reach the scheduler: twice dask's default (comm.timeouts.connect, 30 s)
CALL_LIMIT = 60.0  # s for one request to the scheduler (or through it to workers): ms normally
SETUP_LIMIT = 600.0  # s for a worker's task setup(): a simulator builds in seconds; 10 min is
#                      beyond any real setup, even loaded (DaskExecutor.setup_limit; raise it there)
NO_WORKER_LIMIT = 300.0  # s with jobs waiting and no worker before a user's cluster is given up
NO_WORKER_RESTARTS = 3  # fresh sets of workers for the LocalCluster in a row whose processes all
#                         die before taking a job: if three sets did so, a fourth would too
KILL_LIMIT = 10.0  # s for the scheduler to drop a killed worker (ms normally); past it the executor
#                    goes on: a job handed to the dead worker meanwhile comes back as a death
CLOSE_LIMIT = 60.0  # s for each step of close (task close() on the workers, client, cluster);
#                     a nanny kills a worker that does not stop within 5 s
STRANDED_CHECK = 1.0  # s between looks for running jobs whose worker has left (see _stranded)
_TIMEOUTS = (TimeoutError, asyncio.TimeoutError)  # the same class from Python 3.11 on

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


def _teardown_now(token: str) -> None:
    # a setup still running holds the lock (its task then stays until the process exits)
    locked = _TASKS_LOCK.acquire(timeout=1.0)
    try:
        entry = _TASKS.pop(token, None)
    finally:
        if locked:
            _TASKS_LOCK.release()
    if entry is not None:
        entry[0].close()


async def _teardown(token: str) -> None:
    """On a worker: close the task for token, in a thread: a slow close() must not stall the
    worker's event loop (its heartbeats, its nanny's kill)."""
    await asyncio.to_thread(_teardown_now, token)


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

    A cluster of your own needs SCHEDULER_CONFIG, nannies (to restart hung workers) and the
    plugin modules importable.

    Parameters:
        address: the scheduler to connect to (``tcp://host:8786``); null starts a LocalCluster of
            worker processes (one thread each) that ``close()`` shuts down
        workers: worker processes of the LocalCluster, ignored with an address (processes, >= 1)
        chunk_size: individuals per job (individuals, >= 1; null: the batch split into about 4
            jobs per worker thread)
        timeout: the time an individual may take, a job of k individuals k times it, counted from
            when it is handed to an idle worker thread (and again if the scheduler then reports it
            not running on a set-up worker); the worker process of a job past it is killed, its
            nanny starts a new one (seconds, > 0; null: no limit)
        retries: extra attempts per individual after a failure, then it is recorded as failed
            (attempts, >= 0)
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
        self.no_worker_restarts = NO_WORKER_RESTARTS  # fresh sets of workers before giving up
        self.setup_limit = SETUP_LIMIT  # s a worker's task setup may take
        self._cluster = None
        self._client = None
        self._token: str | None = None

    def _start(self, spec: TaskSpec) -> None:
        import dask
        from distributed import LocalCluster

        if self.address is None:
            with dask.config.set(SCHEDULER_CONFIG):
                self._cluster = LocalCluster(
                    # no workers yet: the constructor would wait for them without a bound
                    n_workers=0, threads_per_worker=1, processes=True,
                    memory_limit=1 / self.workers,  # what "auto" gives this many workers
                    # the scheduler's HTTP server on a free port: never a "port 8787 is in use"
                    # warning in the progress output when another cluster runs
                    dashboard_address=":0",
                )
            self._client = self._connect(self._cluster)
            self._cluster.scale(self.workers)
            try:
                self._client.wait_for_workers(self.workers, timeout=START_LIMIT)
            except _TIMEOUTS:
                started = len(self._call("its workers", self._client.nthreads))
                raise RuntimeError(
                    f"the local dask cluster started {started} of its {self.workers} workers in "
                    f"{START_LIMIT:g} s; see the dask log above for why, or ask for fewer workers"
                ) from None
        else:
            self._client = self._connect(self.address)
            allowed = self._call("its settings", self._client.run_on_scheduler, _allowed_failures)
            if allowed:
                warnings.warn(
                    f"the scheduler at {self.address} re-runs a job whose worker died {allowed} more "
                    "times (distributed.scheduler.allowed-failures) before the executor retries it alone;"
                    " set it to 0 (SCHEDULER_CONFIG)"
                )
        self._spec, self._token = spec, uuid.uuid4().hex
        nthreads = self._call("its workers", self._client.nthreads)
        self.workers = sum(nthreads.values()) or 1
        self._workers, self._workers_at = nthreads, time.monotonic()  # address -> threads, when seen
        self._setting_up: dict = {}  # key -> (address, monotonic s) of jobs seen setting a worker up
        self._ready = set()  # workers with the task set up
        self._setup_workers(nthreads)

    def _connect(self, address):
        from distributed import Client

        where = getattr(address, "scheduler_address", address)
        try:
            return Client(address, timeout=CONNECT_LIMIT)
        except (OSError, *_TIMEOUTS) as exc:  # dask: OSError("Timed out trying to connect ...")
            raise RuntimeError(
                f"could not connect to the dask scheduler at {where} in {CONNECT_LIMIT:g} s ({exc}); "
                "is it running and reachable?"
            ) from None

    def _call(self, what: str, method, *args, **kwargs):
        """A request to the scheduler (or through it to workers) given CALL_LIMIT s."""
        try:
            return method(*args, callback_timeout=CALL_LIMIT, **kwargs)
        except _TIMEOUTS:
            where = f" at {self.address}" if self.address else " of the local cluster"
            raise RuntimeError(
                f"the dask scheduler{where} did not answer a request for {what} in {CALL_LIMIT:g} s; "
                "it is overloaded or gone"
            ) from None

    def _setup_workers(self, nthreads: dict) -> None:
        """Set the task up on the workers there are, within ``setup_limit`` s. A worker that
        leaves before setting up is passed over (its replacement sets up at its first job)."""
        from distributed import wait
        from distributed.scheduler import KilledWorker

        setups = {
            self._client.submit(_setup, self._token, self._spec, workers=[a], allow_other_workers=False,
                                pure=False): a
            for a in nthreads
        }
        pending, end = set(setups), time.monotonic() + self.setup_limit
        while pending:
            left = end - time.monotonic()
            if left <= 0:
                self._client.cancel(list(pending))
                raise RuntimeError(
                    f"{len(pending)} of {len(setups)} dask workers did not finish the task's setup in "
                    f"{self.setup_limit:g} s (DaskExecutor.setup_limit): its setup() hangs, or raise "
                    "setup_limit if it is this slow"
                )
            try:
                poll = min(left, STRANDED_CHECK)
                done = wait(list(pending), timeout=poll, return_when="FIRST_COMPLETED").done
            except _TIMEOUTS:
                done = set()
            for future in done:
                pending.discard(future)
                if future.status == "finished":
                    self._ready.add(future.result())
                    continue
                exc = future.exception() if future.status == "error" else None
                if isinstance(exc, KilledWorker):
                    raise RuntimeError(f"dask worker {setups[future]} died during task setup ({exc})")
                future.result()  # raises the setup's own exception
            if pending and not done:  # its worker left: dask would keep it waiting for ever
                workers = self._current_workers()
                gone = {f.key: f for f in pending if setups[f] not in workers}
                if gone:
                    stranded = self._call("jobs' states", self._client.run_on_scheduler, _stranded, list(gone))
                    for key in stranded:
                        gone[key].cancel()
                        pending.discard(gone[key])

    def _run(self, batch: Batch) -> None:
        from distributed import wait
        from distributed.scheduler import KilledWorker

        inflight: dict = {}  # future -> (job, worker address, deadline in monotonic s or None)
        idle = None  # (since, since the last restart, restarts) while jobs wait with none running
        checked = -math.inf  # when setups were last looked at
        while batch.pending or inflight:
            self._submit(batch, inflight)
            if not inflight:
                idle = self._no_workers(idle)
                time.sleep(0.2)  # look again soon for workers that joined or came back
                continue
            idle = None
            deadlines = [d for _, _, d in inflight.values() if d is not None]
            timeout = max(0.0, min(deadlines) - time.monotonic()) if deadlines else None
            # look again soon for workers that joined or came back (pending jobs), or left (their jobs)
            poll = 0.2 if batch.pending else STRANDED_CHECK
            timeout = min(timeout, poll) if timeout is not None else poll
            try:
                done = wait(list(inflight), timeout=timeout, return_when="FIRST_COMPLETED").done
            except _TIMEOUTS:
                done = set()
            for future in done:
                job, _, _ = inflight.pop(future)
                self._setting_up.pop(future.key, None)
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
            if inflight and time.monotonic() - checked >= STRANDED_CHECK:
                self._check_setups(inflight)
                checked = time.monotonic()

    def _no_workers(self, idle: tuple | None) -> tuple:
        """Jobs are waiting and no worker takes them; idle: (monotonic s since when, since the last
        restart, restarts), None the first time. The executor's own LocalCluster gets a fresh set
        of workers after ``no_worker_grace`` s (its nannies restart a dead worker within seconds,
        but were seen not to under heavy load), given START_LIMIT s to start, at most
        ``no_worker_restarts`` times in a row; a cluster of the user's raises after
        NO_WORKER_LIMIT s rather than wait for ever."""
        now = time.monotonic()
        if idle is None:
            return now, now, 0
        first, since, restarts = idle
        self._workers_at = -math.inf  # look up the workers again
        if self._cluster is not None and now - since > self.no_worker_grace:
            if restarts >= self.no_worker_restarts:
                raise RuntimeError(
                    f"the local dask cluster had no worker for {now - first:.0f} s after {restarts} restarts "
                    f"of its {self._requested} workers; their processes die before taking a job (see the "
                    "dask log above)"
                )
            warnings.warn(f"the local dask cluster had no worker for {now - since:.0f} s; starting "
                          f"{self._requested} new ones")
            self._cluster.scale(0)
            self._cluster.scale(self._requested)
            try:
                self._client.wait_for_workers(1, timeout=START_LIMIT)
            except _TIMEOUTS:
                raise RuntimeError(
                    f"the local dask cluster had no worker for {time.monotonic() - first:.0f} s: none of "
                    f"{self._requested} new ones started in {START_LIMIT:g} s; see the dask log above"
                ) from None
            return first, time.monotonic(), restarts + 1
        if self._cluster is None and now - since > NO_WORKER_LIMIT:
            raise RuntimeError(f"no dask worker at {self.address} took a job for {NO_WORKER_LIMIT:g} s: "
                               "the cluster has no workers left")
        return idle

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
            cluster = self._cluster
            if cluster is not None and len(cluster.workers) < len(cluster.worker_spec):
                # a nanny whose worker takes longer than distributed.deploy.lost-worker-timeout
                # (15 s) to restart, as on a loaded machine, is closed by its cluster for good,
                # its worker with it: start it again (scale opens what is specified but missing)
                cluster.scale(len(cluster.worker_spec))
            self._workers = self._call("its workers", self._client.nthreads)
            self._workers_at = time.monotonic()
        return self._workers

    def _requeue_stranded(self, batch: Batch, inflight: dict) -> None:
        """Hand out again the jobs whose worker has left and that dask keeps waiting for it."""
        workers = self._current_workers()
        orphans = {f.key: f for f, (_, address, _) in inflight.items() if address not in workers}
        if not orphans:
            return
        for key in self._call("jobs' states", self._client.run_on_scheduler, _stranded, list(orphans)):
            future = orphans[key]
            job, _, _ = inflight.pop(future)
            future.cancel()
            batch.pending.appendleft(job)

    def _check_setups(self, inflight: dict) -> None:
        """Raise if a job has kept a worker setting up the task (its first job there) for more
        than ``setup_limit`` s: that is no evaluation, and no job ``timeout`` bounds it (a job's
        deadline starts again while its worker sets up). Only jobs that may run on a worker
        without the task are looked up: sent to one, or to a worker that has left."""
        workers = self._current_workers()
        maybe = [f.key for f, (_, a, _) in inflight.items() if a not in self._ready or a not in workers]
        if not maybe:
            self._setting_up.clear()
            return
        now = time.monotonic()
        running = self._call("jobs' states", self._client.run_on_scheduler, _processing_on, maybe)
        seen = {}
        for key, address in running.items():
            if address in self._ready:
                continue
            since = self._setting_up.get(key, (address, now))
            since = since if since[0] == address else (address, now)
            if now - since[1] > self.setup_limit:
                raise RuntimeError(
                    f"dask worker {address} did not finish the task's setup in {self.setup_limit:g} s "
                    "(DaskExecutor.setup_limit): its setup() hangs, or raise setup_limit if it is this slow"
                )
            seen[key] = since
        self._setting_up = seen

    def _expire(self, batch: Batch, inflight: dict) -> None:
        """Kill the workers of jobs running past their deadline; restart the clock of the others."""
        now = time.monotonic()
        late = {f.key: f for f, (_, _, d) in inflight.items() if d is not None and now >= d}
        if not late:
            return
        running = self._call("jobs' states", self._client.run_on_scheduler, _processing_on, list(late))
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
            killed = self._call(f"killing worker {address}", self._client.run, _kill_worker_process,
                                workers=[address], nanny=True)
        except KeyError:  # the scheduler had dropped it already
            return
        except OSError as exc:  # dask could not reach the nanny
            raise RuntimeError(f"could not reach the nanny of dask worker {address}, hung past its "
                               f"deadline, to kill it: {exc}") from None
        if not killed:
            warnings.warn(f"dask worker {address} hung past its deadline but has no nanny to kill it")
            return
        end = time.monotonic() + KILL_LIMIT
        while time.monotonic() < end:
            if not self._call("its workers", self._client.run_on_scheduler, _has_worker, address):
                return
            time.sleep(0.02)
        warnings.warn(f"the dask scheduler still lists worker {address} {KILL_LIMIT:g} s after it was "
                      "killed; going on")

    def _close(self) -> None:
        """Each step is given CLOSE_LIMIT s; all are tried, then a RuntimeError names those that
        ran out (a warning instead while another exception is on its way out)."""
        late = []
        if self._client is not None:
            if self._token is not None:
                token, self._token = self._token, None
                try:
                    self._client.run(_teardown, token, on_error="ignore", callback_timeout=CLOSE_LIMIT)
                except _TIMEOUTS:
                    late.append(f"the task's close() on the dask workers took more than {CLOSE_LIMIT:g} s")
                except Exception as exc:  # a scheduler gone: nothing left to tear down
                    warnings.warn(f"could not close the task on the dask workers: {exc!r}")
            client, self._client = self._client, None
            try:
                client.close(timeout=CLOSE_LIMIT)
            except _TIMEOUTS:
                late.append(f"closing the dask client took more than {CLOSE_LIMIT:g} s")
        if self._cluster is not None:
            cluster, self._cluster = self._cluster, None
            try:
                cluster.close(timeout=CLOSE_LIMIT)
            except _TIMEOUTS:
                late.append(f"closing the local dask cluster took more than {CLOSE_LIMIT:g} s (its worker processes may "
                            "still run)")
        if late:
            message = f"{'; '.join(late)}: given up (results already returned are not affected)"
            if sys.exc_info()[1] is not None:
                warnings.warn(message)
            else:
                raise RuntimeError(message)
