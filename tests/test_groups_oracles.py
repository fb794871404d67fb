"""More of the group statistics (qdframe/analysis/groups.py) against oracles written here: each run's mean
fitness on the shared cells of three groups of unequal sizes (a brute-force mean over a set
intersection), which pairs get a rank test, the refusals' defaults and messages word for word,
group labels and folders as the command line gives them, and the comparison's text, JSON and
figure settings. Runs are folders written here (tests/test_statistics_oracles.py's ``fake_run``)."""

from __future__ import annotations

import json
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from test_statistics_oracles import fake_run, final_rows  # noqa: E402

from qdframe.analysis import groups as gr  # noqa: E402
from qdframe.errors import UserError  # noqa: E402

CVT = {"type": "cvt", "cells": 16, "bounds": [[0.0, 1.0], [0.0, 1.0]]}


def run(tmp_path, name, slots, fitness, qd=1.0, **kw) -> Path:
    return fake_run(tmp_path / name, final_rows(len(slots), len(slots) / 16, qd, 1.0), slots=slots,
                    fitness=fitness, **kw)


def test_each_runs_shared_cell_mean_in_three_groups_of_unequal_sizes(tmp_path):
    """Groups of 1, 3 and 2 runs; the cells every run fills are {1, 4}; each run's value is its
    own mean over them, so a run read from another group's slot would show."""
    layout = {"p": ([[1, 4, 7], [10.0, 20.0, 30.0]],),
              "q": ([[0, 1, 4], [5.0, 1.0, 3.0]], [[1, 2, 4], [2.0, 9.0, 6.0]], [[1, 4], [7.0, 11.0]]),
              "r": ([[1, 4, 15], [0.5, 1.5, 99.0]], [[1, 3, 4, 9], [4.0, 8.0, 2.0, 1.0]])}
    groups, expected = {}, {}
    for label, members in layout.items():
        groups[label] = [run(tmp_path, f"{label}{i}", s, f, qd=float(10 * i)) for i, (s, f) in enumerate(members)]
    cells = set.intersection(*(set(s) for members in layout.values() for s, _ in members))
    assert cells == {1, 4}
    for label, members in layout.items():
        expected[label] = [float(np.mean([dict(zip(s, f))[c] for c in sorted(cells)])) for s, f in members]
    s = gr.summarise(groups)
    assert s["shared_cells"] == 2
    for label in layout:
        assert s["groups"][label]["values"]["shared_fitness"] == pytest.approx(expected[label], rel=1e-12)
    # rank tests only between groups of two runs or more: q (3) against r (2), not p (1)
    assert [(t["a"], t["b"]) for t in s["tests"]] == [("q", "r")]


def test_shared_cells_of_two_runs_are_the_cells_both_fill(tmp_path):
    a = run(tmp_path, "a", [0, 2, 5, 9], [1.0, 2.0, 3.0, 4.0])
    b = run(tmp_path, "b", [2, 3, 9], [5.0, 6.0, 7.0])
    cells, fitness = gr.shared_cells([a, b])
    assert cells.tolist() == [2, 9] and cells.dtype.kind == "i"
    assert fitness == [{0: 1.0, 2: 2.0, 5: 3.0, 9: 4.0}, {2: 5.0, 3: 6.0, 9: 7.0}]


def test_a_metric_finite_in_one_group_only_gets_no_rank_test(tmp_path):
    """A grid group and a CVT group, compared as asked: the reach fill (grids only) is nan for the
    CVT runs, so that pair has no test for it, while the QD score, finite in both, has one."""
    grid = [run(tmp_path, f"g{i}", [0, 1, 4 + i], [1.0, 2.0, 3.0], qd=float(i)) for i in range(2)]
    cvt = [run(tmp_path, f"c{i}", [0, 1, 4 + i], [1.0, 2.0, 3.0], qd=float(5 + i), container=CVT) for i in range(2)]
    s = gr.summarise({"grid": grid, "cvt": cvt}, allow_mismatch=True)
    assert s["groups"]["cvt"]["summary"]["reach_fill"] is None
    assert s["groups"]["grid"]["summary"]["reach_fill"] is not None
    test = s["tests"][0]
    assert test["reach_fill"] is None and test["qd_score"]["u"] == 0.0


