"""Speed and memory of qdframe's core loop, side by side with pyribs (when installed).

    python benchmarks/bench_core.py            # full: 200 generations, 5 repeats (about a minute)
    python benchmarks/bench_core.py --quick    # 30 generations, 2 repeats, 2,000-cell CVT (~12 s)
    python benchmarks/bench_core.py --profile  # also cProfile qdframe's ask/tell on a full grid

The workload is pyribs's sphere example: MAP-Elites on the 100-D sphere (genome in
[-5.12, 5.12]^100, optimum shifted to 0.4 * 5.12, fitness normalised to [0, 100], descriptors
= sums of the clipped halves), 540 evaluations per generation (pyribs: 15 emitters x batch 36),
a 100x100 grid (and a 10,000-cell CVT). Both sides use the same operator (Gaussian sigma 0.5
absolute, or iso+line 0.1 / 0.2 as in pyribs's line-MAP-Elites example), clip to the genome
bounds, start from the same 540 uniform random genomes, and evaluate with the very same
qdframe Sphere task, so the evaluation cost is identical. The sphere is cheap: everything but
its measured evaluation time is framework overhead ("overhead us/eval").

Tables:
  1. MAP-Elites, 100x100 grid, N generations from scratch: qdframe ask/tell, qdframe's full run
     path (start_run: recipe build, serial executor, metrics.csv, run.json, checkpoints every
     10 generations - the default - or only the final one, in a temp folder), pyribs Scheduler
     ask/tell. The start_run rows' overhead is their us/eval minus the ask/tell row's measured
     evaluation time (same seed, same genomes), marked '~'. Seconds per generation and us per evaluation (median
     over repeats, implementations interleaved), final coverage and QD score (offset 0).
  2. The same on a 10,000-cell CVT (same centroids on both sides; k-means time reported apart).
  3. Steady state with a *full* container (every cell holds a real individual whose
     descriptor is the cell centre): ms/gen for 50x50, 100x100, 200x200 grids and the CVT,
     i.e. how the per-generation cost scales with container size in a long run.
  4. Memory (tracemalloc, a separate pass so timings are not perturbed): memory held after
     the steady-state run and peak during it, per container size.
  5. CMA-ME (pyribs's sphere example "cma_me_imp"): 15 CMA-ME emitters x 36 (two-stage
     improvement ranking, filter selection, restart when nothing is added) from x0 = 0, sigma0
     0.5, 100x100 grid, N generations and no random initial batch: qdframe's QDAlgorithm with
     cma_me emitters against pyribs's Scheduler with EvolutionStrategyEmitters; and CMA-MAE
     ("cma_mae": imp ranking, mu selection, a threshold archive with learning rate 0.01 and
     threshold_min 0 beside the result archive) the same way (``--cma-only``: these alone).
  6. The command itself: `qdframe run recipes/map-elites-sphere.yaml` (1,000 generations; quick:
     200) as a user runs it, with the default checkpoint policy against `checkpoint.every=0`
     (only the final container): wall time of the whole command, run.json's elapsed_s (the
     run's wall time) and checkpoint_s (the part spent writing checkpoints), and the ratio.

Each generation counts as one ask + evaluate + tell; "from scratch" runs do N + 1 batches (the
random initial batch is generation 0, as in qdframe's budget).
"""

from __future__ import annotations

import argparse
import copy
import gc
import os
import platform
import statistics
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from qdframe.algorithm import QDAlgorithm
from qdframe.containers import CVTGrid, Grid
from qdframe.emitters import CMAME
from qdframe.schedulers import Fixed
from qdframe.individuals import Individuals
from qdframe.runs.metrics import measure
from qdframe.operators.selectors import Uniform
from qdframe.tasks.functions import Sphere
from qdframe.operators.variation import GaussianMutation, IsoLine

try:
    import ribs
    from ribs.archives import CVTArchive, GridArchive
    from ribs.emitters import EvolutionStrategyEmitter, GaussianEmitter, IsoLineEmitter
    from ribs.schedulers import Scheduler
except ImportError:  # pyribs columns are skipped
    ribs = None

