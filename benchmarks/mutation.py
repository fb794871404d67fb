"""Mutation score of the core's concept modules and the plugins' algorithms (mutmut).

    .venv/bin/python benchmarks/mutation.py                 # every module (long: tens of minutes)
    .venv/bin/python benchmarks/mutation.py scores grid     # some modules, by the names below
    .venv/bin/python benchmarks/mutation.py --list          # the modules and their test files

Each module is mutated alone in a scratch copy of the repository (``--work``, a temporary folder
by default), and each mutant is run against that module's fast targeted test files only (below),
never the whole suite; mutmut further runs only the tests that call the mutated function. Needs
the mutation extra (``pip install -e ".[mutation]"``). Prints killed / total and the score per
module, then every surviving mutant (file:line and the change). Mutants listed in
``benchmarks/mutation_equivalent.yaml`` (keyed by file, function and change, with the reason they
cannot change behaviour) are left out of the score and shown apart. Not part of CI.
"""

from __future__ import annotations

import argparse
import ast
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
EQUIVALENT = Path(__file__).with_name("mutation_equivalent.yaml")
PLANNING, HEXAPOD = "plugins/planning", "plugins/hexapod"


def props(*names: str) -> list[str]:
    """Some tests of tests/test_properties.py (its others would only slow the module's run)."""
    return [f"tests/test_properties.py::test_{n}" for n in names]


GRID_PROPS = props("grid_cells_follow_the_documented_rule",
                   "every_cell_centre_maps_to_its_own_cell_and_bounds_to_the_edges", "grid_insertion_is_sequential")
# the cell containers' CMA-MAE thresholds, improvement values and batch statuses, against a one-by-one oracle
THRESHOLD_TESTS = [f"tests/test_emitters.py::test_{n}" for n in (
    "threshold_update_is_the_one_by_one_rule", "plain_grid_value_is_improvement_over_the_cell_before_the_batch",
    "thresholds_checkpoint_and_cvt_has_them_too", "threshold_options_are_validated")]
CONTAINER_TESTS = ["tests/test_containers.py"] + THRESHOLD_TESTS + GRID_PROPS + props(
    "cvt_cells_are_the_nearest_centroids", "cvt_insertion_is_sequential_into_the_nearest_centroid",
    "archive_insertion_is_the_documented_sequence", "population_replacement_against_its_definition")
VARIATION_PROPS = props("polynomial_mutation_matches_debs_distribution", "polynomial_offspring_stay_in_bounds",
                        "offspring_stay_in_bounds_without_piling_up_on_them", "clip_piles_offspring_up_on_the_bound",
                        "reflected_gaussian_matches_the_folded_normal", "bounded_sbx_spread_is_cut_at_the_bound",
                        "sbx_spread_factor_follows_its_eta")

# the loop with emitters, budgets, seeds and resumes, run in-process
LOOP_TESTS = [f"tests/test_emitters.py::test_{n}" for n in (
    "interrupted_and_resumed_equals_uninterrupted", "per_emitter_metrics_add_up", "shipped_emitter_recipes_run",
    "selection_emitter_entry_is_todays_selector_and_variation", "bad_emitter_recipes_get_one_clear_error")] + [
    f"tests/test_run.py::test_{n}" for n in (
        "evaluation_budget_is_exact", "same_seed_same_result_different_seed_different",
        "init_from_starts_from_an_earlier_runs_members", "a_budget_of_no_generations_runs_the_initial_batch_and_says_so")]