def test_mismatched_groups_are_refused_by_default_and_the_flags_named(tmp_path):
    a = [run(tmp_path, f"a{i}", [0], [1.0]) for i in range(2)]
    b = [run(tmp_path, f"b{i}", [0], [1.0], budget={"generations": 9}) for i in range(2)]
    groups = {"a": a, "b": b}
    message = (f"compare: groups 'a' and 'b': {a[0]} and {b[0]} differ in budget.generations (2 against 9); "
               "groups are compared on one container and budget (AT compares runs of different budgets at "
               "generation G; ALLOW to compare anyway)")
    for call in (lambda: gr.summarise(groups, flags=("ALLOW", "AT")),
                 lambda: gr.compare_groups(groups, tmp_path, flags=("ALLOW", "AT"))):
        with pytest.raises(UserError) as e:
            call()
        assert str(e.value) == message
    with pytest.raises(UserError, match=r"\(--generation G compares .* --allow-mismatch to compare anyway\)$"):
        gr.summarise(groups)
    # read at a generation both reached, the budgets may differ
    s = gr.summarise(groups, generation=1)
    assert s["mismatch"] == [] and s["generation"] == 1


def test_runs_of_two_containers_name_every_key_that_differs(tmp_path):
    a = run(tmp_path, "a", [0], [1.0])
    b = run(tmp_path, "b", [0], [1.0], container={"type": "grid", "shape": [2, 8], "bounds": [[0.0, 2.0], [0.0, 1.0]]})
    with pytest.raises(UserError) as e:
        gr.check_groups({"x": [a], "y": [b]})
    assert str(e.value).startswith(
        f"compare: groups 'x' and 'y': {a} and {b} differ in container.shape ([4, 4] against [2, 8]), "
        "container.bounds ([[0.0, 1.0], [0.0, 1.0]] against [[0.0, 2.0], [0.0, 1.0]]); ")


def test_a_run_given_twice_is_named_with_its_groups(tmp_path):
    a = run(tmp_path, "a", [0], [1.0])
    b = run(tmp_path, "b", [0], [1.0])
    with pytest.raises(UserError) as e:
        gr.check_runs_once({"x": [a, b, a]})
    assert str(e.value) == (f"compare: {a} is given twice in group 'x'; a run counts once over all groups "
                            "(a group's seeds are different runs)")
    with pytest.raises(UserError) as e:
        gr.check_runs_once({"x": [a], "y": [b, a]})
    assert str(e.value) == (f"compare: {a} is given in group 'x' and in group 'y'; a run counts once over all "
                            "groups (a group's seeds are different runs)")


def test_a_folder_that_is_no_complete_run_is_named_by_compare(tmp_path):
    partial = run(tmp_path, "partial", [0], [1.0], status="running")
    for call in (lambda: gr.finals([partial]), lambda: gr.shared_cells([partial])):
        with pytest.raises(UserError) as e:
            call()
        assert str(e.value).startswith(f"compare: {partial} is not a complete run (status: running)")


def test_a_group_read_at_a_generation_a_run_lacks_names_the_run(tmp_path):
    a = run(tmp_path, "a", [0], [1.0])
    with pytest.raises(UserError) as e:
        gr.group_curve([a], "size", "median", 7)
    assert str(e.value) == f"compare: {a} has no generation 7 (it ran generations 0-2)"


def test_labels_and_folders_as_the_command_line_gives_them(tmp_path):
    """LABEL=PATH splits at the first '=' (a path may hold one); a run folder is one run even when
    run folders sit inside it, with or without a label."""
    outer = run(tmp_path / "x=1", "outer", [0], [1.0])
    inner = run(outer, "inner", [0], [1.0])  # a run folder inside a run folder
    assert gr.parse_groups([f"g={outer}"]) == {"g": [outer]}
    assert gr.parse_groups([str(outer)]) == {"outer": [outer]}
    plain = run(tmp_path / "y=2", "r", [0], [1.0])
    assert gr.parse_groups([f"lab={plain.parent}"]) == {"lab": [plain]}
    assert inner.is_dir()


def test_the_interval_of_one_value_is_nan_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        one = gr.interval(np.array([3.0]))
    assert one["n"] == 1 and one["mean"] == 3.0 and one["median"] == 3.0
    assert np.isnan(one["low"]) and np.isnan(one["high"])
    ints = gr.interval([1, 2])  # whole numbers (sizes) as floats: mean 1.5, t(0.975, 1) s / sqrt 2
    assert ints["mean"] == 1.5 and ints["high"] - ints["mean"] == pytest.approx(12.706204736174707 * 0.5, rel=1e-9)


