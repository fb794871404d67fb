"""The summary tables' cells written out by hand where the other tests' values hide a slip: a goal
whose x and y differ, a metric that is not a number (a robot may report nan energy or seconds:
shown as nan and inf, as Python's f format writes them), a metric no run has (shown as -)."""

import math

import pytest

from qdframe_planning.outputs import _between_table, group_table, summary_markdown

NAN, INF = float("nan"), float("inf")


def row(seed, steps=4, energy=2.0, sim=1.0, **kw):
    return {"variant": f"a-seed{seed}", "group": "a", "seed": seed, "planner": "mcts", "adaptation": "fixed",
            "goal": [2.0, 3.0], "status": "reached", "steps": steps, "path_length": 1.0, "astar_length": 1.0,
            "straight_line": 1.0, "collisions": 0, "wall_contacts": 0, "energy": energy, "mean_x": 0.1,
            "plan_seconds_mean": 0.5, "sim_seconds": sim, "prediction_error": 0.1, **kw}


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")  # the group's nan energy
def test_a_summary_row_shows_the_goal_as_x_y_and_non_numbers_in_lower_case():
    rows = [row(0, energy=NAN, plan_seconds_mean=INF), row(1, mean_x=NAN, path_length=INF)]
    md = summary_markdown({"name": "demo", "plan": "p.yaml", "arena": "a.yaml", "repertoire": "r", "actions": 2,
                           "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": rows, "tests": []})
    lines = md.splitlines()
    assert "| a-seed0 | mcts | fixed | (2, 3) | reached | 4 | 1.00 | 1.00 | 1.00 | 0 | 0 | nan | 0.10 | inf |" in lines
    assert "| a-seed1 | mcts | fixed | (2, 3) | reached | 4 | inf | 1.00 | 1.00 | 0 | 0 | 2.00 | nan | 0.500 |" in lines


def test_the_group_table_shows_a_missing_metric_as_a_dash_and_nan_as_nan():
    line = group_table([row(0), row(1, sim=None)])[-1]
    assert line == ("| a | 2 | 2/2 | 1.00 ± 0.00 | 4.0 ± 0.0 | - | 1.00 ± 0.00 | 1.00 ± 0.00 | 2.0 ± 0.0 | 0.50 ± 0.00 "
                    "| 0.100 ± 0.000 |")
    line = group_table([row(0, sim=NAN), row(1, sim=NAN)])[-1]  # mean nan, no interval
    assert line == ("| a | 2 | 2/2 | 1.00 ± 0.00 | 4.0 ± 0.0 | nan | 1.00 ± 0.00 | 1.00 ± 0.00 | 2.0 ± 0.0 | 0.50 ± 0.00 "
                    "| 0.100 ± 0.000 |")


def test_the_between_table_cells_by_hand():
    stats = {"g": {"repertoires": 2, "reached_fraction": None, "controllers": (5.0, 1.25), "path_ratio": (1.0, 0.0),
                   "energy": (NAN, NAN), "energy_per_step": None, "prediction_error": (INF, 0.0)},
             "h": {"repertoires": 3, "reached_fraction": (0.5, 0.25), "controllers": (7.0, math.nan),
                   "path_ratio": None, "energy": (INF, 1.0), "energy_per_step": (0.25, 0.125),
                   "prediction_error": (NAN, NAN)}}
    lines = _between_table(stats)
    assert lines[-2:] == ["| g | 2 | - | 5.0 ± 1.2 | 1.00 ± 0.00 | nan | - | inf ± 0.000 |",
                          "| h | 3 | 0.50 ± 0.25 | 7.0 | - | inf ± 1.0 | 0.25 ± 0.12 | nan |"]
    assert _between_table({}) == []
