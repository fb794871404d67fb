"""Groups of runs (qdframe compare with seeds): intervals, the rank test and the curves, each
against an oracle written here (pairwise counts, an exact permutation test, percentiles of the
metric files read with the csv module)."""

import csv
import subprocess
import sys
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from qdframe.errors import UserError
from qdframe.groups import group_curve, interval, parse_groups, rank_test

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"


def permutation_p(a, b) -> float:
    """Exact two-sided p of the rank-sum statistic: every split of the pooled values."""
    pooled = np.concatenate([a, b])
    ranks = np.argsort(np.argsort(pooled)) + 1.0
    observed = ranks[: len(a)].sum()
    centre = len(a) * (len(pooled) + 1) / 2
    sums = [ranks[list(idx)].sum() for idx in combinations(range(len(pooled)), len(a))]
    return float(np.mean([abs(s - centre) >= abs(observed - centre) - 1e-9 for s in sums]))


@pytest.mark.parametrize("a, b", [([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]), ([3.1, 0.2, 5.5, 1.0], [2.0, 4.4, 0.7]),
                                  ([10.0, 12.5, 9.0, 11.0, 13.0], [8.0, 14.0, 7.5, 12.0, 6.0])])
def test_rank_test_against_pairwise_counts_and_an_exact_permutation_test(a, b):
    a, b = np.array(a), np.array(b)
    t = rank_test(a, b)
    wins = sum((x > y) + 0.5 * (x == y) for x in a for y in b)
    assert t["u"] == wins and t["a12"] == pytest.approx(wins / (len(a) * len(b)))
    assert t["p"] == pytest.approx(permutation_p(a, b), abs=1e-9)


def test_interval_against_its_formulas():
    v = np.array([2.0, 4.0, 4.0, 5.0, 9.0])
    s = interval(v)
    assert (s["n"], s["median"], s["q1"], s["q3"]) == (5, 4.0, 4.0, 5.0)
    half = 2.776445105 * np.sqrt(np.sum((v - 4.8) ** 2) / 4) / np.sqrt(5)  # t(0.975, 4)
    assert s["mean"] == pytest.approx(4.8) and s["high"] - s["mean"] == pytest.approx(half, rel=1e-6)


@pytest.fixture(scope="module")
def seeds(tmp_path_factory):
    root = tmp_path_factory.mktemp("groups")
    for group, sigma in (("narrow", 0.05), ("wide", 0.2)):
        for seed in (1, 2, 3):
            r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(QUICK), "--set", f"seed={seed}",
                                "--set", "budget.generations=6", "--set", f"variation.0.sigma={sigma}",
                                "--out", str(root / group / f"seed{seed}"), "--quiet"], capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
    return root


def test_groups_from_arguments(seeds):
    groups = parse_groups([str(seeds / "narrow"), f"two={seeds / 'wide' / 'seed1'},{seeds / 'wide' / 'seed2'}",
                           str(seeds / "wide" / "seed3")])
    assert list(groups) == ["narrow", "two", "seed3"]
    assert [p.name for p in groups["narrow"]] == ["seed1", "seed2", "seed3"] and len(groups["two"]) == 2
    both = parse_groups([f"all={seeds / 'narrow'},{seeds / 'wide' / 'seed1'}"])  # a folder of runs, and a run
    assert both == {"all": [seeds / "narrow" / f"seed{i}" for i in (1, 2, 3)] + [seeds / "wide" / "seed1"]}
    with pytest.raises(UserError, match="neither a run folder nor a folder of run folders"):
        parse_groups([str(seeds)])  # the groups are one level further down
    with pytest.raises(UserError, match="given twice"):
        parse_groups([str(seeds / "narrow"), str(seeds / "narrow")])


def test_group_curves_are_the_percentiles_of_the_runs(seeds):
    folders = sorted((seeds / "wide").iterdir())
    columns = []
    for f in folders:
        with open(f / "metrics.csv", newline="") as fh:
            columns.append([float(row["coverage"]) for row in csv.DictReader(fh)])
    x, centre, low, high = group_curve(folders, "coverage", "median")
    np.testing.assert_allclose(centre, np.median(columns, axis=0))
    np.testing.assert_allclose(low, np.percentile(columns, 25, axis=0))
    assert x.tolist() == [100.0 * (g + 1) for g in range(7)]


def test_compare_command_with_groups(seeds, tmp_path):
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "compare", str(seeds / "narrow"), str(seeds / "wide"),
                        "--out", str(tmp_path / "cmp")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    table = (tmp_path / "cmp" / "comparison.md").read_text()
    sizes = {}
    for group in ("narrow", "wide"):
        with_sizes = []
        for f in sorted((seeds / group).iterdir()):
            with open(f / "metrics.csv", newline="") as fh:
                with_sizes.append(int(float(list(csv.DictReader(fh))[-1]["size"])))
        sizes[group] = with_sizes
        assert f"| {group} | 3 | {np.median(with_sizes):.0f} [" in table
    t = rank_test(np.array(sizes["narrow"], float), np.array(sizes["wide"], float))
    assert f"| narrow vs wide | U {t['u']:.1f}, p {t['p']:.3g}, A12 {t['a12']:.2f} |" in table
    assert {p.name for p in (tmp_path / "cmp").glob("*.png")} == {
        "compare-size.png", "compare-coverage.png", "compare-qd-score.png", "compare-mean-fitness.png"}


