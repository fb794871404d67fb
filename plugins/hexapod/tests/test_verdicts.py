"""The DLLM report's verdicts on the thesis's claims (qdframe_hexapod/study/verdicts.py), against the
rules they state, computed by hand here: the direction of the medians, Welch's interval of the
gap written out, the budget under which a count is compared, every goal reached."""

import math

import numpy as np
from scipy import stats

from qdframe_hexapod.study.thesis import CLAIMS, THESIS_NUMBERS
from qdframe_hexapod.study.verdicts import arm_verdicts, layer1_verdicts, planning_verdicts, versatility_verdict


def by_key(verdicts):
    return {v.key: v for v in verdicts}


def welch(a, b):
    """Welch's 95 % interval of mean(a) - mean(b), written out."""
    va, vb = np.var(a, ddof=1) / len(a), np.var(b, ddof=1) / len(b)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    half = stats.t.ppf(0.975, df) * math.sqrt(va + vb)
    d = np.mean(a) - np.mean(b)
    return d - half, d + half


def test_the_layer2_claims_follow_the_medians_and_the_gap_interval():
    h = {"size": np.array([2500.0, 2600, 2700]), "mean_fitness": np.array([-0.10, -0.12, -0.11])}
    s = {"size": np.array([4500.0, 4600, 4700]), "mean_fitness": np.array([-0.18, -0.20, -0.19])}
    v = by_key(arm_verdicts(h, s, {2000}))
    assert v["layer2_count"].verdict == "agrees in direction" and v["layer2_quality"].verdict == "agrees in direction"
    low, high = welch(h["mean_fitness"], s["mean_fitness"])  # gap 0.08, interval about 0.05 to 0.11
    assert not low <= 0.13 <= high
    assert v["layer2_gap"].verdict == "differs (the thesis's value outside our interval)"
    assert v["layer2_gap"].ours == f"0.080 rad (95 % interval {low:.3f} to {high:.3f})"
    # 3 against 3, completely separated: p at its floor 2 / C(6, 3) = 0.1, said beside it
    assert "p 0.1 (no p below 0.1 with 3 against 3 seeds)" in v["layer2_count"].ours
    wide = {"size": h["size"], "mean_fitness": np.array([-0.02, -0.12, -0.22])}
    assert by_key(arm_verdicts(wide, s, {2000}))["layer2_gap"].verdict.startswith("agrees")
    reversed_ = by_key(arm_verdicts(s, h, {100}))
    assert reversed_["layer2_count"].verdict == reversed_["layer2_quality"].verdict == "differs"
    assert reversed_["layer2_count"].ours.endswith(", at 100 of 2,000 generations")
    # a gap at another budget is shown, not judged: the repertoires' quality moves as they fill
    assert reversed_["layer2_gap"].verdict == "not comparable: a gap at another budget (differs as it stands)"
    one = by_key(arm_verdicts({k: x[:1] for k, x in h.items()}, {k: x[:1] for k, x in s.items()}, {2000}))
    assert one["layer2_gap"].verdict.startswith("not comparable") and "no test" in one["layer2_count"].ours


def test_layer1_is_compared_at_the_thesis_budget_and_by_its_ordering():
    leg = {"archive": {"size": 66_000, "coverage_10": 0.99}, "population": {"coverage_10": 0.60},
           "random": {"coverage_10": 0.55}}
    v = by_key(layer1_verdicts([leg] * 6, 2000))
    assert v["layer1_size"].verdict == "agrees (rule: mean within 10 %)"  # 66,000 is 5.7 % from 70,000
    assert by_key(layer1_verdicts([{**leg, "archive": {"size": 60_000, "coverage_10": 0.99}}] * 6, 2000))[
        "layer1_size"].verdict.startswith("differs")
    assert by_key(layer1_verdicts([leg] * 6, 100))["layer1_size"].verdict == \
        "not comparable: 100 of the thesis's 2,000 generations"
    assert v["layer1_order"].verdict == "agrees (on every leg)" and v["layer1_order"].ours == "99%, 60%, 55% (median over the legs, 10^3 grid)"
    assert by_key(layer1_verdicts([leg] * 6, 100))["layer1_order"].ours.endswith(", at 100 of 2,000 generations")
    bad = {**leg, "random": {"coverage_10": 0.65}}
    assert by_key(layer1_verdicts([leg] * 5 + [bad], 2000))["layer1_order"].verdict == "differs (not on every leg)"


def test_versatility_and_planning():
    assert versatility_verdict([0.30, 0.36]).verdict == "agrees (rule: within 5 points)"
    assert versatility_verdict([0.40, 0.41]).verdict == "differs (rule: within 5 points)"
    assert versatility_verdict([0.33], at_thesis_budget=False).verdict.startswith("not comparable")
    goals = {"rows": [{"status": "reached"}] * 7 + [{"status": "step_cap"}]}
    wall = {"rows": [{"status": "reached", "expansion": "astar"}, {"status": "step_cap", "expansion": "uniform"}]}
    v = by_key(planning_verdicts({"goals": goals, "wall": wall}))
    assert (v["goals"].ours, v["goals"].verdict) == ("7 of 8 goals reached", "differs")
    assert (v["wall"].ours, v["wall"].verdict) == ("1 of 1 runs of MCTS + A* reached", "agrees")  # MCTS alone aside


def test_every_verdict_names_a_claim_of_the_thesis():
    assert {"layer1_size", "layer1_order", "versatility", "layer2_count", "layer2_quality", "layer2_gap", "goals",
            "wall"} <= set(CLAIMS)
    assert THESIS_NUMBERS["layer2_gap"] == round(THESIS_NUMBERS["layer2_fitness"] - THESIS_NUMBERS["single_fitness"], 2)
