"""The statistics every study table rests on (qdframe/analysis/groups.py, qdframe/runs/metrics.py and the
comparison of qdframe/analysis/report.py), each against an oracle written here: scipy's own functions
(t.interval, mannwhitneyu), numpy's percentiles, values counted or computed by hand for small
samples, a brute-force set intersection over the runs' archives, and a convex hull found by
brute force (Andrew's monotone chain, or a convex-combination test by linear programming).

The runs are run folders written here (recipe, run.json, metrics rows, final container), so each
figure read from them is known exactly."""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib.colors
import matplotlib.image
import numpy as np
import pytest
import yaml
from scipy import optimize, stats

from qdframe.storage import checkpoint
from qdframe.analysis import groups as gr
from qdframe.errors import UserError
from qdframe.runs.metrics import COLUMNS, MetricsFile, measure, reach_fill
from qdframe.storage.results import RunDir

GRID = {"type": "grid", "shape": [4, 4], "bounds": [[0.0, 1.0], [0.0, 1.0]]}


def fake_run(path: Path, values: list[dict], *, slots=(), fitness=None, container=None, task=None,
             budget=None, inputs=None, status="complete") -> Path:
    """A complete run folder: values[g] holds generation g's metrics (the others 0), and the final
    container holds members in ``slots`` (flat cells of a grid) with ``fitness``."""
    run = RunDir(path)
    run.path.mkdir(parents=True)
    container = dict(GRID if container is None else container)
    recipe = {"name": path.name, "plugins": [], "task": task or {"type": "sphere", "dim": 4},
              "container": container, "budget": budget or {"generations": len(values) - 1}}
    if inputs is not None:
        recipe["inputs"] = inputs
    run.recipe.write_text(yaml.safe_dump(recipe))
    run.status.write_text(json.dumps({"status": status}))
    metrics = MetricsFile(run.metrics("csv"), "csv")
    for g, row in enumerate(values):
        metrics.append({**{k: 0 for k in COLUMNS}, "generation": g, "evaluations": 10 * (g + 1), **row})
    capacity = int(np.prod(container["shape"])) if "shape" in container else int(container["cells"])
    slots = np.asarray(slots, dtype=int)
    occupied = np.zeros(capacity, dtype=bool)
    occupied[slots] = True
    fit = np.full(capacity, np.nan)
    fit[slots] = np.zeros(len(slots)) if fitness is None else fitness
    checkpoint.save(run.final, {}, {"container/occupied": occupied, "container/fitness": fit,
                                    "container/descriptor": np.zeros((capacity, 2)),
                                    "container/genome": np.zeros((capacity, 2))})
    return run.path


def rows(*columns, **constant) -> list[dict]:
    """Metric rows from columns of (key, [value per generation])."""
    n = len(columns[0][1])
    return [{**constant, **{k: v[g] for k, v in columns}} for g in range(n)]


def final_rows(size, coverage, qd, mean, generations=2):
    """Rows whose last generation has the given figures (earlier ones: 0)."""
    early = [{"size": 0, "coverage": 0.0, "qd_score": 0.0, "mean_fitness": 0.0}] * generations
    return early + [{"size": size, "coverage": coverage, "qd_score": qd, "mean_fitness": mean}]


# -- intervals -----------------------------------------------------------------------------------
def test_interval_of_four_values_by_hand():
    """[1, 2, 3, 4]: linear-interpolation quartiles 1.75 and 3.25, mean 2.5, s^2 = 5/3, the
    half-width t(0.975, 3) * s / 2 = 3.18244630528 * 1.29099444874 / 2."""
    s = gr.interval(np.array([4.0, 1.0, 3.0, 2.0]))
    half = 3.1824463052837078 * math.sqrt(5 / 3) / 2
    assert s["n"] == 4
    assert (s["median"], s["q1"], s["q3"], s["mean"]) == (2.5, 1.75, 3.25, 2.5)
    assert s["low"] == pytest.approx(2.5 - half, rel=1e-12) and s["high"] == pytest.approx(2.5 + half, rel=1e-12)
    assert s["low"] == pytest.approx(0.44573974, abs=1e-8) and s["high"] == pytest.approx(4.55426026, abs=1e-8)


def test_interval_of_two_values_and_of_one():
    """Two values: the t-interval with 1 degree of freedom (12.7062 * s / sqrt 2, s = sqrt 2 for
    [1, 3]); one value: the value, and no interval (nan)."""
    s = gr.interval([1.0, 3.0])
    assert (s["n"], s["median"], s["q1"], s["q3"], s["mean"]) == (2, 2.0, 1.5, 2.5, 2.0)
    assert s["low"] == pytest.approx(2.0 - 12.706204736174694, rel=1e-12)
    assert s["high"] == pytest.approx(2.0 + 12.706204736174694, rel=1e-12)
    one = gr.interval([7.25])
    assert (one["n"], one["median"], one["q1"], one["q3"], one["mean"]) == (1, 7.25, 7.25, 7.25, 7.25)
    assert math.isnan(one["low"]) and math.isnan(one["high"])
    assert all(type(one[k]) is float for k in ("median", "q1", "q3", "mean")) and type(one["n"]) is int


@pytest.mark.parametrize("n", [3, 5, 8, 13])
def test_interval_is_scipys_t_interval_and_numpys_linear_percentiles(n):
    v = np.random.default_rng(n).normal(10.0, 3.0, n)
    s = gr.interval(v)
    low, high = stats.t.interval(0.95, n - 1, loc=v.mean(), scale=stats.sem(v))
    assert s["low"] == pytest.approx(low, rel=1e-12) and s["high"] == pytest.approx(high, rel=1e-12)
    q1, med, q3 = np.percentile(v, [25, 50, 75], method="linear")
    assert (s["q1"], s["median"], s["q3"]) == pytest.approx((q1, med, q3), rel=1e-15)
    assert s["mean"] == pytest.approx(np.mean(v), rel=1e-15) and s["n"] == n


# -- the rank test -------------------------------------------------------------------------------
def test_rank_test_of_three_against_three_counted_by_hand():
    """[1, 2, 3] against [2, 4, 5]: of the 9 pairs the first wins one (3 > 2) and ties one (2 = 2):
    U = 1.5, A12 = 1.5 / 9. With the tie scipy uses the normal approximation: sigma^2 = 9 / 12 *
    (7 - 6 / 30) = 5.1, z = (7.5 - 4.5 - 0.5) / sigma, p = 2 (1 - Phi(z))."""
    t = gr.rank_test(np.array([1.0, 2.0, 3.0]), np.array([2.0, 4.0, 5.0]))
    assert t["u"] == 1.5 and t["a12"] == pytest.approx(1 / 6, rel=1e-12)
    z = 2.5 / math.sqrt(5.1)
    assert t["p"] == pytest.approx(math.erfc(z / math.sqrt(2)), rel=1e-9)
    assert t["p"] == pytest.approx(0.26828588367711736, rel=1e-9)
    back = gr.rank_test(np.array([2.0, 4.0, 5.0]), np.array([1.0, 2.0, 3.0]))  # U of the first group
    assert back["u"] == 7.5 and back["a12"] == pytest.approx(5 / 6, rel=1e-12) and back["p"] == pytest.approx(t["p"])


