"""The run folder: its layout, and reading what a run produced (for reports and later layers).

    RUN/recipe.yaml        the resolved recipe
    RUN/run.json           status (running | complete | failed | interrupted), recipe hash,
                           versions, counters; while running, the pid and host of its process
    RUN/metrics.csv|jsonl  one row per generation
    RUN/checkpoints/       checkpoint-GGGGGG.{npz,json}, the newest few
    RUN/container.{npz,json}  the final container, once complete
"""

from __future__ import annotations

import csv
import json
import os
import socket
from pathlib import Path

import numpy as np
import yaml

from qdframe import yamlfile
from qdframe.storage import checkpoint
from qdframe.errors import CheckpointError, UserError


class RunDir:
    """Paths inside a run folder."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.recipe = self.path / "recipe.yaml"
        self.status = self.path / "run.json"
        self.checkpoints = self.path / "checkpoints"
        self.final = self.path / "container"
        self.unchecked = self.path / "container-unchecked"  # as evolved, before a recheck
        self.recheck_report = self.path / "recheck.json"

    def metrics(self, fmt: str = "csv") -> Path:
        return self.path / f"metrics.{fmt}"

    def checkpoint_stems(self) -> list[Path]:
        """Checkpoint stems, oldest first."""
        if not self.checkpoints.is_dir():
            return []
        return sorted(p.with_suffix("") for p in self.checkpoints.glob("checkpoint-*.json"))

    def read_status(self) -> dict:
        try:
            return json.loads(self.status.read_text())
        except FileNotFoundError:
            raise UserError(f"{self.path}: not a qdframe run folder (no run.json)") from None
        except (OSError, ValueError) as exc:
            raise CheckpointError(f"{self.status}: unreadable or corrupt ({exc})") from None

    def read_recipe(self) -> dict:
        try:
            return yamlfile.load(self.recipe.read_text())
        except FileNotFoundError:
            raise UserError(f"{self.path}: no recipe.yaml in the run folder") from None
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
            raise CheckpointError(f"{self.recipe}: corrupt, not valid YAML{at}: "
                                  f"{getattr(exc, 'problem', exc)}") from None
        except OSError as exc:
            raise CheckpointError(f"{self.recipe}: unreadable ({exc.strerror})") from None


def process_alive(status: dict) -> bool:
    """Whether the process a run.json says is running it is alive (on this host)."""
    if status.get("status") != "running" or "pid" not in status or status.get("host") != socket.gethostname():
        return False
    if status["pid"] == os.getpid():
        return False
    try:
        os.kill(int(status["pid"]), 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def check_complete(path: Path, where: str) -> Path:
    """path as an absolute run folder that exists and finished; UserError otherwise."""
    run = RunDir(path)
    if not run.path.is_dir():
        raise UserError(f"{where}: {path} does not exist")
    status = run.read_status()
    if status.get("status") != "complete":
        raise UserError(f"{where}: {path} is not a complete run (status: "
                        f"{status.get('status', '?')}); finish it with `qdframe resume {path}`")
    if not run.final.with_suffix(".npz").exists() or not run.final.with_suffix(".json").exists():
        raise UserError(f"{where}: {path} says it is complete but its final container "
                        f"({run.final.name}.npz + .json) is missing; run it again (--overwrite)")
    return run.path.resolve()


def load_archive(path: str | Path, part: str = "container", *, unchecked: bool = False) -> dict[str, np.ndarray]:
    """The final container (or, with part="population", the NS population) of a complete run,
    as arrays of its m members; ``unchecked``: as evolved, before the recipe's recheck
    (UserError if the run had none).

    Keys: genome (m, genome_dim), descriptor (m, d), fitness (m,), id (m,), parent_id (m,),
    slot (m,) (the cell index for grids), and each extra by its own name (m, ...). Ids count
    individuals in the order they were evaluated, so they also tell when each was born.
    """
    run = RunDir(path)
    check_complete(run.path, str(path))
    stem = run.unchecked if unchecked else run.final
    if unchecked and not stem.with_suffix(".npz").exists():
        raise UserError(f"{path}: the run was not re-checked (its recipe has no recheck)")
    _meta, arrays = checkpoint.load(stem)
    prefix = part + "/"
    if prefix + "occupied" not in arrays:
        raise UserError(f"{path}: the run has no {part}")
    occupied = arrays[prefix + "occupied"].astype(bool)
    slots = np.flatnonzero(occupied)
    out = {"slot": slots}
    for key, value in arrays.items():
        if not key.startswith(prefix) or key == prefix + "occupied":
            continue
        name = key[len(prefix):]
        if name.startswith("_") or name == "centroids":
            continue
        if name.startswith("extra/"):
            name = name[len("extra/"):]
        if value.ndim and value.shape[0] == occupied.shape[0]:
            out[name] = value[slots]
    return out


def read_metrics(path: str | Path) -> list[dict]:
    """The metrics rows of a run folder (numbers as floats)."""
    run = RunDir(path)
    for fmt in ("csv", "jsonl"):
        p = run.metrics(fmt)
        if p.exists():
            if fmt == "csv":
                with open(p, newline="") as f:
                    return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
            return [json.loads(line) for line in p.read_text().splitlines() if line.strip()]
    raise UserError(f"{path}: no metrics file in the run folder")
