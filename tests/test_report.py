"""qdframe.analysis.report: figures of one run and the comparison of several."""

import json
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
import yaml
from matplotlib.quiver import Quiver

from qdframe.storage import checkpoint
from qdframe.analysis import report as rp
from qdframe.cli import main
from qdframe.errors import UserError
from qdframe.runs.metrics import COLUMNS, MetricsFile
from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import RunDir, read_metrics
from qdframe.runs.run import start_run

QUICK = Path(__file__).resolve().parents[1] / "recipes" / "quick-sphere.yaml"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three short real runs: first, second (same recipe name) and wider (another name)."""
    root = tmp_path_factory.mktemp("runs")
    out = {}
    for folder, overrides in (("first", []), ("second", ["seed=2"]),
                              ("wider", ["name=wider", "container.shape=[40,40]"])):
        recipe = load_recipe(QUICK, ["budget.generations=3", "batch_size=20", *overrides])
        out[folder] = start_run(recipe, root / folder, progress=False).path
    return out


SPHERE_FITNESS = "fitness (0-100, 100 at the optimum)"  # the sphere task's label for its fitness


def fake_run(path, descriptor, fitness, container, extras=None, name="fake", task=None,
             generations=3, status="complete", slots=None, capacity=None):
    """A run folder as the core writes it, from given final members in slots of a container of
    capacity slots (default: all slots occupied)."""
    run = RunDir(path)
    run.path.mkdir(parents=True)
    recipe = {"name": name, "plugins": [], "task": task or {"type": "sphere", "dim": 4},
              "container": container}
    run.recipe.write_text(yaml.safe_dump(recipe))
    run.status.write_text(json.dumps({"status": status}))
    m = len(fitness)
    qd, mean, best = (np.sum(fitness), np.mean(fitness), np.max(fitness)) if m else (0, np.nan, np.nan)
    metrics = MetricsFile(run.metrics("csv"), "csv")
    for g in range(generations + 1):
        metrics.append({**{k: 0 for k in COLUMNS}, "generation": g, "evaluations": 10 * (g + 1),
                        "size": m, "coverage": 0.5, "qd_score": qd, "mean_fitness": mean,
                        "max_fitness": best})
    capacity = m if capacity is None else capacity
    slots = np.arange(m) if slots is None else np.asarray(slots, dtype=int)
    arrays = {"container/occupied": np.isin(np.arange(capacity), slots),
              "container/descriptor": np.zeros((capacity, np.shape(descriptor)[1])),
              "container/fitness": np.full(capacity, np.nan),
              "container/genome": np.zeros((capacity, 2))}
    arrays["container/descriptor"][slots] = descriptor
    arrays["container/fitness"][slots] = fitness
    for k, v in (extras or {}).items():
        arrays[f"container/extra/{k}"] = np.zeros(capacity)
        arrays[f"container/extra/{k}"][slots] = v
    checkpoint.save(run.final, {}, arrays)
    return run.path


def png_shape(path):
    assert Path(path).read_bytes()[:8] == PNG
    return matplotlib.image.imread(path).shape


def colorbar_labels(fig):
    return [ax.get_ylabel() for ax in fig.axes if ax.get_label() == "<colorbar>"]


def test_report_of_a_real_grid_run(runs, tmp_path):
    run = runs["first"]
    paths = rp.report(run)
    assert [p.name for p in paths] == ["archive.png", "metrics.png"]
    assert all(p.parent == run / "report" for p in paths)
    for p in paths:
        h, w, channels = png_shape(p)
        assert h > 300 and w > 400 and channels in (3, 4)
    out = rp.report(run, tmp_path / "elsewhere")
    assert all(p.parent == tmp_path / "elsewhere" and p.exists() for p in out)


def test_command_line(runs, tmp_path, capsys):
    run = runs["first"]
    assert main(["report", str(run), "--out", str(tmp_path / "figs")]) == 0
    assert capsys.readouterr().out.split() == [str(tmp_path / "figs" / n)
                                               for n in ("archive.png", "metrics.png")]
    assert main(["compare", str(run), "--out", str(tmp_path / "cmp")]) == 0
    out = capsys.readouterr().out
    assert "| quick-sphere |" in out and str(tmp_path / "cmp" / "compare-qd-score.png") in out
    assert main(["report", str(tmp_path / "missing")]) == 2
    assert "report: " in capsys.readouterr().err


def test_grid_heat_map_puts_each_elite_in_its_cell(tmp_path):
    # 4 x 2 grid over [0, 4] x [0, 2]: slot = 2 * i + j
    desc = np.array([[0.5, 0.5], [3.5, 1.5]])
    run = fake_run(tmp_path / "g", desc, [1.0, 7.0], {"type": "grid", "shape": [4, 2],
                   "bounds": [[0, 4], [0, 2]]}, slots=[0, 7], capacity=8)
    fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
    image = fig.axes[0].images[0].get_array()  # (dim 2, dim 1), origin lower
    image = np.asarray(image, dtype=float)
    assert image.shape == (2, 4) and image[0, 0] == 1.0 and image[1, 3] == 7.0
    assert np.isnan(image).sum() == 6
    assert list(fig.axes[0].images[0].get_extent()) == [0, 4, 0, 2]


def test_three_dimensional_projections_and_constant_fitness(tmp_path):
    rng = np.random.default_rng(0)
    desc = rng.uniform(0, 1, (50, 3))
    ns = fake_run(tmp_path / "ns", desc, np.zeros(50),
                  {"type": "archive", "threshold": 0.1, "coverage_bounds": [[0, 1]] * 3})
    fig = rp._archive_figure(rp.load_archive(ns), RunDir(ns).read_recipe(), "t")
    # fitness is constant: each projection shows the share of the hidden axis's cells filled,
    # on the archive's coverage grid (10 cells a side by default), counted here one by one
    assert colorbar_labels(fig) == [f"share of cells filled along descriptor {k}" for k in (3, 2, 1)]
    cell = np.minimum((desc * 10).astype(int), 9)
    for ax, (i, j, k) in zip(fig.axes[:3], [(0, 1, 2), (0, 2, 1), (1, 2, 0)]):
        image = np.asarray(ax.images[0].get_array(), dtype=float)  # (j cells, i cells)
        for a in range(10):
            for b in range(10):
                hidden = {c[k] for c in cell if c[i] == a and c[j] == b}
                expected = len(hidden) / 10 if hidden else np.nan
                np.testing.assert_equal(image[b, a], expected)
    h, w, _ = png_shape(rp.report(ns)[0])
    assert w > 2.5 * h  # three panels side by side

    flat = fake_run(tmp_path / "flat", desc[:, :2], np.zeros(50),
                    {"type": "archive", "threshold": 0.1, "coverage_bounds": [[0, 1]] * 2})
    fig = rp._archive_figure(rp.load_archive(flat), RunDir(flat).read_recipe(), "t")
    assert colorbar_labels(fig) == [SPHERE_FITNESS]  # 2-D: no hidden coordinate to show instead

    me_fit = rng.uniform(0, 1, 50)
    me = fake_run(tmp_path / "me", desc, me_fit,
                  {"type": "cvt", "cells": 50, "bounds": [[0, 1]] * 3})
    fig = rp._archive_figure(rp.load_archive(me), RunDir(me).read_recipe(), "t")
    assert colorbar_labels(fig) == [SPHERE_FITNESS] * 3
    assert {ax.collections[0].get_clim() for ax in fig.axes[:3]} == {(me_fit.min(), me_fit.max())}


def test_grid_beyond_two_dimensions_shows_best_over_hidden_dims(tmp_path):
    desc = np.array([[0.1, 0.1, 0.1, 0.1], [0.1, 0.1, 0.9, 0.9]])
    shape = [2, 2, 2, 2]
    slots = np.ravel_multi_index(np.array([[0, 0, 0, 0], [0, 0, 1, 1]]).T, shape)
    run = fake_run(tmp_path / "g4", desc, [2.0, 5.0], {"type": "grid", "shape": shape,
                   "bounds": [[0, 1]] * 4}, slots=slots, capacity=16)
    fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
    assert len(fig.axes[0].images) == 1  # first two dimensions only, plus a colour bar
    image = np.asarray(fig.axes[0].images[0].get_array(), dtype=float)
    assert image[0, 0] == 5.0 and np.isnan(image[1, 1])
    assert fig.axes[0].images[0].get_clim() == (2.0, 5.0)  # the scale of the whole archive
    assert "dimensions 1-2 of 4" in fig._suptitle.get_text()


def test_one_dimensional_descriptor_plots_fitness_against_it(tmp_path):
    run = fake_run(tmp_path / "d1", [[0.2], [0.7]], [3.0, -1.0],
                   {"type": "archive", "threshold": 0.1, "coverage_bounds": [[0, 1]]})
    fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_xlim()) == ("descriptor 1", SPHERE_FITNESS, (0, 1))
    np.testing.assert_allclose(ax.collections[0].get_offsets(), [[0.2, 3.0], [0.7, -1.0]])
    assert ax.get_title() == "t (archive, 2 members)"


def yaw_quivers(run):
    fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
    return [c for c in fig.axes[0].collections if isinstance(c, Quiver)]


def test_yaw_extra_draws_orientation_marks(tmp_path):
    desc = np.array([[0.0, 0.0], [0.5, 0.2], [-0.5, -0.3]])
    container = {"type": "grid", "shape": [10, 10], "bounds": [[-1, 1], [-1, 1]]}
    run = fake_run(tmp_path / "hex", desc, [-0.1, -0.2, -0.3], container,
                   extras={"yaw": [0.0, 1.0, -2.0]})
    (quiver,) = yaw_quivers(run)
    marks = {tuple(xy): a for xy, a in zip(quiver.XY, np.arctan2(quiver.V, quiver.U))}
    assert marks.keys() == {tuple(xy) for xy in desc}
    for xy, angle in zip(desc, [0.0, 1.0, -2.0]):
        assert marks[tuple(xy)] == pytest.approx(angle)
    assert not yaw_quivers(fake_run(tmp_path / "plain", desc, [-0.1, -0.2, -0.3], container))


def test_dense_archives_get_one_mark_per_lattice_square(tmp_path):
    # 100 x 100 cells over [0, 1]^2: marks on a 40 x 40 lattice, the fittest member of each square
    shape = [100, 100]
    cells = np.arange(10000)
    desc = (np.column_stack(np.unravel_index(cells, shape)) + 0.5) / 100
    fitness = np.random.default_rng(0).uniform(0, 1, 10000)
    run = fake_run(tmp_path / "dense", desc, fitness, {"type": "grid", "shape": shape,
                   "bounds": [[0, 1], [0, 1]]}, extras={"yaw": fitness}, slots=cells,
                   capacity=10000)
    (quiver,) = yaw_quivers(run)
    assert quiver.N == 40 * 40
    square = np.floor(desc * 40).astype(int)
    first = np.all(square == 0, axis=1)  # the square at the origin
    best = np.flatnonzero(first)[fitness[first].argmax()]
    (k,) = np.flatnonzero(np.all(quiver.XY == desc[best], axis=1))
    assert np.arctan2(quiver.V[k], quiver.U[k]) == pytest.approx(fitness[best])


def test_bounds_fall_back_to_the_task_range_then_to_the_data(tmp_path):
    desc = np.array([[2.0, 3.0], [4.0, 7.0]])
    sphere = fake_run(tmp_path / "s", desc, [1.0, 2.0], {"type": "cvt", "cells": 2, "bounds": None},
                      task={"type": "sphere", "dim": 4, "bound": 1.0})
    fig = rp._archive_figure(rp.load_archive(sphere), RunDir(sphere).read_recipe(), "t")
    assert fig.axes[0].get_xlim() == (-2.0, 2.0)  # the sphere's descriptor range: +-bound*dim/2
    unknown = fake_run(tmp_path / "u", desc, [1.0, 2.0], {"type": "archive", "threshold": 0.1},
                       task={"type": "no_such_task"})
    fig = rp._archive_figure(rp.load_archive(unknown), RunDir(unknown).read_recipe(), "t")
    low, high = fig.axes[0].get_ylim()
    assert low < 3.0 and high > 7.0 and high - low < 5.0


def test_compare_table_and_curves(runs, tmp_path):
    a, b = runs["first"], runs["wider"]
    table, figures = rp.compare([a, b], tmp_path / "cmp")
    lines = table.strip().splitlines()
    assert len(lines) == 4 and lines[0].startswith("| run | evaluations | size")
    for run, label in ((a, "quick-sphere"), (b, "wider")):
        final = read_metrics(run)[-1]
        row = next(line for line in lines if line.startswith(f"| {label} |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[1] == str(int(final["evaluations"])) and cells[2] == str(int(final["size"]))
    assert (tmp_path / "cmp" / "comparison.md").read_text() == table
    assert len(figures) == 4
    for p in figures:
        png_shape(p)


def test_empty_archive(tmp_path):
    run = fake_run(tmp_path / "empty", np.zeros((0, 2)), [], {"type": "grid", "shape": [3, 3],
                   "bounds": [[0, 1], [0, 1]]}, slots=[], capacity=9)
    fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
    assert [t.get_text() for t in fig.axes[0].texts] == ["empty archive"]
    assert all(p.exists() for p in rp.report(run))
    table, _ = rp.compare([run], tmp_path / "cmp")
    assert table.splitlines()[-1] == "| fake | 40 | 0 | 50.00 | n/a | 0 | n/a | n/a |"


def test_compare_reach_fill_ignores_empty_grid_beyond_the_reach(tmp_path):
    """The same filled square in a 10x10 and a 20x20 grid: coverage differs, reach fill not;
    half the square filled reads 50 %; an archive has none."""
    square = [i * 10 + j for i in range(2, 6) for j in range(2, 6)]
    half = [s for s in square if (s // 10 + s % 10) % 2 == 0 or s in (22, 25, 52, 55)]
    runs = []
    for name, n, slots in (("small", 10, square), ("large", 20, [s // 10 * 20 + s % 10 for s in square]),
                           ("half", 10, half)):
        runs.append(fake_run(tmp_path / name, np.zeros((len(slots), 2)), np.zeros(len(slots)),
                             {"type": "grid", "shape": [n, n], "bounds": [[0, 1], [0, 1]]},
                             name=name, slots=slots, capacity=n * n))
    runs.append(fake_run(tmp_path / "archive", [[0.0, 0.0]], [1.0], {"type": "archive", "threshold": 0.1},
                         name="archive"))
    table, _ = rp.compare(runs, tmp_path / "cmp")
    fill = {line.split("|")[1].strip(): line.split("|")[5].strip() for line in table.splitlines()[2:]}
    assert fill == {"small": "100.0", "large": "100.0", "half": f"{100 * len(half) / 16:.1f}",
                    "archive": "n/a"}


def test_compare_labels_runs_by_folder_when_names_collide(runs, tmp_path):
    table, _ = rp.compare([runs["first"], runs["second"]], tmp_path / "cmp")
    assert "| first |" in table and "| second |" in table and "quick-sphere" not in table
    same = [fake_run(tmp_path / d / "run", [[0.0, 0.0]], [1.0], {"type": "archive",
                     "threshold": 0.1, "coverage_bounds": [[0, 1], [0, 1]]}) for d in "xy"]
    table, _ = rp.compare(same, tmp_path / "cmp2")
    assert str(same[0]) in table and str(same[1]) in table


def test_user_errors(tmp_path):
    with pytest.raises(UserError, match="does not exist"):
        rp.report(tmp_path / "missing")
    container = {"type": "archive", "threshold": 0.1, "coverage_bounds": [[0, 1], [0, 1]]}
    running = fake_run(tmp_path / "running", [[0.0, 0.0]], [1.0], container, status="running")
    with pytest.raises(UserError, match="not a complete run"):
        rp.report(running)
    with pytest.raises(UserError, match="not a complete run"):
        rp.compare([running], tmp_path / "cmp")
    empty = fake_run(tmp_path / "empty", [[0.0, 0.0]], [1.0], container)
    RunDir(empty).metrics("csv").write_text(",".join(COLUMNS) + "\n")
    with pytest.raises(UserError, match="no rows"):
        rp.report(empty)
    RunDir(empty).metrics("csv").unlink()
    with pytest.raises(UserError, match="no metrics"):
        rp.report(empty)
    with pytest.raises(UserError, match="at least one"):
        rp.compare([], tmp_path / "cmp")
    assert not (tmp_path / "cmp").exists()


def test_axis_labels_come_from_the_task():
    from qdframe.recipes.recipe import load_recipe
    from qdframe.analysis.report import _names

    arm = load_recipe(Path(__file__).resolve().parents[1] / "recipes" / "map-elites-arm.yaml")
    assert _names(arm, 2) == ["end-effector x (m)", "end-effector y (m)"]
    sphere = load_recipe(Path(__file__).resolve().parents[1] / "recipes" / "quick-sphere.yaml")
    assert _names(sphere, 2) == ["sum of the clipped first half of x", "sum of the clipped second half"]
    assert _names(sphere, 3) == ["descriptor 1", "descriptor 2", "descriptor 3"]  # not the task's


def test_a_two_dimensional_cvt_is_drawn_as_its_cells():
    rng = np.random.default_rng(3)
    centroids = rng.uniform(0, 1, (12, 2))
    slots = np.array([0, 3, 4, 9])
    arch = {"descriptor": centroids[slots] + 0.001, "fitness": np.array([1.0, 2.0, 3.0, 4.0]),
            "slot": slots}
    recipe = {"plugins": [], "task": {"type": "sphere", "dim": 4},
              "container": {"type": "cvt", "cells": 12, "bounds": [[0, 1], [0, 1]]}}
    fig = rp._archive_figure(arch, recipe, "t", centroids)
    image = np.asarray(fig.axes[0].images[0].get_array(), dtype=float)  # (y pixels, x pixels)
    pixels = image.shape[0]
    xs = np.linspace(0, 1, pixels)
    by_cell = dict(zip(slots.tolist(), arch["fitness"]))
    for px, py in rng.integers(0, pixels, (300, 2)):  # brute-force nearest centroid per pixel
        nearest = int(np.argmin(np.hypot(*(centroids - [xs[px], xs[py]]).T)))
        np.testing.assert_equal(image[py, px], by_cell.get(nearest, np.nan))


# -- what each figure shows, against the numbers it is drawn from ---------------------------------
def captured(monkeypatch):
    """The figures report/compare draw, by file name (saved as well)."""
    figures = {}
    real = rp._save

    def save(fig, path):
        figures[Path(path).name] = fig
        return real(fig, path)

    monkeypatch.setattr(rp, "_save", save)
    return figures


def with_rows(path, rows, extra=()):
    """Replace a fake run's metric rows (COLUMNS, then ``extra``, 0 where a row has none)."""
    RunDir(path).metrics("csv").unlink()
    metrics = MetricsFile(RunDir(path).metrics("csv"), "csv", extra=list(extra))
    for row in rows:
        metrics.append(row)
    return path


