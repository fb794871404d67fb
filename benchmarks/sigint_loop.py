"""Ctrl-C, many times: a `qdframe run` stopped by SIGINT must exit at once, every time.

    .venv/bin/python benchmarks/sigint_loop.py [--tries 300] [--timeout 30] [--delay-max 1.5]
                                               [--checkpoint-every N]

Each try starts `qdframe run recipes/quick-sphere.yaml` with a budget it cannot finish, waits
until its metrics file exists, then a random delay (0 to --delay-max s, so the signal lands in
every part of the loop: asking, evaluating, telling, writing metrics), sends SIGINT and waits
--timeout s for exit code 130. A child that does not exit in time gets SIGABRT, and the stacks
that ``faulthandler`` dumps on it are printed: the place it hung. Prints the tries, the hangs,
the wrong exit codes and the median / maximum time from SIGINT to exit.

The recipe's own checkpoint policy (at most one per 30 s) is what `tests/test_cli.py`'s Ctrl-C
test runs; ``--checkpoint-every N`` writes one every N generations as well, so that the signal
also lands in checkpoints: a checkpoint's fsync cannot be interrupted, and on a busy disk
(ext4 with online discard, other processes writing) one was seen to stall for over 30 s.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def one_try(out: Path, delay: float, timeout: float, every: int | None) -> tuple[str, float, str]:
    """('ok' | 'hang' | 'rc N', seconds from SIGINT to exit, stderr)."""
    env = dict(os.environ, PYTHONFAULTHANDLER="1")
    policy = [] if every is None else ["--set", "checkpoint.min_seconds=0", "--set", f"checkpoint.every={every}"]
    p = subprocess.Popen([sys.executable, "-m", "qdframe.cli", "run", str(REPO / "recipes" / "quick-sphere.yaml"),
                          "--set", "budget.generations=100000000", *policy, "--out", str(out), "--quiet"],
                         stderr=subprocess.PIPE, text=True, env=env,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (out / "metrics.csv").is_file():
            time.sleep(0.01)
        time.sleep(delay)
        p.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        try:
            err = p.communicate(timeout=timeout)[1]
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGABRT)  # faulthandler prints every thread's stack
            err = p.communicate(timeout=30)[1]
            return "hang", time.monotonic() - t0, err
        took = time.monotonic() - t0
        return ("ok" if p.returncode == 130 else f"rc {p.returncode}"), took, err
    finally:
        p.kill()
        p.wait()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tries", type=int, default=300)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--delay-max", type=float, default=1.5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--checkpoint-every", type=int, help="also a checkpoint every N generations")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    times, bad = [], []
    with tempfile.TemporaryDirectory(prefix="qdframe-sigint-") as tmp:
        for i in range(args.tries):
            out = Path(tmp) / f"run{i}"
            outcome, took, err = one_try(out, float(rng.uniform(0, args.delay_max)), args.timeout,
                                          args.checkpoint_every)
            times.append(took)
            if outcome != "ok":
                bad.append(outcome)
                print(f"try {i}: {outcome} after {took:.1f} s\n{err}", flush=True)
    print(f"{args.tries} tries: {args.tries - len(bad)} exited with 130, {bad.count('hang')} hung, "
          f"{len(bad) - bad.count('hang')} other exit codes; SIGINT to exit median {np.median(times):.2f} s, "
          f"max {max(times):.2f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
