"""Layer-1 coverage on every grid: which n^3 grid, if any, gives the thesis's four figures.

    python plugins/hexapod/benchmarks/layer1_coverage.py RUN [RUN ...]   # layer-1 run folders, one a leg
    python plugins/hexapod/benchmarks/layer1_coverage.py RUN ... --grids 5-25 --generation 200 --json out.json

Thesis section 4.1.2 (figure 4.2) gives, on a grid it does not state: 81 % coverage after the
first 200 generations, 88 % at the end, 55 % for the final NS population and 50 % for a random
collection of the same size. For each n^3 grid over [0, 1]^3 this prints the four figures of our
runs (mean over the runs given, with its 95 % t interval; each run is one leg, its own seed, the
unit of independence), computed as ``qdframe layer1-study`` computes them (the archive at a
generation from its members' ids; the random collection: uniform valid genotypes, as many as the
population, seeded by the run's index), and each grid's largest distance to the thesis's four
figures. No grid matches when that distance stays above a few points on every grid.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
from scipy import stats

from qdframe.storage.results import RunDir, load_archive
from qdframe_hexapod.study.layer1 import coverage, random_collection

THESIS = {"archive at the generation": 0.81, "archive, final": 0.88, "population, final": 0.55, "random": 0.50}


def collections(run: str, generation: int, seed: int, random=random_collection) -> dict[str, np.ndarray]:
    """The four descriptor sets (n, 3) of one layer-1 run; random(size, seed) draws the last."""
    recipe = RunDir(run).read_recipe()
    archive = load_archive(run)
    init, batch = recipe["init_size"], recipe["batch_size"]
    born = np.where(archive["id"] < init, 0, 1 + (archive["id"] - init) // batch)
    population = load_archive(run, "population")["descriptor"]
    return {"archive at the generation": archive["descriptor"][born <= generation],
            "archive, final": archive["descriptor"], "population, final": population,
            "random": random(len(population), seed)}


def interval(values: list[float]) -> tuple[float, float, float]:
    """Mean and its 95 % t interval."""
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return float(v.mean()), math.nan, math.nan
    half = stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / math.sqrt(len(v))
    return float(v.mean()), float(v.mean() - half), float(v.mean() + half)


def main(argv: list[str] | None = None, random=random_collection) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--grids", default="5-25", help="n from-to (default 5-25)")
    p.add_argument("--generation", type=int, default=200)
    p.add_argument("--json")
    args = p.parse_args(argv)
    lo, hi = (int(x) for x in args.grids.split("-"))
    sets = [collections(r, args.generation, seed, random) for seed, r in enumerate(args.runs)]
    sizes = {k: [len(s[k]) for s in sets] for k in THESIS}
    print(f"{len(args.runs)} runs; sizes (min-max): " + ", ".join(
        f"{k} {min(v):,}-{max(v):,}" for k, v in sizes.items()))
    names = list(THESIS)
    print("grid   " + "  ".join(f"{k[:26]:>26}" for k in names) + "  largest gap")
    print("thesis " + "  ".join(f"{100 * THESIS[k]:>25.0f}%" for k in names))
    rows = []
    for n in range(lo, hi + 1):
        figures = {k: interval([coverage(s[k], n) for s in sets]) for k in names}
        gap = max(abs(figures[k][0] - THESIS[k]) for k in names)
        rows.append({"n": n, "figures": figures, "largest_gap": gap})
        cells = "  ".join(f"{100 * m:6.1f} ({100 * a:5.1f}-{100 * b:5.1f})".rjust(26) for m, a, b in figures.values())
        print(f"{n:>3}^3  {cells}  {100 * gap:6.1f}")
    best = min(rows, key=lambda r: r["largest_gap"])
    print(f"\nclosest grid: {best['n']}^3, largest gap {100 * best['largest_gap']:.1f} points")
    for k in names:
        near = min(rows, key=lambda r: abs(r["figures"][k][0] - THESIS[k]))
        print(f"  {k}: nearest the thesis's {100 * THESIS[k]:.0f} % on {near['n']}^3 "
              f"({100 * near['figures'][k][0]:.1f} %)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"runs": args.runs, "generation": args.generation, "thesis": THESIS, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
