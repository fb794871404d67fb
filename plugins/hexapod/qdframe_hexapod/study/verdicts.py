"""The DLLM report's first screen: what was run (engine, timestep, budget, seeds per arm) and a
verdict on each of the thesis's claims (``thesis.CLAIMS``) that the report's inputs cover.

A verdict is ``agrees``, ``differs`` or ``not comparable`` (with why: a budget other than the
thesis's, a single seed where an interval is needed). The rules, each stated in the row:

- a direction (the hierarchy has fewer controllers, better ones; the archive covers more than the
  population, which covers more than random genotypes): agrees when the medians over the seeds
  (over the legs) are ordered as the thesis says; the rank test's p and the smallest p the seed
  counts allow are given beside it, since 3 seeds against 3 cannot reach p < 0.1;
- a size of effect (the gap in mean fitness): agrees when the thesis's value lies in our 95 %
  interval (Welch's t, over the seeds);
- a count that grows with the budget (layer 1's archive): compared only at the thesis's budget;
- the planning scenarios: every goal reached.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import stats

from qdframe.analysis.groups import finals, p_floor, rank_test
from qdframe.storage.results import RunDir, read_metrics

from qdframe_hexapod.study.thesis import CLAIMS, LAYER1_GENERATIONS, LAYER2_GENERATIONS, LAYER2_WALKS, THESIS_NUMBERS

ANCHORS = {"layer1_size": "layer1", "layer1_order": "layer1", "versatility": "layer2",
           "layer2_count": "layer2", "layer2_quality": "layer2", "layer2_gap": "layer2",
           "goals": "planning", "wall": "planning"}


@dataclass
class Verdict:
    key: str
    ours: str
    verdict: str  # "agrees", "differs" or "not comparable: ..."

    @property
    def claim(self):
        return CLAIMS[self.key]


def budget(folder: Path) -> dict:
    """A run's engine, timestep (s), generations and walks (evaluations done)."""
    recipe = RunDir(folder).read_recipe()
    task = {**recipe["task"], **((recipe.get("recheck") or {}).get("task") or {})}
    rows = read_metrics(folder)
    return {"engine": task.get("engine", "pybullet"), "timestep": float(task["timestep"]),
            "generations": recipe["budget"]["generations"], "walks": int(rows[-1]["evaluations"])}


def what_was_run(arms: dict[str, list[Path]], layer1: list[Path]) -> list[list[str]]:
    """Rows: arm, seeds, physics, budget a run (and the thesis's)."""
    rows = []
    if layer1:
        g = RunDir(layer1[0]).read_recipe()["budget"]["generations"]
        rows.append(["layer 1 (Novelty Search)", f"{len(layer1)} legs", "kinematic",
                     f"{g:,} generations a leg", f"{LAYER1_GENERATIONS:,} generations"])
    for name, folders in arms.items():
        if not folders:
            continue
        b = [budget(f) for f in folders]
        physics = sorted({f"{x['engine']}, {1 / x['timestep']:.0f} Hz" for x in b})
        walks = sorted({x["walks"] for x in b})
        gens = sorted({x["generations"] for x in b if x["generations"] is not None})
        rows.append([name, str(len(folders)), "; ".join(physics),
                     f"{'/'.join(f'{w:,}' for w in walks)} walks ({'/'.join(f'{g:,}' for g in gens)} generations)",
                     f"{LAYER2_WALKS:,} walks ({LAYER2_GENERATIONS:,} generations)"])
    return rows


def _spread(values: np.ndarray, fmt: str) -> str:
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return format(v[0], fmt)
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return f"{format(med, fmt)} [{format(q1, fmt)}, {format(q3, fmt)}]"


def _test(a: np.ndarray, b: np.ndarray) -> str:
    if len(a) < 2 or len(b) < 2:
        return "one seed an arm: no test"
    t = rank_test(a, b)
    return f"p {t['p']:.2g} (no p below {p_floor(len(a), len(b)):.2g} with {len(a)} against {len(b)} seeds)"


def layer1_verdicts(studies: list[dict], generations: int) -> list[Verdict]:
    """From each leg's layer1_study.json 'final' entry."""
    size = np.array([s["archive"]["size"] for s in studies], dtype=float)
    cov = {k: np.array([s[k]["coverage_10"] for s in studies]) for k in ("archive", "population", "random")}
    same = generations == LAYER1_GENERATIONS
    ratio = size.mean() / THESIS_NUMBERS["layer1_size"]
    out = [Verdict("layer1_size", f"{_spread(size, ',.0f')} over {len(size)} legs, at {generations:,} generations",
                   ("agrees" if abs(ratio - 1) <= 0.1 else "differs") + " (rule: mean within 10 %)" if same else
                   f"not comparable: {generations:,} of the thesis's {LAYER1_GENERATIONS:,} generations")]
    med = {k: float(np.median(v)) for k, v in cov.items()}
    ordered = bool(np.all(cov["archive"] > cov["population"]) and np.all(cov["population"] > cov["random"]))
    at = "" if same else f", at {generations:,} of {LAYER1_GENERATIONS:,} generations"
    out.append(Verdict("layer1_order", f"{med['archive']:.0%}, {med['population']:.0%}, {med['random']:.0%} "
                       f"(median over the legs, 10^3 grid){at}",
                       "agrees (on every leg)" if ordered else "differs (not on every leg)"))
    return out