def assert_cell_image(image, extent, clim):
    """A heat map of cells: viridis with empty cells light grey, y upwards, no smoothing."""
    assert image.origin == "lower" and image.get_interpolation() == "nearest"
    assert image.get_cmap().name == "viridis" and tuple(image.get_cmap().get_bad()) == (0.9, 0.9, 0.9, 1.0)
    assert list(image.get_extent()) == pytest.approx(list(extent)) and image.get_clim() == pytest.approx(clim)
    assert image.axes.get_aspect() == "auto"


def test_the_metrics_figure_draws_each_column(tmp_path, monkeypatch):
    rows = [{"generation": g, "evaluations": 20 * (g + 1), "size": 3 * g + 1, "coverage": 0.01 * g,
             "qd_score": 10.0 * g, "mean_fitness": 0.5 * g, "max_fitness": g + 2.0, "new": 4 - g, "improved": g % 2}
            for g in range(4)]
    run = with_rows(fake_run(tmp_path / "m", [[0.1, 0.1]], [1.0], {"type": "archive", "threshold": 0.1,
                                                                    "coverage_bounds": [[0, 1], [0, 1]]}), rows)
    figures = captured(monkeypatch)
    rp.report(run)
    fig = figures["metrics.png"]
    assert tuple(fig.get_size_inches()) == (13.0, 7.0) and fig._suptitle.get_text() == "fake: metrics"
    gens = [0, 1, 2, 3]
    panels = fig.axes[:6]
    expected = [("collection size", "collection size (individuals)", {"collection size": [1, 4, 7, 10]}),
                ("coverage", "coverage (%)", {"coverage": [0, 1, 2, 3]}),
                ("QD score", "QD score", {"QD score": [0, 10, 20, 30]}),
                ("fitness", "fitness", {"mean fitness": [0, 0.5, 1, 1.5], "max fitness": [2, 3, 4, 5]}),
                ("evaluations", "evaluations", {"evaluations": [20, 40, 60, 80]}),
                ("additions", "individuals per generation", {"new": [4, 3, 2, 1], "improved": [0, 1, 0, 1]})]
    for ax, (title, ylabel, lines) in zip(panels, expected):
        assert (ax.get_title(), ax.get_ylabel()) == (title, ylabel)
        assert [line.get_label() for line in ax.lines] == list(lines)
        for line, values in zip(ax.lines, lines.values()):
            assert line.get_ydata().tolist() == pytest.approx(values)
        assert all(line.get_xdata().tolist() == gens for line in ax.lines)
        assert (ax.get_legend() is not None) == (len(lines) > 1)
    assert [ax.get_xlabel() for ax in panels] == ["", "", "", "generation", "generation", "generation"]


