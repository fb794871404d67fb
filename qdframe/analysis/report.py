"""Figures and tables of finished runs: ``qdframe report`` and ``qdframe compare``.

``report(run_dir)`` draws the final archive (a fitness heat map for 2-D descriptors, the three
pairwise projections for 3-D, the first two dimensions beyond), the metric curves and, for a
run with ``emitters``, the per-emitter curves.
``compare(run_dirs, out)`` tabulates the final metrics of several runs (Markdown) and overlays
their curves. Figures are drawn on matplotlib's Agg canvas (no pyplot, no display needed).

Length: the two commands' figures share their axes, colours and table formats; split, each half would import the other's helpers.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qdframe.errors import UserError
from qdframe.runs.metrics import reach_fill
from qdframe.storage.results import RunDir, check_complete, load_archive, read_metrics

DPI = 120
CMAP = "viridis"
YAW_MARKS = 40  # orientation marks across the width of a figure, at most

# metric column -> (name, unit or "", scale applied to the values for display)
CURVES = {
    "size": ("collection size", "individuals", 1.0),
    "coverage": ("coverage", "%", 100.0),
    "qd_score": ("QD score", "", 1.0),
    "mean_fitness": ("mean fitness", "", 1.0),
    "max_fitness": ("max fitness", "", 1.0),
    "evaluations": ("evaluations", "", 1.0),
}
COMPARED = ("coverage", "size", "mean_fitness", "qd_score")


# -- loading ---------------------------------------------------------------------------------
def _load(run_dir: str | Path, where: str) -> tuple[Path, dict, list[dict]]:
    """(absolute folder, recipe, metric rows) of a complete run; UserError otherwise."""
    path = check_complete(Path(run_dir), where)
    rows = read_metrics(path)
    if not rows:
        raise UserError(f"{run_dir}: the metrics file has no rows")
    return path, RunDir(path).read_recipe(), rows


def _task(recipe: dict):
    """The run's task, built (its constructor is cheap by contract), or None if it cannot be."""
    from qdframe.recipes.build import make
    from qdframe.plugins import load_registry

    try:
        return make(load_registry(tuple(recipe["plugins"])), "task", recipe["task"], "task")
    except (UserError, ValueError, TypeError, OSError):  # the task cannot be built here
        return None


def _fitness_label(recipe: dict) -> str:
    """The colour-bar label of fitness: the task's ``fitness_name`` (with its unit), else 'fitness'."""
    return getattr(_task(recipe), "fitness_name", None) or "fitness"


def _names(recipe: dict, dim: int) -> list[str]:
    """Axis labels of the descriptors: the task's ``descriptor_names``, else 'descriptor i'."""
    names = list(getattr(_task(recipe), "descriptor_names", ()) or ())
    return names if len(names) == dim else [f"descriptor {i + 1}" for i in range(dim)]


def _bounds(recipe: dict, descriptor: np.ndarray) -> np.ndarray:
    """(d, 2) descriptor bounds: the container's, else the task's range, else the data's (then
    only approximate for a grid's cells)."""
    conf = recipe["container"]
    given = conf.get("bounds") or conf.get("coverage_bounds")
    if given is not None:
        return np.asarray(given, dtype=float)
    task = _task(recipe)
    if task is not None:
        return np.column_stack([task.descriptor_low, task.descriptor_high]).astype(float)
    if descriptor.shape[0] == 0:
        return np.tile([0.0, 1.0], (descriptor.shape[1], 1))
    low, high = descriptor.min(axis=0), descriptor.max(axis=0)
    pad = np.where(high > low, 0.05 * (high - low), 0.5)
    return np.column_stack([low - pad, high + pad])


def _axis_label(key: str) -> str:
    name, unit, _ = CURVES[key]
    return f"{name} ({unit})" if unit else name


def _curve(rows: list[dict], key: str) -> tuple[np.ndarray, np.ndarray]:
    """(generations, values of key scaled for display)."""
    scale = CURVES[key][2]
    return (np.array([r["generation"] for r in rows], dtype=float),
            np.array([r[key] for r in rows], dtype=float) * scale)


def _figure(rows: int, cols: int, size: tuple, **kw) -> tuple[Figure, np.ndarray]:
    """A figure of size (inches) on an Agg canvas and its (rows, cols) axes."""
    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig, fig.subplots(rows, cols, squeeze=False, **kw)


