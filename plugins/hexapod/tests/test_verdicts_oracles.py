"""The DLLM report's verdicts (study/verdicts.py) on small cases computed here by hand: the
medians and quartiles, the rank test (scipy's Mann-Whitney U) and its floor 2 / C(n1 + n2, n1),
Welch's interval written out, and each rule's threshold on both sides."""

from math import comb

import numpy as np
import pytest
from scipy import stats

from qdframe_hexapod.study import verdicts as V
from qdframe_hexapod.study.thesis import LAYER1_GENERATIONS, LAYER2_GENERATIONS, THESIS_NUMBERS


def welch(a, b):
    """95 % interval of mean(a) - mean(b), Welch-Satterthwaite, by its formula."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    df = (va + vb) ** 2 / (va ** 2 / (a.size - 1) + vb ** 2 / (b.size - 1))
    half = stats.t.ppf(0.975, df) * np.sqrt(va + vb)
    gap = a.mean() - b.mean()
    return gap - half, gap + half


def test_the_layer2_claims_of_three_seeds_an_arm_against_hand_computed_figures():
    h = {"size": np.array([100.0, 120.0, 140.0]), "mean_fitness": np.array([-0.10, -0.12, -0.14])}
    s = {"size": np.array([300.0, 320.0, 340.0]), "mean_fitness": np.array([-0.30, -0.25, -0.20])}
    count, quality, gap = V.arm_verdicts(h, s, {LAYER2_GENERATIONS})
    p_size = stats.mannwhitneyu(h["size"], s["size"], alternative="two-sided").pvalue
    assert p_size == pytest.approx(2 / comb(6, 3)) == pytest.approx(0.1)  # every seed below: the floor
    floor = "(no p below 0.1 with 3 against 3 seeds)"
    assert count.key == "layer2_count" and count.verdict == "agrees in direction"
    assert count.ours == f"120 [110, 130] against 320 [310, 330]; p 0.1 {floor}"
    assert quality.verdict == "agrees in direction"
    assert quality.ours == f"-0.120 [-0.130, -0.110] against -0.250 [-0.275, -0.225] rad; p 0.1 {floor}"
    low, high = welch(h["mean_fitness"], s["mean_fitness"])
    assert gap.ours == f"0.130 rad (95 % interval {low:.3f} to {high:.3f})"
    assert low <= THESIS_NUMBERS["layer2_gap"] <= high
    assert gap.verdict == "agrees (the thesis's value in our interval)"


def test_the_other_direction_another_budget_and_one_seed():
    h = {"size": np.array([300.0, 320.0, 340.0]), "mean_fitness": np.array([-0.50, -0.52, -0.54])}
    s = {"size": np.array([100.0, 120.0, 140.0]), "mean_fitness": np.array([-0.10, -0.11, -0.12])}
    count, quality, gap = V.arm_verdicts(h, s, {1_000})
    assert count.verdict == quality.verdict == "differs"
    assert count.ours.endswith(f", at 1,000 of {LAYER2_GENERATIONS:,} generations")
    low, high = welch(h["mean_fitness"], s["mean_fitness"])
    assert not low <= THESIS_NUMBERS["layer2_gap"] <= high
    assert gap.verdict == "not comparable: a gap at another budget (differs as it stands)"
    one = {"size": np.array([50.0]), "mean_fitness": np.array([-0.2])}
    count, quality, gap = V.arm_verdicts(one, one, {LAYER2_GENERATIONS})
    assert count.ours == "50 against 50; one seed an arm: no test"
    assert count.verdict == "differs"  # equal medians are not "fewer"
    assert gap.ours == "0.000 rad" and gap.verdict == "not comparable: one seed an arm gives no interval"


def study(size, archive, population, random_):
    return {"archive": {"size": size, "coverage_10": archive}, "population": {"coverage_10": population},
            "random": {"coverage_10": random_}}


def test_layer1_size_is_within_ten_percent_at_the_thesis_budget_and_the_order_holds_on_every_leg():
    thesis = THESIS_NUMBERS["layer1_size"]
    legs = [study(thesis * 1.08, 0.9, 0.6, 0.5), study(thesis * 1.10, 0.8, 0.55, 0.45)]  # mean 1.09
    size, order = V.layer1_verdicts(legs, LAYER1_GENERATIONS)
    assert size.verdict == "agrees (rule: mean within 10 %)"
    q1, med, q3 = np.percentile([thesis * 1.08, thesis * 1.10], [25, 50, 75])
    assert size.ours == f"{med:,.0f} [{q1:,.0f}, {q3:,.0f}] over 2 legs, at {LAYER1_GENERATIONS:,} generations"
    assert order.verdict == "agrees (on every leg)"
    assert order.ours == "85%, 57%, 48% (median over the legs, 10^3 grid)"
    far = [study(thesis * 1.2, 0.9, 0.6, 0.5), study(thesis * 1.2, 0.5, 0.6, 0.4)]  # 20 % more; one leg out of order
    size, order = V.layer1_verdicts(far, LAYER1_GENERATIONS)
    assert size.verdict == "differs (rule: mean within 10 %)"
    assert order.verdict == "differs (not on every leg)"
    size, order = V.layer1_verdicts(legs, 500)
    assert size.verdict == f"not comparable: 500 of the thesis's {LAYER1_GENERATIONS:,} generations"
    assert order.ours.endswith(f", at 500 of {LAYER1_GENERATIONS:,} generations")


def test_versatility_is_within_five_points_of_the_thesis():
    thesis = THESIS_NUMBERS["versatility"]
    v = V.versatility_verdict([thesis + 0.04, thesis + 0.045, thesis + 0.2])  # median 4.5 points above
    assert v.verdict == "agrees (rule: within 5 points)"
    q1, med, q3 = np.percentile([thesis + 0.04, thesis + 0.045, thesis + 0.2], [25, 50, 75])
    assert v.ours == f"{med:.0%} [{q1:.0%}, {q3:.0%}] over 3 seed(s)"
    assert V.versatility_verdict([thesis - 0.06]).verdict == "differs (rule: within 5 points)"
    assert V.versatility_verdict([thesis], at_thesis_budget=False).verdict == \
        "not comparable: layer 1 or layer 2 at another budget"


def test_planning_counts_only_mcts_with_astar_on_the_wall_and_skips_what_is_missing():
    summaries = {"goals": {"rows": [{"status": "reached"}, {"status": "timeout"}]},
                 "wall": {"rows": [{"status": "reached", "expansion": "astar"}, {"status": "stuck", "expansion": "uniform"},
                                   {"status": "reached"}]}}
    goals, wall = V.planning_verdicts(summaries)
    assert (goals.key, goals.ours, goals.verdict) == ("goals", "1 of 2 goals reached", "differs")
    assert (wall.key, wall.ours, wall.verdict) == ("wall", "2 of 2 runs of MCTS + A* reached", "agrees")
    assert V.planning_verdicts({"goals": None, "wall": {"rows": [{"status": "x", "expansion": "uniform"}]}}) == []


def fake_run(folder, *, generations, walks, task, recheck=None):
    """A run folder as far as the verdicts read it: recipe.yaml and metrics.csv, written here."""
    import yaml

    folder.mkdir(parents=True)
    recipe = {"task": task, "budget": {"generations": generations}}
    if recheck is not None:
        recipe["recheck"] = {"task": recheck}
    (folder / "recipe.yaml").write_text(yaml.safe_dump(recipe))
    (folder / "metrics.csv").write_text(f"generation,evaluations\n0,100\n{generations},{walks}\n")
    return folder


def test_what_was_run_reads_each_arms_engine_rate_walks_and_generations(tmp_path):
    h = [fake_run(tmp_path / f"h{i}", generations=1_000, walks=90_100 + i, task={"type": "hexapod_walk", "engine": "mujoco",
                                                                                 "timestep": 1 / 80}) for i in (0, 1)]
    s = [fake_run(tmp_path / "s0", generations=1_000, walks=90_100, task={"type": "hexapod_single_layer", "timestep": 1 / 40},
                  recheck={"timestep": 1 / 240})]
    legs = [fake_run(tmp_path / f"leg{i}", generations=500, walks=50_000, task={"type": "hexapod_primitive", "timestep": 0.01})
            for i in range(2)]
    assert V.budget(s[0]) == {"engine": "pybullet", "timestep": 1 / 240, "generations": 1_000, "walks": 90_100}
    rows = V.what_was_run({"hierarchical": h, "single layer": s, "empty": []}, legs)
    assert rows == [
        ["layer 1 (Novelty Search)", "2 legs", "kinematic", "500 generations a leg", f"{LAYER1_GENERATIONS:,} generations"],
        ["hierarchical", "2", "mujoco, 80 Hz", "90,100/90,101 walks (1,000 generations)", "180,100 walks (2,000 generations)"],
        ["single layer", "1", "pybullet, 240 Hz", "90,100 walks (1,000 generations)", "180,100 walks (2,000 generations)"]]
    assert V.what_was_run({}, []) == []


def test_the_layer1_studies_are_read_for_each_leg_that_has_one(tmp_path):
    import json

    for leg in (0, 2):
        (tmp_path / "layer1" / f"leg{leg}").mkdir(parents=True)
        (tmp_path / "layer1" / f"leg{leg}" / "layer1_study.json").write_text(json.dumps({"final": {"leg": leg}, "curve": []}))
    assert V.read_studies(tmp_path, 3) == [{"leg": 0}, {"leg": 2}]
    assert V.read_studies(tmp_path, 1) == [{"leg": 0}]


@pytest.mark.filterwarnings("ignore:Precision loss:RuntimeWarning")  # Welch on two equal arms
def test_ties_are_not_a_direction_and_the_interval_bounds_count_as_inside():
    h = {"size": np.array([5.0, 6.0]), "mean_fitness": np.array([-0.2, -0.2])}
    count, quality, _ = V.arm_verdicts(h, dict(h), {LAYER2_GENERATIONS})
    assert count.verdict == quality.verdict == "differs"  # equal medians: neither fewer nor better
    # a gap whose interval ends exactly at the thesis's value: inside (low <= value <= high)
    thesis = THESIS_NUMBERS["layer2_gap"]
    a = np.array([thesis + 0.1, thesis - 0.1, thesis + 0.3, thesis - 0.3])
    b = np.zeros(4)
    low, high = welch(a, b)
    shift = thesis - high  # move a so that the interval's top is the thesis's value
    *_, gap = V.arm_verdicts({"size": a, "mean_fitness": a + shift}, {"size": b, "mean_fitness": b}, {LAYER2_GENERATIONS})
    low2, high2 = welch(a + shift, b)
    assert high2 == pytest.approx(thesis)
    assert gap.verdict.startswith("agrees") == (low2 <= thesis <= high2)


def test_layer1_order_needs_strictly_more_on_every_leg():
    thesis = THESIS_NUMBERS["layer1_size"]
    tied = [study(thesis, 0.6, 0.6, 0.5), study(thesis, 0.9, 0.7, 0.7)]
    assert V.layer1_verdicts(tied, LAYER1_GENERATIONS)[1].verdict == "differs (not on every leg)"


def test_layer2_verdicts_read_the_arms_final_figures_and_their_generations(tmp_path, monkeypatch):
    finals = {"h": {"size": np.array([100.0, 120.0]), "mean_fitness": np.array([-0.1, -0.12])},
              "s": {"size": np.array([300.0, 320.0]), "mean_fitness": np.array([-0.3, -0.25])}}
    h = [fake_run(tmp_path / f"h{i}", generations=2_000, walks=180_100, task={"timestep": 1 / 80}) for i in (0, 1)]
    s = [fake_run(tmp_path / f"s{i}", generations=1_500, walks=135_100, task={"timestep": 1 / 80}) for i in (0, 1)]
    monkeypatch.setattr(V, "finals", lambda folders: finals["h" if folders == h else "s"])
    count, quality, gap = V.layer2_verdicts(h, s)
    assert count.ours.endswith(f", at 1,500/2,000 of {LAYER2_GENERATIONS:,} generations")
    assert count.verdict == "agrees in direction" and gap.verdict.startswith("not comparable")
