"""A local pool of worker processes, each building the task once and keeping it.

Our own small pool of ``multiprocessing.Process`` workers, one pipe each, rather than
``concurrent.futures``: a dead worker breaks a ProcessPoolExecutor entirely, while here a worker
that dies or hangs past its deadline is killed, replaced (the replacement runs ``setup()`` once)
and its job retried; the other workers keep going.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
import traceback
from multiprocessing.connection import Connection, wait
from typing import Literal

import numpy as np

from qdframe.task import TaskSpec
from qdframe.executors.base import Batch, Executor, Failure, run_job

START_METHODS = ("spawn", "forkserver")  # not fork: unsafe with pybullet and threaded numpy


def _worker_main(conn: Connection, spec: TaskSpec) -> None:
    """Worker loop: build and set up the task, say ready, then answer (genomes, seeds) jobs."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's business
    try:
        task = spec.build()
        task.setup()
    except BaseException:
        conn.send(("setup-error", traceback.format_exc()))
        return
    conn.send(("ready", os.getpid()))
    try:
        while True:
            try:
                job = conn.recv()
            except EOFError:  # the parent went away
                return
            if job is None:
                return
            outcome = run_job(task, *job)
            try:
                conn.send(outcome)
            except Exception:
                conn.send(Failure("error", "cannot send the result back:\n" + traceback.format_exc()))
    finally:
        task.close()


class _Worker:
    """One worker process, its pipe, and the job it is running with its deadline (monotonic s)."""

    def __init__(self, ctx: mp.context.BaseContext, spec: TaskSpec) -> None:
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(
            target=_worker_main, args=(child, spec), daemon=True, name="qdframe-worker"
        )
        self.process.start()
        child.close()
        self.ready = False
        self.pid: int | None = None
        self.job: np.ndarray | None = None
        self.deadline: float | None = None

    def handshake(self, message: tuple) -> None:
        """Handle the worker's first message: ready, or the traceback of a failed setup."""
        kind, value = message
        if kind == "setup-error":
            raise RuntimeError(f"task setup failed in a worker process:\n{value}")
        self.ready, self.pid = True, value

    def kill(self) -> None:
        self.process.kill()
        self.process.join()
        self.conn.close()


class ProcessExecutor(Executor):
    """Evaluates on a local pool of worker processes, each with its own task set up once.

    Each worker is sent the task as a TaskSpec (registry name, parameters, plugin modules:
    pickled), builds it, calls ``setup()`` once and ``close()`` when it stops; results (each
    Evaluation, its extras included) come back pickled. Workers import plugin modules by name,
    so those must be importable there (sys.path of the parent at pool start, or PYTHONPATH).

    Parameters:
        workers: worker processes (processes, >= 1; null: one per core, ``os.cpu_count()``)
        chunk_size: individuals per job (individuals, >= 1; null: the batch split into about 4
            jobs per worker)
        timeout: the time an individual may take, a job of k individuals k times it; a worker
            past its deadline is killed and replaced (seconds, > 0; null: no limit)
        retries: extra attempts per individual after a failure, then it is recorded as failed
            (attempts, >= 0)
        start_method: how workers start: ``spawn`` or ``forkserver`` (never fork: unsafe with
            pybullet and numpy threads)
    """

    def __init__(
        self,
        *,
        workers: int | None = None,
        chunk_size: int | None = None,
        timeout: float | None = None,
        retries: int = 2,
        start_method: Literal["spawn", "forkserver"] = "spawn",
    ) -> None:
        super().__init__(chunk_size=chunk_size, timeout=timeout, retries=retries)
        if start_method not in START_METHODS:
            raise ValueError(f"start_method must be one of {', '.join(START_METHODS)}, got {start_method!r}")
        if workers is not None and workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers or os.cpu_count() or 1
        self.start_method = start_method
        self._pool: list[_Worker] = []

    @property
    def pids(self) -> list[int | None]:
        """Process ids of the current workers (None for one still setting up)."""
        return [w.pid for w in self._pool]

    def _start(self, spec: TaskSpec) -> None:
        self._spec = spec
        self._ctx = mp.get_context(self.start_method)
        self._pool = [_Worker(self._ctx, spec) for _ in range(self.workers)]
        for w in self._pool:
            try:
                w.handshake(w.conn.recv())
            except EOFError:
                w.process.join()
                raise RuntimeError(
                    f"a worker process died during task setup (exit code {w.process.exitcode})"
                ) from None

    def _run(self, batch: Batch) -> None:
        while batch.pending or any(w.job is not None for w in self._pool):
            for w in self._pool:
                if w.ready and w.job is None and batch.pending and w.process.is_alive():
                    self._send(w, batch, batch.pending.popleft())
            self._wait(batch)

    def _send(self, w: _Worker, batch: Batch, job: np.ndarray) -> None:
        limit = batch.deadline(job)
        w.job, w.deadline = job, None if limit is None else time.monotonic() + limit
        try:
            w.conn.send((batch.genomes[job], batch.seeds[job]))
        except OSError:  # the worker just died: its sentinel reports it in _wait
            pass

    def _wait(self, batch: Batch) -> None:
        """Wait for a result, a death or the nearest deadline, and handle whatever happened."""
        deadlines = [w.deadline for w in self._pool if w.deadline is not None]
        timeout = max(0.0, min(deadlines) - time.monotonic()) if deadlines else None
        ready = set(wait([w.conn for w in self._pool] + [w.process.sentinel for w in self._pool], timeout))
        now = time.monotonic()
        for i, w in enumerate(self._pool):
            lost = False
            if w.conn in ready:
                try:
                    message = w.conn.recv()
                except (EOFError, OSError):  # the pipe closed: the worker is dying
                    w.process.join(1.0)
                    lost = True
                except Exception as exc:  # a result that cannot be unpickled here
                    job, w.job, w.deadline = w.job, None, None
                    batch.settle(job, Failure("error", f"cannot read the result: {exc!r}"))
                    continue
                else:
                    if not w.ready:
                        w.handshake(message)
                    else:
                        job, w.job, w.deadline = w.job, None, None
                        batch.settle(job, message)
                    continue
            if lost or w.process.sentinel in ready or not w.process.is_alive():
                w.kill()
                if not w.ready:
                    raise RuntimeError(
                        f"a replacement worker died during task setup (exit code {w.process.exitcode})"
                    )
                message = f"worker {w.pid} died (exit code {w.process.exitcode})"
                if w.job is None:
                    self.counters.worker_deaths += 1
                else:
                    batch.settle(w.job, Failure("death", message))
                self._pool[i] = _Worker(self._ctx, self._spec)
            elif w.deadline is not None and now >= w.deadline:
                w.kill()
                message = f"worker {w.pid} killed after {batch.deadline(w.job):g} s"
                batch.settle(w.job, Failure("timeout", message))
                self._pool[i] = _Worker(self._ctx, self._spec)

    def _close(self) -> None:
        for w in self._pool:
            try:
                w.conn.send(None)
            except OSError:
                pass
        end = time.monotonic() + 5.0
        for w in self._pool:
            w.process.join(max(0.0, end - time.monotonic()))
            if w.process.is_alive():
                w.process.kill()
                w.process.join()
            w.conn.close()
        self._pool = []