@pytest.mark.parametrize("a, b, p", [([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], 2 / 20), ([1.0, 2.0], [3.0, 4.0, 5.0], 2 / 10),
                                     ([5.0, 1.0, 9.0, 3.0], [2.0, 8.0, 4.0, 6.0, 7.0], None)])
def test_rank_test_against_scipys_exact_test_and_pair_counts(a, b, p):
    """No ties: scipy's exact two-sided p; separated samples: the two extreme of C(n1 + n2, n1)
    equally likely rank splits. A12 = the share of pairs the first group wins, for unequal sizes."""
    t = gr.rank_test(np.array(a), np.array(b))
    exact = stats.mannwhitneyu(a, b, alternative="two-sided", method="exact")
    wins = sum(x > y for x in a for y in b)
    assert t["u"] == wins == exact.statistic and t["a12"] == pytest.approx(wins / (len(a) * len(b)), rel=1e-12)
    assert t["p"] == pytest.approx(exact.pvalue if p is None else p, rel=1e-12)
    assert all(type(t[k]) is float for k in ("u", "p", "a12"))


def test_p_floor_never_above_one():
    """A p-value is at most 1: groups of one run each (2 / C(2, 1) = 1) and an empty group."""
    assert gr.p_floor(1, 1) == 1.0 and gr.p_floor(3, 0) == 1.0 and gr.p_floor(0, 0) == 1.0
    assert gr.p_floor(2, 1) == pytest.approx(2 / 3, rel=1e-12) and gr.p_floor(4, 4) == pytest.approx(2 / 70, rel=1e-12)


# -- the table cells -------------------------------------------------------------------------------
def test_table_cells_written_out():
    summary = gr.interval([1.0, 2.0, 3.0, 4.0])
    assert gr.cell(summary, ".2f") == "2.50 [1.75, 3.25]; 2.50 (0.45 to 4.55)"
    assert gr.cell(summary, ".1f", 100.0) == "250.0 [175.0, 325.0]; 250.0 (44.6 to 455.4)"
    assert gr.cell(gr.interval([0.123456]), ".3g", 100.0) == "12.3"  # one run: the value alone
    assert gr.cell(None, ".2f") == "n/a"
    assert gr.rank_cell({"u": 1.5, "p": 0.26828588, "a12": 1 / 6}) == "U 1.5, p 0.268, A12 0.17"
    assert gr.rank_cell(None) == "n/a"


