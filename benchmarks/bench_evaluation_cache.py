"""The evaluation cache on the study's two arms: walks/s, the share reused and the wall time with and
without it, and an estimate of the study's ten main runs.

    .venv/bin/python benchmarks/bench_evaluation_cache.py [--generations 60] [--workers 2]

Layer 1 is run first (recipes/hexapod-layer1-quick.yaml, one run per leg, as recipes/study-quick.yaml
does), then layer 2 (recipes/hexapod-layer2.yaml) and the single-layer baseline
(recipes/hexapod-single-layer.yaml) as the study runs them - MuJoCo at 1/300 s, no re-check, the
recipes' batch of 90 and initial 100 - for ``--generations`` generations, each twice on a process pool
of ``--workers``: with the cache (the default) and with ``evaluation.cache: false``. Both runs of an
arm must give the same container (checked, numpy equality); "walks/s" is simulated walks over the
run's wall time. Then, from the genomes the cache-off run evaluated, the share an LRU of N entries
would reuse for several N (the default cache_size is 20,000), and the cache's memory per entry
(tracemalloc, layer 2's layout). "in the loop" rates leave out the initial batch, the pool's start-up
and its close (from the metrics' elapsed_s). The last lines estimate the study's ten main runs (5 seeds per arm
at 100 + 2,000 x 90 walks) from the measured walks/s and reuse shares: an estimate, not a
measurement (the share grows over a run as the archive fills with parents that are re-selected).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
import tracemalloc
from collections import OrderedDict
from pathlib import Path

import numpy as np

from qdframe.executors.cache import EvaluationCache
from qdframe.executors import ProcessExecutor
from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import RunDir, read_metrics
from qdframe.runs.run import start_run
from qdframe.task import Evaluation

REPO = Path(__file__).resolve().parents[1]
STUDY = ["task.engine=mujoco", "task.timestep=0.0033333333333333335", "recheck=null",
         "outputs.progress=false"]
THESIS_WALKS = 100 + 2000 * 90
IDLE_RATE = 112  # walks/s of a real layer-2 run on 2 idle cores (issue 34)


def containers(run: Path) -> dict:
    with np.load(RunDir(run).final.with_suffix(".npz")) as data:
        return {k: data[k] for k in data.files if k.startswith("container/")}


def same(a: Path, b: Path) -> bool:
    x, y = containers(a), containers(b)
    return x.keys() == y.keys() and all(
        x[k].dtype == y[k].dtype and np.array_equal(x[k], y[k], equal_nan=x[k].dtype.kind == "f") for k in x)


def lru_share(genomes: np.ndarray, batches: list[int], size: int | None) -> float:
    """The share of genomes an LRU of ``size`` entries (None: unbounded) reuses, as the cache does."""
    memory: OrderedDict[bytes, None] = OrderedDict()
    keys = EvaluationCache.keys(genomes)
    reused, start = 0, 0
    for n in batches:
        fresh: dict[bytes, None] = {}
        for key in keys[start:start + n]:
            if key in memory:
                memory.move_to_end(key)
                reused += 1
            elif key in fresh:
                reused += 1
            else:
                fresh[key] = None
        for key in fresh:
            memory[key] = None
            if size is not None and len(memory) > size:
                memory.popitem(last=False)
        start += n
    return reused / (len(genomes) - batches[0])  # the initial batch is random: it holds no copies


def memory_per_entry(n: int = 20_000) -> float:
    """Bytes per entry of a cache holding n layer-2 results (12 genes, 2 descriptors, 5 extras)."""

    class Filler:
        last_failures: dict = {}

        def evaluate(self, genomes, seeds):
            m = len(genomes)
            return Evaluation(np.zeros(m), np.zeros((m, 2)), np.ones(m, dtype=bool),
                              {"yaw": np.zeros(m), "orientation_error": np.zeros(m), "max_tilt": np.zeros(m),
                               "flipped": np.zeros(m, dtype=bool), "launched": np.zeros(m, dtype=bool)}), \
                np.zeros(m, dtype=np.int8)

    genomes = np.random.default_rng(0).random((n, 12))
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    cache = EvaluationCache(n)
    for i in range(0, n, 1000):
        cache.evaluate(Filler(), genomes[i:i + 1000], np.zeros(1000, dtype=np.uint64))
    held = tracemalloc.get_traced_memory()[0] - base
    tracemalloc.stop()
    del genomes
    return held / len(cache)


def run_arm(name: str, recipe_file: str, sets: list[str], out: Path, workers: int) -> dict:
    """The arm with and without the cache; figures of each and the genomes the cache-off run evaluated."""
    offered: list[np.ndarray] = []
    evaluate = ProcessExecutor.evaluate

    def recording(self, genomes, seeds):
        offered.append(np.array(genomes))
        return evaluate(self, genomes, seeds)

    figures = {}
    for label, extra in (("cache", []), ("no cache", ["evaluation.cache=false"])):
        if label == "no cache":
            ProcessExecutor.evaluate = recording
        try:
            recipe = load_recipe(REPO / "recipes" / recipe_file,
                                 [*STUDY, *sets, "executor.type=process", f"executor.workers={workers}", *extra])
            t0 = time.perf_counter()
            run = start_run(recipe, out / f"{name}-{label.replace(' ', '-')}", progress=False).path
            wall = time.perf_counter() - t0
        finally:
            ProcessExecutor.evaluate = evaluate
        rows = read_metrics(run)
        first, last = rows[0], rows[-1]
        loop = last["elapsed_s"] - first["elapsed_s"]  # after the initial batch: no start-up, no close
        figures[label] = {"run": run, "wall": wall, "evaluations": int(last["evaluations"]),
                          "simulated": int(last["simulated"]), "reused": int(last["reused"]),
                          "coverage": float(last["coverage"]),
                          "loop_walks": (last["simulated"] - first["simulated"]) / loop,
                          "loop_offspring": (last["evaluations"] - first["evaluations"]) / loop}
    figures["same"] = same(figures["cache"]["run"], figures["no cache"]["run"])
    figures["genomes"] = np.concatenate(offered)
    figures["batches"] = [len(g) for g in offered]
    return figures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=60)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="folder for the runs (default: a temporary one)")
    args = ap.parse_args()
    out = args.out or Path(tempfile.mkdtemp(prefix="bench-cache-"))
    out.mkdir(parents=True, exist_ok=True)
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}, runs in {out}")
    t0 = time.perf_counter()
    legs = []
    for leg in range(6):
        recipe = load_recipe(REPO / "recipes" / "hexapod-layer1-quick.yaml",
                             [f"task.leg={leg}", f"seed={leg}", "outputs.progress=false"])
        legs.append(str(start_run(recipe, out / f"layer1-leg{leg}", progress=False).path))
    rows = read_metrics(Path(legs[0]))
    print(f"layer 1 (6 legs, quick): {time.perf_counter() - t0:.1f} s; leg 0 reused "
          f"{rows[-1]['reused'] / rows[-1]['evaluations']:.1%} of its {int(rows[-1]['evaluations']):,} evaluations")
    gens = [f"budget.generations={args.generations}"]
    arms = {
        "layer 2": run_arm("layer2", "hexapod-layer2.yaml", [*gens, "task.repertoires=" + "[" + ",".join(legs) + "]"],
                           out, args.workers),
        "single layer": run_arm("single", "hexapod-single-layer.yaml", gens, out, args.workers),
    }
    walks = 100 + args.generations * 90
    print(f"\nMuJoCo at 1/300 s, {args.workers} workers, 100 + {args.generations} x 90 = {walks:,} offspring per run")
    print(f"| arm | cache | wall s | simulated walks | reused | share reused | walks/s | offspring/s | "
          f"walks/s in the loop | offspring/s in the loop | same container |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for arm, f in arms.items():
        for label in ("no cache", "cache"):
            r = f[label]
            print(f"| {arm} | {label} | {r['wall']:.1f} | {r['simulated']:,} | {r['reused']:,} | "
                  f"{r['reused'] / r['evaluations']:.1%} | {r['simulated'] / r['wall']:.1f} | "
                  f"{r['evaluations'] / r['wall']:.1f} | {r['loop_walks']:.1f} | {r['loop_offspring']:.1f} | "
                  f"{f['same']} |")
    print("\nShare an LRU of N entries reuses (from the cache-off run's genomes; offspring only, after the initial batch):")
    sizes = [100, 1_000, 5_000, 20_000, None]
    print("| arm | " + " | ".join("unbounded" if s is None else f"N = {s:,}" for s in sizes) + " |")
    print("|---|" + "---:|" * len(sizes))
    for arm, f in arms.items():
        shares = [lru_share(f["genomes"], f["batches"], s) for s in sizes]
        print(f"| {arm} | " + " | ".join(f"{s:.1%}" for s in shares) + " |")
    per = memory_per_entry()
    print(f"\nMemory per entry, layer 2's layout: {per:.0f} bytes (20,000 entries: {per * 20_000 / 2**20:.1f} MiB)")
    print("\nEstimate (not measured): the study's ten main runs, 5 seeds per arm at "
          f"{THESIS_WALKS:,} walks each. A: the walks left by the share reused here, at this machine's "
          f"walks/s without the cache; B: at this machine's offspring/s with the cache (conservative: "
          f"the share grows as a run goes on); C: as A at {IDLE_RATE} walks/s, the issue's figure for a "
          f"real layer-2 run on 2 idle cores (the single layer's walks are taken to cost the same); D: as "
          f"C, with the walks/s in the loop lowered by the share the cache's smaller batches lost here, and "
          f"the single layer's walks/s scaled by its ratio to layer 2's here (both without the cache)")
    totals = np.zeros(4)
    base = arms["layer 2"]["no cache"]["loop_walks"]
    for arm, f in arms.items():
        plain_rate = f["no cache"]["simulated"] / f["no cache"]["wall"]
        cached_rate = f["cache"]["evaluations"] / f["cache"]["wall"]
        share = f["cache"]["reused"] / (f["cache"]["evaluations"] - 100)  # of the offspring after the initial batch
        walks = 5 * (100 + 2000 * 90 * (1 - share))
        efficiency = f["cache"]["loop_walks"] / f["no cache"]["loop_walks"]
        idle = IDLE_RATE * f["no cache"]["loop_walks"] / base * efficiency
        hours = np.array([walks / plain_rate, 5 * THESIS_WALKS / cached_rate, walks / IDLE_RATE,
                          walks / idle]) / 3600
        totals += hours
        print(f"  {arm}: share of the offspring reused {share:.1%} at {args.generations} generations; "
              f"without the cache {5 * THESIS_WALKS / plain_rate / 3600:.2f} h here, "
              f"{5 * THESIS_WALKS / IDLE_RATE / 3600:.2f} h at {IDLE_RATE}/s; with it A {hours[0]:.2f} h, "
              f"B {hours[1]:.2f} h, C {hours[2]:.2f} h, D {hours[3]:.2f} h (at {idle:.0f} walks/s)")
    print(f"  the ten: A {totals[0]:.2f} h, B {totals[1]:.2f} h, C {totals[2]:.2f} h, D {totals[3]:.2f} h "
          f"(without the cache: {10 * THESIS_WALKS / IDLE_RATE / 3600:.2f} h at {IDLE_RATE}/s)")

if __name__ == "__main__":
    main()
