"""In-process evaluation: no workers, no transfer cost; the reference for every other executor."""

from __future__ import annotations

import signal
import threading

from qdframe.task import Task, TaskSpec
from qdframe.executors.base import Batch, Executor, Failure, run_job


class _Timeout(BaseException):
    """Raised by SIGALRM inside a task; a BaseException so a task's ``except Exception`` lets it by."""


def _alarm(signum, frame):
    raise _Timeout


class SerialExecutor(Executor):
    """Evaluates in the calling process with one task, set up once.

    A task that kills its own process (os._exit, segfault) ends the run: use ProcessExecutor.

    Parameters:
        chunk_size: individuals per task call (individuals, >= 1; null: the whole batch)
        timeout: the time an individual may take, a job of k individuals k times it, enforced with
            SIGALRM: only from the main thread and only where the task runs Python code (a hang
            inside one C call is not interrupted) (seconds, > 0; null: no limit)
        retries: extra attempts per individual after a failure, then it is recorded as failed
            (attempts, >= 0)
    """

    def __init__(
        self, *, chunk_size: int | None = None, timeout: float | None = None, retries: int = 2
    ) -> None:
        super().__init__(chunk_size=chunk_size, timeout=timeout, retries=retries)
        self._task: Task | None = None

    def _default_chunk(self, n: int) -> int:
        return max(1, n)  # an empty batch too (a chunk of 0 would not split it)

    def _start(self, spec: TaskSpec) -> None:
        if self.timeout is not None and threading.current_thread() is not threading.main_thread():
            raise RuntimeError("SerialExecutor with a timeout must run in the main thread (SIGALRM)")
        task = spec.build()
        task.setup()
        self._task = task

    def _run(self, batch: Batch) -> None:
        while batch.pending:
            job = batch.pending.popleft()
            limit = batch.deadline(job)
            if limit is None:
                batch.settle(job, run_job(self._task, batch.genomes[job], batch.seeds[job]))
                continue
            previous = signal.signal(signal.SIGALRM, _alarm)
            try:
                signal.setitimer(signal.ITIMER_REAL, limit)
                outcome = run_job(self._task, batch.genomes[job], batch.seeds[job])
            except _Timeout:
                outcome = Failure("timeout", f"no result after {limit:g} s")
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, previous)
            batch.settle(job, outcome)

    def _close(self) -> None:
        if self._task is not None:
            self._task.close()
            self._task = None
