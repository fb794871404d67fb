"""The Dask dead-worker test, many times: does it ever hang (issue 31, section 8)?

    .venv/bin/python benchmarks/dask_loop.py [--tries 40] [--timeout 120] [--load [N]]
        [-k "dead_worker and dask"] [--repo PATH] [--capture]

Each try runs ``python -m pytest -q -p no:cacheprovider tests/test_executors.py -k EXPR -s``
(by default ``test_dead_worker_is_replaced_and_run_goes_on[dask]``; ``-s`` so that dask's log
lines reach the output, --capture drops it) in a subprocess of its own process group, with
``PYTHONFAULTHANDLER=1``, and waits --timeout s for it. A try that does not finish in time gets
SIGABRT, so faulthandler prints the stacks of every thread of the pytest process (the place it
waits), then its dask worker processes get SIGABRT too (their stacks follow) and the group is
killed. ``--load`` runs a busy-loop process per core (or N of them) meanwhile, to simulate a
loaded machine (each loop in a session of its own, so that autogroup scheduling does not lump
them together). --repo runs the tests of another checkout (a copy of the tree, say, so that edits
made meanwhile do not change what is tested); the default is this one.

Prints the output of every hung or failed try (with the stacks of hung ones) as it happens, then
a summary line: tries, passed, hung, failed, and the median / maximum duration of the tries that
finished (hung ones left out). Exit code 1 if any try hung or failed.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BUSY = "while True: pass"


def one_try(repo: Path, expr: str, timeout: float, log: Path, capture: bool) -> tuple[str, float, str]:
    """('passed' | 'hung' | 'failed (rc N)', seconds, output)."""
    env = dict(os.environ, PYTHONFAULTHANDLER="1")
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/test_executors.py",
           "-k", expr]
    cmd += [] if capture else ["-s"]  # dask's log lines of a hung try reach its output (a SIGABRT
    #                                   loses what pytest captured)
    with open(log, "w") as out:  # a file, not a pipe: orphaned workers holding a pipe open block nobody
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, cwd=repo, env=env, stdout=out, stderr=subprocess.STDOUT,
                             start_new_session=True)
        try:
            p.wait(timeout=timeout)
            took = time.monotonic() - t0
            outcome = "passed" if p.returncode == 0 else f"failed (rc {p.returncode})"
        except subprocess.TimeoutExpired:
            took, outcome = time.monotonic() - t0, "hung"
            p.send_signal(signal.SIGABRT)  # faulthandler prints every thread's stack
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            out.write("\n---- SIGABRT to the rest of the process group (dask workers) ----\n")
            out.flush()
            _signal_group(p.pid, signal.SIGABRT)
            time.sleep(2)
        finally:
            _signal_group(p.pid, signal.SIGKILL)  # leftover dask workers and nannies
            if p.poll() is None:
                p.kill()
                p.wait()
    return outcome, took, log.read_text(errors="replace")


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _stop(signum, frame) -> None:
    raise SystemExit(128 + signum)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tries", type=int, default=40)
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per try before it counts as hung")
    ap.add_argument("--load", type=int, nargs="?", const=os.cpu_count() or 1, default=0,
                    help="busy-loop processes meanwhile (no value: one per core)")
    ap.add_argument("-k", dest="expr", default="dead_worker and dask", help="pytest -k expression")
    ap.add_argument("--repo", type=Path, default=REPO, help="checkout whose tests/test_executors.py runs")
    ap.add_argument("--capture", action="store_true", help="leave pytest's output capture on (no -s)")
    args = ap.parse_args(argv)
    # stoppable with kill PID (and Ctrl-C, which a shell's background job ignores): the busy loops
    # and the current try's process group are cleaned up on the way out
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, _stop)
    # each in a session of its own: with the kernel's autogroup scheduling (sched_autogroup_enabled)
    # CPU time is shared between sessions first, so N loops in one session would weigh as one
    load = [subprocess.Popen([sys.executable, "-c", BUSY], start_new_session=True) for _ in range(args.load)]
    times, outcomes = [], []
    print(f"{args.tries} tries of -k {args.expr!r} in {args.repo}, timeout {args.timeout:g} s, "
          f"{args.load} busy-loop processes", flush=True)
    try:
        with tempfile.TemporaryDirectory(prefix="qdframe-dask-loop-") as tmp:
            for i in range(args.tries):
                outcome, took, output = one_try(args.repo, args.expr, args.timeout, Path(tmp) / f"try{i}.log",
                                               args.capture)
                times.append(took)
                outcomes.append(outcome)
                print(f"try {i}: {outcome} in {took:.1f} s", flush=True)
                if outcome != "passed":
                    print(output, flush=True)
    finally:
        for p in load:
            p.kill()
            p.wait()
    hung = outcomes.count("hung")
    failed = len(outcomes) - hung - outcomes.count("passed")
    finished = [t for t, o in zip(times, outcomes) if o != "hung"] or [float("nan")]
    print(f"{len(outcomes)} tries: {outcomes.count('passed')} passed, {hung} hung, {failed} failed; "
          f"duration of finished tries median {statistics.median(finished):.1f} s, max {max(finished):.1f} s "
          f"(timeout {args.timeout:g} s, {args.load} busy-loop processes)")
    return 1 if hung or failed else 0


if __name__ == "__main__":
    sys.exit(main())