# -- finals, shared cells, curves ------------------------------------------------------------------
def hull_count(points: np.ndarray, shape: tuple) -> int:
    """Cells of a 2-D grid inside or on the convex hull of points (cell coordinates): Andrew's
    monotone chain, then a cell is in when it is left of or on every edge."""
    pts = sorted(set(map(tuple, points.tolist())))
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])  # noqa: E731

    def chain(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    hull = chain(pts) + chain(pts[::-1])
    (x0, y0), (x1, y1) = np.min(points, axis=0), np.max(points, axis=0)  # the cells outside: out
    count = 0
    for c in np.ndindex(int(x1 - x0) + 1, int(y1 - y0) + 1):
        c = (c[0] + x0, c[1] + y0)
        count += all(cross(hull[i], hull[(i + 1) % len(hull)], c) >= 0 for i in range(len(hull)))
    return count


def in_hull_lp(points: np.ndarray, c) -> bool:
    """c is a convex combination of points (a linear programme's feasibility, any dimension)."""
    n = len(points)
    res = optimize.linprog(np.zeros(n), A_eq=np.vstack([points.T, np.ones(n)]), b_eq=[*c, 1.0],
                           bounds=[(0, None)] * n, method="highs")
    return res.status == 0


@pytest.mark.parametrize("shape, slots", [((4, 4), [0, 3, 12, 5]), ((5, 6), [1, 8, 14, 27, 20, 9]),
                                          ((6, 6), [0, 5, 30, 7, 14])])
def test_reach_fill_is_filled_cells_over_a_brute_force_hull_count(shape, slots):
    """Filled cells over the cells of their convex hull (cells on an edge count as inside)."""
    filled = np.column_stack(np.unravel_index(slots, shape))
    inside = hull_count(filled, shape)
    assert inside == sum(in_hull_lp(filled.astype(float), c) for c in np.ndindex(*shape))
    assert reach_fill(np.array(slots), shape) == pytest.approx(len(slots) / inside, rel=1e-12)


def test_reach_fill_of_a_triangle_counts_its_edge_cells():
    """The triangle (0, 0), (4, 0), (0, 4) of a 5 x 5 grid holds 15 cells, 5 of them on its long
    edge; its three corners filled read 3 / 15."""
    shape = (5, 5)
    corners = [np.ravel_multi_index(c, shape) for c in ((0, 0), (4, 0), (0, 4))]
    assert reach_fill(np.array(corners), shape) == pytest.approx(3 / 15, rel=1e-12)


def test_reach_fill_counts_the_cells_on_a_thin_triangles_edges():
    """A thin triangle whose edges pass exactly through cells of a 235 x 302 grid: 11 cells in or
    on it (integer cross products), one of which Qhull's default tolerance (100 eps) leaves out."""
    corners = np.array([[157, 117], [199, 154], [110, 76]])
    shape = (235, 302)
    assert hull_count(corners, shape) == 11
    assert reach_fill(np.ravel_multi_index(corners.T, shape), shape) == pytest.approx(3 / 11, rel=1e-12)


def test_reach_fill_reads_slots_given_as_floats():
    """Flat indices read back from a CSV or JSON file are floats: the same cells."""
    assert reach_fill([0.0, 3.0, 12.0, 15.0, 5.0], (4, 4)) == pytest.approx(5 / 16, rel=1e-12)
    assert np.isnan(reach_fill([0.0], (4, 4)))


def test_reach_fill_in_three_dimensions_against_a_linear_programme():
    shape = (3, 4, 3)
    slots = [0, 11, 35, 26, 17, 13]
    filled = np.column_stack(np.unravel_index(slots, shape)).astype(float)
    inside = sum(in_hull_lp(filled, c) for c in np.ndindex(*shape))
    assert reach_fill(np.array(slots), shape) == pytest.approx(len(slots) / inside, rel=1e-12)
    assert np.isnan(reach_fill(np.array([0, 1, 3, 4]), (3, 3, 3)))  # one plane: no volume


def test_finals_at_the_end_and_at_a_generation(tmp_path):
    """A run's figures at its last row, or at the row of ``generation``; reach fill (the brute-force
    hull count) only for a run that ends there."""
    slots = [0, 3, 12, 5]
    fill = len(slots) / hull_count(np.column_stack(np.unravel_index(slots, (4, 4))), (4, 4))
    size = ("size", [1, 2, 3, 4])
    a = fake_run(tmp_path / "a", rows(size, ("coverage", [0.1, 0.2, 0.3, 0.4]), ("qd_score", [1.0, 2.0, 3.0, 4.5]),
                                      ("mean_fitness", [0.5, 0.6, 0.7, 0.8])), slots=slots)
    b = fake_run(tmp_path / "b", rows(("size", [5, 6, 7]), ("coverage", [0.5, 0.6, 0.7]), ("qd_score", [5.0, 6.0, 7.5]),
                                      ("mean_fitness", [0.9, 1.0, 1.1])), slots=slots[:3] + [15])
    fb = 4 / hull_count(np.column_stack(np.unravel_index(slots[:3] + [15], (4, 4))), (4, 4))
    end = gr.finals([a, b])
    assert set(end) == {"size", "coverage", "reach_fill", "qd_score", "mean_fitness"}
    assert end["size"].tolist() == [4.0, 7.0] and end["coverage"].tolist() == [0.4, 0.7]
    assert end["qd_score"].tolist() == [4.5, 7.5] and end["mean_fitness"].tolist() == [0.8, 1.1]
    assert end["reach_fill"].tolist() == pytest.approx([fill, fb], rel=1e-12)
    at2 = gr.finals([a, b], 2)
    assert at2["size"].tolist() == [3.0, 7.0] and at2["qd_score"].tolist() == [3.0, 7.5]
    assert math.isnan(at2["reach_fill"][0]) and at2["reach_fill"][1] == pytest.approx(fb, rel=1e-12)
    at0 = gr.finals([a, b], 0)
    assert at0["size"].tolist() == [1.0, 5.0] and np.isnan(at0["reach_fill"]).all()
    with pytest.raises(UserError) as e:
        gr.finals([a, b], 3)
    assert str(e.value) == f"compare: {b} has no generation 3 (it ran generations 0-2)"
    with pytest.raises(UserError) as e:
        gr.finals([a], -1)  # before the first row
    assert str(e.value) == f"compare: {a} has no generation -1 (it ran generations 0-3)"


def test_a_cvt_run_has_no_reach_fill(tmp_path):
    cvt = fake_run(tmp_path / "cvt", final_rows(3, 0.5, 1.0, 0.2), slots=[0, 1, 2],
                   container={"type": "cvt", "cells": 3, "bounds": [[0, 1], [0, 1]]})
    assert np.isnan(gr.finals([cvt])["reach_fill"]).all()


SHARED = {"a1": ([0, 1, 2, 5, 6, 9], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
          "a2": ([1, 2, 5, 9, 10], [10.0, 20.0, 30.0, 40.0, 50.0]),
          "b1": ([0, 1, 2, 3, 5, 9, 15], [7.0, 8.0, 9.0, 1.0, 2.0, 3.0, 4.0]),
          "b2": ([1, 2, 4, 5, 9], [0.5, 1.5, 2.5, 3.5, 4.5])}


def shared_runs(tmp_path, **kw):
    return {name: fake_run(tmp_path / name, final_rows(len(s), len(s) / 16, sum(f), float(np.mean(f))),
                           slots=s, fitness=f, **kw) for name, (s, f) in SHARED.items()}


def test_shared_cells_are_the_intersection_of_the_archives(tmp_path):
    runs = shared_runs(tmp_path)
    brute = set(range(16))
    for s, _ in SHARED.values():
        brute &= set(s)
    cells, fitness = gr.shared_cells(list(runs.values()))
    assert cells.tolist() == sorted(brute) == [1, 2, 5, 9] and cells.dtype.kind == "i"
    assert fitness == [dict(zip(s, f)) for s, f in SHARED.values()]
    assert gr.shared_cells([runs["a1"]])[0].tolist() == SHARED["a1"][0]  # one run: all its cells


def test_summary_shared_fitness_is_each_runs_mean_on_the_shared_cells(tmp_path):
    """Each run's mean fitness over cells 1, 2, 5, 9 (the brute-force intersection), in the order
    of the groups' runs; the rank test on those means (3.75, 25 against 5.5, 2.5: a wins 3 pairs of
    4; of the 6 equally likely rank splits of 2 against 2, U is 0, 1, 2, 2, 3, 4: p = P(|U - 2| >= 1)
    = 4 / 6)."""
    runs = shared_runs(tmp_path)
    summary = gr.summarise({"a": [runs["a1"], runs["a2"]], "b": [runs["b1"], runs["b2"]]})
    expected = {"a": [np.mean([2.0, 3.0, 4.0, 6.0]), np.mean([10.0, 20.0, 30.0, 40.0])],
                "b": [np.mean([8.0, 9.0, 2.0, 3.0]), np.mean([0.5, 1.5, 3.5, 4.5])]}
    assert summary["shared_cells"] == 4
    for label, means in expected.items():
        assert summary["groups"][label]["values"]["shared_fitness"] == pytest.approx(means, rel=1e-12)
        assert summary["groups"][label]["summary"]["shared_fitness"]["median"] == pytest.approx(np.median(means))
    test = summary["tests"][0]
    assert test["shared_fitness"]["u"] == 3.0 and test["shared_fitness"]["a12"] == 0.75
    assert test["shared_fitness"]["p"] == pytest.approx(4 / 6, rel=1e-12)
    assert test["p_floor"] == pytest.approx(2 / 6, rel=1e-12)
    assert summary["warnings"] == ["Warning: only 4 cells are filled by every run; a mean over so few cells is noisy."]


@pytest.mark.parametrize("change", ["type", "shape", "bounds", "task", "generation"])
def test_shared_cells_only_on_one_grid_read_at_its_end(tmp_path, change):
    """No shared cells (None) for a run on another container, grid shape or bounds, for null
    bounds of another task, or read before its end."""
    runs = list(shared_runs(tmp_path).values())
    other = {"type": dict(container={"type": "cvt", "cells": 16, "bounds": [[0, 1], [0, 1]]}),
             "shape": dict(container={**GRID, "shape": [16, 1]}),
             "bounds": dict(container={**GRID, "bounds": [[0, 2], [0, 1]]}),
             "task": dict(container={**GRID, "bounds": None}, task={"type": "sphere", "dim": 6}),
             "generation": {}}[change]
    if change == "task":  # the same task with null bounds on both: the same grid
        same = [fake_run(tmp_path / f"n{i}", final_rows(2, 0.1, 1.0, 0.5), slots=[1, 2], fitness=[1.0, 2.0],
                         container={**GRID, "bounds": None}) for i in (1, 2)]
        assert gr.shared_cells(same)[0].tolist() == [1, 2]
        runs = same
    odd = fake_run(tmp_path / "odd", final_rows(2, 0.1, 1.0, 0.5, generations=3 if change == "generation" else 2),
                   slots=[1, 2], fitness=[1.0, 2.0], **other)
    for order in (runs + [odd], [odd] + runs):
        assert gr.shared_cells(order, 2 if change == "generation" else None) == (None, [])


def test_no_shared_cell_and_exactly_thirty(tmp_path):
    """No cell filled by every run: the mean is nan (n/a, no test) and no warning; 30 shared cells:
    no warning (fewer than 30 is noisy), 29: one."""
    big = {"type": "grid", "shape": [64], "bounds": [[0.0, 1.0]]}  # one dimension: no hull to find
    apart = [fake_run(tmp_path / f"apart{i}", final_rows(2, 0.1, 1.0, 0.5), slots=[2 * i, 2 * i + 1],
                      fitness=[1.0, 2.0], container=big) for i in range(4)]
    s = gr.summarise({"A": apart[:2], "B": apart[2:]})
    assert s["shared_cells"] == 0 and s["warnings"] == []
    assert s["groups"]["A"]["summary"]["shared_fitness"] is None and s["tests"][0]["shared_fitness"] is None
    assert np.isnan(s["groups"]["A"]["values"]["shared_fitness"]).all()
    for n, warned in ((30, False), (29, True)):
        common = list(range(n))
        runs = [fake_run(tmp_path / f"c{n}_{i}", final_rows(n + 1, 0.5, 1.0, 0.5), slots=common + [40 + i],
                         fitness=np.arange(n + 1.0), container=big) for i in range(4)]
        s = gr.summarise({"A": runs[:2], "B": runs[2:]})
        assert s["shared_cells"] == n
        assert s["warnings"] == ([f"Warning: only {n} cells are filled by every run; a mean over so few "
                                  "cells is noisy."] if warned else [])


def curve_runs(tmp_path):
    """Three runs of 4, 5 and 4 generations (the middle one longer), coverage values chosen."""
    cov = [[0.1, 0.3, 0.35, 0.4], [0.2, 0.25, 0.5, 0.55, 0.9], [0.05, 0.4, 0.45, 0.7]]
    return [fake_run(tmp_path / f"c{i}", rows(("coverage", c), ("size", [3 * i + g for g in range(len(c))])),
                     slots=[0, 5, 10]) for i, c in enumerate(cov)], cov


def test_group_curve_median_and_quartiles_per_evaluation(tmp_path):
    """Cut to the shortest run; at each evaluation the median and quartiles of the runs' values
    (numpy's percentiles, written out for the first column)."""
    folders, cov = curve_runs(tmp_path)
    x, centre, low, high = gr.group_curve(folders, "coverage", "median")
    values = np.array([c[:4] for c in cov])
    assert x.tolist() == [10.0, 20.0, 30.0, 40.0]
    assert centre.tolist() == np.median(values, axis=0).tolist()
    assert low.tolist() == np.percentile(values, 25, axis=0).tolist()
    assert high.tolist() == np.percentile(values, 75, axis=0).tolist()
    assert (centre[0], low[0], high[0]) == pytest.approx((0.1, 0.075, 0.15), rel=1e-12)  # of 0.05, 0.1, 0.2
    x, centre, _, _ = gr.group_curve(folders, "size", "median", 2)
    assert x.tolist() == [10.0, 20.0, 30.0] and centre.tolist() == [3.0, 4.0, 5.0]


def test_group_curve_mean_and_scipys_t_interval(tmp_path):
    folders, cov = curve_runs(tmp_path)
    x, centre, low, high = gr.group_curve(folders, "coverage", "mean")
    values = np.array([c[:4] for c in cov])
    lo, hi = stats.t.interval(0.95, 2, loc=values.mean(axis=0), scale=stats.sem(values, axis=0))
    np.testing.assert_allclose(centre, values.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(low, lo, rtol=1e-12)
    np.testing.assert_allclose(high, hi, rtol=1e-12)
    x, centre, low, high = gr.group_curve(folders[1:2], "coverage", "mean")  # one run: no band
    assert centre.tolist() == low.tolist() == high.tolist() == cov[1] and len(x) == 5


# -- what may be compared --------------------------------------------------------------------------
def settings_runs(tmp_path, specs: dict) -> dict:
    """name -> a small run folder with the recipe parts given (task, container, budget, inputs)."""
    return {name: fake_run(tmp_path / name, final_rows(1, 0.1, 1.0, 1.0), slots=[0], fitness=[1.0], **kw)
            for name, kw in specs.items()}


def refusal(groups, *args, **kw) -> str:
    with pytest.raises(UserError) as e:
        gr.check_groups(groups, *args, **kw)
    return str(e.value)


def test_a_third_run_that_differs_is_named(tmp_path):
    r = settings_runs(tmp_path, {"r1": {}, "r2": {}, "r3": dict(task={"type": "sphere", "dim": 4, "bound": 2.0})})
    assert refusal({"A": [r["r1"], r["r2"], r["r3"]]}) == (
        f"compare: group 'A': {r['r1']} and {r['r3']} differ in task.bound (null against 2.0); a group pools "
        "seeds of one setting (--allow-mismatch to compare anyway)")
    lines = gr.check_groups({"A": [r["r1"], r["r2"], r["r3"]]}, allow_mismatch=True)
    assert lines == [f"group 'A': {r['r1']} and {r['r3']} differ in task.bound (null against 2.0)"]
    assert gr.check_groups({"A": [r["r1"], r["r2"]], "B": [r["r3"]]}) == []  # groups may differ in task


def test_every_difference_is_listed_types_alone(tmp_path):
    """Several keys that differ, one line; a component of another type: its type only; the
    flags named are the caller's."""
    r = settings_runs(tmp_path, {
        "r1": dict(task={"type": "sphere", "dim": 4}, budget={"generations": 2, "evaluations": None}),
        "r2": dict(task={"type": "sphere", "dim": 6, "bound": 1.0}, budget={"generations": 3}),
        "r3": dict(task={"type": "rastrigin", "dim": 6}),
        "r4": dict(container={"type": "cvt", "cells": 16, "bounds": [[0, 1], [0, 1]]})})
    assert refusal({"A": [r["r1"], r["r2"]]}, flags=("--waive", "--at G")) == (
        f"compare: group 'A': {r['r1']} and {r['r2']} differ in task.dim (4 against 6), task.bound (null against "
        "1.0), budget.generations (2 against 3); a group pools seeds of one setting (--at G compares runs of "
        "different budgets at generation G; --waive to compare anyway)")
    assert refusal({"A": [r["r1"], r["r3"]]}, generation=0) == (
        f"compare: group 'A': {r['r1']} and {r['r3']} differ in task.type (sphere against rastrigin); a group "
        "pools seeds of one setting (--allow-mismatch to compare anyway)")
    assert refusal({"A": [r["r1"]], "B": [r["r4"]]}, generation=0) == (
        f"compare: groups 'A' and 'B': {r['r1']} and {r['r4']} differ in container.type (grid against cvt); "
        "groups are compared on one container (--allow-mismatch to compare anyway)")


def test_groups_are_checked_against_the_first_group(tmp_path):
    """Across groups: each group's first run against the first group's first run; every
    mismatch listed when waived, in order."""
    r = settings_runs(tmp_path, {"a": {}, "b": {}, "c": dict(budget={"generations": 5}),
                                 "d": dict(container={**GRID, "shape": [2, 8]})})
    assert gr.check_groups({"A": [r["a"]], "B": [r["b"]]}) == []
    lines = gr.check_groups({"A": [r["a"]], "B": [r["b"]], "C": [r["c"]], "D": [r["d"]]}, allow_mismatch=True)
    assert lines == [f"groups 'A' and 'C': {r['a']} and {r['c']} differ in budget.generations (2 against 5)",
                     f"groups 'A' and 'D': {r['a']} and {r['d']} differ in container.shape ([4, 4] against [2, 8])"]
    assert gr.check_groups({"A": [r["a"]], "C": [r["c"]]}, generation=1) == []  # budgets may differ at G
    assert refusal({"A": [r["a"]], "C": [r["c"]]}) == (
        f"compare: groups 'A' and 'C': {r['a']} and {r['c']} differ in budget.generations (2 against 5); "
        "groups are compared on one container and budget (--generation G compares runs of different budgets "
        "at generation G; --allow-mismatch to compare anyway)")


def test_a_key_only_one_run_has_and_values_yaml_reads_as_dates(tmp_path):
    """A key the first run's task has and the other's lacks compares against null; a value YAML
    reads as a date is shown as written."""
    r = settings_runs(tmp_path, {"a": dict(task={"type": "sphere", "dim": 4, "note": "kept"}),
                                 "b": dict(task={"type": "sphere", "dim": 4}),
                                 "c": dict(task={"type": "sphere", "dim": 4, "note": [1, "x"]})})
    (r["c"] / "recipe.yaml").write_text((r["c"] / "recipe.yaml").read_text().replace("- x", "- 2024-01-02"))
    assert gr.check_groups({"A": [r["a"], r["b"]]}, allow_mismatch=True) == [
        f"group 'A': {r['a']} and {r['b']} differ in task.note (kept against null)"]
    assert gr.check_groups({"A": [r["a"], r["c"]]}, allow_mismatch=True) == [
        f"group 'A': {r['a']} and {r['c']} differ in task.note (kept against [1, \"2024-01-02\"])"]


def test_long_values_are_cut_in_the_message(tmp_path):
    """A value of more than 80 characters is shown as its first 77 and '...'; 80 in full."""
    at80, at81 = "x" * 80, "y" * 81
    r = settings_runs(tmp_path, {"a": dict(task={"type": "sphere", "dim": 4, "note": at80}),
                                 "b": dict(task={"type": "sphere", "dim": 4, "note": at81}),
                                 "c": dict(task={"type": "sphere", "dim": 4, "note": {"k": at80}})})
    assert refusal({"A": [r["a"], r["b"]]}).startswith(
        f"compare: group 'A': {r['a']} and {r['b']} differ in task.note ({at80} against {'y' * 77}...); ")
    shown = json.dumps({"k": at80})[:77] + "..."
    assert f"differ in task.note ({at80} against {shown}); " in refusal({"A": [r["a"], r["c"]]})


def test_input_folders_are_marked_not_compared(tmp_path):
    """A task parameter naming the run's input folder (a string, or a list of them) is not a
    difference; a list mixing input folders and other strings is compared item by item; an empty
    list is not a list of input folders."""
    r = settings_runs(tmp_path, {
        "one": dict(task={"type": "sphere", "dim": 4, "src": "/runs/x", "names": ["/runs/x", "keep"]},
                    inputs={"prev": "/runs/x"}),
        "two": dict(task={"type": "sphere", "dim": 4, "src": "/runs/y", "names": ["/runs/y", "keep"]},
                    inputs={"prev": "/runs/y", "none": None}),
        "lists": dict(task={"type": "sphere", "dim": 4, "src": ["/runs/p", "/runs/q"], "names": ["/runs/p", "keep"]},
                      inputs={"prev": ["/runs/p", "/runs/q"]}),
        "other": dict(task={"type": "sphere", "dim": 4, "src": "/runs/x", "names": ["/runs/x", "drop"]},
                      inputs={"prev": "/runs/z"}),
        "empty": dict(task={"type": "sphere", "dim": 4, "src": [], "names": ["/runs/w", "keep"]},
                      inputs={"prev": [], "other": "/runs/w"}),
    })
    assert gr.check_groups({"A": [r["one"], r["two"]]}) == []
    assert gr.check_groups({"A": [r["one"], r["other"]]}, allow_mismatch=True) == [
        f"group 'A': {r['one']} and {r['other']} differ in task.names ([\"<input folder>\", \"keep\"] against "
        "[\"/runs/x\", \"drop\"]), task.src (<input folder> against /runs/x)"]
    assert gr.check_groups({"A": [r["one"], r["lists"]]}, allow_mismatch=True) == [
        f"group 'A': {r['one']} and {r['lists']} differ in task.src (<input folder> against <input folders>)"]
    assert gr.check_groups({"A": [r["two"], r["empty"]]}, allow_mismatch=True) == [
        f"group 'A': {r['two']} and {r['empty']} differ in task.src (<input folder> against [])"]


def test_null_bounds_are_the_tasks_range_or_said_to_be(tmp_path):
    """Null bounds compare as the task's descriptor range, [-bound * dim / 2, ...] of the sphere;
    a task that cannot be built here is named instead; a container of another type: its type."""
    null = {**GRID, "bounds": None}
    r = settings_runs(tmp_path, {
        "null": dict(container=null, task={"type": "sphere", "dim": 4, "bound": 0.5}),
        "given": dict(container=GRID, task={"type": "sphere", "dim": 4, "bound": 0.5}),
        "wide": dict(container=GRID, task={"type": "sphere", "dim": 6, "bound": 1 / 3}),
        "unknown": dict(container=null, task={"type": "no_such_task"}),
        "null6": dict(container=null, task={"type": "sphere", "dim": 6, "bound": 1 / 3})})
    assert gr.check_groups({"A": [r["null"]], "B": [r["given"]]}, allow_mismatch=True) == [
        f"groups 'A' and 'B': {r['null']} and {r['given']} differ in container.bounds ([[-1.0, 1.0], [-1.0, 1.0]] "
        "against [[0.0, 1.0], [0.0, 1.0]])"]
    assert gr.check_groups({"A": [r["given"]], "B": [r["null"]]}, allow_mismatch=True) == [
        f"groups 'A' and 'B': {r['given']} and {r['null']} differ in container.bounds ([[0.0, 1.0], [0.0, 1.0]] "
        "against [[-1.0, 1.0], [-1.0, 1.0]])"]
    assert gr.check_groups({"A": [r["null"]], "B": [r["null6"]]}) == []  # the same range, from two tasks
    assert gr.check_groups({"A": [r["unknown"]], "B": [r["given"]]}, allow_mismatch=True) == [
        f"groups 'A' and 'B': {r['unknown']} and {r['given']} differ in container.bounds (the range of task "
        "{\"type\": \"no_such_task\"} against [[0.0, 1.0], [0.0, 1.0]])"]


def test_a_folder_twice_is_refused_before_anything_is_read(tmp_path):
    """The same folder twice: refused even where it is not a run (nothing is read first)."""
    ghost = tmp_path / "ghost"
    with pytest.raises(UserError) as e:
        gr.check_groups({"A": [ghost], "B": [tmp_path / "x" / ".." / "ghost"]}, allow_mismatch=True)
    assert str(e.value) == (f"compare: {tmp_path / 'x' / '..' / 'ghost'} is given in group 'A' and in group 'B'; "
                            "a run counts once over all groups (a group's seeds are different runs)")


# -- summarise and compare_groups ------------------------------------------------------------------
def test_a_folder_that_is_not_a_run_is_named_first(tmp_path):
    run = fake_run(tmp_path / "r1", final_rows(1, 0.1, 1.0, 1.0), slots=[0])
    (tmp_path / "plain").mkdir()
    (tmp_path / "plain" / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "sphere"}}))
    with pytest.raises(UserError) as e:
        gr.summarise({"A": [run], "B": [tmp_path / "plain"]})
    assert str(e.value) == f"{tmp_path / 'plain'}: not a qdframe run folder (no run.json)"


