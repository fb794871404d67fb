"""`qdframe status`'s figures (qdframe/runs/status.py) against values written here: progress counted
in the unit the budget counts (generations, evaluations, or the simulated evaluations of a run
with ``evaluation.budget_counts: simulated``), the pace over a run's rows, and durations."""

import pytest

from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import read_metrics
from qdframe.runs.run import start_run
from qdframe.runs.status import budget_progress, describe, format_duration, run_pace

RECIPE = """\
seed: 2
task: {type: sphere, dim: 3}
container: {type: grid, shape: [4, 4]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.3, rate: 0.3}]
batch_size: 10
budget: {evaluations: 200}
evaluation: {cache: true, budget_counts: %s}
outputs: {progress: false}
"""


def test_progress_in_the_unit_the_budget_counts():
    row = {"generation": 4, "evaluations": 50, "simulated": 35}
    assert budget_progress(row, {"generations": 9, "evaluations": None}) == (4, 9, "generation")
    assert budget_progress(row, {"generations": None, "evaluations": 80}) == (50, 80, "evaluations")
    assert budget_progress(row, {"generations": None, "evaluations": 80}, "simulated") == (35, 80, "simulated")
    assert budget_progress(row, {"generations": None, "evaluations": None}, "simulated") == (35, 0, "simulated")
    old = {"generation": 4, "evaluations": 50}  # a row written before the cache counted
    assert budget_progress(old, {"generations": None, "evaluations": 80}, "simulated") == (50, 80, "evaluations")


@pytest.mark.parametrize("counts", ["offspring", "simulated"])
def test_status_of_a_run_counts_its_budget_as_the_recipe_says(tmp_path, counts):
    path = tmp_path / "r.yaml"
    path.write_text(RECIPE % counts)
    run = start_run(load_recipe(path), tmp_path / "run", progress=False).path
    last = read_metrics(run)[-1]
    line = describe(run)
    if counts == "simulated":
        assert last["simulated"] < last["evaluations"]  # the cache reused some copies
        done, unit = int(last["simulated"]), "simulated evaluations"
    else:
        done, unit = int(last["evaluations"]), "evaluations"
    assert line.startswith(f"complete, {unit} {done:,}/200 (100%), {int(last['evaluations']):,} evaluations"), line


def rows(*pairs):
    """Metric rows of (elapsed_s, evaluations, generation)."""
    return [{"elapsed_s": t, "evaluations": e, "generation": g} for t, e, g in pairs]


def test_the_whole_runs_pace_by_hand():
    # 30 evaluations in 3 s over 3 generations: 10 evaluations/s, 1 s a generation
    assert run_pace(rows((1.0, 10, 1), (2.5, 25, 3), (4.0, 40, 4)), "generation", True) == (10.0, 1.0)
    # a quarter second over 2 generations: 0.125 s a generation
    assert run_pace(rows((0.0, 0, 0), (0.25, 20, 2)), "generation", True) == (80.0, 0.125)
    assert run_pace(rows((1.0, 10, 1), (2.0, 30, 1)), "generation", True) == (20.0, 0.0)  # no step made
    assert run_pace(rows((1.0, 10, 1)), "generation", True) is None
    assert run_pace(rows((1.0, 10, 1), (1.0, 30, 2)), "generation", True) is None  # no time passed


def test_durations_written_out():
    assert format_duration(7140) == "1 h 59 min" and format_duration(3600) == "1 h 00 min"
    assert format_duration(3599) == "59 min 59 s" and format_duration(59.4) == "59 s"
    assert format_duration(float("nan")) == "?"
