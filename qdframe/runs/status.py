"""Where a run or a pipeline stands: ``qdframe status DIR`` on a run folder or a pipeline's output.

A line per run folder at DIR or up to two levels below it (a pipeline's stages and their
foreach runs): in stage order for a pipeline's output (its pipeline.json; stages not reached
yet say 'not started'), else in path order. Each gives the status, generations (or evaluations)
done of the budget, size and coverage from the newest metrics row, and the pace (the median
over the last PACE_ROWS rows of a run that is not complete, with the time left at that pace and how long ago
it last wrote; over all rows of a finished one; a run past its budget re-checking its members
says so, and a re-checked one counts its generations without the re-check's row), and the task
parameters its task class names in ``status_params`` (a robot task's physics engine, say). Read-only:
it can be pointed at a run another process is writing.
"""

from __future__ import annotations

import json
import socket
import time
from pathlib import Path

import numpy as np

from qdframe.errors import UserError
from qdframe.storage.outputs import PIPELINE_FILE
from qdframe.storage.results import RunDir, process_alive, read_metrics

PACE_ROWS = 20  # the pace is measured over this many newest metrics rows


def run_folders(path: Path) -> list[Path]:
    """path itself if it is a run folder, else the run folders one or two levels below it."""
    if (path / "run.json").exists():
        return [path]
    return sorted({p.parent for pattern in ("*/run.json", "*/*/run.json") for p in path.glob(pattern)})


def budget_progress(row: dict, budget: dict, counts: str = "offspring") -> tuple[int, int, str]:
    """(done, total, metrics key) of a metrics row against a recipe's budget: generations
    after the initial batch (generation 0) of a generation budget, else evaluations (the
    simulated ones, with ``evaluation.budget_counts`` ``counts`` simulated); total 0 if none is
    set."""
    if budget.get("generations") is not None:
        return int(row["generation"]), int(budget["generations"]), "generation"
    if counts == "simulated" and "simulated" in row:
        return int(row["simulated"]), int(budget.get("evaluations") or 0), "simulated"
    return int(row["evaluations"]), int(budget.get("evaluations") or 0), "evaluations"


def describe(folder: Path, now: float | None = None) -> str:
    """One line on the run folder (see the module docstring)."""
    run = RunDir(folder)
    status = run.read_status()
    state = status.get("status", "?")
    if "recipe_hash" not in status:  # a plugin stage's folder: its status is all there is
        return f"{state}"
    if state == "running" and "pid" in status and status.get("host") == socket.gethostname() \
            and not process_alive(status):
        state = (f"stopped (its process {status['pid']} ended without finishing: killed, or an "
                 f"evaluation ended the process; `qdframe resume {folder}` continues it)")
    elif state in ("failed", "interrupted"):
        why = f": {status['error']}" if status.get("error") else ""
        state = f"{state}{why} (`qdframe resume {folder}` continues it)"
    try:
        rows = read_metrics(folder)
    except UserError:
        rows = []
    if not rows:
        return f"{state}, nothing evaluated yet"
    recipe = run.read_recipe() or {}
    budget = recipe.get("budget") or {}
    last = rows[-1]
    rechecked = run.recheck_report.exists() and len(rows) > 1  # its last row is the re-check's
    counts = (recipe.get("evaluation") or {}).get("budget_counts", "offspring")
    done, total, key = budget_progress(rows[-2] if rechecked else last, budget, counts)
    unit = {"generation": "generations", "simulated": "simulated evaluations"}.get(key, "evaluations")
    if total and done > total:  # a budget lowered in recipe.yaml after the run went past it
        reached = (f"{unit} {done:,}, past its budget of {total:,} (lowered in recipe.yaml after the "
                   f"run went past it)")
    else:
        reached = f"{unit} {done:,}/{total:,}" + (f" ({done / total:.0%})" if total else "")
    text = (f"{state}, {reached}"
            + f", {int(last['evaluations']):,} evaluations, {int(last['size']):,} members"
            + (" after the re-check" if rechecked else "") + f", coverage {last['coverage']:.1%}"
            + task_params(recipe))
    # the budget is spent and the final members are being re-evaluated (the recipe's recheck)
    rechecking = status.get("status") == "running" and run.unchecked.with_suffix(".npz").exists() \
        and not run.recheck_report.exists()
    finished = status.get("status") == "complete"
    pace = run_pace(rows, key, whole=finished)
    if pace is not None:
        evals_per_s, seconds_per_step = pace
        text += f", {evals_per_s:,.1f} evals/s"
        if not finished and not rechecking and total and seconds_per_step > 0 and done <= total:
            text += f", about {format_duration((total - done) * seconds_per_step)} left at this pace"
    if rechecking:
        text += f", re-checking its {int(last['size']):,} members (recheck.task)"
    metrics_file = next((p for p in (run.metrics("csv"), run.metrics("jsonl")) if p.exists()), None)
    if not finished and metrics_file is not None:
        age = (now if now is not None else time.time()) - metrics_file.stat().st_mtime
        text += f"; last written {format_duration(age)} ago"
    return text