def test_warnings_of_what_differs_come_first_and_the_others_after(tmp_path):
    """Waived mismatches: one warning line each at the top of the table; few shared cells: a
    warning under the shared-cells line; several weak floors: one line, by group sizes."""
    a = [fake_run(tmp_path / f"a{i}", final_rows(2, 0.1, 1.0, 1.0), slots=[0, i + 1], fitness=[1.0, 2.0])
         for i in range(3)]
    b = [fake_run(tmp_path / f"b{i}", final_rows(2, 0.1, 1.0, 1.0), slots=[0, i + 5], fitness=[1.0, 2.0],
                  budget={"generations": 3}) for i in range(2)]
    c = [fake_run(tmp_path / f"c{i}", final_rows(2, 0.1, 1.0, 1.0), slots=[0, i + 9], fitness=[1.0, 2.0])
         for i in range(2)]
    table, _ = gr.compare_groups({"A": a, "B": b, "C": c}, tmp_path, allow_mismatch=True)
    lines = table.splitlines()
    what = f"groups 'A' and 'B': {a[0]} and {b[0]} differ in budget.generations (2 against 3)"
    assert lines[1:4] == ["", f"Warning: {what} (compared anyway, as asked).", ""]
    assert lines[4].startswith("| group | runs |")
    shared = lines.index("Mean fitness on shared cells: each run's mean over the 1 cells every run fills.")
    assert lines[shared + 1:shared + 3] == ["", "Warning: only 1 cells are filled by every run; a mean over so few "
                                                "cells is noisy."]
    assert [l[:13] for l in lines if l.startswith("| A vs") or l.startswith("| B vs")] == [
        "| A vs B | U ", "| A vs C | U ", "| B vs C | U "]
    assert lines[-1] == ("p cannot go below 0.33 with 2 against 2 runs; p cannot go below 0.2 with 3 against 2 runs: "
                         "no difference between such groups can reach p < 0.05, however large.")



