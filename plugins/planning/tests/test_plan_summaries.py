"""The plan summaries' statistics against values worked out by hand: paired_tests pairs runs by
repertoire and planner seed, and its exact Wilcoxon p is the textbook one for 3 pairs."""

import pytest

from qdframe_planning.outputs import paired_tests, summary_markdown


def row(group, seed, steps, energy, reached=True, repertoire=None):
    r = {"variant": f"{group}-seed{seed}", "group": group, "seed": seed, "steps": steps, "energy": energy,
         "status": "reached" if reached else "step_cap"}
    return r if repertoire is None else {**r, "repertoire": repertoire, "variant": f"{repertoire}/{r['variant']}"}


def test_paired_tests_pair_runs_by_seed_and_use_the_exact_signed_rank_p():
    rows = [row("a", s, steps, 2.0) for s, steps in ((0, 5), (1, 6), (2, 7))]
    rows += [row("b", s, 4, 2.0) for s in (0, 1, 2)]
    rows += [row("a", 0, 1, 1.0), row("b", 0, 1, 1.0)]  # a second goal of seed 0's runs: summed into them
    rows += [row("c", 9, 3, 1.0)]  # shares no seed: no test with it
    (test,) = paired_tests(rows)
    assert test["groups"] == ["a", "b"] and test["pairs"] == 3
    # differences +1, +2, +3: all 3 signs positive, exact two-sided p = 2 / 2^3
    assert test["controllers"] == {"mean_difference": pytest.approx(2.0), "first_lower": 0, "p": pytest.approx(0.25)}
    assert test["energy"] == {"mean_difference": 0.0, "first_lower": 0, "p": 1.0}  # every difference 0
    assert test["reached"]["p"] == 1.0


def test_paired_tests_pair_within_a_repertoire_only():
    rows = [row("a", 0, 5, 1.0, repertoire="r0"), row("b", 0, 4, 1.0, repertoire="r1"),
            row("a", 1, 5, 1.0, repertoire="r0"), row("b", 1, 4, 1.0, repertoire="r1")]
    assert paired_tests(rows) == []  # the same seeds, but on different repertoires
    rows += [row("b", 0, 4, 1.0, repertoire="r0"), row("b", 1, 7, 1.0, repertoire="r0")]
    (test,) = paired_tests(rows)
    assert test["pairs"] == 2 and test["controllers"]["mean_difference"] == pytest.approx(-0.5)
    assert test["controllers"]["first_lower"] == 1


def test_the_summary_markdown_shows_the_tests():
    rows = [{**row(g, s, steps, 1.0), "planner": "mcts", "adaptation": "none", "goal": [1, 1], "path_length": 1.0,
             "astar_length": 1.0, "straight_line": 1.0, "collisions": 0, "wall_contacts": 0, "mean_x": 0.0,
             "plan_seconds_mean": 0.1} for g, s, steps in (("a", 0, 5), ("a", 1, 6), ("b", 0, 4), ("b", 1, 4))]
    md = summary_markdown({"name": "demo", "plan": "p.yaml", "arena": "a.yaml", "repertoire": "run", "actions": 3,
                           "robot": {"type": "rover"}, "robot_radius": 0.1, "rows": rows, "tests": paired_tests(rows)})
    assert "| a | b | 2 | +1.50, lower on 0, p 0.5 |" in md