DIM = 100
BATCH = 540  # pyribs's sphere example: 15 emitters x 36
EMITTERS, EMITTER_BATCH = 15, 36
BOUND = 5.12
OPERATORS = {
    # name: (qdframe operator factory, pyribs emitter factory)
    "gaussian": (lambda: GaussianMutation(sigma=0.5, relative=False, bounds="clip"),  # pyribs clips
                 lambda archive, init, seed: GaussianEmitter(
                     archive, sigma=0.5, initial_solutions=init, bounds=[(-BOUND, BOUND)] * DIM,
                     batch_size=EMITTER_BATCH, seed=seed)),
    "iso_line": (lambda: IsoLine(iso_sigma=0.1, line_sigma=0.2, bounds="clip"),
                 lambda archive, init, seed: IsoLineEmitter(
                     archive, iso_sigma=0.1, line_sigma=0.2, initial_solutions=init,
                     bounds=[(-BOUND, BOUND)] * DIM, batch_size=EMITTER_BATCH, seed=seed)),
}

TASK = Sphere(dim=DIM, bound=BOUND)
DESC_LOW, DESC_HIGH = TASK.descriptor_low, TASK.descriptor_high


def initial_genomes(seed: int) -> np.ndarray:
    """The 540 uniform random genomes both sides start from."""
    return np.random.default_rng(seed).uniform(-BOUND, BOUND, size=(BATCH, DIM))


_LOOP_START = {}


def loop_start_memory():
    """When tracing memory: note what is held once the container is full and restart the
    peak, so the peak reported is the loop's own (its transient copies), not the prefill's."""
    if tracemalloc.is_tracing():
        _LOOP_START["held"] = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()


class Timer:
    """Accumulates the evaluation time so it can be taken out of the total."""

    def __init__(self):
        self.eval_s = 0.0

    def evaluate(self, genomes):
        t = time.perf_counter()
        ev = TASK.evaluate(genomes, None)
        self.eval_s += time.perf_counter() - t
        return ev


# -- qdframe --------------------------------------------------------------------------------
def qd_grid(shape):
    return Grid(shape=list(shape), genome_dim=DIM, descriptor_low=DESC_LOW.tolist(),
                descriptor_high=DESC_HIGH.tolist())


def qd_algorithm(container, operator: str, seed: int) -> QDAlgorithm:
    return QDAlgorithm(container=container, selector=Uniform(), variation=[OPERATORS[operator][0]()],
                       genome_low=TASK.genome_low, genome_high=TASK.genome_high,
                       batch_size=BATCH, init_size=BATCH, seed=seed)


def qd_first_ask(algo: QDAlgorithm, seed: int) -> np.ndarray:
    """The initial batch, replaced by the shared uniform genomes (same distribution as
    qdframe's own initial batch, identical to pyribs's)."""
    algo.ask()
    genomes = initial_genomes(seed)
    algo._pending = (genomes, *algo._pending[1:])
    return genomes


def run_qdframe(container, operator, generations, seed, prefill=False):
    algo = qd_algorithm(container, operator, seed)
    timer = Timer()
    t0 = time.perf_counter()
    genomes = qd_first_ask(algo, seed)
    algo.tell(timer.evaluate(genomes))
    if prefill:
        qd_prefill(algo)
        loop_start_memory()
        timer.eval_s, t0 = 0.0, time.perf_counter()  # time the full-container generations only
    for _ in range(generations):
        genomes = algo.ask()
        algo.tell(timer.evaluate(genomes))
    total = time.perf_counter() - t0
    stats = measure(container, qd_offset=0.0)  # the fitness column only, as a run's metrics
    return {"total_s": total, "eval_s": timer.eval_s, "coverage": stats["coverage"],
            "qd_score": stats["qd_score"], "batches": generations if prefill else generations + 1,
            "_keep": algo}


def qd_prefill(algo):
    g, d, f = full_individuals(algo.container)
    n = len(f)
    ids = np.arange(algo.next_id, algo.next_id + n, dtype=np.int64)
    algo.next_id += n
    algo.container.add(Individuals(g, d, f, ids, np.full(n, -1, dtype=np.int64)))
    assert algo.container.coverage() == 1.0, algo.container.coverage()