def table_runs(tmp_path):
    """Group A: three runs, group B: two, group C: one, on the 4 x 4 grid (the values chosen)."""
    spec = {"a1": (4, 0.25, 10.0, 2.5, [0, 1, 2, 5]), "a2": (6, 0.375, 12.0, 2.0, [0, 1, 2, 5, 6, 9]),
            "a3": (5, 0.3125, 16.0, 3.2, [0, 1, 4, 5, 6]), "b1": (2, 0.125, 1.0, 0.5, [0, 6, 9]),
            "b2": (3, 0.1875, 3.0, 1.0, [0, 1, 5]), "c1": (7, 0.4375, 7.0, 1.0, [0, 1, 2, 3, 4, 5, 6])}
    return {name: fake_run(tmp_path / name, final_rows(size, cov, qd, mean), slots=slots,
                           fitness=np.arange(1.0, len(slots) + 1))
            for name, (size, cov, qd, mean, slots) in spec.items()}, spec


def test_summary_figures_and_tests(tmp_path):
    """The JSON summary: each group's values per run, their interval, and the rank test between
    each pair of groups of two runs or more (A against B here; C has one run)."""
    runs, spec = table_runs(tmp_path)
    groups = {"A": [runs["a1"], runs["a2"], runs["a3"]], "B": [runs["b1"], runs["b2"]], "C": [runs["c1"]]}
    s = gr.summarise(groups)
    assert s["metrics"] == ["size", "coverage", "reach_fill", "qd_score", "mean_fitness", "shared_fitness"]
    assert s["generation"] is None and s["mismatch"] == [] and s["shared_cells"] == 1  # cell 0 alone
    assert list(s["groups"]) == ["A", "B", "C"]
    assert s["groups"]["A"]["runs"] == [str(runs[n]) for n in ("a1", "a2", "a3")]
    for label, names in (("A", ("a1", "a2", "a3")), ("B", ("b1", "b2")), ("C", ("c1",))):
        v = s["groups"][label]["values"]
        assert v["size"] == [spec[n][0] for n in names] and v["qd_score"] == [spec[n][2] for n in names]
        assert v["coverage"] == [spec[n][1] for n in names] and v["mean_fitness"] == [spec[n][3] for n in names]
        assert v["shared_fitness"] == [1.0] * len(names)  # cell 0 holds each run's first fitness, 1
        fills = [len(spec[n][4]) / hull_count(np.column_stack(np.unravel_index(spec[n][4], (4, 4))), (4, 4))
                 for n in names]
        assert v["reach_fill"] == pytest.approx(fills, rel=1e-12)
        np.testing.assert_equal(s["groups"][label]["summary"]["qd_score"], gr.interval([spec[n][2] for n in names]))
    assert [(t["a"], t["b"]) for t in s["tests"]] == [("A", "B")]
    t = s["tests"][0]
    assert t["p_floor"] == pytest.approx(2 / math.comb(5, 3), rel=1e-12)
    assert t["size"]["u"] == 6.0 and t["size"]["a12"] == 1.0  # every A run above every B run
    assert t["size"]["p"] == pytest.approx(0.2, rel=1e-12)
    assert t["shared_fitness"]["u"] == 3.0 and t["shared_fitness"]["a12"] == 0.5  # all ties


