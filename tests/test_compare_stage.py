"""The compare stage in a pipeline: foreach seeds as groups, its table against oracles written
here (the metric files read with the csv module, numpy percentiles, scipy's Mann-Whitney U, the
reach fill from scipy's ConvexHull facets), its reuse and its bad input."""

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import ConvexHull
from scipy.stats import mannwhitneyu, t

from qdframe.cli import main
from qdframe.errors import RecipeError
from qdframe.runs.pipeline import run_pipeline
from qdframe.storage.results import load_archive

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


def test_the_table_states_the_smallest_p_the_group_sizes_allow(study):
    """4 runs against 3: 2 / C(7, 4), which is also scipy's exact p for separated samples."""
    _, out, _ = study
    test = json.loads((out / "arms" / "comparison.json").read_text())["tests"][0]
    separated = mannwhitneyu([10.0, 11.0, 12.0, 13.0], [1.0, 2.0, 3.0], alternative="two-sided", method="exact").pvalue
    assert test["p_floor"] == pytest.approx(2 / math.comb(7, 4), rel=1e-12) == pytest.approx(separated, rel=1e-12)
    table = (out / "arms" / "comparison.md").read_text()
    row = next(l for l in table.splitlines() if l.startswith("| narrow vs wide |"))
    assert row.endswith(" | 0.057 (4 against 3 runs) |")
    assert "p cannot go below 0.057 with 4 against 3 runs" in table


TINY = "[budget.generations=2, batch_size=20, init_size=20]"
GRIDS = f"""
name: grids
stages:
  - name: wide_grid
    recipe: {QUICK}
    foreach: {{seed: [1, 2]}}
    set: {TINY}
  - name: small_grid
    recipe: {QUICK}
    foreach: {{seed: [1, 2]}}
    set: {TINY[:-1]}, "container.shape=[10, 10]"]
  - name: budgets
    recipe: {QUICK}
    foreach: {{budget.generations: [2, 3]}}
    set: [batch_size=20, init_size=20]
  - name: grids
    stage: compare
    inputs: {{wide: wide_grid, small: small_grid}}
"""


def _one_line_refusal(tmp_path, name: str, text: str, capsys) -> str:
    """The message of `qdframe run` on a pipeline refused at its compare stage: one line, exit 2."""
    (tmp_path / name).write_text(text)
    code = main(["run", str(tmp_path / name), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_a_compare_stage_refuses_what_would_mislead_unless_allowed(tmp_path, capsys):
    """Groups on other grids, a group of two budgets: refused naming the runs and the stage's
    params that let them through; allow_mismatch: true compares them with a warning. A stage
    given twice is refused even so."""
    err = _one_line_refusal(tmp_path, "p.yaml", GRIDS, capsys)
    out = (tmp_path / "out").resolve()
    assert (f"compare: groups 'wide' and 'small': {out / 'wide_grid' / 'seed1'} and {out / 'small_grid' / 'seed1'} "
            "differ in container.shape ([20, 20] against [10, 10]); groups are compared on one container and "
            "budget (params: {allow_mismatch: true} to compare anyway)") in err
    assert not (out / "grids" / "comparison.md").exists()
    one, two = sorted((out / "budgets").iterdir())
    mixed = GRIDS.replace("{wide: wide_grid, small: small_grid}", "{mixed: budgets}")
    err = _one_line_refusal(tmp_path, "b.yaml", mixed, capsys)
    assert (f"compare: group 'mixed': {one} and {two} differ in budget.generations (2 against 3); a group pools "
            "seeds of one setting (params: {generation: G} compares runs of different budgets at generation G; "
            "params: {allow_mismatch: true} to compare anyway)") in err
    twice = GRIDS.replace("{wide: wide_grid, small: small_grid}", "{x: wide_grid, y: wide_grid}")
    err = _one_line_refusal(tmp_path, "t.yaml", twice.replace("    stage: compare\n", "    stage: compare\n"
                                                              "    params: {allow_mismatch: true}\n"), capsys)
    # refused before any stage runs, from the pipeline's inputs alone
    assert err.endswith("t.yaml: grids.inputs: x and y both name 'wide_grid'; a run counts once over all groups"), err

    allowed = GRIDS.replace("    stage: compare\n", "    stage: compare\n    params: {allow_mismatch: true}\n")
    (tmp_path / "ok.yaml").write_text(allowed)
    run_pipeline(tmp_path / "ok.yaml", out, progress=False, log=lambda s: None)
    what = (f"groups 'wide' and 'small': {out / 'wide_grid' / 'seed1'} and {out / 'small_grid' / 'seed1'} differ in "
            "container.shape ([20, 20] against [10, 10])")
    summary = json.loads((out / "grids" / "comparison.json").read_text())
    assert summary["mismatch"] == [what] and f"Warning: {what} (compared anyway, as asked)." in summary["warnings"]
    assert f"Warning: {what} (compared anyway, as asked)." in (out / "grids" / "comparison.md").read_text()


def test_allow_mismatch_is_a_documented_boolean_of_the_stage():
    from qdframe.cli.reference import recipe_reference
    from qdframe.recipes.schema import check_params
    from qdframe.analysis.compare import Compare

    assert check_params(Compare, {}, "c.params")["allow_mismatch"] is False
    with pytest.raises(RecipeError, match="c.params.allow_mismatch"):
        check_params(Compare, {"allow_mismatch": "sometimes"}, "c.params")
    reference = recipe_reference()
    assert "| `allow_mismatch` | true or false | `False` |" in reference
    assert "are refused unless ``allow_mismatch``; a run given twice always is." in reference
    assert "allow_mismatch: compare runs that differ" in " ".join(Compare.__init__.__doc__.split())