def _row(folder: Path, generation: int) -> dict:
    with open(folder / "metrics.csv", newline="") as fh:
        return next(r for r in csv.DictReader(fh) if int(float(r["generation"])) == generation)


def test_compare_at_a_generation_reads_the_runs_there(seeds, tmp_path):
    """A run's first generations do not depend on its budget: a 3-generation run ends where the
    6-generation run of the same seed is at generation 3, and compare --generation 3 reads the
    longer runs there (their metric rows, read here with the csv module)."""
    short = tmp_path / "short"
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(QUICK), "--set", "seed=1",
                        "--set", "budget.generations=3", "--set", "variation.0.sigma=0.05",
                        "--out", str(short), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(short / "metrics.csv", newline="") as fh:
        last = list(csv.DictReader(fh))[-1]
    at3 = _row(seeds / "narrow" / "seed1", 3)
    assert {k: last[k] for k in ("size", "qd_score", "mean_fitness")} == \
        {k: at3[k] for k in ("size", "qd_score", "mean_fitness")}
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "compare", str(seeds / "narrow"), str(seeds / "wide"),
                        f"short={short}", "--generation", "3", "--out", str(tmp_path / "cmp")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    table = (tmp_path / "cmp" / "comparison.md").read_text()
    assert table.startswith("Figures at generation 3 per group")
    for group in ("narrow", "wide"):
        sizes = [float(_row(f, 3)["size"]) for f in sorted((seeds / group).iterdir())]
        qd = [float(_row(f, 3)["qd_score"]) for f in sorted((seeds / group).iterdir())]
        line = next(l for l in table.splitlines() if l.startswith(f"| {group} |"))
        cells = [c.strip() for c in line.split("|")[1:-1]]
        assert cells[2].startswith(f"{np.median(sizes):.0f} [")
        assert cells[5].startswith(f"{np.median(qd):.6g} [")
        assert cells[4] == "n/a"  # reach fill: the 6-generation runs' containers are not at 3
    short_cells = [c.strip() for c in next(l for l in table.splitlines() if l.startswith("| short |")).split("|")[1:-1]]
    assert short_cells[4] != "n/a"  # the short run ends at 3: its container is the one there
    x, centre, _, _ = group_curve(sorted((seeds / "wide").iterdir()), "size", "median", 3)
    assert x.tolist() == [100.0 * (g + 1) for g in range(4)]
    assert centre[-1] == np.median([float(_row(f, 3)["size"]) for f in sorted((seeds / "wide").iterdir())])


def test_compare_at_a_generation_a_run_has_not_reached(seeds, tmp_path):
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "compare", str(seeds / "narrow"), "--generation", "9",
                        "--out", str(tmp_path / "cmp")], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "has no generation 9 (it ran generations 0-6)" in r.stderr, r.stderr
    assert not (tmp_path / "cmp").exists()
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "compare", str(seeds / "narrow"), "--generation", "-1",
                        "--out", str(tmp_path / "cmp")], capture_output=True, text=True)
    assert r.returncode == 2 and "whole number >= 0, got -1" in r.stderr, r.stderr


def test_mean_fitness_on_shared_cells_against_the_container_files(seeds, tmp_path):
    """Each run's mean fitness over the cells every run fills, from the container files read here
    with numpy (occupied masks intersected); the rank test on those; n/a where cells differ."""
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "compare", str(seeds / "narrow"), str(seeds / "wide"),
                        "--out", str(tmp_path / "cmp")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    files = {g: [np.load(f / "container.npz") for f in sorted((seeds / g).iterdir())] for g in ("narrow", "wide")}
    every = np.logical_and.reduce([z["container/occupied"].astype(bool) for zs in files.values() for z in zs])
    assert 0 < every.sum() < 400
    means = {g: np.array([z["container/fitness"][every].mean() for z in zs]) for g, zs in files.items()}
    table = (tmp_path / "cmp" / "comparison.md").read_text()
    assert f"each run's mean over the {every.sum():,} cells every run fills" in table
    header = [c.strip() for c in table.splitlines()[2].split("|")[1:-1]]
    column = header.index("mean fitness on shared cells")
    for group, values in means.items():
        line = next(l for l in table.splitlines() if l.startswith(f"| {group} |"))
        cell = [c.strip() for c in line.split("|")[1:-1]][column]
        assert cell.startswith(f"{np.median(values):.4g} [{np.percentile(values, 25):.4g}, ")
    t = rank_test(means["narrow"], means["wide"])
    test_line = next(l for l in table.splitlines() if l.startswith("| narrow vs wide |"))
    assert test_line.rstrip(" |").endswith(f"U {t['u']:.1f}, p {t['p']:.3g}, A12 {t['a12']:.2f}")
    other = tmp_path / "other"  # another grid: its cells are other regions
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(QUICK), "--set", "budget.generations=2",
                        "--set", "container.shape=[10, 10]", "--out", str(other), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for args in ([str(seeds / "narrow"), str(other)], [str(seeds / "narrow"), "--generation", "3"]):
        r = subprocess.run([sys.executable, "-m", "qdframe.cli", "compare", *args, "--out", str(tmp_path / "n"),
                            "--overwrite"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        table = (tmp_path / "n" / "comparison.md").read_text()
        assert "Mean fitness on shared cells: n/a (given where every run is a grid run of one shape" in table