def test_the_emitters_figure_against_a_centred_ten_generation_window(tmp_path, monkeypatch):
    """Additions per evaluation: over generations n-5 .. n+4 (numpy's 'same' alignment), the new
    and improved summed, over the evaluations summed; nan where no evaluation; the scheduler's
    choices and the restarts as they are."""
    names = ["e0_cma_me", "e1_selection"]
    n = 14
    rng = np.random.default_rng(5)
    cols = {f"{e}_{m}": rng.integers(0, 9, n).astype(float) for e in names for m in
            ("evaluations", "new", "improved", "restarts", "chosen")}
    cols["e1_selection_evaluations"][:] = 0  # never run: no rate
    rows = [{**{k: 0 for k in COLUMNS}, "generation": g, **{k: v[g] for k, v in cols.items()}} for g in range(n)]
    run = with_rows(fake_run(tmp_path / "e", [[0.1, 0.1]], [1.0], {"type": "archive", "threshold": 0.1,
                                                                    "coverage_bounds": [[0, 1], [0, 1]]}),
                    rows, extra=list(cols))
    assert rp.emitter_names(read_metrics(run)) == names
    figures = captured(monkeypatch)
    assert [p.name for p in rp.report(run)] == ["archive.png", "metrics.png", "emitters.png"]
    fig = figures["emitters.png"]
    rate, chosen, restarts = fig.axes[:3]
    e0 = names[0]
    for g in range(n):
        window = range(max(0, g - 5), min(n, g + 5))
        added = sum(cols[f"{e0}_new"][i] + cols[f"{e0}_improved"][i] for i in window)
        evals = sum(cols[f"{e0}_evaluations"][i] for i in window)
        assert rate.lines[0].get_ydata()[g] == (pytest.approx(added / evals) if evals else None) or \
            (not evals and np.isnan(rate.lines[0].get_ydata()[g]))
    assert np.isnan(rate.lines[1].get_ydata()).all()
    assert [line.get_label() for line in rate.lines] == names
    for ax, m in ((chosen, "chosen"), (restarts, "restarts")):
        for line, e in zip(ax.lines, names):
            assert line.get_xdata().tolist() == list(range(n)) and line.get_ydata().tolist() == cols[f"{e}_{m}"].tolist()
    assert [(ax.get_title(), ax.get_ylabel(), ax.get_xlabel()) for ax in (rate, chosen, restarts)] == [
        ("additions per evaluation", "new + improved / evaluations (10-gen. mean)", "generation"),
        ("chosen (scheduler)", "generations active so far", "generation"), ("restarts", "so far", "generation")]
    assert [t.get_text() for t in rate.get_legend().get_texts()] == names
    assert fig._suptitle.get_text() == "fake: emitters" and tuple(fig.get_size_inches()) == (15.0, 4.2)