def _save(fig: Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    return path


# -- the archive -----------------------------------------------------------------------------
def _grid_image(ax, arch: dict, shape: tuple, bounds: np.ndarray, i: int, j: int):
    """imshow of the best fitness per cell over grid dimensions (i, j), the others maxed out."""
    full = np.full(shape, np.nan)
    full[np.unravel_index(arch["slot"], shape)] = arch["fitness"]
    others = tuple(k for k in range(len(shape)) if k not in (i, j))
    plane = np.fmax.reduce(full, axis=others) if others else full
    cmap = matplotlib.colormaps[CMAP].with_extremes(bad="0.9")
    return ax.imshow(plane.T, origin="lower", cmap=cmap, aspect="auto", interpolation="nearest",
                     extent=(bounds[i, 0], bounds[i, 1], bounds[j, 0], bounds[j, 1]),
                     vmin=arch["fitness"].min(), vmax=arch["fitness"].max())


def _cvt_image(ax, arch: dict, centroids: np.ndarray, bounds: np.ndarray, pixels: int = 400):
    """The Voronoi cells of a 2-D CVT, each coloured by its member's fitness (grey: empty),
    drawn as the nearest centroid of every pixel of a pixels x pixels raster."""
    from scipy.spatial import cKDTree

    xs = np.linspace(*bounds[0], pixels)
    ys = np.linspace(*bounds[1], pixels)
    grid = np.stack(np.meshgrid(xs, ys, indexing="xy"), axis=-1).reshape(-1, 2)
    cell = cKDTree(centroids).query(grid)[1]
    value = np.full(len(centroids), np.nan)
    value[arch["slot"]] = arch["fitness"]
    cmap = matplotlib.colormaps[CMAP].with_extremes(bad="0.9")
    return ax.imshow(value[cell].reshape(pixels, pixels), origin="lower", cmap=cmap, aspect="auto",
                     interpolation="nearest", extent=(*bounds[0], *bounds[1]),
                     vmin=arch["fitness"].min(), vmax=arch["fitness"].max())


def _filled_share(ax, desc: np.ndarray, shape: tuple, bounds: np.ndarray, i: int, j: int, k: int):
    """For members with no quality to show: the share of the cells along hidden dimension k
    that hold a member, per (i, j) cell of a grid of ``shape`` over bounds (grey: none)."""
    cells = np.stack([np.clip(((desc[:, d] - bounds[d, 0]) / np.ptp(bounds[d]) * shape[d]).astype(np.int64),
                              0, shape[d] - 1) for d in (i, j, k)], axis=1)
    filled = np.zeros((shape[i], shape[j], shape[k]), dtype=bool)
    filled[cells[:, 0], cells[:, 1], cells[:, 2]] = True
    share = filled.mean(axis=2)
    cmap = matplotlib.colormaps[CMAP].with_extremes(bad="0.9")
    return ax.imshow(np.where(share > 0, share, np.nan).T, origin="lower", cmap=cmap, aspect="auto",
                     interpolation="nearest", extent=(*bounds[i], *bounds[j]), vmin=0.0, vmax=1.0)


def _scatter(ax, desc: np.ndarray, colour: np.ndarray, i: int, j: int, vrange):
    """Points in dimensions (i, j), the highest colour values drawn on top."""
    order = np.argsort(colour, kind="stable")
    size = float(np.clip(4000 / max(len(colour), 1), 2, 40))
    return ax.scatter(desc[order, i], desc[order, j], c=colour[order], s=size, cmap=CMAP,
                      vmin=vrange[0], vmax=vrange[1], linewidths=0)


def _yaw_marks(ax, arch: dict, recipe: dict, bounds: np.ndarray) -> None:
    """Small black marks of the final orientation (extra "yaw", radians) of the fittest member in
    each square of a lattice YAW_MARKS squares across (a grid's cells if they are coarser)."""
    conf = recipe["container"]
    span = bounds[:, 1] - bounds[:, 0]
    side = span[0] / YAW_MARKS
    if conf["type"] == "grid":
        side = max(side, float(np.max(span / np.asarray(conf["shape"]))))
    d, fit = arch["descriptor"], arch["fitness"]
    square = np.floor((d - bounds[:, 0]) / side).astype(np.int64)
    bins = np.unique(square, axis=0, return_inverse=True)[1].reshape(-1)
    order = np.lexsort((fit, bins))  # by square, fittest last
    best = order[np.r_[bins[order][1:] != bins[order][:-1], True]]
    yaw = np.asarray(arch["yaw"], dtype=float).reshape(-1)[best]
    length = 0.8 * side
    ax.quiver(d[best, 0], d[best, 1], length * np.cos(yaw), length * np.sin(yaw), angles="xy",
              scale_units="xy", scale=1, pivot="middle", width=0.002, headwidth=3,
              headlength=3, headaxislength=2.5, color="black")
    ax.set_aspect("equal")


def _archive_figure(arch: dict, recipe: dict, title: str, centroids: np.ndarray | None = None) -> Figure:
    """The final members of load_archive in descriptor space (fitness against it in 1-D): a
    grid's cells or a 2-D CVT's cells (given its ``centroids``) coloured by fitness, else points;
    with no quality to show in 3-D (novelty search), each projection shows how much of the
    hidden dimension is filled."""
    desc, fit = arch["descriptor"], arch["fitness"]
    m, dim = desc.shape
    conf = recipe["container"]
    bounds = _bounds(recipe, desc)
    names = _names(recipe, dim)
    fitness = _fitness_label(recipe)
    title = f"{title} ({conf['type']}, {m} members" + (f", dimensions 1-2 of {dim})" if dim > 3
                                                          else ")")
    if dim == 1:
        fig, axes = _figure(1, 1, (6, 4))
        axes[0, 0].scatter(desc[:, 0], fit, s=8)
        axes[0, 0].set(xlim=bounds[0], xlabel=names[0], ylabel=fitness, title=title)
        return fig
    pairs = list(combinations(range(3), 2)) if dim == 3 else [(0, 1)]
    yaw = dim == 2 and "yaw" in arch  # positions in a plane: drawn to scale
    ratio = float(np.clip(np.ptp(bounds[0]) / np.ptp(bounds[1]), 0.5, 3.0))
    width = 3.8 * ratio + 2.0 if yaw else 5.8
    fig, axes = _figure(1, len(pairs), (width * len(pairs), 4.6))
    constant = m == 0 or np.ptp(fit) == 0
    for ax, (i, j) in zip(axes[0], pairs):
        ax.set(xlim=bounds[i], ylim=bounds[j], xlabel=names[i], ylabel=names[j])
        if m == 0:
            ax.text(0.5, 0.5, "empty archive", ha="center", va="center", transform=ax.transAxes)
            continue
        if conf["type"] == "grid" and not (constant and dim > 2):
            mappable, label = _grid_image(ax, arch, tuple(conf["shape"]), bounds, i, j), fitness
            if dim > 2:
                label = f"best over hidden dimensions: {fitness}"
        elif constant and dim > 2:  # no quality to show (novelty search): the hidden axis's fill
            k = next(k for k in range(dim) if k not in (i, j))
            shape = tuple(conf.get("shape") or conf.get("coverage_shape") or [10] * dim)
            mappable = _filled_share(ax, desc, shape, bounds, i, j, k)
            label = f"share of cells filled along {names[k]}"
        elif conf["type"] == "cvt" and dim == 2 and centroids is not None:
            mappable, label = _cvt_image(ax, arch, centroids, bounds), fitness
        else:
            mappable, label = _scatter(ax, desc, fit, i, j, (fit.min(), fit.max())), fitness
        fig.colorbar(mappable, ax=ax, label=label)
        if yaw:
            _yaw_marks(ax, arch, recipe, bounds)
    fig.suptitle(title)
    return fig


def _metrics_figure(rows: list[dict], title: str) -> Figure:
    fig, axes = _figure(2, 3, (13, 7), sharex=True)
    panels = [("size",), ("coverage",), ("qd_score",), ("mean_fitness", "max_fitness"),
              ("evaluations",)]
    for ax, keys in zip(axes.flat, panels):
        for key in keys:
            ax.plot(*_curve(rows, key), label=CURVES[key][0])
        if len(keys) > 1:
            ax.set(title="fitness", ylabel="fitness")
            ax.legend()
        else:
            ax.set(title=CURVES[keys[0]][0], ylabel=_axis_label(keys[0]))
    ax = axes.flat[5]
    for key in ("new", "improved"):
        ax.plot([r["generation"] for r in rows], [r[key] for r in rows], label=key)
    ax.set(title="additions", ylabel="individuals per generation")
    ax.legend()
    for ax in axes[1]:
        ax.set_xlabel("generation")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: metrics")
    return fig


def _centroids(path: Path) -> np.ndarray | None:
    """A CVT run's cell centroids (cells, d), None for other containers."""
    from qdframe.storage import checkpoint

    _meta, arrays = checkpoint.load(RunDir(path).final)
    return arrays.get("container/centroids")
def emitter_names(rows: list[dict]) -> list[str]:
    """The emitters of a run's metric rows (``e<i>_<type>``), in order; none for a selector run."""
    return [k[: -len("_evaluations")] for k in rows[0] if k.endswith("_evaluations")]


def _emitters_figure(rows: list[dict], names: list[str], title: str) -> Figure:
    """Per emitter: additions to the container per evaluation (a 10-generation moving
    average), generations it was active in so far (the scheduler's choices) and restarts so far."""
    fig, axes = _figure(1, 3, (15, 4.2), sharex=True)
    gen = np.array([r["generation"] for r in rows], dtype=float)
    col = lambda name, m: np.array([r[f"{name}_{m}"] for r in rows], dtype=float)  # noqa: E731
    window = np.ones(min(10, len(rows)))
    for name in names:
        added = np.convolve(col(name, "new") + col(name, "improved"), window, "same")
        evals = np.convolve(col(name, "evaluations"), window, "same")
        with np.errstate(invalid="ignore", divide="ignore"):
            axes[0, 0].plot(gen, np.where(evals > 0, added / evals, np.nan), label=name)
        axes[0, 1].plot(gen, col(name, "chosen"), label=name)
        axes[0, 2].plot(gen, col(name, "restarts"), label=name)
    for ax, t, y in zip(axes[0], ("additions per evaluation", "chosen (scheduler)", "restarts"),
                        ("new + improved / evaluations (10-gen. mean)", "generations active so far",
                         "so far")):
        ax.set(title=t, ylabel=y, xlabel="generation")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="small")
    fig.suptitle(f"{title}: emitters")
    return fig


