"""Groups of runs compared as QD papers do: several seeds per algorithm or setting, curves with
their spread, final figures with intervals, and a rank test between groups.

``parse_groups(args)``: each argument is ``LABEL=DIR[,DIR...]`` (a group of run folders, or of
the runs in folders of run folders), a run folder (a group of one), or a folder holding run
folders (a pipeline's ``foreach`` stage: a group of its runs, labelled by the folder's name).
``compare_groups(groups, out)`` writes out/comparison.md, out/comparison.json (``summarise``: the
same numbers, unrounded) and one figure per metric: the median over a group's runs with the
inter-quartile band (or the mean with its 95 % t-interval), against evaluations.

``generation``: read every run at that generation instead of at its end (its metrics row; the
curves stop there), so runs of a longer budget compare with shorter ones where the shorter end:
a run's first G generations do not depend on its budget. Reach fill needs the container, so it
is given only for runs that end at G.

Mean fitness on shared cells: each run's mean fitness over the cells that every run of every
group fills, so that groups which fill different regions compare on the same cells (a group
that also fills cells where good controllers are hard to find has a lower mean fitness over
its whole container without being worse cell for cell). Given only where every run is a grid
run of one shape and bounds, read at its end.

Final figures per group: median and inter-quartile range, mean and 95 % t-interval. Between each
pair of groups with at least two runs each: the two-sided Mann-Whitney U test (scipy; exact for
small samples without ties), its p-value and the effect size A12 = U / (n1 n2) (Vargha and
Delaney: the probability that a run of the first group scores higher than one of the second,
ties counted half; 0.5 is no effect).
"""

from __future__ import annotations

import json
from itertools import combinations
from pathlib import Path

import numpy as np
from scipy import stats

from .errors import UserError
from .results import RunDir

METRICS = {  # key -> (label, scale for display, format)
    "size": ("size", 1.0, ".0f"),
    "coverage": ("coverage (%)", 100.0, ".2f"),
    "reach_fill": ("reach fill (%)", 100.0, ".1f"),
    "qd_score": ("QD score", 1.0, ".6g"),
    "mean_fitness": ("mean fitness", 1.0, ".4g"),
    "shared_fitness": ("mean fitness on shared cells", 1.0, ".4g"),
}
CURVES = ("size", "coverage", "qd_score", "mean_fitness")


def run_folders_in(path: Path) -> list[Path]:
    """The run folders directly inside path, in name order."""
    return sorted(p for p in path.iterdir() if (p / "run.json").is_file()) if path.is_dir() else []


def _runs_of(path: Path) -> list[Path]:
    """[path] for a run folder (or anything else: the reader names what is wrong), the runs in it
    for a folder of run folders."""
    return [path] if (path / "run.json").is_file() else run_folders_in(path) or [path]


def parse_groups(args: list[str]) -> dict[str, list[Path]]:
    """Group label -> run folders, from the command line's arguments (see the module docstring)."""
    groups: dict[str, list[Path]] = {}
    for arg in args:
        label, sep, rest = arg.partition("=")
        if sep and label and not Path(arg).exists():
            folders = [run for p in rest.split(",") if p for run in _runs_of(Path(p))]
            if not folders:
                raise UserError(f"compare: group {label!r} names no run folder")
        else:
            path = Path(arg)
            if not path.exists():
                raise UserError(f"compare: {arg} does not exist")
            inner = [] if (path / "run.json").is_file() else run_folders_in(path)
            if not (path / "run.json").is_file() and not inner:
                raise UserError(f"compare: {arg} is neither a run folder nor a folder of run folders")
            label, folders = path.resolve().name, inner or [path]
        if label in groups:
            raise UserError(f"compare: group {label!r} given twice")
        groups[label] = folders
    if not groups:
        raise UserError("compare: give at least one run folder or group")
    return groups