def test_a_short_run_averages_over_all_its_generations(tmp_path, monkeypatch):
    """Fewer than 10 generations: the window is the whole run's length, centred."""
    e = "e0_x"
    rows = [{**{k: 0 for k in COLUMNS}, "generation": g, f"{e}_evaluations": 10, f"{e}_new": [1, 2, 3, 4][g],
             f"{e}_improved": 0, f"{e}_restarts": 0, f"{e}_chosen": g} for g in range(4)]
    run = with_rows(fake_run(tmp_path / "e", [[0.1, 0.1]], [1.0], {"type": "archive", "threshold": 0.1,
                                                                    "coverage_bounds": [[0, 1], [0, 1]]}),
                    rows, extra=[f"{e}_{m}" for m in ("evaluations", "new", "improved", "restarts", "chosen")])
    figures = captured(monkeypatch)
    rp.report(run)
    # a window of 4, generations n-2 .. n+1: (1+2)/20, (1+2+3)/30, (1+2+3+4)/40, (2+3+4)/30
    assert figures["emitters.png"].axes[0].lines[0].get_ydata().tolist() == pytest.approx(
        [3 / 20, 6 / 30, 10 / 40, 9 / 30])


def test_the_archive_figure_title_size_and_name(tmp_path, monkeypatch):
    container = {"type": "grid", "shape": [4, 2], "bounds": [[0, 4], [0, 2]]}
    run = fake_run(tmp_path / "folder", [[0.5, 0.5], [3.5, 1.5]], [1.0, 7.0], container, slots=[0, 7],
                   capacity=8, name=None)
    figures = captured(monkeypatch)
    rp.report(run)
    fig = figures["archive.png"]
    assert fig._suptitle.get_text() == "folder: archive (grid, 2 members)"  # no name: the folder's
    assert tuple(fig.get_size_inches()) == (5.8, 4.6)
    assert_cell_image(fig.axes[0].images[0], (0, 4, 0, 2), (1.0, 7.0))
    assert (fig.axes[0].get_xlim(), fig.axes[0].get_ylim()) == ((0.0, 4.0), (0.0, 2.0))
    assert colorbar_labels(fig) == [SPHERE_FITNESS]
    desc3 = np.array([[0.5, 0.5, 0.5], [3.5, 1.5, 0.2]])
    three = fake_run(tmp_path / "three", desc3, [1.0, 2.0], {"type": "cvt", "cells": 2, "bounds": [[0, 4]] * 3},
                     name="three")
    fig = rp._archive_figure(rp.load_archive(three), RunDir(three).read_recipe(), "t")
    assert tuple(fig.get_size_inches()) == (3 * 5.8, 4.6) and fig._suptitle.get_text() == "t (cvt, 2 members)"
    assert [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes[:3]] == [
        ("descriptor 1", "descriptor 2"), ("descriptor 1", "descriptor 3"), ("descriptor 2", "descriptor 3")]


