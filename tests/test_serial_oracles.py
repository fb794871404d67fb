"""The serial executor's timeout (qdframe/executors/serial.py): SIGALRM, set and given back.

With the ``scripted`` task of tests/support/qdtest_tasks.py (genome (x, action, sleep, turns);
fitness -x^2). The oracle is a SIGALRM handler installed here before the batch: it must be the
one in place after the batch, and no alarm may be left running to reach it.
"""

from __future__ import annotations

import signal

import numpy as np
import pytest

from qdframe.executors import SerialExecutor
from qdframe.task import TaskSpec


def test_the_alarm_is_cancelled_and_the_previous_handler_given_back(tmp_path):
    rang = []

    def mine(signum, frame):
        rang.append(signum)

    previous = signal.signal(signal.SIGALRM, mine)
    try:
        with SerialExecutor(timeout=5.0) as ex:
            ex.start(TaskSpec("scripted", {"log_dir": str(tmp_path)}, ("qdtest_tasks",)))
            g = np.zeros((2, 4))
            g[:, 0] = [0.5, -0.25]
            ev, status = ex.evaluate(g, np.array([1, 2], np.uint64))
            assert signal.getsignal(signal.SIGALRM) is mine
            assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)  # no alarm left to ring
        assert rang == [] and ev.fitness.tolist() == [-0.25, -0.0625] and status.tolist() == [0, 0]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_an_executor_started_again_after_close_reports_its_own_setup_failure(tmp_path):
    """start, close, start again with a setup that now raises: that error, not one from closing
    the task of the first start a second time."""
    spec = TaskSpec("scripted", {"log_dir": str(tmp_path), "setups_ok": 1, "setup_raises": True}, ("qdtest_tasks",))
    ex = SerialExecutor()
    ex.start(spec)
    ex.close()
    with pytest.raises(RuntimeError, match="^scripted setup failure$"):
        ex.start(spec)
    log = (tmp_path / "calls.log").read_text().split()
    assert log[0::2] == ["setup", "close", "setup"]  # the first task closed once