# name -> (source file, package root it is imported from, targeted test files)
MODULES: dict[str, tuple[str, str, list[str]]] = {
    "grid": ("qdframe/containers/grid.py", ".", CONTAINER_TESTS),
    "cvt": ("qdframe/containers/cvt.py", ".", CONTAINER_TESTS),
    "archive": ("qdframe/containers/archive.py", ".", CONTAINER_TESTS + ["tests/test_scores.py"]),
    "cells": ("qdframe/containers/cells.py", ".", CONTAINER_TESTS),
    "base": ("qdframe/containers/base.py", ".", CONTAINER_TESTS),
    "population": ("qdframe/containers/population.py", ".", CONTAINER_TESTS),
    "scores": ("qdframe/scores.py", ".", ["tests/test_scores.py"]),
    "selectors": ("qdframe/selectors.py", ".", ["tests/test_selectors.py"]),
    "variation": ("qdframe/variation.py", ".", ["tests/test_variation.py"] + VARIATION_PROPS),
    "algorithm": ("qdframe/algorithm.py", ".", ["tests/test_algorithm.py"] + LOOP_TESTS
                  + props("a_loop_restored_into_a_fresh_object_asks_the_same")),
    "checkpoint": ("qdframe/checkpoint.py", ".", ["tests/test_checkpoint.py"]),
    "recipe": ("qdframe/recipe.py", ".", ["tests/test_recipe.py"]),
    "schema": ("qdframe/schema.py", ".", ["tests/test_recipe.py"]),
    "astar": (f"{PLANNING}/qdframe_planning/astar.py", PLANNING, [f"{PLANNING}/tests/test_astar.py"]),
    "mcts": (f"{PLANNING}/qdframe_planning/mcts.py", PLANNING, [f"{PLANNING}/tests/test_mcts.py"]),
    "bo": (f"{PLANNING}/qdframe_planning/bo.py", PLANNING, [f"{PLANNING}/tests/test_bo.py"]),
    "fitness": (f"{HEXAPOD}/qdframe_hexapod/fitness.py", HEXAPOD,
                [f"{HEXAPOD}/tests/test_fitness.py", f"{HEXAPOD}/tests/test_ablations.py::test_the_three_readings_against_the_tangent"]
                + props("arrival_orientation_fitness_is_the_arc_tangent_error")),
    "gait": (f"{HEXAPOD}/qdframe_hexapod/gait.py", HEXAPOD, [f"{HEXAPOD}/tests/test_gait.py"]),
    "primitives": (f"{HEXAPOD}/qdframe_hexapod/primitives.py", HEXAPOD, [f"{HEXAPOD}/tests/test_primitives.py"]),
}
COPY = ["qdframe", "tests/conftest.py", "tests/support", "recipes", f"{HEXAPOD}/tests/hexapod_cases.py"]  # + tests


