"""Per-generation metrics of a run and the file they are appended to."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from .checkpoint import atomic_write_text

COLUMNS = ("generation", "evaluations", "size", "coverage", "qd_score", "mean_fitness",
           "max_fitness", "new", "improved", "invalid", "failed", "evals_per_s", "elapsed_s")
"""qd_score = sum(fitness - qd_offset) over members; coverage in [0, 1]; evals_per_s is the
wall-clock rate of the last generation; elapsed_s the run's wall-clock time so far."""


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


class MetricsFile:
    """Appends rows to metrics.csv or metrics.jsonl, flushed after each row (not fsynced: rows
    past the last checkpoint are dropped and rewritten on resume anyway)."""

    def __init__(self, path: Path, fmt: str):
        self.path, self.fmt = Path(path), fmt

    def append(self, row: dict) -> None:
        new = not self.path.exists()
        with open(self.path, "a", newline="") as f:
            if self.fmt == "csv":
                w = csv.DictWriter(f, fieldnames=COLUMNS)
                if new:
                    w.writeheader()
                w.writerow({k: row[k] for k in COLUMNS})
            else:
                f.write(json.dumps({k: row[k] for k in COLUMNS}) + "\n")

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
