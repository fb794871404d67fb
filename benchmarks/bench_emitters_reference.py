"""qdframe's CMA-ME and CMA-MAE against pyribs's on pyribs's sphere benchmark, several seeds, a
long budget: per-seed QD score and coverage, and the difference with its interval.

    python benchmarks/bench_emitters_reference.py                       # both, 1,000 generations, 10 seeds (~20 min)
    python benchmarks/bench_emitters_reference.py --kinds cma_mae --generations 300 --seeds 5
    python benchmarks/bench_emitters_reference.py --json out.json       # also the per-seed figures

Set-up, both sides (as tests/test_reference_emitters.py, at the shipped recipes' full size): the
100-D sphere of qdframe.tasks.functions (pyribs's conventions, fitness in [0, 100]), a 100x100
grid, 15 CMA-ES emitters of 36 from x0 = 0 with sigma0 0.5, no random initial batch (540
evaluations a generation). qdframe runs recipes/cma-me-sphere.yaml and recipes/cma-mae-sphere.yaml
(seed and generations changed only); pyribs: ``EvolutionStrategyEmitter`` with ranker ``2imp``,
selection ``filter``, restarts ``no_improvement`` (CMA-ME), ranker ``imp``, ``mu``, ``basic``
and a threshold archive (learning rate 0.01, threshold_min 0) beside a plain result archive
(CMA-MAE), as pyribs's examples/sphere.py. QD score: sum of the result archive's fitness
(offset 0), coverage: share of the 10,000 cells filled.

Summary per algorithm and measure: mean +- sd over seeds each side, the relative difference
qdframe / pyribs - 1 with its 95 % Welch interval (delta method on the ratio of means), and the
smallest relative difference the seeds can show (2.8 standard errors of the difference: 5 %
two-sided, 80 % power). Runs go one at a time (``--jobs`` to run some in parallel processes),
qdframe and pyribs interleaved seed by seed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DIM, EMITTERS, BATCH = 100, 15, 36
RECIPES = {"cma_me": "cma-me-sphere.yaml", "cma_mae": "cma-mae-sphere.yaml"}


def run_qdframe(kind: str, seed: int, generations: int) -> tuple[float, float, float]:
    from qdframe.recipes.build import build
    from qdframe.recipes.recipe import load_recipe
    from qdframe.tasks.functions import Sphere

    task = Sphere(dim=DIM)
    recipe = load_recipe(REPO / "recipes" / RECIPES[kind], [f"seed={seed}"])
    algo = build(recipe).algorithm
    start = time.perf_counter()
    for _ in range(generations):
        genomes = algo.ask()
        algo.tell(task.evaluate(genomes, algo.seeds))
    return (algo.container.coverage(), float(algo.container.members().fitness.sum()),
            time.perf_counter() - start)


def run_pyribs(kind: str, seed: int, generations: int) -> tuple[float, float, float]:
    from ribs.archives import GridArchive
    from ribs.emitters import EvolutionStrategyEmitter
    from ribs.schedulers import Scheduler

    from qdframe.tasks.functions import Sphere

    task = Sphere(dim=DIM)
    ranges = list(zip(task.descriptor_low.tolist(), task.descriptor_high.tolist()))
    grid = dict(solution_dim=DIM, dims=[100, 100], ranges=ranges, seed=seed)
    seeds = [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(EMITTERS)]
    common = dict(x0=np.zeros(DIM), sigma0=0.5, batch_size=BATCH)
    if kind == "cma_me":
        archive = result = GridArchive(**grid)
        emitters = [EvolutionStrategyEmitter(archive, ranker="2imp", selection_rule="filter",
                                             restart_rule="no_improvement", seed=s, **common) for s in seeds]
        scheduler = Scheduler(archive, emitters)
    else:
        archive = GridArchive(**grid, learning_rate=0.01, threshold_min=0.0)
        result = GridArchive(**grid)
        emitters = [EvolutionStrategyEmitter(archive, ranker="imp", selection_rule="mu",
                                             restart_rule="basic", seed=s, **common) for s in seeds]
        scheduler = Scheduler(archive, emitters, result_archive=result)
    start = time.perf_counter()
    for _ in range(generations):
        genomes = scheduler.ask()
        ev = task.evaluate(genomes, None)
        scheduler.tell(ev.fitness, ev.descriptors)
    return float(result.stats.coverage), float(result.stats.qd_score), time.perf_counter() - start


def one(job: tuple[str, str, int, int]) -> dict:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    side, kind, seed, generations = job
    try:
        cov, qd, secs = (run_qdframe if side == "qdframe" else run_pyribs)(kind, seed, generations)
    except np.linalg.LinAlgError as exc:  # pyribs 0.12's CMA-ES: "Eigenvalues did not converge" (seed 9)
        return {"side": side, "kind": kind, "seed": seed, "error": f"{type(exc).__name__}: {exc}"}
    return {"side": side, "kind": kind, "seed": seed, "coverage": cov, "qd_score": qd, "seconds": secs}


def line(r: dict) -> str:
    if "error" in r:
        return f"{r['kind']:8} {r['side']:8} {r['seed']:4d} failed: {r['error']} (left out of the summary)"
    return f"{r['kind']:8} {r['side']:8} {r['seed']:4d} {r['qd_score']:10,.0f} {r['coverage']:9.4f} {r['seconds']:8.0f}"


def ratio_interval(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float, float]:
    """(mean(a) / mean(b) - 1, its 95 % Welch interval (delta method), the smallest relative
    difference detectable: 2.8 standard errors of the difference of means, over mean(b))."""
    from scipy import stats

    ma, mb = a.mean(), b.mean()
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    r = ma / mb
    se = r * math.sqrt(va / ma ** 2 + vb / mb ** 2)
    dof = (va + vb) ** 2 / (va ** 2 / (a.size - 1) + vb ** 2 / (b.size - 1))
    t = stats.t.ppf(0.975, dof)
    return r - 1, r - 1 - t * se, r - 1 + t * se, 2.8 * math.sqrt(va + vb) / mb


def summary(rows: list[dict]) -> str:
    out = []
    for kind in dict.fromkeys(r["kind"] for r in rows):
        out.append(f"\n{kind}:")
        failed = [f"{r['side']} seed {r['seed']}" for r in rows if r["kind"] == kind and "error" in r]
        if failed:
            out.append(f"  failed runs, left out: {', '.join(failed)}")
        for measure, fmt in (("qd_score", "{:,.0f}"), ("coverage", "{:.4f}")):
            q, p = (np.array([r[measure] for r in rows if (r["kind"], r["side"]) == (kind, side) and "error" not in r])
                    for side in ("qdframe", "pyribs"))
            if q.size < 2 or p.size < 2:
                continue
            d, lo, hi, mdd = ratio_interval(q, p)
            from scipy import stats

            welch = stats.ttest_ind(q, p, equal_var=False)
            out.append(f"  {measure:9} qdframe {fmt.format(q.mean())} +- {fmt.format(q.std(ddof=1))}, "
                       f"pyribs {fmt.format(p.mean())} +- {fmt.format(p.std(ddof=1))} ({q.size} and {p.size} seeds); "
                       f"qdframe / pyribs - 1 = {100 * d:+.1f} % (95 % CI {100 * lo:+.1f} to {100 * hi:+.1f} %), "
                       f"Welch p = {welch.pvalue:.2g}; detectable difference {100 * mdd:.1f} %")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--kinds", nargs="+", default=["cma_me", "cma_mae"], choices=list(RECIPES))
    p.add_argument("--generations", type=int, default=1000)
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--jobs", type=int, default=1, help="runs in parallel processes (default 1)")
    p.add_argument("--json", type=Path, help="write the per-seed rows here (and read the ones already in it)")
    args = p.parse_args(argv)
    try:
        import ribs
    except ImportError:
        p.error("needs ribs (pyribs): pip install -e \".[bench]\"")
    import qdframe

    print(f"pyribs {ribs.__version__}, qdframe {getattr(qdframe, '__version__', '?')}, numpy {np.__version__}, "
          f"{args.generations} generations of {EMITTERS * BATCH}, seeds {args.first_seed}.."
          f"{args.first_seed + args.seeds - 1}", flush=True)
    rows = json.loads(args.json.read_text()) if args.json and args.json.exists() else []
    done = {(r["side"], r["kind"], r["seed"]) for r in rows if r.get("generations") == args.generations}
    rows = [r for r in rows if r.get("generations") == args.generations]
    jobs = [(side, kind, seed, args.generations) for kind in args.kinds
            for seed in range(args.first_seed, args.first_seed + args.seeds) for side in ("qdframe", "pyribs")
            if (side, kind, seed) not in done]
    print(f"{'algorithm':8} {'side':8} {'seed':>4} {'QD score':>10} {'coverage':>9} {'seconds':>8}")
    for r in rows:
        print(line(r) + " (earlier)", flush=True)
    with ProcessPoolExecutor(args.jobs) as pool:
        for r in pool.map(one, jobs):
            r["generations"] = args.generations
            rows.append(r)
            print(line(r), flush=True)
            if args.json:
                args.json.write_text(json.dumps(rows, indent=1))
    print(summary(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
