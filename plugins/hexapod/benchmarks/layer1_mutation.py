"""Layer 1's mutation operator against the final NS population's coverage (thesis figure 4.2).

The thesis's final NS population (2,000) covers more of the descriptor cube than a random
collection of the same size (55 % against 50 %); with the thesis's operator (polynomial, 3 % per
gene) ours covers less (45 % against 87 % on a 10^3 grid), and (1 - 0.03)^3 = 91 % of its offspring
are copies of their parent. This script runs recipes/hexapod-layer1.yaml (leg 0) once per seed
for each setting (operator, rate, replacement) and prints, over the seeds, median
[inter-quartile range] and mean (95 % t-interval) of: the population's coverage, the random
collection's (same size, the run's seed), their paired difference, the share of distinct genomes in
the population, the archive's size and its coverage. Coverage: share of the cells of a 10^3 (or
20^3) grid over [0, 1]^3 holding a point (qdframe_hexapod.study.layer1).

Usage: python plugins/hexapod/benchmarks/layer1_mutation.py [--generations 200] [--seeds 0 1 2]
       [--workers 1] [--only NAME ...] [--out DIR]
(--out keeps the runs, DIR/SETTING/seedK, and reuses the finished ones; DIR/layer1_mutation.json
holds every number.) At the thesis's budget (2,000 generations) a run takes 2-4 minutes.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import tempfile
import time
from pathlib import Path

import numpy as np

RECIPE = Path(__file__).resolve().parents[3] / "recipes" / "hexapod-layer1.yaml"

# name -> (overrides of hexapod-layer1.yaml, the share of offspring equal to their parent)
SETTINGS = {
    "polynomial eta 15, rate 0.03 (thesis, default)": ([], 0.97 ** 3),
    "polynomial eta 15, rate 0.33": (["variation=[{type: polynomial, eta: 15, rate: 0.33}]"], 0.67 ** 3),
    "polynomial eta 15, rate 1.0": (["variation=[{type: polynomial, eta: 15, rate: 1.0}]"], 0.0),
    "polynomial eta 5, rate 1.0": (["variation=[{type: polynomial, eta: 5, rate: 1.0}]"], 0.0),
    "polynomial eta 1, rate 1.0": (["variation=[{type: polynomial, eta: 1, rate: 1.0}]"], 0.0),
    "gaussian sigma 0.02, rate 1.0": (["variation=[{type: gaussian, sigma: 0.02, rate: 1.0}]"], 0.0),
    "gaussian sigma 0.05, rate 1.0": (["variation=[{type: gaussian, sigma: 0.05, rate: 1.0}]"], 0.0),
    "gaussian sigma 0.15, rate 1.0": (["variation=[{type: gaussian, sigma: 0.15, rate: 1.0}]"], 0.0),
    "plus replacement, polynomial eta 15, rate 0.03": (["population.replacement=plus"], 0.97 ** 3),
    "plus replacement, polynomial eta 15, rate 1.0": (
        ["population.replacement=plus", "variation=[{type: polynomial, eta: 15, rate: 1.0}]"], 0.0),
}
COLUMNS = (  # key -> (header, scale, format)
    ("population_10", "population, 10^3 (%)", 100, ".1f"),
    ("random_10", "random, 10^3 (%)", 100, ".1f"),
    ("difference_10", "population - random, 10^3 (points)", 100, "+.1f"),
    ("population_20", "population, 20^3 (%)", 100, ".1f"),
    ("random_20", "random, 20^3 (%)", 100, ".1f"),
    ("distinct", "distinct genomes in the population (%)", 100, ".0f"),
    ("archive_size", "archive size", 1, ",.0f"),
    ("archive_20", "archive, 20^3 (%)", 100, ".1f"),
)


def slug(name: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in name.split(" (")[0]).strip("-").replace("--", "-")


def run_one(job: tuple) -> dict:
    """One layer-1 run (or its finished folder reused) -> its figures."""
    from qdframe.recipes.recipe import load_recipe, recipe_hash
    from qdframe.storage.results import RunDir, load_archive
    from qdframe.runs.run import start_run
    from qdframe_hexapod.study.layer1 import study

    name, seed, generations, folder = job
    overrides = SETTINGS[name][0] + [f"seed={seed}", f"budget.generations={generations}",
                                     "checkpoint.every=100000", "outputs.progress=false"]
    recipe = load_recipe(RECIPE, overrides)
    run = RunDir(folder)
    done = run.status.exists() and run.read_status().get("status") == "complete" and \
        recipe_hash(run.read_recipe()) == recipe_hash(recipe)
    start = time.perf_counter()
    if not done:
        start_run(recipe, folder, overwrite=True, progress=False)
    seconds = time.perf_counter() - start
    final = study(folder, seed=seed)["final"]
    genomes = load_archive(folder, "population")["genome"]
    return {"setting": name, "seed": seed, "seconds": seconds if not done else None,
            "population_10": final["population"]["coverage_10"], "random_10": final["random"]["coverage_10"],
            "difference_10": final["population"]["coverage_10"] - final["random"]["coverage_10"],
            "population_20": final["population"]["coverage_20"], "random_20": final["random"]["coverage_20"],
            "distinct": len(np.unique(genomes, axis=0)) / len(genomes),
            "population_size": final["population"]["size"],
            "archive_size": final["archive"]["size"], "archive_10": final["archive"]["coverage_10"],
            "archive_20": final["archive"]["coverage_20"]}


def table(results: list[dict], generations: int) -> str:
    """Markdown: one row per setting; cells median [q1, q3] over its seeds, the difference also
    mean (95 % t-interval)."""
    from qdframe.analysis.groups import cell, interval

    head = ["setting", "copies of the parent", "population size"] + [c[1] for c in COLUMNS] + [
        "population above random"]
    lines = [f"Layer 1, leg 0, {generations:,} generations; per setting over its seeds: median "
             "[inter-quartile range]; the difference also mean (95 % t-interval).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name in dict.fromkeys(r["setting"] for r in results):
        rows = [r for r in results if r["setting"] == name]
        cells = [f"{np.median([r['population_size'] for r in rows]):,.0f}"]
        for key, _, scale, fmt in COLUMNS:
            full = cell(interval(np.array([r[key] for r in rows])), fmt, scale)
            cells.append(full if key == "difference_10" else full.split("; ")[0])
        above = sum(r["difference_10"] > 0 for r in rows)
        lines.append(f"| {name} | {SETTINGS[name][1]:.0%} | " + " | ".join(cells)
                     + f" | {above} of {len(rows)} seeds |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=200, help="per run (the thesis: 2000)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--only", nargs="+", metavar="NAME", help="settings whose names contain one of these")
    ap.add_argument("--out", help="keep the runs and the numbers here (reused when run again)")
    args = ap.parse_args(argv)
    names = [n for n in SETTINGS if not args.only or any(o in n for o in args.only)]
    if not names:
        ap.error(f"--only matches no setting; settings: {'; '.join(SETTINGS)}")
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(args.out) if args.out else Path(scratch)
        jobs = [(n, s, args.generations, root / slug(n) / f"seed{s}") for n in names for s in args.seeds]
        if args.workers > 1:
            with mp.get_context("spawn").Pool(args.workers) as pool:
                results = pool.map(run_one, jobs)
        else:
            results = [run_one(job) for job in jobs]
    text = table(results, args.generations)
    times = [r["seconds"] for r in results if r["seconds"] is not None]
    print(text)
    if times:
        print(f"{len(times)} runs, {np.median(times):.0f} s each (median)")
    if args.out:
        Path(args.out, "layer1_mutation.json").write_text(json.dumps(
            {"generations": args.generations, "runs": results}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
