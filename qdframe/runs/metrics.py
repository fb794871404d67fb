"""Per-generation metrics of a run and the file they are appended to."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay, QhullError

from qdframe.storage.checkpoint import atomic_write_text

COLUMNS = ("generation", "evaluations", "simulated", "reused", "size", "coverage", "qd_score",
           "mean_fitness", "max_fitness", "new", "improved", "invalid", "failed", "evals_per_s",
           "elapsed_s", "checkpoint_s")
"""evaluations counts the offspring evaluated so far (initial batch included), simulated those
the task was run for and reused those that took the evaluation cache's result of an exact copy
(qdframe/executors/cache.py; 0 for a task that is not deterministic), so simulated + reused = evaluations,
all three cumulative; qd_score = sum(fitness - qd_offset) over members; coverage in [0, 1]; evals_per_s is the
wall-clock rate of the last generation (ask, evaluate, tell); failed counts individuals with
no usable result (the task raised, hung or died, or returned NaN or an infinity for a valid
individual), invalid those the task itself marked invalid; elapsed_s the run's wall-clock
time so far, everything included; checkpoint_s the part of it spent writing checkpoints. A
run with ``emitters`` adds, per emitter NAME (``e<i>_<type>``): NAME_evaluations, NAME_new and
NAME_improved (its genomes of the generation and what the container made of them), NAME_restarts
and NAME_chosen (generations it was active in), both cumulative; 0 for the initial batch."""


def measure(container, *, qd_offset: float) -> dict:
    """Size, coverage, QD score, mean and max fitness of a container."""
    fitness = container.store.arrays["fitness"][container.slots()]
    has = fitness.size > 0
    return {
        "size": int(fitness.size),
        "coverage": float(container.coverage()),
        "qd_score": float(np.sum(fitness - qd_offset)) if has else 0.0,
        "mean_fitness": float(fitness.mean()) if has else float("nan"),
        "max_fitness": float(fitness.max()) if has else float("nan"),
    }


def reach_fill(slots: np.ndarray, shape: tuple[int, ...]) -> float:
    """Share of a grid's cells inside the convex hull of its filled cells that are filled.

    slots: (m,) flat indices of the filled cells of a grid of ``shape`` (2 or 3 dimensions).
    Unlike coverage it does not depend on how far the grid's bounds reach past what a run can
    reach, so it compares grids of different extents. nan for other dimensions or fewer filled
    cells than span a hull. Cells are equal-width, so the hull is taken in cell coordinates.
    """
    if len(shape) not in (2, 3):
        return float("nan")
    filled = np.stack(np.unravel_index(np.asarray(slots, dtype=np.int64), shape), axis=1)
    if len(filled) <= len(shape):
        return float("nan")
    try:
        hull = Delaunay(filled)
    except QhullError:  # too few cells, or all on one line or plane
        return float("nan")
    cells = np.stack(np.unravel_index(np.arange(int(np.prod(shape))), shape), axis=1)
    inside = int(np.count_nonzero(hull.find_simplex(cells, tol=1e-9) >= 0))
    return len(filled) / inside


class MetricsFile:
    """Appends rows to metrics.csv or metrics.jsonl, flushed after each row (not fsynced: rows
    past the last checkpoint are dropped and rewritten on resume anyway). ``extra``: columns
    after COLUMNS (per-emitter metrics), 0 in a row that lacks them. Rows appended to an existing
CSV file (a resumed run) follow that file's header, so an older run's file stays readable."""

    def __init__(self, path: Path, fmt: str, extra: list[str] | tuple[str, ...] = ()):
        self.path, self.fmt = Path(path), fmt
        self.extra = tuple(extra)
        self.columns: tuple[str, ...] | None = None  # an existing file's own (an older run's)

    def append(self, row: dict) -> None:
        new = not self.path.exists() or self.path.stat().st_size == 0
        if self.columns is None:
            self.columns = COLUMNS + self.extra if new or self.fmt != "csv" else tuple(
                self.path.read_text().splitlines()[0].split(","))
        with open(self.path, "a", newline="") as f:
            if self.fmt == "csv":
                w = csv.DictWriter(f, fieldnames=self.columns)
                if new:
                    w.writeheader()
                w.writerow({k: row.get(k, 0) for k in self.columns})
            else:
                f.write(json.dumps({k: row.get(k, 0) for k in self.columns}) + "\n")

    def truncate(self, generation: int) -> None:
        """Drop rows after ``generation`` (rows a killed run wrote past its last checkpoint)."""
        if not self.path.exists():
            return
        lines = self.path.read_text().splitlines(keepends=True)
        if self.fmt == "csv":
            header, rows = lines[:1], lines[1:]
            kept = [r for r in rows if r.strip() and int(float(r.split(",")[0])) <= generation]
            atomic_write_text(self.path, "".join(header + kept))
        else:
            kept = [r for r in lines if r.strip() and json.loads(r)["generation"] <= generation]
            atomic_write_text(self.path, "".join(kept))