def scratch_copy(name: str, work: Path) -> tuple[Path, str]:
    """A copy of what the module's tests need, the module's package at the top (mutmut imports
    mutated code from the project's root, so a plugin's package moves up from plugins/X/)."""
    source, root, tests = MODULES[name]
    dest = work / name
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for rel in COPY + [t.split("::")[0] for t in tests]:
        src = REPO / rel
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            shutil.copytree(src, dest / rel, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.exists():
            shutil.copy2(src, dest / rel)
    package = Path(source).relative_to(root).parts[0]
    if root != ".":
        shutil.copytree(REPO / root / package, dest / package, ignore=shutil.ignore_patterns("__pycache__"))
    mutated = str(Path(source).relative_to(root))
    lines = ["[mutmut]", f"source_paths={package}/", f"only_mutate={mutated}",
             "also_copy=", "    recipes", *[f"    {d}" for d in sorted({str(Path(t.split("::")[0]).parent) for t in tests} - {"tests"})],
             "pytest_add_cli_args_test_selection=", *[f"    {t}" for t in tests],
             "pytest_add_cli_args=", "    -p", "    no:cacheprovider", "    -q",
             "timeout_multiplier=5.0", ""]  # 15 by default: minutes for a mutant that loops forever
    (dest / "setup.cfg").write_text("\n".join(lines))
    return dest, mutated


def function_lines(path: Path) -> dict[str, int]:
    """'Class.method' / 'function' -> line of its ``def``."""
    out: dict[str, int] = {}

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                out[prefix + child.name] = child.lineno
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
    visit(ast.parse(path.read_text()), "")
    return out


def describe(mutmut: list[str], cwd: Path, mutant: str, mutated: str, defs: dict[str, int]) -> dict:
    """File, line, function and the removed / added lines of one mutant (from ``mutmut show``)."""
    local = mutant.split(".")[-1]
    m = re.match(r"x[ǁ_](.*?)__mutmut_\d+$", local)
    function = m.group(1).replace("ǁ", ".").strip(".") if m else local
    diff = subprocess.run(mutmut + ["show", mutant], cwd=cwd, capture_output=True, text=True).stdout
    removed, added, line, offset = [], [], None, None
    for text in diff.splitlines():
        if text.startswith("@@"):
            offset = int(re.match(r"@@ -(\d+)", text).group(1)) - 1
        elif offset is None or text.startswith(("---", "+++")):
            continue
        elif text.startswith("-"):
            removed.append(text[1:].strip())
            line = line or defs.get(function, 1) + offset
            offset += 1
        elif text.startswith("+"):
            added.append(text[1:].strip())
        else:
            offset += 1
    return {"file": mutated, "line": line, "function": function,
            "change": " / ".join(removed) + "  ->  " + " / ".join(added)}


def key(d: dict) -> str:
    return f"{d['file']} | {d['function']} | {d['change']}"


def run_module(name: str, work: Path, children: int, mutmut: list[str], report_only: bool) -> dict:
    source, root, _ = MODULES[name]
    if report_only:
        dest = work / name
    else:
        dest, _ = scratch_copy(name, work)
        # one OpenMP / BLAS thread: mutmut forks a warm process per mutant, and GNU OpenMP's thread
        # pool (scikit-learn's k-means) deadlocks in a forked child, so every CVT mutant "timed out"
        threads = {v: "1" for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", **threads)
        with open(dest / "mutmut.log", "w") as f:
            subprocess.run(["nice", "-n", "5"] + mutmut + ["run", "--max-children", str(children)],
                           cwd=dest, stdout=f, stderr=subprocess.STDOUT, env=env)
    out = subprocess.run(mutmut + ["results", "--all", "true"], cwd=dest, capture_output=True, text=True).stdout
    status = dict(re.findall(r"^\s*(\S+): (.+)$", out, re.M))
    defs = function_lines(REPO / source)
    return {"status": status, "describe": lambda m: describe(mutmut, dest, m, source, defs)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("modules", nargs="*", help=f"among: {', '.join(MODULES)} (all by default)")
    p.add_argument("--work", type=Path, help="scratch folder (kept; a temporary one by default)")
    p.add_argument("--children", type=int, default=1, help="parallel mutants (default 1: shared cores)")
    p.add_argument("--list", action="store_true")
    p.add_argument("--report", action="store_true", help="only read the results already in --work")
    args = p.parse_args(argv)
    if args.list:
        for name, (source, _, tests) in MODULES.items():
            print(f"{name:11} {source:45} {' '.join(tests)}")
        return 0
    unknown = [m for m in args.modules if m not in MODULES]
    if unknown:
        p.error(f"unknown module(s) {unknown}; choose among {', '.join(MODULES)}")
    mutmut = [str(Path(sys.executable).with_name("mutmut"))]
    if not Path(mutmut[0]).exists():
        p.error(f"mutmut is not installed beside {sys.executable}: pip install -e \".[mutation]\"")
    equivalent = yaml.safe_load(EQUIVALENT.read_text()) or {} if EQUIVALENT.exists() else {}
    work = args.work or Path(tempfile.mkdtemp(prefix="qdframe-mutation-"))
    rows, survivors, excluded = [], [], []
    for name in args.modules or list(MODULES):
        if args.report and not (work / name / "mutants").exists():
            continue
        result = run_module(name, work, args.children, mutmut, args.report)
        status = result["status"]
        killed = sum(s == "killed" for s in status.values())
        bad = {m: s for m, s in status.items() if s not in ("killed",)}
        equiv, live = 0, []
        for mutant, s in sorted(bad.items()):
            d = result["describe"](mutant)
            d["status"] = s
            if key(d) in equivalent and s == "survived":
                equiv += 1
                excluded.append((d, equivalent[key(d)]))
            else:
                live.append(d)
        # timeouts count as killed (the mutant hangs the tests), as mutmut and cosmic-ray both do;
        # shown apart, since on a busy machine a slow mutant can time out without hanging
        timeouts = sum(d["status"] == "timeout" for d in live)
        killed += timeouts
        live = [d for d in live if d["status"] != "timeout"]
        total = len(status) - equiv
        rows.append((name, killed, total, equiv, timeouts, killed / total if total else float("nan")))
        survivors += live
        print(f"{name}: {killed} / {total} killed, {equiv} equivalent excluded", flush=True)
    print(f"\n| module | killed / total | score | of which timeouts | equivalent (excluded) |\n|---|---:|---:|---:|---:|")
    for name, killed, total, equiv, timeouts, score in rows:
        print(f"| {name} | {killed} / {total} | {100 * score:.1f} % | {timeouts} | {equiv} |")
    print(f"\nSurviving mutants ({len(survivors)}):")
    for d in sorted(survivors, key=lambda d: (d["file"], d["line"] or 0)):
        print(f"  {d['file']}:{d['line']} [{d['status']}] {d['function']}: {d['change']}")
    print(f"\nEquivalent mutants, excluded ({len(excluded)}; reasons from {EQUIVALENT.name}):")
    for d, reason in excluded:
        print(f"  {d['file']}:{d['line']} {d['function']}: {d['change']}\n      {reason}")
    print(f"\nScratch copies in {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