def full_individuals(container):
    """One real individual per cell: genome with both halves constant, so its descriptors are
    exactly the cell centre; its fitness is the true sphere fitness."""
    centres = container.cell_centres() if isinstance(container, Grid) else container.centroids
    half = DIM // 2
    genomes = np.repeat(centres / half, half, axis=1)  # (cells, 100): c1/50 x50, c2/50 x50
    ev = TASK.evaluate(genomes, None)
    return genomes, ev.descriptors, ev.fitness


def run_qdframe_full_path(shape, operator, generations, seed, folder, every=10):
    """start_run on a recipe: recipe resolution, build, serial executor, metrics, checkpoints."""
    from qdframe.recipes.recipe import resolve
    from qdframe.runs.run import start_run

    variation = ({"type": "gaussian", "sigma": 0.5, "relative": False, "bounds": "clip"} if operator == "gaussian"
                 else {"type": "iso_line", "iso_sigma": 0.1, "line_sigma": 0.2, "bounds": "clip"})
    raw = {"name": "bench", "seed": seed, "task": {"type": "sphere", "dim": DIM},
           "container": {"type": "grid", "shape": list(shape)}, "selector": {"type": "uniform"},
           "variation": [variation], "batch_size": BATCH, "budget": {"generations": generations},
           "executor": {"type": "serial"}, "checkpoint": {"every": every, "keep": 2},
           "outputs": {"progress": False}}
    t0 = time.perf_counter()
    run = start_run(resolve(raw), folder, overwrite=True, progress=False)
    total = time.perf_counter() - t0
    import csv

    with open(run.path / "metrics.csv") as f:
        last = list(csv.DictReader(f))[-1]
    return {"total_s": total, "eval_s": None, "coverage": float(last["coverage"]),
            "qd_score": float(last["qd_score"]), "batches": generations + 1}


def bench_command(args, tmp):
    """Table 6: the qdframe run command, default checkpoints against none, interleaved."""
    import json
    import subprocess
    import sys

    recipe = Path(__file__).resolve().parents[1] / "recipes" / "map-elites-sphere.yaml"
    policies = {"default checkpoints": [], "checkpoint.every=0": []}
    times = {name: [] for name in policies}
    for r in range(args.repeats):
        for name, extra in policies.items():
            out = Path(tmp) / f"cmd-{r}-{name.split()[0]}"
            sets = ["--set", f"budget.generations={args.command_generations}"]
            sets += [] if not name.startswith("checkpoint") else ["--set", "checkpoint.every=0"]
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(recipe), "--out", str(out),
                            "--quiet", *sets], check=True, capture_output=True)
            wall = time.perf_counter() - t0
            status = json.loads((out / "run.json").read_text())
            times[name].append((wall, status["elapsed_s"], status["checkpoint_s"],
                                len(list((out / "checkpoints").glob("*.npz"))) if (out / "checkpoints").exists() else 0))
    print(f"\n6. `qdframe run recipes/map-elites-sphere.yaml`, {args.command_generations} generations x 540 "
          f"evaluations, serial (median of {args.repeats}; the command's wall time includes start-up)")
    print(f"{'policy':<22}{'command s':>11}{'elapsed_s':>11}{'checkpoint_s':>14}{'checkpoints kept':>18}")
    med = {}
    for name, rows in times.items():
        wall, elapsed, ckpt, kept = (float(np.median([row[i] for row in rows])) for i in range(4))
        med[name] = wall
        print(f"{name:<22}{wall:>11.2f}{elapsed:>11.2f}{ckpt:>14.2f}{kept:>18.0f}")
    print(f"ratio default / none: {med['default checkpoints'] / med['checkpoint.every=0']:.3f} (target <= 1.1)")


# -- pyribs ---------------------------------------------------------------------------------
def rb_grid(shape, seed):
    return GridArchive(solution_dim=DIM, dims=list(shape), ranges=list(zip(DESC_LOW, DESC_HIGH)),
                       seed=seed)


def rb_cvt(centroids, seed):
    return CVTArchive(solution_dim=DIM, centroids=centroids, ranges=list(zip(DESC_LOW, DESC_HIGH)),
                      seed=seed)


