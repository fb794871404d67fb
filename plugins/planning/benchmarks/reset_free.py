"""Reset-free walking against re-placing, on the four planning scenarios, over seeds.

Runs each scenario's plan file (recipes/planning-{goals,wall,uneven,changing}.yaml, the wall with
its MCTS + A* variant only) with a layer-2 repertoire, once with the robot re-placed and settled
before every controller (the thesis's way) and once reset-free (``robot.reset_free=true``: each
controller runs on from the robot's actual state after a joint-target transition), for every
seed, through ``qdframe plan``. Prints per scenario and mode, over the seeds: goals reached,
controllers, the median error between the displacement the repertoire predicted and the one the
robot made (m, per controller), falls (invalid controllers) and trips, each as the median with
the range over seeds.

Usage: python reset_free.py REPERTOIRE OUT [--seeds 5] [--transition 0.2] [--scenarios goals wall ...]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

RECIPES = Path(__file__).resolve().parents[3] / "recipes"
SCENARIOS = {
    "goals": [],
    "wall": ["variants=[{name: mcts_astar, mcts: {iterations: 1000, expansion: astar}}]"],
    "uneven": [],
    "changing": [],
}


def run(scenario: str, repertoire: Path, out: Path, seed: int, reset_free: bool, transition: float) -> Path:
    """The plan's output folder (run unless it holds a summary already)."""
    folder = out / ("reset-free" if reset_free else "re-placed") / scenario / f"seed{seed}"
    if (folder / "summary.json").exists():
        return folder
    sets = [f"repertoire={repertoire}", f"seed={seed}", *SCENARIOS[scenario]]
    if reset_free:
        sets += ["robot.reset_free=true", f"robot.transition={transition}"]
    cmd = [str(Path(sys.executable).parent / "qdframe"), "plan", str(RECIPES / f"planning-{scenario}.yaml"), "--out", str(folder),
           "--quiet", "--overwrite", *[a for s in sets for a in ("--set", s)]]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"{' '.join(cmd)}: {done.stderr.strip()}")
    return folder


def figures(folder: Path) -> dict:
    """Reached goals, controllers, median prediction error (m), falls and trips of one plan run."""
    summary = json.loads((folder / "summary.json").read_text())
    errors = []
    for traj in folder.glob("*/trajectory.json"):
        for goal in json.loads(traj.read_text())["goals"]:
            for step in goal["steps"]:
                errors.append(np.hypot(*(np.array(step["pose"][:2]) - step["predicted_pose"][:2])))
    rows = summary["rows"]
    return {"reached": sum(r["status"] == "reached" for r in rows) / len(rows),
            "controllers": sum(r["steps"] for r in rows), "error": float(np.median(errors)) if errors else np.nan,
            "falls": sum(r["invalid"] for r in rows), "trips": sum(r["collisions"] for r in rows)}


def spread(values) -> str:
    v = np.asarray(values, dtype=float)
    return f"{np.median(v):.3g} [{v.min():.3g}, {v.max():.3g}]"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repertoire", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--transition", type=float, default=0.2)
    ap.add_argument("--scenarios", nargs="+", default=list(SCENARIOS), choices=list(SCENARIOS))
    args = ap.parse_args()
    print(f"repertoire {args.repertoire}, {args.seeds} seeds, transition {args.transition} s; "
          "median [min, max] over the seeds")
    print("scenario | mode | goals reached | controllers | prediction error m (median per controller) | falls | trips")
    print("---|---|---|---|---|---|---")
    for scenario in args.scenarios:
        for reset_free in (False, True):
            rows = [figures(run(scenario, args.repertoire.resolve(), args.out, s, reset_free, args.transition))
                    for s in range(args.seeds)]
            cells = [spread([r[k] for r in rows]) for k in ("reached", "controllers", "error", "falls", "trips")]
            print(f"{scenario} | {'reset-free' if reset_free else 're-placed'} | " + " | ".join(cells), flush=True)


if __name__ == "__main__":
    main()