def test_the_comparisons_text_json_and_figures_as_written(tmp_path, monkeypatch):
    """The rank-test paragraph and the blank lines between parts word for word, comparison.json
    indented by one space, one axes per figure with a grid at alpha 0.3 and bands without edges
    in their line's colour, drawn with the statistic and generation asked for."""
    figures = []
    monkeypatch.setattr("qdframe.analysis.report._save", lambda fig, path: figures.append((fig, path)) or path)
    sizes = [(1, 2, 9), (2, 4, 9), (6, 12, 9)]  # generations 0-2 of A's runs: medians 2, 4; means 3, 6
    a = [fake_run(tmp_path / f"a{i}", [{"size": s0, "coverage": 0.1}, {"size": s1, "coverage": 0.2},
                                       {"size": s2, "coverage": 0.3}], slots=[0, 1])
         for i, (s0, s1, s2) in enumerate(sizes)]
    b = [fake_run(tmp_path / f"b{i}", [{"size": 5, "coverage": 0.1}, {"size": 6 + i, "coverage": 0.3},
                                       {"size": 7, "coverage": 0.4}], slots=[1, 2]) for i in range(2)]
    out = tmp_path / "out"
    out.mkdir()
    table, _ = gr.compare_groups({"A": a, "B": b}, out, "mean", generation=1)
    lines = table.splitlines()
    at = lines.index("Mean fitness on shared cells: n/a (given where every run is a grid run of one shape and "
                     "bounds, read at its end).")
    assert lines[at - 1] == "" and lines[at + 1] == ""
    assert lines[at + 2] == (
        "Two-sided Mann-Whitney U test between groups: U of the first group, p-value, A12 (the chance that a run "
        "of the first scores higher; 0.5: no difference), and the smallest p the exact test can give at the two "
        "groups' sizes, 2 / C(n1 + n2, n1), reached only when every run of one group is above every run of the "
        "other (values with ties are tested by scipy's normal approximation instead, which that bound does not "
        "limit).")
    assert lines[at + 3] == "" and lines[at + 4].startswith("| groups | size |")
    assert lines[-2] == "" and lines[-1].startswith("p cannot go below 0.2 with 3 against 2 runs")
    text = (out / "comparison.json").read_text()
    assert text == json.dumps(json.loads(text), indent=1)
    size = next(fig for fig, p in figures if p.name == "compare-size.png")
    assert len(size.axes) == 1
    ax = size.axes[0]
    assert ax.xaxis.get_gridlines()[0].get_visible() and ax.xaxis.get_gridlines()[0].get_alpha() == 0.3
    for line, band in zip(ax.lines, ax.collections):
        assert list(band.get_linewidths()) == [0.0]
    # the mean of group A's sizes at generations 0 and 1 only (generation 1 asked): 3 and 6
    np.testing.assert_allclose(ax.lines[0].get_xdata(), [10, 20])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [3.0, 6.0])
    figures.clear()
    gr.compare_groups({"A": a, "B": b}, out, generation=1)  # the median by default: 2 and 4
    ax = next(fig for fig, p in figures if p.name == "compare-size.png").axes[0]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [2.0, 4.0])


def test_runs_that_share_no_cell_say_so_in_the_table(tmp_path):
    a = run(tmp_path, "a", [0, 1], [1.0, 2.0])
    b = run(tmp_path, "b", [2, 3], [1.0, 2.0])
    cells, _ = gr.shared_cells([a, b])
    assert cells.size == 0 and cells.dtype.kind == "i"  # an index array, even empty
    out = tmp_path / "out"
    out.mkdir()
    table, _ = gr.compare_groups({"A": [a], "B": [b]}, out)
    assert "Mean fitness on shared cells: n/a (no cell is filled by every run)." in table.splitlines()


def test_null_bounds_of_two_tasks_of_other_ranges_differ(tmp_path):
    """Both grids' bounds null, tasks of other descriptor ranges (the sphere's is +-bound dim / 2):
    the cells cover other regions, so the groups differ in container.bounds."""
    null = {"type": "grid", "shape": [4, 4], "bounds": None}
    a = run(tmp_path, "a", [0], [1.0], container=null, task={"type": "sphere", "dim": 4, "bound": 0.5})
    b = run(tmp_path, "b", [0], [1.0], container=null, task={"type": "sphere", "dim": 4, "bound": 1.0})
    assert gr.check_groups({"A": [a], "B": [b]}, allow_mismatch=True) == [
        f"groups 'A' and 'B': {a} and {b} differ in container.bounds ([[-1.0, 1.0], [-1.0, 1.0]] against "
        "[[-2.0, 2.0], [-2.0, 2.0]])"]