def run_pace(rows: list[dict], key: str, whole: bool) -> tuple[float, float] | None:
    """(evaluations per s, s per budget step) from a run's metrics rows; None without two rows
    apart in time. whole: the whole run's average (a finished run). Otherwise the medians over
    the last PACE_ROWS row-to-row intervals, so that one stall (a suspended process, a slow
    checkpoint) does not set the pace of a running one."""
    recent = rows if whole else rows[-PACE_ROWS:]
    t, evals, steps = (np.array([r[c] for r in recent], dtype=float) for c in ("elapsed_s", "evaluations", key))
    if whole:
        seconds, n_steps = t[-1] - t[0], steps[-1] - steps[0]
        if len(t) < 2 or seconds <= 0:
            return None
        return (evals[-1] - evals[0]) / seconds, seconds / n_steps if n_steps > 0 else 0.0
    dt, de, ds = np.diff(t), np.diff(evals), np.diff(steps)
    moving = dt > 0
    if not moving.any():
        return None
    advancing = moving & (ds > 0)
    per_step = float(np.median(dt[advancing] / ds[advancing])) if advancing.any() else 0.0
    return float(np.median(de[moving] / dt[moving])), per_step


def task_params(recipe: dict) -> str:
    """', NAME VALUE' for each parameter the run's task class lists in ``status_params`` (its
    default when the saved recipe predates the parameter); '' if there are none."""
    from qdframe.plugins import load_registry
    from qdframe.recipes.schema import params_of

    task = recipe.get("task")
    if not isinstance(task, dict):
        return ""
    try:
        cls = load_registry(tuple(recipe.get("plugins", []))).get("task", task.get("type"))
    except Exception:  # noqa: BLE001 - a plugin no longer installed: nothing to add
        return ""
    defaults = {p.name: p.default for p in params_of(cls)}
    return "".join(f", {name} {task.get(name, defaults.get(name))}"
                   for name in getattr(cls, "status_params", ()))


def planned_folders(root: Path) -> list[Path]:
    """A pipeline output's stage folders in stage order, from its pipeline.json ([] without)."""
    try:
        plan = json.loads((root / PIPELINE_FILE).read_text())
        return [root / f for stage in plan["stages"] for f in stage["folders"]]
    except (OSError, ValueError, KeyError, TypeError):
        return []


def status_lines(path: str | Path) -> list[str]:
    """'FOLDER: description' for every run folder at or below path; a pipeline's output lists
    its stages in order, the ones not reached yet as 'not started'."""
    root = Path(path)
    if not root.is_dir():
        raise UserError(f"{root}: {'not a folder' if root.exists() else 'no such folder'}")
    found = run_folders(root)
    planned = planned_folders(root)
    folders = planned + [f for f in found if f not in planned]
    if not found and not planned:
        raise UserError(f"{root}: no run folders here (none has a run.json)")
    return [f"{folder.relative_to(root) if folder != root else folder}: "
            f"{describe(folder) if folder in found else 'not started'}" for folder in folders]


def format_duration(seconds: float) -> str:
    """'2 h 05 min', '4 min 10 s', '12 s'; '?' for nan."""
    if seconds != seconds:
        return "?"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min"
    if s >= 60:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s} s"