def test_the_comparison_table_written_out(tmp_path, monkeypatch):
    """comparison.md line by line for groups A (3 runs) and B (2 runs), each cell from the hand
    values (median [q1, q3]; mean (t-interval)), and comparison.json as the summary with its nan
    as null."""
    runs, spec = table_runs(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    groups = {"A": [runs["a1"], runs["a2"], runs["a3"]], "B": [runs["b1"], runs["b2"]]}
    figures = []
    monkeypatch.setattr("qdframe.analysis.report._save", lambda fig, path: figures.append((fig, path)) or path)
    table, paths = gr.compare_groups(groups, out)
    lines = table.splitlines()
    assert lines[0] == "Final figures per group: median [inter-quartile range]; mean (95 % t-interval), over the group's runs."
    assert lines[2] == ("| group | runs | size | coverage (%) | reach fill (%) | QD score | mean fitness | mean fitness "
                        "on shared cells |")
    assert lines[3] == "|---|---:|---:|---:|---:|---:|---:|---:|"

    def cell(values, fmt, scale=1.0):
        v = np.array(values, float) * scale
        q1, med, q3 = np.percentile(v, [25, 50, 75])
        half = stats.t.ppf(0.975, len(v) - 1) * stats.sem(v)
        return (f"{format(med, fmt)} [{format(q1, fmt)}, {format(q3, fmt)}]; {format(v.mean(), fmt)} "
                f"({format(v.mean() - half, fmt)} to {format(v.mean() + half, fmt)})")

    for i, (label, names) in enumerate((("A", ("a1", "a2", "a3")), ("B", ("b1", "b2")))):
        fills = [len(spec[n][4]) / hull_count(np.column_stack(np.unravel_index(spec[n][4], (4, 4))), (4, 4))
                 for n in names]
        expected = [cell([spec[n][0] for n in names], ".0f"), cell([spec[n][1] for n in names], ".2f", 100.0),
                    cell(fills, ".1f", 100.0), cell([spec[n][2] for n in names], ".6g"),
                    cell([spec[n][3] for n in names], ".4g"), "1 [1, 1]; 1 (1 to 1)"]
        assert lines[4 + i] == f"| {label} | {len(names)} | " + " | ".join(expected) + " |"
    # by hand: sizes 4, 6, 5 (s = 1, t(0.975, 2) = 4.3027), QD scores 10, 12, 16 (s^2 = 28 / 3)
    assert lines[4] == ("| A | 3 | 5 [4, 6]; 5 (3 to 7) | 31.25 [28.12, 34.38]; 31.25 (15.72 to 46.78) | "
                        "100.0 [100.0, 100.0]; 100.0 (100.0 to 100.0) | 12 [11, 14]; 12.6667 (5.0775 to 20.2558) | "
                        "2.5 [2.25, 2.85]; 2.567 (1.069 to 4.064) | 1 [1, 1]; 1 (1 to 1) |")
    assert lines[7] == "Mean fitness on shared cells: each run's mean over the 1 cells every run fills."
    assert lines[9] == "Warning: only 1 cells are filled by every run; a mean over so few cells is noisy."
    assert lines[11].startswith("Two-sided Mann-Whitney U test between groups: U of the first group, p-value, A12")
    assert lines[13] == ("| groups | size | coverage (%) | reach fill (%) | QD score | mean fitness | mean fitness on "
                         "shared cells | smallest p possible |")
    assert lines[14] == "|---|---:|---:|---:|---:|---:|---:|---|"
    assert lines[15].startswith("| A vs B | U 6.0, p 0.2, A12 1.00 | U 6.0, p 0.2, A12 1.00 | ")
    assert lines[15].endswith(" | U 3.0, p 1, A12 0.50 | 0.2 (3 against 2 runs) |")
    assert lines[17] == ("p cannot go below 0.2 with 3 against 2 runs: no difference between such groups can reach "
                         "p < 0.05, however large.")
    assert len(lines) == 18 and table.endswith("\n") and (out / "comparison.md").read_text() == table
    assert json.loads((out / "comparison.json").read_text()) == json.loads(json.dumps(gr.summarise(groups)))
    assert [p.name for p in paths] == ["compare-size.png", "compare-coverage.png", "compare-qd-score.png",
                                       "compare-mean-fitness.png"] and all(p.parent == out for p in paths)


def test_the_comparison_figures_are_written_as_pngs(tmp_path):
    """7 x 4.5 inches at 120 dots per inch: 840 x 540 pixels."""
    folders, _ = curve_runs(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    _, paths = gr.compare_groups({"G": folders}, out, allow_mismatch=True)
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and matplotlib.image.imread(p).shape[:2] == (540, 840)


def test_the_comparison_figures_are_the_group_curves(tmp_path, monkeypatch):
    """Each figure: one line per group, the group curve scaled for display (coverage in %),
    labelled with the group's size, over evaluations; the axes named."""
    folders, cov = curve_runs(tmp_path)
    figures = []
    monkeypatch.setattr("qdframe.analysis.report._save", lambda fig, path: figures.append((fig, path)) or path)
    out = tmp_path / "out"
    out.mkdir()
    gr.compare_groups({"G": folders[:2], "H": folders[2:]}, out, "mean", allow_mismatch=True)
    by_name = {p.name: fig for fig, p in figures}
    ax = by_name["compare-coverage.png"].axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("evaluations", "coverage (%)")
    assert ax.get_title() == "coverage (%): mean and 95 % interval of the mean"
    assert [line.get_label() for line in ax.lines] == ["G (n = 2)", "H (n = 1)"]
    g = np.array([c[:4] for c in cov[:2]])
    np.testing.assert_allclose(ax.lines[0].get_xdata(), [10, 20, 30, 40])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 100 * g.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(ax.lines[1].get_ydata(), 100 * np.array(cov[2]), rtol=1e-12)
    band = ax.collections[0].get_paths()[0].vertices[:, 1]
    lo, hi = stats.t.interval(0.95, 1, loc=g.mean(axis=0), scale=stats.sem(g, axis=0))
    assert band.min() == pytest.approx(100 * lo.min()) and band.max() == pytest.approx(100 * hi.max())
    face = ax.collections[0].get_facecolor()[0]
    assert tuple(face[:3]) == pytest.approx(matplotlib.colors.to_rgb(ax.lines[0].get_color()))  # its line's colour
    assert face[3] == pytest.approx(0.2) and [t.get_text() for t in ax.get_legend().get_texts()] == [
        "G (n = 2)", "H (n = 1)"]
    assert tuple(by_name["compare-coverage.png"].get_size_inches()) == (7.0, 4.5)
    size = by_name["compare-size.png"].axes[0]
    assert size.get_ylabel() == "size" and size.get_title() == "size: mean and 95 % interval of the mean"
    gr.compare_groups({"G": folders[:2], "H": folders[2:]}, out, allow_mismatch=True)
    ax = [fig for fig, p in figures if p.name == "compare-qd-score.png"][-1].axes[0]
    assert ax.get_title() == "QD score: median and inter-quartile range"


def test_a_comparison_at_a_generation_and_its_refusals(tmp_path):
    runs, spec = table_runs(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    groups = {"A": [runs["a1"], runs["a2"]], "B": [runs["b1"], runs["b2"]]}
    table, _ = gr.compare_groups(groups, out, generation=1)
    lines = table.splitlines()
    assert lines[0].startswith("Figures at generation 1 per group: median [inter-quartile range]")
    assert lines[4] == "| A | 2 | 0 [0, 0]; 0 (0 to 0) | 0.00 [0.00, 0.00]; 0.00 (0.00 to 0.00) | n/a | " \
                       "0 [0, 0]; 0 (0 to 0) | 0 [0, 0]; 0 (0 to 0) | n/a |"
    assert "Mean fitness on shared cells: n/a (given where every run is a grid run of one shape and bounds, " \
           "read at its end)." in lines
    summary = json.loads((out / "comparison.json").read_text())
    assert summary["generation"] == 1 and summary["shared_cells"] is None
    assert summary["groups"]["A"]["values"]["reach_fill"] == [None, None]  # nan in JSON: null
    assert summary["tests"][0]["reach_fill"] is None
    with pytest.raises(UserError, match=r"^compare: --stat must be median or mean, got 'mode'$"):
        gr.compare_groups(groups, out, "mode")
    with pytest.raises(UserError, match=r"^compare: the generation must be a whole number >= 0, got -1$"):
        gr.compare_groups(groups, out, generation=-1)
    table, _ = gr.compare_groups(groups, out, generation=0)  # 0 is a generation
    assert table.startswith("Figures at generation 0 per group")


def test_large_groups_have_no_weak_floor_line(tmp_path):
    """5 runs against 5: p can reach 2 / 252, so no line says it cannot go below 0.05; the
    smallest p possible is still given per pair."""
    runs = [fake_run(tmp_path / f"r{i}", final_rows(i + 1, 0.1, float(i), 1.0), slots=[0, i + 1], fitness=[1.0, 2.0])
            for i in range(10)]
    table, _ = gr.compare_groups({"A": runs[:5], "B": runs[5:]}, tmp_path)
    assert "p cannot go below" not in table
    line = next(l for l in table.splitlines() if l.startswith("| A vs B |"))
    assert line.endswith(" | 0.0079 (5 against 5 runs) |")
    assert line.startswith("| A vs B | U 0.0, p 0.00794, A12 0.00 | ")


def test_parse_groups_messages(tmp_path):
    run = fake_run(tmp_path / "runs" / "r1", final_rows(1, 0.1, 1.0, 1.0), slots=[0])
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError, match=r"^compare: group 'G' names no run folder$"):
        gr.parse_groups(["G=,"])
    with pytest.raises(UserError, match=r"^compare: give at least one run folder or group$"):
        gr.parse_groups([])
    with pytest.raises(UserError) as e:
        gr.parse_groups([str(tmp_path / "nowhere")])
    assert str(e.value) == f"compare: {tmp_path / 'nowhere'} does not exist"
    with pytest.raises(UserError) as e:
        gr.parse_groups([str(tmp_path / "empty")])
    assert str(e.value) == f"compare: {tmp_path / 'empty'} is neither a run folder nor a folder of run folders"
    assert gr.parse_groups([str(run)]) == {"r1": [run]}
    assert gr.parse_groups([f"G={tmp_path / 'runs'},,{tmp_path / 'empty'}"]) == {"G": [run, tmp_path / "empty"]}
    assert gr.run_folders_in(tmp_path / "nowhere") == [] and gr.run_folders_in(run / "run.json") == []
    with pytest.raises(UserError, match=r"^compare: group 'r1' given twice$"):
        gr.parse_groups([str(run), f"r1={run}"])
    assert gr.parse_groups([str(run / "..")]) == {"runs": [run / ".." / "r1"]}  # labelled by the resolved name
    assert gr.parse_groups([f"G={tmp_path / 'nowhere'}"]) == {"G": [tmp_path / "nowhere"]}  # named when read
    odd = fake_run(tmp_path / "a=b", final_rows(1, 0.1, 1.0, 1.0), slots=[0])  # a folder with '=' in its name
    assert gr.parse_groups([str(odd)]) == {"a=b": [odd]}
    with pytest.raises(UserError) as e:
        gr.parse_groups(["=x"])
    assert str(e.value) == "compare: =x does not exist"
    second = fake_run(tmp_path / "runs" / "r0", final_rows(1, 0.1, 1.0, 1.0), slots=[0])
    (tmp_path / "runs" / "notes").mkdir()  # not a run: no run.json
    (tmp_path / "runs" / "file").write_text("")
    assert gr.run_folders_in(tmp_path / "runs") == [second, run]
    assert gr.parse_groups([str(tmp_path / "runs")]) == {"runs": [second, run]}


# -- metrics ------------------------------------------------------------------------------------------
def test_measure_against_the_members(tmp_path):
    """Size, coverage (filled cells over cells), QD score (fitness minus the offset, summed), mean
    and max fitness of a grid's members; an empty container: 0, 0, 0 and no mean or max."""
    from qdframe.containers import Grid
    from qdframe.individuals import Individuals

    grid = Grid(shape=[4, 5], bounds=[[0, 1], [0, 1]], genome_dim=1)
    empty = measure(grid, qd_offset=-3.0)
    assert (empty["size"], empty["coverage"], empty["qd_score"]) == (0, 0.0, 0.0)
    assert math.isnan(empty["mean_fitness"]) and math.isnan(empty["max_fitness"])
    d = np.array([[0.1, 0.1], [0.6, 0.3], [0.9, 0.9]])
    f = np.array([2.0, -1.0, 0.5])
    grid.add(Individuals(np.zeros((3, 1)), d, f, np.arange(3), -np.ones(3, dtype=np.int64)))
    m = measure(grid, qd_offset=-3.0)
    assert m == {"size": 3, "coverage": 3 / 20, "qd_score": (2.0 + 3) + (-1.0 + 3) + (0.5 + 3),
                 "mean_fitness": pytest.approx(0.5), "max_fitness": 2.0}
    assert type(m["size"]) is int and all(type(m[k]) is float for k in ("coverage", "qd_score"))


def test_metrics_file_rows_csv_and_jsonl(tmp_path):
    """A header once, then one row per append in COLUMNS order (and the extra columns), 0 for a
    column a row lacks; JSON lines alike; truncate keeps the rows up to a generation."""
    import csv

    path = tmp_path / "metrics.csv"
    f = MetricsFile(path, "csv", extra=["e0_new"])
    for g in range(4):
        f.append({"generation": g, "size": 10 * g, "e0_new": g + 0.5, "unknown": 1})
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(COLUMNS + ("e0_new",)) and len(lines) == 5
    with open(path, newline="") as fh:
        got = list(csv.DictReader(fh))
    assert [r["size"] for r in got] == ["0", "10", "20", "30"] and got[2]["e0_new"] == "2.5"
    assert got[1]["coverage"] == "0" and "unknown" not in got[1]
    f.truncate(1)
    assert path.read_text().splitlines() == lines[:3]
    MetricsFile(tmp_path / "none.csv", "csv").truncate(0)  # no file: nothing to do
    assert not (tmp_path / "none.csv").exists()
    j = MetricsFile(tmp_path / "metrics.jsonl", "jsonl")
    for g in range(3):
        j.append({"generation": g, "qd_score": g * 1.5})
    docs = [json.loads(x) for x in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    assert list(docs[0]) == list(COLUMNS) and [d["qd_score"] for d in docs] == [0.0, 1.5, 3.0]
    assert docs[1]["size"] == 0
    j.truncate(0)
    assert [json.loads(x)["generation"] for x in (tmp_path / "metrics.jsonl").read_text().splitlines()] == [0]


def test_a_resumed_csv_follows_its_own_header(tmp_path):
    """Rows appended to an existing CSV (an older run's, with fewer columns) follow that file's
    header, written once; a new object on an empty file writes the header."""
    path = tmp_path / "metrics.csv"
    path.write_text("generation,evaluations,size\n0,10,3\n")
    f = MetricsFile(path, "csv", extra=["e0_new"])
    f.append({"generation": 1, "evaluations": 20, "size": 4, "coverage": 0.5, "e0_new": 2})
    f.append({"generation": 2, "evaluations": 30, "size": 5})
    assert path.read_text().splitlines() == ["generation,evaluations,size", "0,10,3", "1,20,4", "2,30,5"]
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    MetricsFile(empty, "csv").append({"generation": 0})
    assert empty.read_text().splitlines()[0] == ",".join(COLUMNS)
    blank = tmp_path / "blank.csv"
    blank.write_text("generation,size\n0,1\n\n2,3\n")
    MetricsFile(blank, "csv").truncate(1)
    assert blank.read_text() == "generation,size\n0,1\n"