def layer2_verdicts(hierarchical: list[Path], single: list[Path]) -> list[Verdict]:
    """From the arms' run folders: their final figures and budgets."""
    return arm_verdicts(finals(hierarchical), finals(single),
                        {budget(f)["generations"] for f in hierarchical + single})


def arm_verdicts(h: dict[str, np.ndarray], s: dict[str, np.ndarray], gens: set) -> list[Verdict]:
    """The layer-2 claims from each arm's final size and mean fitness per seed (qdframe.analysis.groups.finals)
    and the generations the runs ran."""
    at = "" if gens == {LAYER2_GENERATIONS} else f", at {'/'.join(f'{g:,}' for g in sorted(gens))} of " \
                                                  f"{LAYER2_GENERATIONS:,} generations"
    out = [Verdict("layer2_count", f"{_spread(h['size'], ',.0f')} against {_spread(s['size'], ',.0f')}; "
                   f"{_test(h['size'], s['size'])}{at}",
                   "agrees in direction" if np.median(h["size"]) < np.median(s["size"]) else "differs"),
           Verdict("layer2_quality", f"{_spread(h['mean_fitness'], '.3f')} against {_spread(s['mean_fitness'], '.3f')}"
                   f" rad; {_test(h['mean_fitness'], s['mean_fitness'])}{at}",
                   "agrees in direction" if np.median(h["mean_fitness"]) > np.median(s["mean_fitness"]) else "differs")]
    gap = h["mean_fitness"].mean() - s["mean_fitness"].mean()
    if len(h["mean_fitness"]) < 2 or len(s["mean_fitness"]) < 2:
        out.append(Verdict("layer2_gap", f"{gap:.3f} rad{at}", "not comparable: one seed an arm gives no interval"))
        return out
    low, high = stats.ttest_ind(h["mean_fitness"], s["mean_fitness"], equal_var=False).confidence_interval()
    inside = low <= THESIS_NUMBERS["layer2_gap"] <= high
    verdict = ("agrees (the thesis's value in our interval)" if inside else
               "differs (the thesis's value outside our interval)")
    if gens != {LAYER2_GENERATIONS}:  # the gap moves as the repertoires fill: the thesis's is at 2,000
        verdict = f"not comparable: a gap at another budget ({verdict.split(' (')[0]} as it stands)"
    out.append(Verdict("layer2_gap", f"{gap:.3f} rad (95 % interval {low:.3f} to {high:.3f}){at}", verdict))
    return out


def versatility_verdict(means: list[float], at_thesis_budget: bool = True) -> Verdict:
    """means: each seed's mean versatility over its legs; at_thesis_budget: layer 1 and layer 2 both
    ran the thesis's generations (the share falls as layer 1's archive grows, and rises as layer 2 fills)."""
    v = np.array(means)
    close = abs(np.median(v) - THESIS_NUMBERS["versatility"]) <= 0.05
    verdict = ("agrees" if close else "differs") + " (rule: within 5 points)"
    return Verdict("versatility", f"{_spread(v, '.0%')} over {len(v)} seed(s)",
                   verdict if at_thesis_budget else "not comparable: layer 1 or layer 2 at another budget")


def planning_verdicts(summaries: dict[str, dict | None]) -> list[Verdict]:
    """From the goals and wall plan stages' summary.json (their MCTS + A* rows)."""
    out = []
    for key in ("goals", "wall"):
        summary = summaries.get(key)
        if summary is None:
            continue
        rows = [r for r in summary["rows"] if key == "goals" or r.get("expansion", "astar") == "astar"]
        if not rows:
            continue
        reached = sum(r["status"] == "reached" for r in rows)
        what = "goals" if key == "goals" else "runs of MCTS + A*"
        out.append(Verdict(key, f"{reached} of {len(rows)} {what} reached",
                           "agrees" if reached == len(rows) else "differs"))
    return out


def read_studies(out: Path, legs: int) -> list[dict]:
    """The layer-1 studies the report wrote (out/layer1/legN/layer1_study.json), 'final' entries."""
    paths = [out / "layer1" / f"leg{leg}" / "layer1_study.json" for leg in range(legs)]
    return [json.loads(p.read_text())["final"] for p in paths if p.exists()]