def interval(values: np.ndarray) -> dict[str, float]:
    """n, median, quartiles, mean and the 95 % t-interval of the mean (nan with one value)."""
    v = np.asarray(values, dtype=float)
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    mean = float(v.mean())
    half = float(stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else np.nan
    return {"n": len(v), "median": float(med), "q1": float(q1), "q3": float(q3), "mean": mean,
            "low": mean - half, "high": mean + half}


def rank_test(a: np.ndarray, b: np.ndarray) -> dict[str, float]:
    """Two-sided Mann-Whitney U of a against b: U (of a), p-value, A12 = U / (n_a n_b)."""
    result = stats.mannwhitneyu(a, b, alternative="two-sided")
    return {"u": float(result.statistic), "p": float(result.pvalue),
            "a12": float(result.statistic) / (len(a) * len(b))}


def _rows_to(folder: Path, rows: list[dict], generation: int | None) -> list[dict]:
    """A run's metric rows up to and including ``generation`` (all of them for None)."""
    if generation is None:
        return rows
    kept = [row for row in rows if int(row["generation"]) <= generation]
    if not kept or int(kept[-1]["generation"]) != generation:
        raise UserError(f"compare: {folder} has no generation {generation} (it ran generations "
                        f"{int(rows[0]['generation'])}-{int(rows[-1]['generation'])})")
    return kept


def finals(folders: list[Path], generation: int | None = None) -> dict[str, np.ndarray]:
    """Metric -> (runs,) values of each run at its end, or at ``generation`` (reach fill for
    grids, and only where the run ends there; nan otherwise), but for shared_fitness (a
    property of the runs together: ``shared_cells``)."""
    from .report import _load, _reach_fill

    out: dict[str, list[float]] = {k: [] for k in METRICS if k != "shared_fitness"}
    for folder in folders:
        path, recipe, rows = _load(folder, "compare")
        kept = _rows_to(folder, rows, generation)
        at_end = len(kept) == len(rows)
        for key in out:
            if key == "reach_fill":
                out[key].append(_reach_fill(path, recipe) if at_end else np.nan)
            else:
                out[key].append(float(kept[-1][key]))
    return {k: np.array(v) for k, v in out.items()}


def shared_cells(folders: list[Path], generation: int | None = None) -> tuple[np.ndarray | None, list[dict]]:
    """(the grid cells every run fills, each run's {cell: fitness}); (None, []) unless every run
    is a grid run of one shape and bounds (the recipe's, or else the same task's range) read at
    its end: cells then mean the same region."""
    from .report import _load
    from .results import load_archive

    geometry = None
    for folder in folders:
        _path, recipe, rows = _load(folder, "compare")
        container = recipe.get("container") or {}
        bounds = container.get("bounds")  # none given: the task's range, so the same task
        here = (container.get("type"), container.get("shape"), bounds if bounds is not None else recipe.get("task"))
        if here[0] != "grid" or geometry not in (None, here) or len(_rows_to(folder, rows, generation)) != len(rows):
            return None, []
        geometry = here
    fitness = []
    for folder in folders:
        archive = load_archive(folder)
        fitness.append(dict(zip(archive["slot"].tolist(), archive["fitness"].tolist())))
    cells = set(fitness[0]).intersection(*fitness[1:])
    return np.array(sorted(cells), dtype=int), fitness


def group_curve(folders: list[Path], key: str, statistic: str, generation: int | None = None):
    """(evaluations, centre, band low, band high) over a group's runs, on the evaluations every
    run reached (runs are cut to the shortest, or at ``generation``); median and quartiles, or
    mean and its 95 % t-interval."""
    from .results import read_metrics

    runs = [_rows_to(f, read_metrics(f), generation) for f in folders]
    length = min(len(r) for r in runs)
    values = np.array([[row[key] for row in r[:length]] for r in runs], dtype=float)
    evaluations = np.array([row["evaluations"] for row in runs[0][:length]], dtype=float)
    if statistic == "median":
        low, centre, high = np.percentile(values, [25, 50, 75], axis=0)
    else:
        centre = values.mean(axis=0)
        half = stats.t.ppf(0.975, len(runs) - 1) * values.std(axis=0, ddof=1) / np.sqrt(len(runs)) \
            if len(runs) > 1 else np.zeros(length)
        low, high = centre - half, centre + half
    return evaluations, centre, low, high


def summarise(groups: dict[str, list[Path]], generation: int | None = None) -> dict:
    """The final figures of groups of runs, as plain data (JSON-ready):

    {"metrics": [key, ...], "generation": generation, "shared_cells": how many (None: not given),
    "groups": {label: {"runs": [folder, ...], "values": {key: [per run]},
    "summary": {key: interval(...) or None}}}, "tests": [{"a": label, "b": label, key: rank_test
    or None, ...}]}; a summary or test is None where a value is not finite (reach fill of a
    container that is not a grid, or a run read before its end). Tests: each pair of groups with
    at least two runs each."""
    for folders in groups.values():
        for folder in folders:
            RunDir(folder).read_status()  # a clear error for a folder that is not a run
    values = {label: finals(folders, generation) for label, folders in groups.items()}
    cells, fitness = shared_cells([f for folders in groups.values() for f in folders], generation)
    first = 0  # the group's first run in fitness
    for label, folders in groups.items():
        values[label]["shared_fitness"] = np.array([
            np.mean([fitness[first + i][c] for c in cells]) if cells is not None and len(cells) else np.nan
            for i in range(len(folders))])
        first += len(folders)
    finite = lambda v: bool(np.isfinite(v).all())  # noqa: E731
    out = {"metrics": list(METRICS), "generation": generation,
           "shared_cells": None if cells is None else len(cells), "groups": {}, "tests": []}
    for label, v in values.items():
        out["groups"][label] = {"runs": [str(f) for f in groups[label]],
                                "values": {k: v[k].tolist() for k in METRICS},
                                "summary": {k: interval(v[k]) if finite(v[k]) else None for k in METRICS}}
    for a, b in combinations(values, 2):
        if len(groups[a]) > 1 and len(groups[b]) > 1:
            out["tests"].append({"a": a, "b": b, **{
                k: rank_test(values[a][k], values[b][k]) if finite(values[a][k]) and finite(values[b][k])
                else None for k in METRICS}})
    return out


def _plain(value):
    """value with its non-finite floats as None (strict JSON)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return None if isinstance(value, float) and not np.isfinite(value) else value


def cell(summary: dict | None, fmt: str, scale: float = 1.0) -> str:
    """A table cell: median [q1, q3]; mean (95 % t-interval) - the value alone for one run."""
    if summary is None:
        return "n/a"
    if summary["n"] == 1:
        return format(summary["median"] * scale, fmt)
    med, q1, q3 = (format(summary[k] * scale, fmt) for k in ("median", "q1", "q3"))
    mean, low, high = (format(summary[k] * scale, fmt) for k in ("mean", "low", "high"))
    return f"{med} [{q1}, {q3}]; {mean} ({low} to {high})"


def rank_cell(test: dict | None) -> str:
    """A table cell of a rank test: U, p, A12."""
    return "n/a" if test is None else f"U {test['u']:.1f}, p {test['p']:.3g}, A12 {test['a12']:.2f}"


def compare_groups(groups: dict[str, list[Path]], out: str | Path, statistic: str = "median",
                   generation: int | None = None) -> tuple[str, list[Path]]:
    """(Markdown: the final figures per group, or at ``generation``, and the rank tests between
    groups, the figures); also out/comparison.md and out/comparison.json (``summarise``)."""
    from .report import _figure, _save

    if statistic not in ("median", "mean"):
        raise UserError(f"compare: --stat must be median or mean, got {statistic!r}")
    if generation is not None and generation < 0:
        raise UserError(f"compare: the generation must be a whole number >= 0, got {generation}")
    out = Path(out)
    summary = summarise(groups, generation)
    when = "Final figures" if generation is None else f"Figures at generation {generation:,}"
    lines = [f"{when} per group: median [inter-quartile range]; mean (95 % t-interval), "
             "over the group's runs.", "",
             "| group | runs | " + " | ".join(m[0] for m in METRICS.values()) + " |",
             "|" + "|".join(["---", "---:"] + ["---:"] * len(METRICS)) + "|"]
    for label, g in summary["groups"].items():
        cells = [cell(g["summary"][k], fmt, scale) for k, (_, scale, fmt) in METRICS.items()]
        lines.append(f"| {label} | {len(groups[label])} | " + " | ".join(cells) + " |")
    shared = summary["shared_cells"]
    lines += ["", "Mean fitness on shared cells: " + (
        "n/a (given where every run is a grid run of one shape and bounds, read at its end)." if shared is None
        else "n/a (no cell is filled by every run)." if shared == 0
        else f"each run's mean over the {shared:,} cells every run fills.")]
    if summary["tests"]:
        lines += ["", "Two-sided Mann-Whitney U test between groups: U of the first group, p-value, "
                  "A12 (the chance that a run of the first scores higher; 0.5: no difference).", "",
                  "| groups | " + " | ".join(m[0] for m in METRICS.values()) + " |",
                  "|" + "|".join(["---"] + ["---:"] * len(METRICS)) + "|"]
        for t in summary["tests"]:
            lines.append(f"| {t['a']} vs {t['b']} | " + " | ".join(rank_cell(t[k]) for k in METRICS) + " |")
    (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, allow_nan=False))
    table = "\n".join(lines) + "\n"
    (out / "comparison.md").write_text(table)
    figures = []
    band = "inter-quartile range" if statistic == "median" else "95 % interval of the mean"
    for key in CURVES:
        fig, axes = _figure(1, 1, (7, 4.5))
        ax = axes[0, 0]
        label, scale = METRICS[key][0], METRICS[key][1]
        for name, folders in groups.items():
            x, centre, low, high = group_curve(folders, key, statistic, generation)
            line, = ax.plot(x, centre * scale, label=f"{name} (n = {len(folders)})")
            ax.fill_between(x, low * scale, high * scale, color=line.get_color(), alpha=0.2, lw=0)
        ax.set(xlabel="evaluations", ylabel=label, title=f"{label}: {statistic} and {band}")
        ax.grid(alpha=0.3)
        ax.legend()
        figures.append(_save(fig, out / f"compare-{key.replace('_', '-')}.png"))
    return table, figures