def test_positions_with_a_yaw_are_drawn_to_scale(tmp_path):
    """A 2-D archive with a yaw extra: each panel (3.8 x the x / y span ratio, kept within 0.5 and
    3, plus 2) inches wide, equal aspect; marks in data units, 0.8 of a lattice square long,
    centred on the member, black; the lattice square is a 40th of the x span, or a grid cell
    when that is larger."""
    desc = np.array([[0.1, 0.1], [3.0, 0.4]])
    wide = {"type": "archive", "threshold": 0.1, "coverage_bounds": [[0, 4], [0, 1]]}
    run = fake_run(tmp_path / "w", desc, [1.0, 2.0], wide, extras={"yaw": [0.0, np.pi / 2]})
    fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
    assert tuple(fig.get_size_inches()) == pytest.approx((3.8 * 3.0 + 2.0, 4.6))  # 4 / 1 cut to 3
    ax = fig.axes[0]
    (q,) = [c for c in ax.collections if isinstance(c, Quiver)]
    side = 4 / 40
    assert (q.angles, q.scale_units, q.scale, q.pivot) == ("xy", "xy", 1, "middle")
    np.testing.assert_allclose(q.U, [0.8 * side, 0.0], atol=1e-15)
    np.testing.assert_allclose(q.V, [0.0, 0.8 * side], atol=1e-15)
    assert tuple(q.get_facecolor()[0]) == (0.0, 0.0, 0.0, 1.0) and ax.get_aspect() == 1.0
    tall = fake_run(tmp_path / "t", desc / [4, 1] * [1, 4], [1.0, 2.0],
                    {"type": "archive", "threshold": 0.1, "coverage_bounds": [[0, 1], [0, 4]]}, extras={"yaw": [0, 0]})
    fig = rp._archive_figure(rp.load_archive(tall), RunDir(tall).read_recipe(), "t")
    assert tuple(fig.get_size_inches()) == pytest.approx((3.8 * 0.5 + 2.0, 4.6))  # 1 / 4 raised to 0.5
    coarse = fake_run(tmp_path / "g", np.array([[0.5, 0.5], [1.4, 1.6]]), [1.0, 2.0],
                      {"type": "grid", "shape": [2, 2], "bounds": [[0, 2], [-1, 3]]}, extras={"yaw": [0.0, 0.0]},
                      slots=[1, 3], capacity=4)
    fig = rp._archive_figure(rp.load_archive(coarse), RunDir(coarse).read_recipe(), "t")
    (q,) = [c for c in fig.axes[0].collections if isinstance(c, Quiver)]
    np.testing.assert_allclose(q.U, [0.8 * 2.0, 0.8 * 2.0])  # cells 1 x 2: the larger, 2


