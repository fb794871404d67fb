"""Groups of runs (qdframe compare with seeds): intervals, the rank test and the curves, each
against an oracle written here (pairwise counts, an exact permutation test, percentiles of the
metric files read with the csv module)."""

import csv
import json
import math
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest
from inprocess import cli  # tests/support

from scipy.stats import mannwhitneyu

from qdframe.cli import main
from qdframe.errors import UserError
from qdframe.analysis.groups import group_curve, interval, p_floor, parse_groups, rank_test
from qdframe.recipes.recipe import load_recipe
from qdframe.runs.run import start_run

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
            r = cli("run", str(QUICK), "--set", f"seed={seed}",
                                "--set", "budget.generations=6", "--set", f"variation.0.sigma={sigma}",
                                "--out", str(root / group / f"seed{seed}"), "--quiet")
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
    r = cli("compare", str(seeds / "narrow"), str(seeds / "wide"),
                        "--out", str(tmp_path / "cmp"))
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
    r = cli("run", str(QUICK), "--set", "seed=1",
                        "--set", "budget.generations=3", "--set", "variation.0.sigma=0.05",
                        "--out", str(short), "--quiet")
    assert r.returncode == 0, r.stderr
    with open(short / "metrics.csv", newline="") as fh:
        last = list(csv.DictReader(fh))[-1]
    at3 = _row(seeds / "narrow" / "seed1", 3)
    assert {k: last[k] for k in ("size", "qd_score", "mean_fitness")} == \
        {k: at3[k] for k in ("size", "qd_score", "mean_fitness")}
    r = cli("compare", str(seeds / "narrow"), str(seeds / "wide"),
                        f"short={short}", "--generation", "3", "--out", str(tmp_path / "cmp"))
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
    r = cli("compare", str(seeds / "narrow"), "--generation", "9",
                        "--out", str(tmp_path / "cmp"))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "has no generation 9 (it ran generations 0-6)" in r.stderr, r.stderr
    assert not (tmp_path / "cmp").exists()
    r = cli("compare", str(seeds / "narrow"), "--generation", "-1",
                        "--out", str(tmp_path / "cmp"))
    assert r.returncode == 2 and "whole number >= 0, got -1" in r.stderr, r.stderr


def test_mean_fitness_on_shared_cells_against_the_container_files(seeds, tmp_path):
    """Each run's mean fitness over the cells every run fills, from the container files read here
    with numpy (occupied masks intersected); the rank test on those; n/a where cells differ."""
    r = cli("compare", str(seeds / "narrow"), str(seeds / "wide"),
                        "--out", str(tmp_path / "cmp"))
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
    assert test_line.split(" | ")[-2] == f"U {t['u']:.1f}, p {t['p']:.3g}, A12 {t['a12']:.2f}"  # then the p floor
    other = tmp_path / "other"  # another grid: its cells are other regions
    r = cli("run", str(QUICK), "--set", "budget.generations=2",
                        "--set", "container.shape=[10, 10]", "--out", str(other), "--quiet")
    assert r.returncode == 0, r.stderr
    for args in ([str(seeds / "narrow"), str(other), "--allow-mismatch"], [str(seeds / "narrow"), "--generation", "3"]):
        r = cli("compare", *args, "--out", str(tmp_path / "n"),
                            "--overwrite")
        assert r.returncode == 0, r.stderr
        table = (tmp_path / "n" / "comparison.md").read_text()
        assert "Mean fitness on shared cells: n/a (given where every run is a grid run of one shape" in table


# -- comparisons that cannot mislead ------------------------------------------------------------
@pytest.mark.parametrize("n1, n2", [(2, 2), (3, 3), (5, 5), (4, 3), (2, 6), (7, 7), (3, 8)])
def test_p_floor_is_the_binomial_formula_and_scipys_exact_p_of_separated_samples(n1, n2):
    """2 / C(n1 + n2, n1): of the C(n1 + n2, n1) equally likely splits of the ranks, the two
    extreme ones; scipy's exact p for samples where every value of one is above the other."""
    formula = 2 / math.comb(n1 + n2, n1)
    exact = mannwhitneyu(np.arange(n1) + 100.0, np.arange(n2), alternative="two-sided", method="exact").pvalue
    assert p_floor(n1, n2) == pytest.approx(formula, rel=1e-12) == pytest.approx(exact, rel=1e-12)
    assert p_floor(n2, n1) == p_floor(n1, n2)
    assert f"{p_floor(3, 3):.2g}" == "0.1" and f"{p_floor(5, 5):.2g}" == "0.0079"


