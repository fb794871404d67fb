"""The command line run in the test's own process (tests/support is on the tests' path)."""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import warnings

from qdframe.cli import main


def cli(*args, cwd=None) -> subprocess.CompletedProcess:
    """The command line run in this process, as ``python -m qdframe.cli ARGS`` would run it (a
    tenth of the time): its exit code, and what it printed, warnings included as Python's default
    filters would show them. An unexpected exception is not caught: the test fails with its
    traceback. Tests that need a real process (dropped capabilities, a terminal, the installed
    entry point, signals) start one instead."""
    out, err = io.StringIO(), io.StringIO()
    here, sigint = os.getcwd(), signal.getsignal(signal.SIGINT)
    try:
        if cwd is not None:
            os.chdir(cwd)
        with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out), \
                contextlib.redirect_stderr(err):
            warnings.resetwarnings()
            warnings.simplefilter("default")
            for category in (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning):
                warnings.filterwarnings("ignore", category=category)
            try:
                code = main([str(a) for a in args])
            except SystemExit as exc:  # argparse's usage errors
                code = exc.code if isinstance(exc.code, int) else 1
    finally:
        os.chdir(here)
        signal.signal(signal.SIGINT, sigint)  # the command takes over Ctrl-C
    shown = "".join(warnings.formatwarning(w.message, w.category, w.filename, w.lineno) for w in caught)
    return subprocess.CompletedProcess(list(args), code, out.getvalue(), err.getvalue() + shown)