def run_pyribs(archive, operator, generations, seed, prefill=False, centres=None):
    init = initial_genomes(seed)
    ss = np.random.SeedSequence(seed).spawn(EMITTERS)
    emitters = [OPERATORS[operator][1](archive, init[i * EMITTER_BATCH:(i + 1) * EMITTER_BATCH],
                                       int(s.generate_state(1)[0])) for i, s in enumerate(ss)]
    scheduler = Scheduler(archive, emitters)
    timer = Timer()
    t0 = time.perf_counter()
    genomes = scheduler.ask()
    ev = timer.evaluate(genomes)
    scheduler.tell(ev.fitness, ev.descriptors)
    if prefill:
        g, d, f = centres
        archive.add(solution=g, objective=f, measures=d)
        assert archive.stats.coverage == 1.0, archive.stats.coverage
        loop_start_memory()
        timer.eval_s, t0 = 0.0, time.perf_counter()
    for _ in range(generations):
        genomes = scheduler.ask()
        ev = timer.evaluate(genomes)
        scheduler.tell(ev.fitness, ev.descriptors)
    total = time.perf_counter() - t0
    return {"total_s": total, "eval_s": timer.eval_s, "coverage": float(archive.stats.coverage),
            "qd_score": float(archive.stats.qd_score), "batches": generations if prefill else generations + 1,
            "_keep": scheduler}


# -- reporting ------------------------------------------------------------------------------
def summarise(results):
    """Medians over repeats: s/gen, us/eval total and overhead, coverage, QD score."""
    per_gen = [r["total_s"] / r["batches"] for r in results]
    us = [r["total_s"] / (r["batches"] * BATCH) * 1e6 for r in results]
    over = [(r["total_s"] - r["eval_s"]) / (r["batches"] * BATCH) * 1e6
            for r in results if r["eval_s"] is not None]
    return {"s_gen": statistics.median(per_gen), "s_gen_min": min(per_gen), "s_gen_max": max(per_gen),
            "us_eval": statistics.median(us), "overhead": statistics.median(over) if over else None,
            "eval_us": statistics.median([r["eval_s"] / (r["batches"] * BATCH) * 1e6 for r in results
                                          if r["eval_s"] is not None]) if over else None,
            "coverage": statistics.median(r["coverage"] for r in results),
            "qd_score": statistics.median(r["qd_score"] for r in results), "n": len(results)}


def table(title, rows):
    print(f"\n{title}")
    head = (f"{'implementation':34s} {'ms/gen':>8s} {'(min-max)':>15s} {'us/eval':>8s} "
            f"{'overhead':>9s} {'coverage':>9s} {'QD score':>11s}")
    print(head)
    print("-" * len(head))
    for name, s in rows:
        over = f"{s['overhead']:9.2f}" if s["overhead"] is not None else f"{'~' + format(s['us_eval'] - rows[0][1]['eval_us'], '.2f'):>9s}"
        rng = f"({s['s_gen_min'] * 1e3:.2f}-{s['s_gen_max'] * 1e3:.2f})"
        print(f"{name:34s} {s['s_gen'] * 1e3:8.2f} {rng:>15s} {s['us_eval']:8.2f} {over} "
              f"{s['coverage']:9.2%} {s['qd_score']:11.0f}")
    evals = [s["eval_us"] for _, s in rows if s["eval_us"] is not None]
    if evals:
        print(f"(sphere evaluation itself: {statistics.median(evals):.2f} us/eval, in us/eval but "
              f"not in overhead; medians of {rows[0][1]['n']} repeats)")


def ratio_line(rows, a="qdframe ask/tell", b="pyribs Scheduler"):
    d = dict(rows)
    if a in d and b in d and d[a]["overhead"] and d[b]["overhead"]:
        r = d[a]["overhead"] / d[b]["overhead"]
        verdict = "faster" if r < 1 else "SLOWER"
        print(f"=> qdframe overhead / pyribs overhead = {r:.2f} (qdframe {verdict} per evaluation)")


def repeat_interleaved(makers, repeats):
    """Run each (name, fn) once as warm-up, then `repeats` rounds, interleaved."""
    out = {name: [] for name, _ in makers}
    for name, fn in makers:
        fn(warmup=True)
    for _ in range(repeats):
        for name, fn in makers:
            gc.collect()
            out[name].append(fn(warmup=False))
    return [(name, summarise(out[name])) for name, _ in makers]


