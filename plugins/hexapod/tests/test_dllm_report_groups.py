"""The study pipeline's appended stages (compare, dllm_report) at a tiny budget: two seeds per
arm on MuJoCo. The report's group rows and rank test against oracles written here: the final
archives and metric files, numpy percentiles, scipy's Mann-Whitney U and a reach fill from
scipy's ConvexHull facets."""

import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.spatial import ConvexHull
from scipy.stats import mannwhitneyu

from qdframe.runs.pipeline import run_pipeline
from qdframe.storage.results import load_archive

RECIPES = Path(__file__).resolve().parents[3] / "recipes"
TINY = {"layer1": ["population.size=100", "batch_size=100", "budget.generations=5"],
        "layer2": ["init_size=16", "batch_size=8", "budget.generations=2", "executor={type: serial}"],
        "single_layer": ["init_size=16", "batch_size=8", "budget.generations=2", "executor={type: serial}"]}


def hull_fill(slots: np.ndarray, shape: tuple) -> float:
    filled = np.column_stack(np.unravel_index(slots, shape)).astype(float)
    hull = ConvexHull(filled)
    i, j = np.meshgrid(np.arange(shape[0]), np.arange(shape[1]), indexing="ij")
    lattice = np.column_stack([i.ravel(), j.ravel()]).astype(float)
    inside = np.all(lattice @ hull.equations[:, :-1].T + hull.equations[:, -1] <= 1e-9, axis=1)
    return len(filled) / inside.sum()


def spread(values, fmt: str, scale: float = 1.0) -> str:
    """The cell's leading part, median [q1, q3], from numpy."""
    q1, med, q3 = (format(v * scale, fmt) for v in np.percentile(values, [25, 50, 75]))
    return f"{med} [{q1}, {q3}]; "


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """recipes/dllm-study-mujoco.yaml's main comparison, at tiny budgets and two seeds per arm."""
    root = tmp_path_factory.mktemp("study")
    raw = yaml.safe_load((RECIPES / "dllm-study-mujoco.yaml").read_text())
    main = ["layer1", "layer2", "single_layer", "compare", "report"]
    # the main comparison; test_ablations.py runs the planning scenarios and the ablations with it
    raw["stages"] = [s for s in raw["stages"] if s["name"] in main]
    assert [s["name"] for s in raw["stages"]] == main
    raw["stages"][-1]["inputs"] = {k: raw["stages"][-1]["inputs"][k] for k in ("layer1", "layer2", "single_layer")}
    for stage in raw["stages"]:
        if "recipe" in stage:
            stage["recipe"] = str(RECIPES / stage["recipe"])
            stage["set"] = stage.get("set", []) + TINY[stage["name"]]
            if stage["name"] != "layer1":
                stage["foreach"] = {"seed": [0, 1]}
    (root / "study.yaml").write_text(yaml.safe_dump(raw))
    return run_pipeline(root / "study.yaml", root / "out", progress=False, log=lambda s: None)


def test_the_report_shows_the_arms_as_groups_beside_the_thesis(study):
    md = (study / "report" / "report.md").read_text()
    values = {}
    for arm, name in (("layer2", "hierarchical"), ("single_layer", "single layer")):
        archives = [load_archive(study / arm / f"seed{s}") for s in (0, 1)]
        sizes = np.array([len(a["fitness"]) for a in archives])
        fill = np.array([hull_fill(a["slot"], (100, 100)) for a in archives])
        fitness = np.array([a["fitness"].mean() for a in archives])
        qd = np.array([np.sum(a["fitness"] + np.pi) for a in archives])
        for s, size in zip((0, 1), sizes):  # the archives are the runs' last metric rows
            with open(study / arm / f"seed{s}" / "metrics.csv", newline="") as f:
                assert int(float(list(csv.DictReader(f))[-1]["size"])) == size
        row = (f"| {name} | mujoco, 300 Hz | 2 | {spread(sizes, ',.0f')}{sizes.mean():,.0f} (")
        assert row in md
        line = next(line for line in md.splitlines() if line.startswith(f"| {name} |"))
        assert spread(fill, ".1f", 100) in line and spread(fitness, ".3f") in line and spread(qd, ",.0f") in line
        values[arm] = {"size": sizes, "reach_fill": fill, "mean_fitness": fitness, "qd_score": qd, "archives": archives}
    # the cells every run fills: at these budgets none (tests/test_groups.py has the values)
    every = set.intersection(*(set(a["slot"].tolist()) for arm in values.values() for a in arm["archives"]))
    assert not every and "Mean fitness on shared cells: n/a, no cell is filled by every run." in md
    cells = []
    for key in ("size", "reach_fill", "mean_fitness", "qd_score"):
        u, p = mannwhitneyu(values["layer2"][key], values["single_layer"][key], alternative="two-sided")
        cells.append(f"U {u:.1f}, p {p:.3g}, A12 {u / 4:.2f}")
    cells.append("n/a")
    assert "| hierarchical vs single layer | " + " | ".join(cells) + " |" in md
    assert "| thesis, hierarchical |  | 1 | 5,347 |  | -0.13 |  |  |" in md
    assert "| thesis, single layer |  | 1 | 5,762 |  | -0.26 |  |  |" in md
    assert "median [inter-quartile range]; mean (95 % t-interval) over the seeds" in md
    images = re.findall(r"\]\((figures/[^)]+)\)", md)
    assert {"figures/groups-compare-size.png", "figures/groups-compare-mean-fitness.png"} <= set(images)
    for image in images:
        assert (study / "report" / image).exists()
    assert "Versatility" in md and "per seed: " in md