def _start(out: Path, *sets: str, recipe: Path = QUICK) -> Path:
    """A small real run (a fraction of a second), made in this process."""
    start_run(load_recipe(recipe, ["budget.generations=2", "batch_size=20", "init_size=20", *sets]),
              out, progress=False)
    return out


CUBE = """plugins: [qdtest_tasks]
task: {type: cube, sources: "${inputs.prev}"}
container: {type: grid, shape: [3, 3, 3]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
budget: {generations: 2}
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """Small runs of the quick sphere: seeds s1-s5 (20 x 20, 2 generations), and runs that
    differ in one thing each; cube runs that read other runs as inputs."""
    root = tmp_path_factory.mktemp("small")
    runs = {f"s{i}": _start(root / f"s{i}", f"seed={i}") for i in range(1, 6)}
    for i in (1, 2):
        runs[f"grid10_{i}"] = _start(root / f"grid10_{i}", f"seed={i}", "container.shape=[10, 10]")
        runs[f"long{i}"] = _start(root / f"long{i}", f"seed={i}", "budget.generations=3")
        runs[f"dim6_{i}"] = _start(root / f"dim6_{i}", f"seed={i}", "task.dim=6")
        runs[f"rastrigin{i}"] = _start(root / f"rastrigin{i}", f"seed={i}", "task.type=rastrigin")
        runs[f"bounded{i}"] = _start(root / f"bounded{i}", f"seed={i}", "container.bounds=[[-10, 10], [-10, 10]]")
    runs["range"] = _start(root / "range", "seed=3", "container.bounds=[[-25.6, 25.6], [-25.6, 25.6]]")  # the task's
    (root / "cube.yaml").write_text(CUBE)
    runs["cube1"] = _start(root / "cube1", "seed=1", f"inputs.prev=[{runs['s1']}]", recipe=root / "cube.yaml")
    runs["cube2"] = _start(root / "cube2", "seed=2", f"inputs.prev=[{runs['s2']}, {runs['s3']}]",
                           recipe=root / "cube.yaml")
    runs["cube_plain"] = _start(root / "cube_plain", "seed=3", "task.sources=[plain]", recipe=root / "cube.yaml")
    return runs


def _compare(capsys, *args):
    """(exit code, stderr) of `qdframe compare ARGS` run in this process."""
    code = main(["compare", *map(str, args)])
    return code, capsys.readouterr().err.strip()


def _refused(capsys, tmp_path, *args) -> str:
    """The one-line message of a compare that is refused (exit 2), having written nothing."""
    code, err = _compare(capsys, *args, "--out", tmp_path / "refused")
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert not (tmp_path / "refused").exists()
    return err.removeprefix("qdframe: error: ")


def test_a_group_of_runs_of_two_tasks_is_refused(small, tmp_path, capsys):
    s1, s2, s3 = small["s1"], small["s2"], small["s3"]
    assert _refused(capsys, tmp_path, f"A={s1},{small['dim6_1']}", f"B={s2},{s3}") == (
        f"compare: group 'A': {s1} and {small['dim6_1']} differ in task.dim (10 against 6), container.bounds "
        "([[-25.6, 25.6], [-25.6, 25.6]] against [[-15.36, 15.36], [-15.36, 15.36]]); a group pools "
        "seeds of one setting (--allow-mismatch to compare anyway)")  # null bounds: the task's range
    assert _refused(capsys, tmp_path, f"A={s1},{small['rastrigin1']}", f"B={s2},{s3}") == (
        f"compare: group 'A': {s1} and {small['rastrigin1']} differ in task.type (sphere against rastrigin); "
        "a group pools seeds of one setting (--allow-mismatch to compare anyway)")
    # a task parameter that is not an input folder counts, for a task that reads inputs too
    message = _refused(capsys, tmp_path, f"C={small['cube1']},{small['cube_plain']}")
    assert message.startswith(f"compare: group 'C': {small['cube1']} and {small['cube_plain']} differ in "
                              "task.sources (<input folders> against [\"plain\"]); ")


def test_seeds_that_read_other_input_folders_are_one_setting(small, tmp_path, capsys):
    """cube1 reads [s1] and cube2 [s2, s3] as task.sources (their recipes' inputs): one setting."""
    from qdframe.storage.results import RunDir

    sources = [RunDir(small[c]).read_recipe()["task"]["sources"] for c in ("cube1", "cube2")]
    assert sources == [[str(small["s1"])], [str(small["s2"]), str(small["s3"])]]
    code, err = _compare(capsys, f"C={small['cube1']},{small['cube2']}", "--out", tmp_path / "cmp")
    assert code == 0, err
    assert json.loads((tmp_path / "cmp" / "comparison.json").read_text())["mismatch"] == []


def test_a_group_of_two_grids_is_refused(small, tmp_path, capsys):
    s1, g = small["s1"], small["grid10_1"]
    assert _refused(capsys, tmp_path, f"A={s1},{g}", f"B={small['s2']},{small['s3']}") == (
        f"compare: group 'A': {s1} and {g} differ in container.shape ([20, 20] against [10, 10]); a group "
        "pools seeds of one setting (--allow-mismatch to compare anyway)")
    b = small["bounded1"]  # null bounds are the task's range: [-25.6, 25.6] on both axes here
    assert _refused(capsys, tmp_path, f"A={s1},{b}", "--generation", "1") == (
        f"compare: group 'A': {s1} and {b} differ in container.bounds ([[-25.6, 25.6], [-25.6, 25.6]] "
        "against [[-10.0, 10.0], [-10.0, 10.0]]); a group pools seeds of one setting (--allow-mismatch to compare "
        "anyway)")
    code, err = _compare(capsys, f"A={s1},{small['s2']},{small['range']}", "--out", tmp_path / "same")
    assert code == 0, err  # the task's range written out is the same grid


def test_a_group_of_two_budgets_is_refused_unless_read_at_a_generation(small, tmp_path, capsys):
    s1, long = small["s1"], small["long1"]
    assert _refused(capsys, tmp_path, f"A={s1},{long}") == (
        f"compare: group 'A': {s1} and {long} differ in budget.generations (2 against 3); a group pools seeds "
        "of one setting (--generation G compares runs of different budgets at generation G; --allow-mismatch "
        "to compare anyway)")
    code, err = _compare(capsys, f"A={s1},{long}", "--generation", "2", "--out", tmp_path / "at2")
    assert code == 0, err
    assert json.loads((tmp_path / "at2" / "comparison.json").read_text())["warnings"] == []


def test_groups_share_the_container_and_budget_but_may_differ_in_task(small, tmp_path, capsys):
    s1, s2 = small["s1"], small["s2"]
    code, err = _compare(capsys, f"A={s1},{s2}", f"R={small['rastrigin1']},{small['rastrigin2']}",
                         "--out", tmp_path / "t")
    assert code == 0, err  # what groups compare: a task against another, on one grid
    assert "Warning" not in (tmp_path / "t" / "comparison.md").read_text()
    six = small["dim6_1"]  # null bounds: the task's range, here another one
    assert _refused(capsys, tmp_path, f"A={s1},{s2}", f"six={six},{small['dim6_2']}") == (
        f"compare: groups 'A' and 'six': {s1} and {six} differ in container.bounds ([[-25.6, 25.6], [-25.6, 25.6]] "
        "against [[-15.36, 15.36], [-15.36, 15.36]]); groups are compared on one container and budget "
        "(--allow-mismatch to compare anyway)")
    g1, g2 = small["grid10_1"], small["grid10_2"]
    assert _refused(capsys, tmp_path, f"A={s1},{s2}", f"B={g1},{g2}") == (
        f"compare: groups 'A' and 'B': {s1} and {g1} differ in container.shape ([20, 20] against [10, 10]); "
        "groups are compared on one container and budget (--allow-mismatch to compare anyway)")
    assert _refused(capsys, tmp_path, f"A={s1},{s2}", f"B={g1},{g2}", "--generation", "1") == (
        f"compare: groups 'A' and 'B': {s1} and {g1} differ in container.shape ([20, 20] against [10, 10]); "
        "groups are compared on one container (--allow-mismatch to compare anyway)")
    assert _refused(capsys, tmp_path, f"A={s1},{s2}", small["long1"]).startswith(
        f"compare: groups 'A' and 'long1': {s1} and {small['long1']} differ in budget.generations (2 against 3); "
        "groups are compared on one container and budget (--generation G compares")
    code, err = _compare(capsys, f"A={s1},{s2}", small["long1"], "--generation", "2", "--out", tmp_path / "g")
    assert code == 0, err


def test_a_run_counts_once_over_all_groups(small, tmp_path, capsys):
    s1, s2, s3 = small["s1"], small["s2"], small["s3"]
    assert _refused(capsys, tmp_path, f"A={s1},{s1}", f"B={s2},{s3}") == (
        f"compare: {s1} is given twice in group 'A'; a run counts once over all groups (a group's seeds are "
        "different runs)")
    again = s2.parent / "s3" / ".." / "s2"  # the same folder, spelled otherwise
    for extra in ([], ["--allow-mismatch"]):  # never waived
        assert _refused(capsys, tmp_path, f"A={s1},{s2}", f"B={again},{s3}", *extra) == (
            f"compare: {again} is given in group 'A' and in group 'B'; a run counts once over all groups (a "
            "group's seeds are different runs)")
    assert _refused(capsys, tmp_path, f"A={s1}", f"B={s1}").startswith(  # runs side by side, too
        f"compare: {s1} is given in group 'A' and in group 'B'; ")


def test_allow_mismatch_compares_with_a_warning_saying_what_differs(small, tmp_path, capsys):
    s1, g, s2, s3 = small["s1"], small["grid10_1"], small["s2"], small["s3"]
    code, err = _compare(capsys, f"A={s1},{g}", f"B={s2},{s3}", "--allow-mismatch", "--out", tmp_path / "cmp")
    assert code == 0, err
    what = f"group 'A': {s1} and {g} differ in container.shape ([20, 20] against [10, 10])"
    summary = json.loads((tmp_path / "cmp" / "comparison.json").read_text())
    assert summary["mismatch"] == [what]
    assert summary["warnings"] == [f"Warning: {what} (compared anyway, as asked)."]
    table = (tmp_path / "cmp" / "comparison.md").read_text().splitlines()
    assert table[2] == f"Warning: {what} (compared anyway, as asked)." and table[4].startswith("| group | runs |")


def test_the_smallest_p_the_group_sizes_allow_in_the_table_and_json(small, tmp_path, capsys):
    a, b = [small[f"s{i}"] for i in (1, 2, 3)], [small[f"s{i}"] for i in (4, 5)]
    code, err = _compare(capsys, "A=" + ",".join(map(str, a)), "B=" + ",".join(map(str, b)), "--out", tmp_path / "cmp")
    assert code == 0, err
    test = json.loads((tmp_path / "cmp" / "comparison.json").read_text())["tests"][0]
    separated = mannwhitneyu([10.0, 11.0, 12.0], [1.0, 2.0], alternative="two-sided", method="exact").pvalue
    assert test["p_floor"] == pytest.approx(2 / math.comb(5, 3), rel=1e-12) == pytest.approx(separated, rel=1e-12)
    table = (tmp_path / "cmp" / "comparison.md").read_text()
    header = next(l for l in table.splitlines() if l.startswith("| groups |"))
    assert header.endswith(" | smallest p possible |")
    assert next(l for l in table.splitlines() if l.startswith("| A vs B |")).endswith(" | 0.2 (3 against 2 runs) |")
    assert "p cannot go below 0.2 with 3 against 2 runs: no difference between such groups can reach p < 0.05" in table


def _shared(folders) -> int:
    """The cells every run fills, from the container files (numpy)."""
    return int(np.logical_and.reduce([np.load(f / "container.npz")["container/occupied"].astype(bool)
                                      for f in folders]).sum())


@pytest.mark.parametrize("sets, few", [(["container.shape=[5, 5]"], True),
                                       (["container.shape=[7, 7]", "container.bounds=[[-7, 7], [-7, 7]]",
                                         "init_size=100", "batch_size=50"], False),
                                       (["init_size=1", "batch_size=1", "budget.generations=1"], False)])
def test_few_shared_cells_are_a_warning(tmp_path, capsys, sets, few):
    """Fewer than 30 cells filled by every run (but some): a warning saying how many; 30 or more,
    or none (then the mean is n/a), no warning."""
    runs = [_start(tmp_path / f"r{i}", f"seed={i}", *sets) for i in range(4)]
    n = _shared(runs)
    assert (0 < n < 30) if few else (n >= 30 or n == 0)
    code, err = _compare(capsys, f"A={runs[0]},{runs[1]}", f"B={runs[2]},{runs[3]}", "--out", tmp_path / "cmp")
    assert code == 0, err
    summary = json.loads((tmp_path / "cmp" / "comparison.json").read_text())
    assert summary["shared_cells"] == n
    warning = f"Warning: only {n:,} cells are filled by every run; a mean over so few cells is noisy."
    assert summary["warnings"] == ([warning] if few else [])
    assert (warning in (tmp_path / "cmp" / "comparison.md").read_text()) == few
