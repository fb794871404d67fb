"""Bound handling of the variation operators: clip vs reflect (vs resample) on shipped recipes.

    .venv/bin/python benchmarks/bench_bounds.py            # 5 seeds, ~2 minutes
    .venv/bin/python benchmarks/bench_bounds.py --seeds 2

For each recipe and bound rule: final coverage and QD score (median over seeds), the share of
offspring genes exactly on a bound over the whole run, and the share of the final elites'
genes on a bound. ``resample`` (Gaussian only) redraws each out-of-bounds gene's step until it
lands inside, a truncated normal; it is measured here, not shipped.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from qdframe.recipes.build import build
from qdframe.runs.metrics import measure
from qdframe.recipes.recipe import load_recipe
from qdframe.operators.variation import GaussianMutation

CASES = [  # recipe, overrides, operator index, rules
    ("recipes/quick-sphere.yaml", [], 0, ["clip", "reflect", "resample"]),
    ("recipes/cvt-map-elites-rastrigin.yaml", ["budget.evaluations=20000", "container.samples=5000"], 0,
     ["clip", "reflect", "resample"]),
    ("recipes/map-elites-sphere.yaml", ["budget.generations=100"], 0, ["clip", "reflect"]),
    ("recipes/curiosity-arm.yaml", ["budget.generations=50"], 0, ["clip", "deb"]),
]


class ResampledGaussian(GaussianMutation):
    def __call__(self, genomes, rng, low, high):
        scale = np.broadcast_to(self.sigma * (high - low) if self.relative else self.sigma, genomes.shape)
        x = genomes + rng.standard_normal(genomes.shape) * scale
        if self.rate < 1.0:
            keep = rng.random(genomes.shape) >= self.rate
            x[keep] = genomes[keep]
        out = (x < low) | (x > high)
        while out.any():
            x[out] = genomes[out] + rng.standard_normal(out.sum()) * scale[out]
            out = (x < low) | (x > high)
        return x


def run(path: str, overrides: list[str], op: int, rule: str, seed: int) -> dict:
    recipe = load_recipe(path, overrides + [f"seed={seed}"] +
                         ([f"variation.{op}.bounds={rule}"] if rule != "resample" else []))
    built = build(recipe)
    algo, task = built.algorithm, built.task
    if rule == "resample":
        algo.variation[op].__class__ = ResampledGaussian  # the same object the emitters hold
    low, high = np.asarray(task.genome_low, float), np.asarray(task.genome_high, float)
    on_bound = genes = 0
    evaluations, budget = 0, recipe["budget"]
    generations = 0
    while True:
        if budget.get("generations") is not None and generations > budget["generations"]:
            break
        if budget.get("evaluations") is not None and evaluations >= budget["evaluations"]:
            break
        genomes = algo.ask()
        if generations > 0:  # the first batch is uniform random: not offspring
            on_bound += int(np.sum((genomes == low) | (genomes == high)))
            genes += genomes.size
        algo.tell(task.evaluate(genomes, algo.seeds))
        evaluations += len(genomes)
        generations += 1
    m = measure(algo.container, qd_offset=built.qd_offset)
    elites = algo.container.store.arrays["genome"][algo.container.slots()]
    return {"coverage": m["coverage"], "qd_score": m["qd_score"], "offspring_on_bound": on_bound / genes,
            "elites_on_bound": float(np.mean((elites == low) | (elites == high)))}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=5)
    args = p.parse_args()
    print("| recipe | bounds | coverage | QD score | offspring genes on a bound | elite genes on a bound |")
    print("|---|---|---:|---:|---:|---:|")
    for path, overrides, op, rules in CASES:
        for rule in rules:
            t = time.perf_counter()
            rows = [run(path, overrides, op, rule, s) for s in range(args.seeds)]
            med = {k: float(np.median([r[k] for r in rows])) for k in rows[0]}
            lo = {k: min(r[k] for r in rows) for k in rows[0]}
            hi = {k: max(r[k] for r in rows) for k in rows[0]}
            name = path.split("/")[-1] + (f" ({', '.join(overrides)})" if overrides else "")
            print(f"| {name} | {rule} | {med['coverage']:.3f} ({lo['coverage']:.3f}-{hi['coverage']:.3f}) | "
                  f"{med['qd_score']:,.0f} ({lo['qd_score']:,.0f}-{hi['qd_score']:,.0f}) | "
                  f"{100 * med['offspring_on_bound']:.2f} % | {100 * med['elites_on_bound']:.2f} % |"
                  f"  <!-- {time.perf_counter() - t:.0f} s -->", flush=True)


if __name__ == "__main__":
    main()