def test_marks_keep_the_fittest_member_per_square_from_the_lower_bound(tmp_path):
    """Squares start at the lower bounds: two members 0.01 apart at -0.99 and -0.98 share the
    square [-1, -0.95) (x span 2, 40 squares), and the fitter's yaw is drawn."""
    desc = np.array([[-0.99, -0.99], [-0.98, -0.98], [0.5, 0.5]])
    run = fake_run(tmp_path / "y", desc, [1.0, 3.0, 2.0], {"type": "archive", "threshold": 0.001,
                   "coverage_bounds": [[-1, 1], [-1, 1]]}, extras={"yaw": [0.3, -1.2, 2.0]})
    (q,) = yaw_quivers(run)
    assert sorted(map(tuple, q.XY)) == [(-0.98, -0.98), (0.5, 0.5)]
    angle = dict(zip(map(tuple, q.XY), np.arctan2(q.V, q.U)))
    assert angle[(-0.98, -0.98)] == pytest.approx(-1.2) and angle[(0.5, 0.5)] == pytest.approx(2.0)


def test_points_with_the_best_on_top_sized_by_their_number(tmp_path):
    """An archive in 2-D without a grid: points coloured by fitness on its range, the fittest
    drawn last; marker area 4000 / members within [2, 40]."""
    for m, size in ((50, 40.0), (400, 10.0), (4000, 2.0)):
        rng = np.random.default_rng(m)
        desc, fit = rng.uniform(0, 1, (m, 2)), rng.normal(0, 1, m)
        run = fake_run(tmp_path / f"p{m}", desc, fit, {"type": "archive", "threshold": 0.001,
                                                        "coverage_bounds": [[0, 1], [0, 1]]})
        fig = rp._archive_figure(rp.load_archive(run), RunDir(run).read_recipe(), "t")
        points = fig.axes[0].collections[0]
        order = np.argsort(fit, kind="stable")
        np.testing.assert_allclose(points.get_offsets(), desc[order])
        np.testing.assert_allclose(points.get_array(), fit[order])
        assert points.get_sizes().tolist() == [size] and points.get_clim() == (fit.min(), fit.max())
        assert points.get_cmap().name == "viridis" and points.get_linewidths().tolist() == [0.0]