def report(run_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Write archive.png, metrics.png and (with emitters) emitters.png of a complete run into
    out (default RUN_DIR/report)."""
    path, recipe, rows = _load(run_dir, "report")
    out = Path(out) if out is not None else path / "report"
    out.mkdir(parents=True, exist_ok=True)
    name = recipe.get("name") or path.name
    arch = load_archive(path)
    written = [_save(_archive_figure(arch, recipe, f"{name}: archive", _centroids(path)), out / "archive.png"),
               _save(_metrics_figure(rows, name), out / "metrics.png")]
    names = emitter_names(rows)
    if names:
        written.append(_save(_emitters_figure(rows, names, name), out / "emitters.png"))
    return written


# -- comparison ------------------------------------------------------------------------------
def _labels(paths: list[Path], recipes: list[dict], given: list[str]) -> list[str]:
    """Run names; folder names if names collide; the paths as given if those collide too."""
    for labels in ([r.get("name") or p.name for p, r in zip(paths, recipes)],
                   [p.name for p in paths]):
        if len(set(labels)) == len(labels):
            return labels
    return given


def _number(value: float, fmt: str) -> str:
    return "n/a" if not np.isfinite(value) else format(value, fmt)


def _reach_fill(path: Path, recipe: dict) -> float:
    """metrics.reach_fill of a grid run's final archive; nan for other containers."""
    container = recipe.get("container") or {}
    if container.get("type") != "grid":
        return float("nan")
    return reach_fill(load_archive(path)["slot"], tuple(container["shape"]))


def _table(labels: list[str], finals: list[dict], fills: list[float]) -> str:
    head = ["run", "evaluations", "size", "coverage (%)", "reach fill (%)", "QD score",
            "mean fitness", "max fitness"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] + ["---:"] * 7) + "|"]
    for label, r, fill in zip(labels, finals, fills):
        cells = [label.replace("|", "\\|"), f"{int(r['evaluations'])}", f"{int(r['size'])}",
                 _number(100 * r["coverage"], ".2f"), _number(100 * fill, ".1f"),
                 _number(r["qd_score"], ".6g"), _number(r["mean_fitness"], ".6g"),
                 _number(r["max_fitness"], ".6g")]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def compare(run_dirs: list[str | Path], out: str | Path) -> tuple[str, list[Path]]:
    """(Markdown table of final metrics, PNGs of overlaid curves) of complete runs; the table is
    also written to out/comparison.md. Reach fill (grids): metrics.reach_fill."""
    if not run_dirs:
        raise UserError("compare: give at least one run folder")
    loaded = [_load(d, "compare") for d in run_dirs]
    paths, recipes, all_rows = (list(x) for x in zip(*loaded))
    labels = _labels(paths, recipes, [str(d) for d in run_dirs])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = _table(labels, [rows[-1] for rows in all_rows],
                   [_reach_fill(p, r) for p, r in zip(paths, recipes)])
    (out / "comparison.md").write_text(table)
    figures = []
    for key in COMPARED:
        fig, axes = _figure(1, 1, (7, 4.5))
        ax = axes[0, 0]
        for label, rows in zip(labels, all_rows):
            ax.plot(*_curve(rows, key), label=label)
        ax.set(xlabel="generation", ylabel=_axis_label(key), title=f"{CURVES[key][0]} per run")
        ax.grid(alpha=0.3)
        ax.legend()
        figures.append(_save(fig, out / f"compare-{key.replace('_', '-')}.png"))
    return table, figures
