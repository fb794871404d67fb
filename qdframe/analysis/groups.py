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
ties counted half; 0.5 is no effect), and the smallest p-value the exact test can give at those
group sizes, ``p_floor`` = 2 / C(n1 + n2, n1) (0.1 for 3 runs against 3, 0.0079 for 5 against 5):
small groups cannot show a difference at p < 0.05 however large it is.

Comparisons that cannot mislead (``check_groups``, before any figure is read or written): a run
folder (resolved path) counts once over all groups, always; within a group the runs share the
task (its type and parameters, but for parameters that name the run's input folders: seeds of
layer 2 may read different layer-1 runs), the container (type, shape or cells, bounds, coverage
grid; null bounds are the task's range) and, unless read at ``generation``, the budget; across
groups the runs share the container and, unless read at ``generation``, the budget (the task may
differ: that is what groups compare). A mismatch is one UserError naming the two runs and what
differs, unless ``allow_mismatch``: then the table and comparison.json say what differs
(``mismatch``, ``warnings``). Fewer than 30 shared cells (but some) is a warning too.

Length: grouping runs, the refusals of groups that could mislead, and each group's and pair's statistics make one comparison; the statistics are scipy's.
"""

from __future__ import annotations

import json
import math
from itertools import combinations
from pathlib import Path

import numpy as np
from scipy import stats

from qdframe.errors import UserError
from qdframe.storage.results import RunDir

METRICS = {  # key -> (label, scale for display, format)
    "size": ("size", 1.0, ".0f"),
    "coverage": ("coverage (%)", 100.0, ".2f"),
    "reach_fill": ("reach fill (%)", 100.0, ".1f"),
    "qd_score": ("QD score", 1.0, ".6g"),
    "mean_fitness": ("mean fitness", 1.0, ".4g"),
    "shared_fitness": ("mean fitness on shared cells", 1.0, ".4g"),
}
CURVES = ("size", "coverage", "qd_score", "mean_fitness")
GEOMETRY = ("type", "shape", "cells", "bounds", "coverage_shape", "coverage_bounds")  # container keys compared
FEW_SHARED_CELLS = 30  # below this (and above 0), the mean on shared cells is flagged as noisy
CLI_FLAGS = ("--allow-mismatch", "--generation G")  # how the user waives a mismatch, reads at a generation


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


def p_floor(n1: int, n2: int) -> float:
    """The smallest two-sided p-value of the exact Mann-Whitney U test without ties for groups of
    n1 and n2 runs: 2 / C(n1 + n2, n1) (every run of one group above every run of the other)."""
    return min(1.0, 2.0 / math.comb(n1 + n2, n1))


# -- what may be compared ----------------------------------------------------------------------
def _show(value) -> str:
    """A recipe value in a message: strings bare, the rest as JSON, long ones cut."""
    text = value if isinstance(value, str) else json.dumps(value, default=str)
    return text if len(text) <= 80 else text[:77] + "..."


def _without_inputs(value, paths: set[str]):
    """value with the strings (and lists of strings) that name the run's input folders replaced
    by a mark: seeds of a layer may read different runs of the layer below."""
    if isinstance(value, str) and value in paths:
        return "<input folder>"
    if isinstance(value, list) and value and all(isinstance(v, str) and v in paths for v in value):
        return "<input folders>"
    if isinstance(value, dict):
        return {k: _without_inputs(v, paths) for k, v in value.items()}
    if isinstance(value, list):
        return [_without_inputs(v, paths) for v in value]
    return value


class _Setting:
    """What a run folder's resolved recipe says of its task (input folders marked), container
    (GEOMETRY) and budget; ``bounds()``: the container's bounds, or the task's range for null."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.recipe = RunDir(folder).read_recipe() or {}
        paths = set()
        for v in (self.recipe.get("inputs") or {}).values():
            paths.update([v] if isinstance(v, str) else v or [])
        self.task = _without_inputs(self.recipe.get("task"), paths)
        container = self.recipe.get("container") or {}
        self.container = {k: container.get(k) for k in GEOMETRY}
        self.budget = self.recipe.get("budget")
        self._range = None

    def bounds(self):
        if self.container["bounds"] is not None:
            return self.container["bounds"]
        if self._range is None:
            from qdframe.analysis.report import _task

            task = _task(self.recipe)
            self._range = ([[float(lo), float(hi)] for lo, hi in zip(task.descriptor_low, task.descriptor_high)]
                           if task is not None else f"the range of task {_show(self.task)}")
        return self._range


def _diff(a, b, where: str) -> list[str]:
    """'key (a against b)' for each dotted key where a and b differ (only the type where the
    types differ: the rest then means other things)."""
    if isinstance(a, dict) and isinstance(b, dict):
        if "type" in a and "type" in b and a["type"] != b["type"]:
            return [f"{where}.type ({_show(a['type'])} against {_show(b['type'])})"]
        return [d for k in list(a) + [k for k in b if k not in a]
                for d in _diff(a.get(k), b.get(k), f"{where}.{k}")]
    return [] if a == b else [f"{where} ({_show(a)} against {_show(b)})"]


def _differences(a: _Setting, b: _Setting, task: bool, budget: bool) -> list[str]:
    """What differs between two runs' settings: the container always, the task and the budget
    if asked. Null bounds are the task's range: read (the task built) unless both are null of
    the same task."""
    out = _diff(a.task, b.task, "task") if task else []
    ca, cb = dict(a.container), dict(b.container)
    if ca["type"] == cb["type"] and (ca["bounds"] is None or cb["bounds"] is None) \
            and not (ca["bounds"] is None and cb["bounds"] is None and a.task == b.task):
        ca["bounds"], cb["bounds"] = a.bounds(), b.bounds()
    out += _diff(ca, cb, "container")
    if budget:
        out += _diff(a.budget, b.budget, "budget")
    return out


def check_runs_once(groups: dict[str, list[Path]]) -> None:
    """UserError if a run folder (resolved) is in the groups twice: never two seeds."""
    seen: dict[Path, str] = {}
    for label, folders in groups.items():
        for folder in folders:
            key = Path(folder).resolve()
            if key in seen:
                where = f"twice in group {label!r}" if seen[key] == label else \
                    f"in group {seen[key]!r} and in group {label!r}"
                raise UserError(f"compare: {folder} is given {where}; a run counts once over all groups "
                                "(a group's seeds are different runs)")
            seen[key] = label


def check_groups(groups: dict[str, list[Path]], generation: int | None = None, allow_mismatch: bool = False,
                 flags: tuple[str, str] = CLI_FLAGS) -> list[str]:
    """Refuse groups that would mislead (see the module docstring): a run twice always; runs of
    a group that differ in task, container or (``generation`` None) budget, or groups that differ
    in container or (``generation`` None) budget, unless ``allow_mismatch``. Returns what differs
    (one line each; empty when nothing does). ``flags``: how the user waives a mismatch and reads
    runs at a generation, named in the refusal."""
    check_runs_once(groups)
    allow, at = flags
    settings = {label: [_Setting(Path(f)) for f in folders] for label, folders in groups.items()}
    found = []
    for label, runs in settings.items():
        for run in runs[1:]:
            diffs = _differences(runs[0], run, task=True, budget=generation is None)
            if diffs:
                found.append((f"group {label!r}: {runs[0].folder} and {run.folder} differ in {', '.join(diffs)}",
                              "a group pools seeds of one setting", any(d.startswith("budget.") for d in diffs)))
    labels = list(settings)
    for label in labels[1:]:
        a, b = settings[labels[0]][0], settings[label][0]
        diffs = _differences(a, b, task=False, budget=generation is None)
        if diffs:
            what = "container" if generation is not None else "container and budget"
            found.append((f"groups {labels[0]!r} and {label!r}: {a.folder} and {b.folder} differ in {', '.join(diffs)}",
                          f"groups are compared on one {what}", any(d.startswith("budget.") for d in diffs)))
    if found and not allow_mismatch:
        line, rule, budget = found[0]
        hint = f"{at} compares runs of different budgets at generation G; " if budget else ""
        raise UserError(f"compare: {line}; {rule} ({hint}{allow} to compare anyway)")
    return [line for line, _, _ in found]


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
    from qdframe.analysis.report import _load, _reach_fill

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
    from qdframe.analysis.report import _load
    from qdframe.storage.results import load_archive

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
    from qdframe.storage.results import read_metrics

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


def summarise(groups: dict[str, list[Path]], generation: int | None = None, allow_mismatch: bool = False,
              flags: tuple[str, str] = CLI_FLAGS) -> dict:
    """The final figures of groups of runs, as plain data (JSON-ready):

    {"metrics": [key, ...], "generation": generation, "shared_cells": how many (None: not given),
    "mismatch": [what differs, one line each: only with allow_mismatch], "warnings": [the table's
    warning lines], "groups": {label: {"runs": [folder, ...], "values": {key: [per run]},
    "summary": {key: interval(...) or None}}}, "tests": [{"a": label, "b": label, "p_floor":
    p_floor(n_a, n_b), key: rank_test or None, ...}]}; a summary or test is None where a value is
    not finite (reach fill of a container that is not a grid, or a run read before its end).
    Tests: each pair of groups with at least two runs each. Groups that would mislead are refused
    first (``check_groups``)."""
    for folders in groups.values():
        for folder in folders:
            RunDir(folder).read_status()  # a clear error for a folder that is not a run
    mismatch = check_groups(groups, generation, allow_mismatch, flags)
    values = {label: finals(folders, generation) for label, folders in groups.items()}
    cells, fitness = shared_cells([f for folders in groups.values() for f in folders], generation)
    first = 0  # the group's first run in fitness
    for label, folders in groups.items():
        values[label]["shared_fitness"] = np.array([
            np.mean([fitness[first + i][c] for c in cells]) if cells is not None and len(cells) else np.nan
            for i in range(len(folders))])
        first += len(folders)
    finite = lambda v: bool(np.isfinite(v).all())  # noqa: E731
    warnings = [f"Warning: {line} (compared anyway, as asked)." for line in mismatch]
    if cells is not None and 0 < len(cells) < FEW_SHARED_CELLS:
        warnings.append(f"Warning: only {len(cells):,} cells are filled by every run; a mean over so few "
                        "cells is noisy.")
    out = {"metrics": list(METRICS), "generation": generation,
           "shared_cells": None if cells is None else len(cells), "mismatch": mismatch,
           "warnings": warnings, "groups": {}, "tests": []}
    for label, v in values.items():
        out["groups"][label] = {"runs": [str(f) for f in groups[label]],
                                "values": {k: v[k].tolist() for k in METRICS},
                                "summary": {k: interval(v[k]) if finite(v[k]) else None for k in METRICS}}
    for a, b in combinations(values, 2):
        if len(groups[a]) > 1 and len(groups[b]) > 1:
            out["tests"].append({"a": a, "b": b, "p_floor": p_floor(len(groups[a]), len(groups[b])), **{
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
                   generation: int | None = None, allow_mismatch: bool = False,
                   flags: tuple[str, str] = CLI_FLAGS) -> tuple[str, list[Path]]:
    """(Markdown: the final figures per group, or at ``generation``, and the rank tests between
    groups, the figures); also out/comparison.md and out/comparison.json (``summarise``). Groups
    that differ where they should not are refused (``check_groups``), or with ``allow_mismatch``
    compared with a warning line saying what differs; ``flags`` as there."""
    from qdframe.analysis.report import _figure, _save

    if statistic not in ("median", "mean"):
        raise UserError(f"compare: --stat must be median or mean, got {statistic!r}")
    if generation is not None and generation < 0:
        raise UserError(f"compare: the generation must be a whole number >= 0, got {generation}")
    out = Path(out)
    summary = summarise(groups, generation, allow_mismatch, flags)
    when = "Final figures" if generation is None else f"Figures at generation {generation:,}"
    first = len(summary["mismatch"])  # the warnings of what differs come first, the rest below
    lines = [f"{when} per group: median [inter-quartile range]; mean (95 % t-interval), "
             "over the group's runs.", "", *[line for w in summary["warnings"][:first] for line in (w, "")],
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
    lines += [line for w in summary["warnings"][first:] for line in ("", w)]
    if summary["tests"]:
        lines += ["", "Two-sided Mann-Whitney U test between groups: U of the first group, p-value, "
                  "A12 (the chance that a run of the first scores higher; 0.5: no difference), and the "
                  "smallest p the exact test can give at the two groups' sizes, 2 / C(n1 + n2, n1), reached "
                  "only when every run of one group is above every run of the other (values with ties are "
                  "tested by scipy's normal approximation instead, which that bound does not limit).", "",
                  "| groups | " + " | ".join(m[0] for m in METRICS.values()) + " | smallest p possible |",
                  "|" + "|".join(["---"] + ["---:"] * len(METRICS) + ["---"]) + "|"]
        for t in summary["tests"]:
            floor = f"{t['p_floor']:.2g} ({len(groups[t['a']])} against {len(groups[t['b']])} runs)"
            lines.append(f"| {t['a']} vs {t['b']} | " + " | ".join(rank_cell(t[k]) for k in METRICS)
                         + f" | {floor} |")
        floors = sorted({(len(groups[t['a']]), len(groups[t['b']]), t["p_floor"]) for t in summary["tests"]})
        weak = [(n1, n2, f) for n1, n2, f in floors if f >= 0.05]
        if weak:
            lines += ["", "; ".join(f"p cannot go below {f:.2g} with {n1} against {n2} runs" for n1, n2, f in weak)
                      + ": no difference between such groups can reach p < 0.05, however large."]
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