def test_the_cell_images_of_cvt_and_filled_share(tmp_path):
    rng = np.random.default_rng(2)
    centroids = rng.uniform(0, 1, (6, 2)) * [2, 1] + [1, 0]
    arch = {"descriptor": centroids[[1, 4]], "fitness": np.array([-1.0, 2.0]), "slot": np.array([1, 4])}
    recipe = {"plugins": [], "task": {"type": "sphere", "dim": 4},
              "container": {"type": "cvt", "cells": 6, "bounds": [[1, 3], [0, 1]]}}
    fig = rp._archive_figure(arch, recipe, "t", centroids)
    assert_cell_image(fig.axes[0].images[0], (1, 3, 0, 1), (-1.0, 2.0))
    image = np.asarray(fig.axes[0].images[0].get_array(), dtype=float)
    assert image.shape == (400, 400)
    ys, xs = np.linspace(0, 1, 400), np.linspace(1, 3, 400)  # rows are y, columns x
    for py, px in ((0, 0), (399, 0), (0, 399), (200, 123), (57, 300)):
        nearest = int(np.argmin(np.hypot(*(centroids - [xs[px], ys[py]]).T)))
        np.testing.assert_equal(image[py, px], {1: -1.0, 4: 2.0}.get(nearest, np.nan))
    desc = np.array([[0.05, 0.05, 0.05], [0.05, 0.05, 0.95], [0.95, 0.05, 0.5], [1.0, 1.0, 1.0]])
    ns = fake_run(tmp_path / "ns", desc * 2 - 1, np.zeros(4), {"type": "archive", "threshold": 0.1,
                  "coverage_bounds": [[-1, 1]] * 3, "coverage_shape": [2, 2, 2]})
    fig = rp._archive_figure(rp.load_archive(ns), RunDir(ns).read_recipe(), "t")
    image = fig.axes[0].images[0]  # dimensions 1, 2 on a 2 x 2 x 2 coverage grid, share along 3
    assert_cell_image(image, (-1, 1, -1, 1), (0.0, 1.0))
    np.testing.assert_equal(np.asarray(image.get_array(), dtype=float), [[1.0, 0.5], [np.nan, 0.5]])