def bench_scratch(args, tmp):
    for op in args.operators:
        g, R = args.generations, args.repeats
        makers = [("qdframe ask/tell", lambda warmup, op=op: run_qdframe(
            qd_grid((100, 100)), op, 5 if warmup else g, 1))]
        if op == args.operators[0] and not args.no_full_path:
            makers.append(("qdframe start_run, checkpoint/10", lambda warmup, op=op: run_qdframe_full_path(
                (100, 100), op, 5 if warmup else g, 1, Path(tmp) / "run")))
            makers.append(("qdframe start_run, final ckpt only", lambda warmup, op=op: run_qdframe_full_path(
                (100, 100), op, 5 if warmup else g, 1, Path(tmp) / "run0", every=0)))
        if ribs:
            makers.append(("pyribs Scheduler", lambda warmup, op=op: run_pyribs(
                rb_grid((100, 100), 1), op, 5 if warmup else g, 1)))
        rows = repeat_interleaved(makers, R)
        table(f"1. MAP-Elites, 100-D sphere, 100x100 grid, {BATCH} evals/gen, {g} generations "
              f"(+ initial batch), operator {op}", rows)
        ratio_line(rows)


def bench_cvt(args, cvt_template):
    for op in args.operators:
        g, R = args.generations, args.repeats
        makers = [("qdframe ask/tell", lambda warmup, op=op: run_qdframe(
            copy.deepcopy(cvt_template), op, 5 if warmup else g, 1))]
        if ribs:
            makers.append(("pyribs Scheduler", lambda warmup, op=op: run_pyribs(
                rb_cvt(cvt_template.centroids, 1), op, 5 if warmup else g, 1)))
        rows = repeat_interleaved(makers, R)
        table(f"2. CVT-MAP-Elites, {cvt_template.n_cells} cells, {g} generations (+ initial), operator {op}", rows)
        ratio_line(rows)


def steady_makers(kind, shape_or_cvt, op, gens):
    if kind == "grid":
        def make_qd():
            return qd_grid(shape_or_cvt)
        centres = full_individuals(qd_grid(shape_or_cvt))

        def make_rb():
            return rb_grid(shape_or_cvt, 1)
    else:
        def make_qd():
            return copy.deepcopy(shape_or_cvt)
        centres = full_individuals(shape_or_cvt)

        def make_rb():
            return rb_cvt(shape_or_cvt.centroids, 1)
    makers = [("qdframe ask/tell", lambda warmup: run_qdframe(make_qd(), op, 3 if warmup else gens, 1, prefill=True))]
    if ribs:
        makers.append(("pyribs Scheduler", lambda warmup: run_pyribs(
            make_rb(), op, 3 if warmup else gens, 1, prefill=True, centres=centres)))
    return makers


def bench_steady(args, cvt_template):
    op = args.operators[0]
    configs = [("grid", (50, 50), "grid 50x50"), ("grid", (100, 100), "grid 100x100"),
               ("grid", (200, 200), "grid 200x200"), ("cvt", cvt_template, f"CVT {cvt_template.n_cells}")]
    print(f"\n3. Steady state, container full (every cell occupied), {args.steady} generations, operator {op}")
    head = f"{'container':16s} {'cells':>6s} " + " ".join(
        f"{n + ' ms/gen':>18s} {'overhead us/ev':>14s}" for n in (["qdframe"] + (["pyribs"] if ribs else [])))
    print(head + ("   ratio" if ribs else ""))
    print("-" * (len(head) + 8))
    for kind, what, label in configs:
        rows = dict(repeat_interleaved(steady_makers(kind, what, op, args.steady), args.repeats))
        cells = what[0] * what[1] if kind == "grid" else what.n_cells
        line = f"{label:16s} {cells:6d} "
        line += " ".join(f"{s['s_gen'] * 1e3:18.2f} {s['overhead']:14.2f}" for s in rows.values())
        if ribs:
            line += f"   {rows['qdframe ask/tell']['overhead'] / rows['pyribs Scheduler']['overhead']:5.2f}"
        print(line)
    print("(ratio = qdframe overhead / pyribs overhead; < 1: qdframe faster)")