def test_the_compare_stage_of_the_study_holds_the_same_groups(study):
    table = (study / "compare" / "comparison.md").read_text()
    assert "| hierarchical | 2 | " in table and "| single_layer | 2 | " in table
    assert "| hierarchical vs single_layer | U " in table


def test_single_runs_keep_the_per_run_report(study, tmp_path):
    """One seed per arm: the layer-2 section lists each run, as before groups."""
    from qdframe_hexapod.study.report import DllmReport

    DllmReport().run({"layer2": [str(study / "layer2" / "seed0")], "single_layer": str(study / "single_layer" / "seed1")},
                     tmp_path, False)
    md = (tmp_path / "report.md").read_text()
    a = load_archive(study / "layer2" / "seed0")
    assert f"| hierarchical | mujoco, 300 Hz | {len(a['fitness']):,} | " in md
    assert "Mann-Whitney" not in md and "| seeds |" not in md


def test_the_report_opens_with_what_was_run_and_its_verdicts(study):
    """The first screen: what was run (arms, seeds, engine and rate, walks and generations beside the
    thesis's) and one verdict row per claim covered, linked to its section; the details after."""
    from qdframe_hexapod.study.thesis import CLAIMS, LAYER2_WALKS

    md = (study / "report" / "report.md").read_text()
    html = (study / "report" / "report.html").read_text()
    headings = re.findall(r"^## (.+)$", md, re.M)
    assert headings[0] == "What was run, and what it found" and headings[1].startswith("Layer 1")
    first = md[:md.index("## Layer 1")]
    sizes = {arm: json.loads((study / arm / "seed0" / "run.json").read_text())["evaluations"]
             for arm in ("layer2", "single_layer")}
    assert f"| layer 2 (hierarchical) | 2 | mujoco, 300 Hz | {sizes['layer2']:,} walks (" in first
    assert f"| {LAYER2_WALKS:,} walks (2,000 generations) |" in first
    for key in ("layer2_count", "layer2_quality", "layer2_gap"):
        claim = CLAIMS[key]
        row = next(line for line in first.splitlines() if line.startswith(f"| {claim.section} | {claim.claim} |"))
        assert f"| {claim.thesis} |" in row and row.endswith("| [section](#layer2) |"), row
    assert "no p below 0.33 with 2 against 2 seeds" in first  # 2 / C(4, 2)
    assert "<h2 id='layer2'>" in html and "<a href='#layer2'>section</a>" in html


def test_a_misspelt_report_input_is_refused_before_any_stage_runs(tmp_path):
    from qdframe.errors import RecipeError
    from qdframe.runs.pipeline import load_pipeline, validate_pipeline

    (tmp_path / "r.yaml").write_text("seed: 0\n")
    (tmp_path / "p.yaml").write_text("stages:\n  - {name: l2, recipe: r.yaml}\n"
                                     "  - {name: report, stage: dllm_report, inputs: {layer_2: l2}}\n")
    with pytest.raises(RecipeError) as err:
        validate_pipeline(tmp_path / "p.yaml")
    assert str(err.value) == (f"{tmp_path / 'p.yaml'}: report.inputs: 'layer_2' is not an input of "
                              "dllm_report (it reads layer1, layer2, single_layer, refined, goals, wall, uneven, "
                              "changing, damage_goal, damage_goals); did you mean 'layer2'?")
    assert not (tmp_path / "out").exists()
    load_pipeline(tmp_path / "p.yaml")  # the file itself is well formed: the stage's check refuses it
