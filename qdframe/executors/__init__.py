"""Executors: evaluate batches of genomes with a task built once per worker, tolerating failures.

``SerialExecutor`` (in-process), ``ProcessExecutor`` (local process pool) and ``DaskExecutor``
(dask.distributed, imported only when started) share the ``Executor`` interface:
``start(spec)``, ``evaluate(genomes, seeds) -> (Evaluation, status)``, ``close()``, ``counters``.
"""

from qdframe.executors.base import Counters, Executor, Status
from qdframe.executors.dask import DaskExecutor
from qdframe.executors.process import ProcessExecutor
from qdframe.executors.serial import SerialExecutor

__all__ = ["Counters", "DaskExecutor", "Executor", "ProcessExecutor", "SerialExecutor", "Status"]