def bench_memory(args, cvt_template):
    op = args.operators[0]
    configs = [("grid", (50, 50), "grid 50x50"), ("grid", (100, 100), "grid 100x100"),
               ("grid", (200, 200), "grid 200x200"), ("cvt", cvt_template, f"CVT {cvt_template.n_cells}")]
    gens = max(3, args.steady // 4)
    names = ["qdframe"] + (["pyribs"] if ribs else [])
    print(f"\n4. Memory (tracemalloc, MiB), container full, {gens} generations. 'held' = allocated "
          f"once the container is full (container, algorithm and its state); 'loop peak' = the "
          f"most allocated during the generations on top of 'held' (transient copies)")
    head = f"{'container':16s} {'genome array':>12s} " + " ".join(
        f"{n + ' held':>13s} {n + ' loop peak':>18s}" for n in names)
    print(head)
    print("-" * len(head))
    for kind, what, label in configs:
        cells = (what[0] * what[1]) if kind == "grid" else what.n_cells
        line = f"{label:16s} {cells * DIM * 8 / 2**20:12.1f} "
        for name, fn in steady_makers(kind, what, op, gens):
            gc.collect()
            tracemalloc.start()
            base = tracemalloc.get_traced_memory()[0]
            result = fn(warmup=False)  # result["_keep"] keeps the algorithm/scheduler alive
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            held = _LOOP_START["held"] - base
            line += f"{held / 2**20:13.1f} {(peak - _LOOP_START['held']) / 2**20:18.1f} "
            del result
        print(line)
    print("(genome array = cells x 100 x 8 bytes, the unavoidable part of any container)")


def run_cma(side: str, kind: str, generations: int, seed: int) -> dict:
    """One CMA-ME or CMA-MAE run (kind "me" or "mae") of ``generations`` batches of 15 x 36."""
    timer = Timer()
    mae = kind == "mae"
    rules = dict(ranker="imp", selection="mu", restart_after=None) if mae else \
        dict(ranker="2imp", selection="filter", restart_after=1)
    if side == "qdframe":
        container = qd_grid((100, 100))
        soft = Grid(shape=[100, 100], genome_dim=DIM, descriptor_low=DESC_LOW.tolist(),
                    descriptor_high=DESC_HIGH.tolist(), learning_rate=0.01, threshold_min=0.0) if mae else None
        emitters = [CMAME(x0=[0.0] * DIM, sigma0=0.5, bounds="ignore", genome_dim=DIM,
                          descriptor_low=DESC_LOW.tolist(), descriptor_high=DESC_HIGH.tolist(), **rules)
                    for _ in range(EMITTERS)]
        algo = QDAlgorithm(container=container, emitters=emitters, genome_low=TASK.genome_low,
                           genome_high=TASK.genome_high, batch_size=BATCH, init_size=0, seed=seed,
                           scheduler=Fixed(batch_size=BATCH, shares=[1.0] * EMITTERS), soft_archive=soft)
        t0 = time.perf_counter()
        for _ in range(generations):
            genomes = algo.ask()
            algo.tell(timer.evaluate(genomes))
        total = time.perf_counter() - t0
        stats = measure(container, qd_offset=0.0)
    else:
        result = rb_grid((100, 100), seed)
        archive = GridArchive(solution_dim=DIM, dims=[100, 100], ranges=list(zip(DESC_LOW, DESC_HIGH)),
                              learning_rate=0.01, threshold_min=0.0, seed=seed) if mae else result
        emitters = [EvolutionStrategyEmitter(archive, x0=np.zeros(DIM), sigma0=0.5, ranker=rules["ranker"],
                                             selection_rule=rules["selection"],
                                             restart_rule="basic" if mae else "no_improvement",
                                             batch_size=EMITTER_BATCH, seed=seed * 100 + i)
                    for i in range(EMITTERS)]
        scheduler = Scheduler(archive, emitters, result_archive=result if mae else None)
        t0 = time.perf_counter()
        for _ in range(generations):
            genomes = scheduler.ask()
            ev = timer.evaluate(genomes)
            scheduler.tell(ev.fitness, ev.descriptors)
        total = time.perf_counter() - t0
        stats = {"coverage": result.stats.coverage, "qd_score": result.stats.qd_score}
    return {"total_s": total, "eval_s": timer.eval_s, "batches": generations,
            "coverage": stats["coverage"], "qd_score": stats["qd_score"]}


def bench_cma(args):
    g = args.generations
    for kind, label in (("me", "CMA-ME"), ("mae", "CMA-MAE")):
        makers = [("qdframe ask/tell", lambda warmup, kind=kind: run_cma("qdframe", kind, 5 if warmup else g, 1))]
        if ribs:
            makers.append(("pyribs Scheduler", lambda warmup, kind=kind: run_cma("pyribs", kind, 5 if warmup else g, 1)))
        rows = repeat_interleaved(makers, args.repeats)
        table(f"5. {label}, 100-D sphere, 100x100 grid, {EMITTERS} emitters x {EMITTER_BATCH}, {g} generations", rows)
        ratio_line(rows)


def profile_qdframe(args):
    import cProfile
    import pstats

    op = args.operators[0]
    print(f"\n6. cProfile of qdframe ask/tell, full 100x100 grid, {args.steady} generations, operator {op}")
    prof = cProfile.Profile()
    prof.enable()
    run_qdframe(qd_grid((100, 100)), op, args.steady, 1, prefill=True)
    prof.disable()
    pstats.Stats(prof, stream=sys.stdout).sort_stats("tottime").print_stats(15)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="30 generations, 2 repeats, 2,000-cell CVT")
    p.add_argument("--generations", type=int, help="generations per from-scratch run (default 200; quick 30)")
    p.add_argument("--steady", type=int, help="generations of the full-container runs (default 100; quick 20)")
    p.add_argument("--repeats", type=int, help="timed repeats per implementation (default 5; quick 2)")
    p.add_argument("--operator", choices=["gaussian", "iso_line", "both"], default="both")
    p.add_argument("--cvt-cells", type=int, help="CVT cells (default 10,000; quick 2,000)")
    p.add_argument("--no-full-path", action="store_true", help="skip the start_run column")
    p.add_argument("--no-memory", action="store_true")
    p.add_argument("--no-command", action="store_true", help="skip table 6 (the qdframe run command)")
    p.add_argument("--command-generations", type=int, help="generations of table 6 (default 1,000; quick 200)")
    p.add_argument("--profile", action="store_true", help="cProfile qdframe on a full grid")
    p.add_argument("--cma-only", action="store_true", help="only table 5 (CMA-ME, CMA-MAE)")
    args = p.parse_args(argv)
    args.generations = args.generations or (30 if args.quick else 200)
    args.steady = args.steady or (20 if args.quick else 100)
    args.repeats = args.repeats or (2 if args.quick else 5)
    args.cvt_cells = args.cvt_cells or (2_000 if args.quick else 10_000)
    args.command_generations = args.command_generations or (200 if args.quick else 1_000)
    args.operators = ["gaussian", "iso_line"] if args.operator == "both" else [args.operator]

    print(f"qdframe core benchmark  {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"pyribs {ribs.__version__ if ribs else 'not installed (pyribs columns skipped)'}, "
          f"{os.cpu_count()} cpus, {platform.processor() or platform.machine()}")
    blas = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OMP_NUM_THREADS",
                                       "OPENBLAS_NUM_THREADS") if k in os.environ}
    print(f"environment: {blas or 'no OPENBLAS_*/OMP_* variables set'}")
    if args.cma_only:
        bench_cma(args)
        return
    with tempfile.TemporaryDirectory(prefix="qdbench-") as tmp:
        bench_scratch(args, tmp)
    t = time.perf_counter()
    cvt = CVTGrid(cells=args.cvt_cells, samples=max(args.cvt_cells, 25_000 if not args.quick else 2 * args.cvt_cells),
                  genome_dim=DIM, descriptor_low=DESC_LOW.tolist(), descriptor_high=DESC_HIGH.tolist(),
                  seed=0)
    print(f"\n(CVT: qdframe k-means for {cvt.n_cells} centroids took {time.perf_counter() - t:.1f} s; "
          f"pyribs is given the same centroids)")
    bench_cvt(args, cvt)
    bench_steady(args, cvt)
    if not args.no_memory:
        bench_memory(args, cvt)
    bench_cma(args)
    if not args.no_command:
        with tempfile.TemporaryDirectory(prefix="qdbench-") as tmp:
            bench_command(args, tmp)
    if args.profile:
        profile_qdframe(args)
    try:
        import resource

        print(f"\nprocess max RSS: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")
    except ImportError:
        pass


if __name__ == "__main__":
    main()
