"""The compare stage in a pipeline: foreach seeds as groups, its table against oracles written
here (the metric files read with the csv module, numpy percentiles, scipy's Mann-Whitney U, the
reach fill from scipy's ConvexHull facets), its reuse and its bad input."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import ConvexHull
from scipy.stats import mannwhitneyu, t

from qdframe.errors import RecipeError
from qdframe.pipeline import run_pipeline
from qdframe.results import load_archive

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"

PIPELINE = f"""
name: arms
stages:
  - name: narrow
    recipe: {QUICK}
    foreach: {{seed: [1, 2, 3, 4]}}
    set: [budget.generations=5, variation.0.sigma=0.02]
  - name: wide
    recipe: {QUICK}
    foreach: {{seed: [1, 2, 3]}}
    set: [budget.generations=5, variation.0.sigma=0.3]
  - name: one
    recipe: {QUICK}
    set: [budget.generations=5]
  - name: arms
    stage: compare
    inputs: {{narrow: narrow, wide: wide, single: one}}
"""


def final_row(folder: Path) -> dict:
    with open(folder / "metrics.csv", newline="") as f:
        return {k: float(v) for k, v in list(csv.DictReader(f))[-1].items()}


def hull_fill(slots: np.ndarray, shape: tuple) -> float:
    """Filled cells / lattice cells inside the hull of the filled ones (facet inequalities)."""
    filled = np.column_stack(np.unravel_index(slots, shape)).astype(float)
    hull = ConvexHull(filled)
    lattice = np.array([(i, j) for i in range(shape[0]) for j in range(shape[1])], dtype=float)
    inside = np.all(lattice @ hull.equations[:, :-1].T + hull.equations[:, -1] <= 1e-9, axis=1)
    return len(filled) / inside.sum()


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("compare-stage")
    (root / "p.yaml").write_text(PIPELINE)
    logs = []
    out = run_pipeline(root / "p.yaml", root / "out", progress=False, log=logs.append)
    return root, out, logs


def test_the_table_against_the_metric_files(study):
    _, out, _ = study
    table = (out / "arms" / "comparison.md").read_text()
    sizes = {}
    for group, n in (("narrow", 4), ("wide", 3)):
        folders = [out / group / f"seed{s}" for s in range(1, n + 1)]
        rows = [final_row(f) for f in folders]
        size = np.array([r["size"] for r in rows])
        q1, med, q3 = np.percentile(size, [25, 50, 75])
        half = t.ppf(0.975, n - 1) * size.std(ddof=1) / np.sqrt(n)
        assert (f"| {group} | {n} | {med:.0f} [{q1:.0f}, {q3:.0f}]; {size.mean():.0f} "
                f"({size.mean() - half:.0f} to {size.mean() + half:.0f}) |") in table
        fill = np.array([hull_fill(load_archive(f)["slot"], (20, 20)) for f in folders])
        q1, med, q3 = 100 * np.percentile(fill, [25, 50, 75])
        assert f"| {med:.1f} [{q1:.1f}, {q3:.1f}]; " in table
        qd = np.array([r["qd_score"] for r in rows])
        assert f"| {np.median(qd):.6g} [" in table
        sizes[group] = size
    u, p = mannwhitneyu(sizes["narrow"], sizes["wide"], alternative="two-sided")
    assert f"| narrow vs wide | U {u:.1f}, p {p:.3g}, A12 {u / 12:.2f} |" in table
    assert "single vs" not in table and "vs single" not in table  # a group of one is not tested
    single = final_row(out / "one")
    assert f"| single | 1 | {single['size']:.0f} | " in table
    summary = json.loads((out / "arms" / "comparison.json").read_text())
    assert summary["groups"]["wide"]["values"]["mean_fitness"] == pytest.approx(
        [final_row(out / "wide" / f"seed{s}")["mean_fitness"] for s in (1, 2, 3)])
    assert {p.name for p in (out / "arms").glob("*.png")} == {
        "compare-size.png", "compare-coverage.png", "compare-qd-score.png", "compare-mean-fitness.png"}


def test_the_stage_is_reused_and_status_lists_it(study):
    root, out, logs = study
    assert "arms ran" in logs[-1]
    again = []
    run_pipeline(root / "p.yaml", out, progress=False, log=again.append)
    assert "arms reused" in again[-1]
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "status", str(out)], capture_output=True, text=True)
    assert r.returncode == 0 and "arms" in r.stdout


def test_a_compare_stage_without_inputs_is_one_error_before_anything_runs(tmp_path):
    (tmp_path / "p.yaml").write_text(f"stages:\n  - {{name: a, recipe: {QUICK}}}\n  - {{name: c, stage: compare}}\n")
    with pytest.raises(RecipeError, match="c.inputs: a compare stage needs inputs"):
        run_pipeline(tmp_path / "p.yaml", tmp_path / "out", progress=False, log=lambda s: None)
    assert not (tmp_path / "out").exists()
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "validate", str(tmp_path / "p.yaml")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "a compare stage needs inputs" in r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_compare_stage_at_a_generation_reads_the_runs_there(study):
    """params: {generation: 2}: every run's row at generation 2 (read with the csv module), the
    figure's title says so, and reach fill is not given for runs that end later."""
    root, out, _ = study
    (root / "at.yaml").write_text(PIPELINE.replace("    inputs: {narrow: narrow, wide: wide, single: one}",
                                                   "    inputs: {narrow: narrow, wide: wide, single: one}\n"
                                                   "    params: {generation: 2}"))
    run_pipeline(root / "at.yaml", out, progress=False, log=lambda s: None)
    table = (out / "arms" / "comparison.md").read_text()
    assert table.startswith("Figures at generation 2 per group")
    sizes = []
    for f in sorted((out / "narrow").iterdir()):
        with open(f / "metrics.csv", newline="") as fh:
            sizes.append(float(next(r for r in csv.DictReader(fh) if float(r["generation"]) == 2)["size"]))
    cells = [c.strip() for c in next(l for l in table.splitlines() if l.startswith("| narrow |")).split("|")[1:-1]]
    assert cells[2].startswith(f"{np.median(sizes):.0f} [") and cells[4] == "n/a"
    (root / "bad.yaml").write_text(PIPELINE.replace("    inputs: {narrow: narrow, wide: wide, single: one}",
                                                    "    inputs: {narrow: narrow, wide: wide, single: one}\n"
                                                    "    params: {generation: -1}"))
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "validate", str(root / "bad.yaml")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "generation must be >= 0" in r.stderr and "Traceback" not in r.stderr, r.stderr
