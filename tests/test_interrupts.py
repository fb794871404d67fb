"""A Ctrl-C is never lost: when code in the loop swallows the KeyboardInterrupt that Python raises
for a SIGINT (as C code clearing an error can, without a word), the run still stops at its next
generation, as interrupted, and says how to go on. (benchmarks/sigint_loop.py repeats the real
thing, a `qdframe run` sent SIGINT, hundreds of times.)"""

import json
import os
import signal
import time
from pathlib import Path

import pytest

from qdframe.runs import interrupts
from qdframe.recipes.recipe import load_recipe
from qdframe.runs.run import start_run

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def installed():
    previous = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    interrupts.install()
    yield
    signal.signal(signal.SIGINT, previous)


def swallowed_ctrl_c() -> None:
    """A SIGINT whose KeyboardInterrupt some code catches and drops."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)  # the handler runs here
    except KeyboardInterrupt:
        pass


def test_a_swallowed_ctrl_c_still_stops_the_run_at_its_next_generation(tmp_path, installed):
    swallowed_ctrl_c()
    recipe = load_recipe(REPO / "recipes" / "quick-sphere.yaml")
    with pytest.raises(KeyboardInterrupt):
        start_run(recipe, tmp_path / "run", progress=False)
    assert not (tmp_path / "run").exists()  # stopped before its first generation: nothing kept
    interrupts.check()  # the request is spent: no second interrupt
    from qdframe.runs.run import Runner

    original, seen = Runner.metrics_row, []

    def then_swallow(self, *args):
        row = original(self, *args)
        seen.append(row["generation"])
        if len(seen) == 3:
            swallowed_ctrl_c()  # lost in the middle of generation 2's bookkeeping
        return row

    Runner.metrics_row = then_swallow
    try:
        with pytest.raises(KeyboardInterrupt):
            start_run(recipe, tmp_path / "run", progress=False)
    finally:
        Runner.metrics_row = original
    assert seen == [0, 1, 2]  # the run went no further than the generation it was in
    assert json.loads((tmp_path / "run" / "run.json").read_text())["status"] == "interrupted"


def test_an_ignored_sigint_stays_ignored(installed):
    """A shell's background job inherits SIGINT ignored; the command line keeps it so."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    interrupts.install()
    assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN


def test_install_forgets_an_earlier_request_and_check_forgets_what_it_raised(installed):
    swallowed_ctrl_c()
    interrupts.install()  # a new command: an old Ctrl-C is not its business
    interrupts.check()
    swallowed_ctrl_c()
    with pytest.raises(KeyboardInterrupt):
        interrupts.check()
    interrupts.check()  # raised once, then forgotten
