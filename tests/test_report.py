"""qdframe.report: figures of one run and the comparison of several."""

import json
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
import yaml
from matplotlib.quiver import Quiver

from qdframe import checkpoint, report as rp
from qdframe.cli import main
from qdframe.errors import UserError
from qdframe.metrics import COLUMNS, MetricsFile
from qdframe.recipe import load_recipe
from qdframe.results import RunDir, read_metrics
from qdframe.run import start_run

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
    from qdframe.recipe import load_recipe
    from qdframe.report import _names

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