def test_bounds_of_a_figure(tmp_path):
    """The container's bounds, else its coverage bounds, else the task's range, else the data's
    padded by 5 % (0.5 where the data do not spread); [0, 1] with no data."""
    unknown = {"type": "no_such_task"}
    d = np.array([[1.0, 2.0], [3.0, 2.0]])
    assert rp._bounds({"container": {"bounds": [[0, 1], [2, 3]]}}, d).tolist() == [[0, 1], [2, 3]]
    assert rp._bounds({"container": {"coverage_bounds": [[5, 6], [7, 8]]}}, d).tolist() == [[5, 6], [7, 8]]
    arm = {"plugins": [], "task": {"type": "arm", "dof": 3}, "container": {"bounds": None}}
    assert rp._bounds(arm, d).tolist() == [[-1.0, 1.0], [-1.0, 1.0]]
    recipe = {"plugins": [], "task": unknown, "container": {}}
    np.testing.assert_allclose(rp._bounds(recipe, d), [[0.9, 3.1], [1.5, 2.5]])
    assert rp._bounds(recipe, np.zeros((0, 3))).tolist() == [[0.0, 1.0]] * 3
    assert rp._task(recipe) is None and rp._fitness_label(recipe) == "fitness"
    assert rp._names(recipe, 2) == ["descriptor 1", "descriptor 2"]
    assert rp._task({"plugins": ["qd_no_such_plugin"], "task": {"type": "arm"}}) is None
    assert rp._fitness_label(arm) == "-variance of the joint angles (rad^2)"
    assert rp._axis_label("size") == "collection size (individuals)" and rp._axis_label("qd_score") == "QD score"


def test_the_comparison_table_cells_and_curves(tmp_path, monkeypatch):
    """Each run's last row: evaluations and size as integers, coverage and reach fill in % (2 and
    1 decimals), QD score and fitness to 6 significant digits, n/a where not finite; a '|' in a
    label escaped; one curve per run on each figure."""
    rows = [{**{k: 0 for k in COLUMNS}, "generation": g, "evaluations": 30.0 * (g + 1), "size": 5.0 + g,
             "coverage": 0.123456 * (g + 1), "qd_score": 1234.56789 * g, "mean_fitness": -0.000123456 * g,
             "max_fitness": float("nan") if g == 0 else 7.0 / 3} for g in range(3)]
    square = [0, 1, 2, 3, 4, 5, 6, 7, 8]  # all 9 cells of a 3 x 3 grid: reach fill 100 %
    a = with_rows(fake_run(tmp_path / "a", np.zeros((9, 2)), np.zeros(9), {"type": "grid", "shape": [3, 3],
                           "bounds": [[0, 1], [0, 1]]}, slots=square, capacity=9, name="a|b"), rows)
    b = fake_run(tmp_path / "b", [[0.0, 0.0]], [1.0], {"type": "archive", "threshold": 0.1}, name="plain")
    figures = captured(monkeypatch)
    table, paths = rp.compare([a, b], tmp_path / "cmp")
    lines = table.splitlines()
    assert lines[:2] == ["| run | evaluations | size | coverage (%) | reach fill (%) | QD score | mean fitness | "
                         "max fitness |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    assert lines[2] == "| a\\|b | 90 | 7 | 37.04 | 100.0 | 2469.14 | -0.000246912 | 2.33333 |"
    assert lines[3] == "| plain | 40 | 1 | 50.00 | n/a | 1 | 1 | 1 |"
    assert len(lines) == 4 and table.endswith("\n")
    assert [p.name for p in paths] == ["compare-coverage.png", "compare-size.png", "compare-mean-fitness.png",
                                       "compare-qd-score.png"]
    ax = figures["compare-coverage.png"].axes[0]
    assert [line.get_label() for line in ax.lines] == ["a|b", "plain"]
    assert ax.lines[0].get_ydata().tolist() == pytest.approx([12.3456, 24.6912, 37.0368])
    assert ax.lines[0].get_xdata().tolist() == [0, 1, 2]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == ("generation", "coverage (%)", "coverage per run")
    ax = figures["compare-qd-score.png"].axes[0]
    assert ax.get_title() == "QD score per run" and ax.get_legend() is not None
    assert tuple(figures["compare-size.png"].get_size_inches()) == (7.0, 4.5)
    h, w, _ = png_shape(paths[0])
    assert (h, w) == (540, 840)  # 7 x 4.5 inches at 120 dpi


def test_a_cvt_runs_centroids_are_read_from_its_final_container(tmp_path):
    run = fake_run(tmp_path / "c", [[0.1, 0.2]], [1.0], {"type": "cvt", "cells": 1, "bounds": [[0, 1], [0, 1]]})
    _, arrays = checkpoint.load(RunDir(run).final)
    arrays["container/centroids"] = np.array([[0.25, 0.75]])
    checkpoint.save(RunDir(run).final, {}, arrays)
    assert rp._centroids(run).tolist() == [[0.25, 0.75]]
    assert rp._centroids(fake_run(tmp_path / "g", [[0.1, 0.2]], [1.0], {"type": "grid", "shape": [1, 1]})) is None
