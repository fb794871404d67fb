"""Where the walking controllers of layer-2 repertoires are, and how good they are there.

Per run of each group: the convex hull of the final positions (m^2), the controllers at the side
(their final position more than 45 degrees from the x axis) and their mean fitness there and
ahead / behind, the controllers ending within 0.1 m of the start (the fitness's near-start rule,
min_distance) and their mean fitness, the Spearman correlation of lateral distance |y| with fitness (thesis 4.2.1:
"controllers with a lateral distance further away ... have lower quality"), the reach (x and y
ranges, m) and, for hierarchical runs, layer 1's versatility (qdframe_hexapod.study.versatility); then
per group the median [inter-quartile range]; mean (95 % t-interval) of each. Last, over the grid
cells every run of every group fills (qdframe compare's shared cells; the runs share one grid):
each run's mean fitness on those at the side and on those ahead or behind (cell centres).
Usage: python repertoire_sides.py GROUP_FOLDER [GROUP_FOLDER ...]   (a foreach stage's folder,
e.g. runs/dllm-study-mujoco/layer2; its complete runs)
"""

import sys
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull
from scipy.stats import spearmanr

from qdframe.containers.grid import Grid
from qdframe.analysis.groups import interval, run_folders_in, shared_cells
from qdframe.storage.results import RunDir, load_archive
from qdframe_hexapod.fitness import MIN_DISTANCE
from qdframe_hexapod.study.versatility import versatility

SIDE = np.pi / 4  # rad from the x axis


def figures(run: Path) -> dict:
    a = load_archive(run)
    xy, f = a["descriptor"][:, :2], a["fitness"]
    side = np.abs(np.arctan2(xy[:, 1], np.abs(xy[:, 0]))) > SIDE
    near = np.hypot(xy[:, 0], xy[:, 1]) < MIN_DISTANCE
    out = {"controllers": len(f), "hull_m2": ConvexHull(xy).volume, "side": int(side.sum()),
           "fitness_side": f[side].mean(), "fitness_ahead": f[~side].mean(),
           "near": int(near.sum()), "fitness_near": f[near].mean() if near.any() else np.nan,
           "rho_y_fitness": spearmanr(np.abs(xy[:, 1]), f).statistic,
           "x_min": xy[:, 0].min(), "x_max": xy[:, 0].max(), "y_min": xy[:, 1].min(), "y_max": xy[:, 1].max()}
    if RunDir(run).read_recipe()["task"].get("repertoires"):  # a hierarchical run
        out["versatility"] = 100 * versatility(run)["mean"]
    return out


def main() -> None:
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    groups = {}
    for group in map(Path, sys.argv[1:]):
        runs = [p for p in run_folders_in(group) if RunDir(p).read_status().get("status") == "complete"]
        if not runs:
            sys.exit(f"{group}: no complete run folders")
        rows = [figures(r) for r in runs]
        print(f"{group} ({len(runs)} runs)")
        for run, row in zip(runs, rows):
            print(f"  {run.name}: " + ", ".join(f"{k} {v:.3g}" for k, v in row.items()))
        for key in rows[0]:
            s = interval([row[key] for row in rows])
            print(f"  {key}: {s['median']:.4g} [{s['q1']:.4g}, {s['q3']:.4g}]; {s['mean']:.4g} "
                  f"({s['low']:.4g} to {s['high']:.4g})")
        print(f"  reach over the runs: x {min(r['x_min'] for r in rows):.2f}..{max(r['x_max'] for r in rows):.2f}, "
              f"y {min(r['y_min'] for r in rows):.2f}..{max(r['y_max'] for r in rows):.2f} m")
        groups[group] = runs
    shared_by_side(groups)


def shared_by_side(groups: dict[Path, list[Path]]) -> None:
    """Each run's mean fitness on the shared cells at the side and ahead / behind."""
    cells, fitness = shared_cells([r for runs in groups.values() for r in runs])
    if cells is None or not len(cells):
        print("shared cells: none (the runs' grids differ, or no cell is filled by every run)")
        return
    container = RunDir(next(iter(groups.values()))[0]).read_recipe()["container"]
    x, y = Grid(shape=container["shape"], bounds=container["bounds"]).cell_centres()[cells].T
    side = np.abs(np.arctan2(y, np.abs(x))) > SIDE
    print(f"shared cells: {len(cells):,}, {side.sum():,} of them at the side")
    per_run = iter(fitness)
    for group, runs in groups.items():
        values = np.array([[f[c] for c in cells] for f in (next(per_run) for _ in runs)])
        for key, part in (("at the side", values[:, side]), ("ahead / behind", values[:, ~side])):
            s = interval(part.mean(axis=1))
            print(f"  {group.name}, mean fitness on the shared cells {key}: " + ", ".join(f"{v:.3f}" for v in part.mean(axis=1))
                  + f"; {s['median']:.3f} [{s['q1']:.3f}, {s['q3']:.3f}]; {s['mean']:.3f} ({s['low']:.3f} to {s['high']:.3f})")


if __name__ == "__main__":
    main()
