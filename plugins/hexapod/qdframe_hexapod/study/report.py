"""The DLLM reproduction report: a pipeline stage (``dllm_report``) that gathers every stage's
figures and puts our numbers beside the thesis's, as report.md and report.html.

Inputs (earlier stages' folders): ``layer1`` (the 6 leg runs), ``layer2``, ``single_layer``,
``refined`` (layer 2 evolved on at 240 Hz), and
the planning plan-stage folders ``goals``, ``wall``, ``uneven``, ``changing`` and the damage
recovery ones ``damage_goal``, ``damage_goals`` (their summary.json and figures, read as files).
Any input may be missing; its rows then say so.

``layer2``, ``single_layer`` and ``refined`` may each be a foreach stage's runs (seeds). When
one of them has several, the layer-2 section compares them as groups (``qdframe.analysis.groups``):
controllers, reach fill, mean fitness and QD score as median [inter-quartile range] and mean
(95 % t-interval) over the seeds, the Mann-Whitney U test between the arms beside the thesis's
numbers, and the group curves against evaluations; with single runs it lists each run.

Length: one section per thesis chapter-4 result, each reading its own stage folders; the verdicts and the thesis's figures are in verdicts.py and thesis.py.
"""

from __future__ import annotations

import difflib
import html
import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from qdframe.errors import RecipeError
from qdframe.analysis.groups import cell, compare_groups, rank_cell
from qdframe.analysis.report import compare, report
from qdframe.runs.metrics import reach_fill
from qdframe.storage.results import RunDir, load_archive

from qdframe_hexapod.study.layer1 import write_study
from qdframe_hexapod.study.thesis import CLAIMS, LAYER2_GENERATIONS, THESIS
from qdframe_hexapod.study.verdicts import (ANCHORS, budget, layer1_verdicts, layer2_verdicts, planning_verdicts, read_studies,
                       versatility_verdict, what_was_run)
from qdframe_hexapod.study.versatility import versatility

PLAN_SCENARIOS = (("goals", "eight goals"), ("wall", "wall"), ("uneven", "uneven terrain"),
                  ("changing", "changing terrain"))
DAMAGE_SCENARIOS = (("damage_goal", "one goal"), ("damage_goals", "eight goals"))


@dataclass(frozen=True)
class Link:
    """A table cell that links to a heading of the page (its anchor)."""

    text: str
    anchor: str


class Page:
    """Blocks written both as Markdown and as HTML; a heading may carry an anchor, and a table
    cell may be a Link to one."""

    def __init__(self, title: str):
        self.title, self.blocks = title, []

    def heading(self, text: str, anchor: str | None = None):
        self.blocks.append(("h2", text, anchor))

    def text(self, text: str):
        self.blocks.append(("p", text))

    def table(self, header: list[str], rows: list[list[str]]):
        self.blocks.append(("table", header, rows))

    def image(self, path: str, caption: str):
        self.blocks.append(("img", path, caption))

    def markdown(self) -> str:
        def md(c):
            return f"[{c.text}](#{c.anchor})" if isinstance(c, Link) else c

        out = [f"# {self.title}", ""]
        for b in self.blocks:
            if b[0] == "h2":
                out += ([f'<a id="{b[2]}"></a>', ""] if b[2] else []) + [f"## {b[1]}", ""]
            elif b[0] == "p":
                out += [b[1], ""]
            elif b[0] == "table":
                out += ["| " + " | ".join(b[1]) + " |", "|" + "---|" * len(b[1])]
                out += ["| " + " | ".join(md(c) for c in r) + " |" for r in b[2]] + [""]
            else:
                out += [f"![{b[2]}]({b[1]})", f"*{b[2]}*", ""]
        return "\n".join(out)

    def html(self) -> str:
        e = html.escape
        out = [f"<!doctype html><html><head><meta charset='utf-8'><title>{e(self.title)}</title>",
               "<style>body{font-family:sans-serif;max-width:70em;margin:auto}table{margin:1em 0;border-collapse:"
               "collapse}td,th{border:1px solid #ccc;padding:2px 8px}img{max-width:100%}</style>"
               "</head><body>", f"<h1>{e(self.title)}</h1>"]
        def td(c):
            return f"<a href='#{e(c.anchor)}'>{e(c.text)}</a>" if isinstance(c, Link) else e(c)

        for b in self.blocks:
            if b[0] == "h2":
                out.append(f"<h2 id='{e(b[2])}'>{e(b[1])}</h2>" if b[2] else f"<h2>{e(b[1])}</h2>")
            elif b[0] == "p":
                out.append(f"<p>{e(b[1])}</p>")
            elif b[0] == "table":
                out.append("<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in b[1]) + "</tr>")
                out += ["<tr>" + "".join(f"<td>{td(c)}</td>" for c in r) + "</tr>" for r in b[2]]
                out.append("</table>")
            else:
                out.append(f"<figure><img src='{e(b[1])}'><figcaption>{e(b[2])}</figcaption></figure>")
        return "\n".join(out + ["</body></html>"])


def _copy(src: Path, out: Path, name: str) -> str | None:
    if not src.exists():
        return None
    (out / "figures").mkdir(exist_ok=True)
    shutil.copyfile(src, out / "figures" / name)
    return f"figures/{name}"


def _runs(value) -> list[Path]:
    """An input's run folders: none, one, or a foreach stage's."""
    if value is None:
        return []
    return [Path(value)] if isinstance(value, (str, Path)) else [Path(v) for v in value]


def _members_task(recipe: dict) -> dict:
    """The task settings the final members were evaluated with (the re-check's, if any)."""
    return {**recipe["task"], **((recipe.get("recheck") or {}).get("task") or {})}


def _plan_summary(folder: Path | None) -> dict | None:
    """A plan stage's summary.json (None when it has none)."""
    if folder is None or not (Path(folder) / "summary.json").exists():
        return None
    return json.loads((Path(folder) / "summary.json").read_text())


def _thesis(scenario: str, variant: str) -> str:
    if scenario == "wall":
        return THESIS["wall_astar"] if "astar" in variant else THESIS["wall_mcts"]
    return {"goals": THESIS["goals"], "uneven": THESIS["swing"],
            "changing": "swing raised on the obstacles only"}[scenario]


def _row_cell(scenario: str, r: dict) -> str:
    """One run's goal row (a plan's summary.json row) in words (the wall, uneven or changing terrain)."""
    if scenario == "wall":
        return (f"{r['status']}, {r['steps']} controllers, path {r['path_length']:.1f} m vs A* "
                f"{r['astar_length']:.1f} m, {r['collisions']} collisions, {r['wall_contacts']} wall contacts")
    if scenario == "uneven":
        return (f"{r['status']}, {r['steps']} controllers, energy {r['energy']:.1f} "
                f"({r['energy'] / max(r['steps'], 1):.2f} per step), {r['collisions']} trips")
    return f"{r['status']}, {r['steps']} controllers, mean x {r['mean_x']:.2f}, {r['collisions']} trips"


def _search(r: dict) -> str:
    """' (A*-guided expansion, 1,000 iterations)': how an MCTS row searched ('' for other planners)."""
    if "iterations" not in r:
        return ""
    return f" ({'A*-guided' if r['expansion'] == 'astar' else 'uniform'} expansion, {r['iterations']:,} iterations)"


def _group_cell(g: dict, between: dict | None = None) -> str:
    """A variant group over runs (a plan's summary.json groups entry) in words, with its spread
    between the repertoires (its between_repertoires entry) when it ran on several."""
    text = (f"{g['reached']}/{g['goals']} goals reached over {g['runs']} runs; per run: "
            f"{cell_ci(g['controllers'], 1)} controllers, path / A* optimum {cell_ci(g['path_ratio'], 2)}, "
            f"energy {cell_ci(g['energy'], 1)} ({cell_ci(g['energy_per_step'], 2)} per controller)")
    if between:
        text += (f"; between the {between['repertoires']} repertoires (each by its runs' mean): "
                 f"{cell_ci(between['controllers'], 1)} controllers, energy {cell_ci(between['energy'], 1)}")
    return text


class DllmReport:
    """Pipeline stage: the reproduction report of the DLLM pipeline (report.md, report.html).

    Every input is optional (a section without its input says so); a name not listed here is
    refused before any stage runs (a misspelt input would drop its section without a word).

    Parameters:
        title: the report's title, its first heading and the HTML page's title

    Inputs:
        layer1: the layer-1 leg runs, a ``foreach`` stage's folders in leg order (the primitive
            repertoires' tables, thesis figure 4.2)
        layer2: the hierarchical layer-2 run, or a ``foreach`` stage's runs (seeds: compared as
            groups)
        single_layer: the single-layer baseline's run or runs, as layer2
        refined: layer 2 evolved on at 240 Hz (``init_from``), its run or runs, as layer2
        goals: the plan stage of the eight-goals scenario (thesis figure 4.6)
        wall: the plan stage of the wall scenario (thesis figure 4.7)
        uneven: the plan stage of the uneven-terrain scenario (thesis figure 4.8)
        changing: the plan stage of the changing-terrain scenario (thesis figure 4.9)
        damage_goal: the damage-recovery plan stage with one goal
        damage_goals: the damage-recovery plan stage with eight goals
    """

    INPUTS = ("layer1", "layer2", "single_layer", "refined", "goals", "wall", "uneven", "changing",
              "damage_goal", "damage_goals")

    def __init__(self, *, title: str = "DLLM reproduction report"):
        self.title = title

    @classmethod
    def check_inputs(cls, inputs: dict[str, str], where: str) -> None:
        """Before anything runs (inputs: name -> source stage): every name is one of INPUTS."""
        for name in inputs:
            if name not in cls.INPUTS:
                close = difflib.get_close_matches(name, cls.INPUTS, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise RecipeError(f"{where}: {name!r} is not an input of dllm_report (it reads "
                                  f"{', '.join(cls.INPUTS)}){hint}")

    def run(self, inputs: dict, out: Path, progress: bool) -> None:
        out = Path(out)
        page = Page(self.title)
        get = {k: (Path(v) if isinstance(v, str) else [Path(p) for p in v]) for k, v in inputs.items()}
        self._layer1(page, get.get("layer1"), out)
        self._layer2(page, get.get("layer2"), get.get("single_layer"), out, get.get("refined"))
        self._planning(page, get, out)
        self._damage(page, get, out)
        sections, page.blocks = page.blocks, []
        self._first_screen(page, get, out)  # what was run and the verdicts, read before the details
        page.blocks += sections
        (out / "report.md").write_text(page.markdown())
        (out / "report.html").write_text(page.html())

    def _first_screen(self, page: Page, get: dict, out: Path) -> None:
        """What was run (engine, timestep, budget, seeds per arm) and the verdict on each thesis
        claim the inputs cover, each linked to its section (verdicts.py)."""
        layer1 = _runs(get.get("layer1"))
        arms = {"layer 2 (hierarchical)": _runs(get.get("layer2")), "layer 2, refined": _runs(get.get("refined")),
                "single layer (the baseline)": _runs(get.get("single_layer"))}
        page.heading("What was run, and what it found", "summary")
        page.table(["arm", "runs (seeds)", "physics", "budget a run", "the thesis's"], what_was_run(arms, layer1))
        hierarchical, single = arms["layer 2 (hierarchical)"], arms["single layer (the baseline)"]
        found = []
        if layer1:
            studies = read_studies(out, len(layer1))
            if studies:
                found += layer1_verdicts(studies, RunDir(layer1[0]).read_recipe()["budget"]["generations"])
        if hierarchical:
            budgets = {budget(f)["generations"] for f in hierarchical} | \
                {RunDir(f).read_recipe()["budget"]["generations"] for f in layer1}
            found.append(versatility_verdict([versatility(f)["mean"] for f in hierarchical],
                                             budgets == {LAYER2_GENERATIONS}))
        if hierarchical and single:
            found += layer2_verdicts(hierarchical, single)
        found += planning_verdicts({k: _plan_summary(get.get(k)) for k in ("goals", "wall")})
        if not found:
            page.text("The inputs cover none of the thesis's claims.")
            return
        order = list(CLAIMS)
        page.table(["thesis", "claim", "the thesis", "ours", "verdict", "details"],
                   [[v.claim.section, v.claim.claim, v.claim.thesis, v.ours, v.verdict,
                     Link("section", ANCHORS[v.key])] for v in sorted(found, key=lambda v: order.index(v.key))])
        page.text("Verdicts: a direction agrees when the medians over the seeds are ordered as the thesis "
                  "says (the rank test's p beside it, with the smallest p the seed counts allow); a size of "
                  "effect agrees when the thesis's value lies in our 95 % interval; a count that grows with "
                  "the budget is compared only at the thesis's budget. Below: the sections, with the thesis's "
                  "headings.")

    def _layer1(self, page: Page, legs: list[Path] | None, out: Path) -> None:
        page.heading("Layer 1: primitive repertoires (Novelty Search, one per leg)", "layer1")
        if not legs:
            page.text("No layer-1 runs were given.")
            return
        rows = []
        for leg, folder in enumerate(legs):
            write_study(folder, out / "layer1" / f"leg{leg}")
            s = json.loads((out / "layer1" / f"leg{leg}" / "layer1_study.json").read_text())["final"]
            rows.append([f"leg {leg}", f"{s['archive']['size']:,}", f"{s['archive']['coverage_10']:.1%}",
                         f"{s['archive']['coverage_20']:.1%}", f"{s['population']['coverage_10']:.1%}",
                         f"{s['random']['coverage_10']:.1%}"])
        rows.append(["thesis", THESIS["layer1_size"], THESIS["layer1_coverage"], "",
                     THESIS["population_coverage"], THESIS["random_coverage"]])
        page.table(["repertoire", "primitives", "coverage 10^3", "coverage 20^3",
                    "final population, 10^3", "random (same size), 10^3"], rows)
        fig = _copy(out / "layer1" / "leg0" / "layer1_evolution.png", out, "layer1_evolution.png")
        if fig:
            page.image(fig, "Layer 1, leg 0: archive size and coverage over generations (thesis figure 4.2)")

    def _layer2(self, page: Page, layer2, single, out: Path, refined=None) -> None:
        page.heading("Layer 2: walking controllers, hierarchical and single-layer (MAP-Elites)", "layer2")
        arms = {name: _runs(p) for name, p in (("hierarchical", layer2), ("hierarchical, refined", refined),
                                               ("single layer", single))}
        if any(len(folders) > 1 for folders in arms.values()):
            self._layer2_groups(page, {k: v for k, v in arms.items() if v}, out)
            return
        layer2, refined, single = (f[0] if f else None for f in arms.values())
        runs = [(n, slug, p) for n, slug, p in (("hierarchical", "hierarchical", layer2),
                                                ("hierarchical, refined", "refined", refined),
                                                ("single layer", "single_layer", single)) if p]
        if not runs:
            page.text("No layer-2 runs were given.")
            return
        rows, any_rechecked = [], False
        for name, slug, folder in runs:
            report(folder, out / "layer2" / slug)
            fig = _copy(out / "layer2" / slug / "archive.png", out, f"archive-{slug}.png")
            if fig:
                page.image(fig, f"{name}: final position, fitness and arrival orientation (thesis figure 4.4)")
            run = RunDir(folder)
            recipe = run.read_recipe()
            shape = tuple(recipe["container"]["shape"])
            rechecked = run.unchecked.with_suffix(".npz").exists()
            any_rechecked |= rechecked
            versions = [(f"{name}, as evolved", True), (f"{name}, re-checked", False)] if rechecked \
                else [(name, False)]
            evolved = recipe["task"]
            checked = {**evolved, **((recipe.get("recheck") or {}).get("task") or {})}
            for label, unchecked in versions:
                a = load_archive(folder, unchecked=unchecked)
                task = evolved if unchecked else checked  # the physics its members were evaluated with
                at = f"{task.get('engine', 'pybullet')}, {1 / task['timestep']:.0f} Hz"
                rows.append([label, at, f"{len(a['fitness']):,}", f"{reach_fill(a['slot'], shape):.0%}",
                             f"{a['fitness'].mean():.3f}", f"{np.sum(a['fitness'] + np.pi):.0f}"])
        rows += [["thesis, hierarchical", "", THESIS["layer2_size"], "", THESIS["layer2_fitness"], ""],
                 ["thesis, single layer", "", THESIS["single_size"], "", THESIS["single_fitness"], ""]]
        page.table(["repertoire", "physics", "controllers", "reach fill", "mean fitness (rad)",
                    "QD score (offset -pi)"], rows)
        notes = []
        if any_rechecked:
            notes.append("As evolved: the container the run evolved (in fast mode, at the recipe's "
                         "timestep); re-checked: its members re-evaluated at the recheck's timestep "
                         "(the default 240 Hz), one per cell.")
        if refined:
            notes.append("Refined: evolved on at 240 Hz from the re-checked repertoire (init_from); "
                         "planning uses it.")
        notes.append("Reach fill: the share of the grid cells inside the convex hull of the filled "
                     "ones that are filled; unlike the count it does not depend on how far the grid's "
                     "bounds reach past where the robot can walk (the thesis does not state its bounds).")
        page.text(" ".join(notes))
        if layer2 and single:
            _, figures = compare([layer2, single], out / "layer2" / "compare")
            for f in figures:
                if "coverage" in f.name or "mean-fitness" in f.name:
                    page.image(_copy(f, out, f.name), f"{f.stem}: hierarchical vs single layer (thesis figure 4.5)")
        if layer2:
            v = versatility(layer2)
            page.text("Versatility of the layer-1 repertoires (share of height-0/1 primitives layer 2 "
                      "uses): " + ", ".join(f"leg {leg['leg']} {leg['versatility']:.0%}" for leg in v["legs"])
                      + f"; mean {v['mean']:.0%} (thesis {THESIS['versatility']}).")

    def _layer2_groups(self, page: Page, groups: dict[str, list[Path]], out: Path) -> None:
        """The layer-2 section over seeds: group table, rank tests, group curves, versatility."""
        folder = out / "layer2" / "compare"
        folder.mkdir(parents=True, exist_ok=True)
        # the arms may differ in budget (a refined arm): compared anyway, what differs said below
        _, figures = compare_groups(groups, folder, allow_mismatch=True)
        summary = json.loads((folder / "comparison.json").read_text())
        columns = (("size", ",.0f", 1.0), ("reach_fill", ".1f", 100.0), ("mean_fitness", ".3f", 1.0),
                   ("qd_score", ",.0f", 1.0), ("shared_fitness", ".3f", 1.0))
        rows = []
        for name, folders in groups.items():
            task = _members_task(RunDir(folders[0]).read_recipe())
            at = f"{task.get('engine', 'pybullet')}, {1 / task['timestep']:.0f} Hz"
            g = summary["groups"][name]["summary"]
            rows.append([name, at, str(len(folders))] + [cell(g[k], fmt, scale) for k, fmt, scale in columns])
        rows += [["thesis, hierarchical", "", "1", THESIS["layer2_size"], "", THESIS["layer2_fitness"], "", ""],
                 ["thesis, single layer", "", "1", THESIS["single_size"], "", THESIS["single_fitness"], "", ""]]
        page.table(["repertoire", "physics", "seeds", "controllers", "reach fill (%)", "mean fitness (rad)",
                    "QD score (offset -pi)", "mean fitness on shared cells (rad)"], rows)
        shared = summary["shared_cells"]
        page.text("Each cell: median [inter-quartile range]; mean (95 % t-interval) over the seeds (one "
                  "value for a single run). Reach fill: the share of the grid cells inside the convex hull "
                  "of the filled ones that are filled; unlike the count it does not depend on how far the "
                  "grid's bounds reach past where the robot can walk (the thesis does not state its bounds). "
                  + ("Mean fitness on shared cells: n/a, the runs' grids differ." if shared is None else
                   "Mean fitness on shared cells: n/a, no cell is filled by every run." if shared == 0 else
                   f"Mean fitness on shared cells: over the {shared:,} cells that every run of both arms "
                   "fills, so the arms compare cell for cell (a mean over the whole repertoire also "
                   "weighs where each arm reaches)."))
        if summary["warnings"]:
            page.text(" ".join(summary["warnings"]))
        if summary["tests"]:
            page.table(["arms (first vs second)", "controllers", "reach fill", "mean fitness", "QD score",
                        "mean fitness on shared cells", "smallest p possible"],
                       [[f"{t['a']} vs {t['b']}"] + [rank_cell(t[k]) for k, _, _ in columns]
                        + [f"{t['p_floor']:.2g} ({len(groups[t['a']])} against {len(groups[t['b']])} seeds)"]
                        for t in summary["tests"]])
            page.text("Two-sided Mann-Whitney U test over the seeds: U of the first arm, p-value and A12 "
                      "(the chance that a seed of the first arm scores higher than one of the second; 0.5: no "
                      "difference); the smallest p the exact test can give at those numbers of seeds is "
                      "2 / C(n1 + n2, n1), reached when every seed of one arm is above every seed of the "
                      f"other, so small arms cannot reach p < 0.05 however large the difference. The thesis (one run per arm): hierarchical {THESIS['layer2_size']} "
                      f"controllers against {THESIS['single_size']}, mean fitness {THESIS['layer2_fitness']} "
                      f"against {THESIS['single_fitness']}: fewer controllers, better ones.")
        names = {"size": "controllers (thesis figure 4.5a)", "coverage": "coverage of the grid",
                 "qd-score": "QD score", "mean-fitness": "mean fitness (thesis figure 4.5b)"}
        for f in figures:
            name = names.get(f.stem.removeprefix("compare-"), f.stem)
            page.image(_copy(f, out, f"groups-{f.name}"), f"{name} against walks: median and "
                       "inter-quartile band over the seeds")
        for name, folders in groups.items():
            sizes = np.array(summary["groups"][name]["values"]["size"])
            median_run = folders[int(np.argsort(sizes, kind="stable")[(len(sizes) - 1) // 2])]
            slug = name.replace(", ", "-").replace(" ", "_")
            report(median_run, out / "layer2" / slug)
            fig = _copy(out / "layer2" / slug / "archive.png", out, f"archive-{slug}.png")
            if fig:
                page.image(fig, f"{name}, {median_run.name} (the middle seed by controllers): final "
                           "position, fitness and arrival orientation (thesis figure 4.4)")
        if groups.get("hierarchical"):
            means = [versatility(f)["mean"] for f in groups["hierarchical"]]
            page.text("Versatility of the layer-1 repertoires (share of height-0/1 primitives layer 2 uses), "
                      "mean over the legs, per seed: " + ", ".join(
                          f"{f.name} {m:.0%}" for f, m in zip(groups["hierarchical"], means))
                      + f"; median {np.median(means):.0%} (thesis {THESIS['versatility']}).")

    def _planning(self, page: Page, get: dict, out: Path) -> None:
        """The four scenarios: one row per run, or per variant group where a plan ran over seeds
        or repertoires (mean ± 95 % t-interval per run); each group's first run's figures."""
        page.heading("Layer 3: planning (MCTS + A*, model predictive control) and swing-height adaptation",
                     "planning")
        summaries = {key: _plan_summary(get.get(key)) for key, _ in PLAN_SCENARIOS}
        rows, pooled = [], False
        for key, label in PLAN_SCENARIOS:
            summary = summaries[key]
            if summary is None:
                continue
            groups = summary.get("groups") or {}
            pooled = pooled or bool(groups)
            between = summary.get("between_repertoires") or {}
            rows += [[f"{label}, {group}", _group_cell(g, between.get(group)), _thesis(key, group)]
                     for group, g in groups.items()]
            single = [r for r in summary["rows"] if r.get("group", r["variant"]) not in groups]
            if key == "goals" and single:  # one run over the goals: one row
                reached = sum(r["status"] == "reached" for r in single)
                ratio = np.mean([r["path_length"] / r["astar_length"] for r in single if r["astar_length"]])
                rows.append([label, f"{reached} of {len(single)} reached; path / A* optimum {ratio:.2f}; "
                             f"{sum(r['steps'] for r in single)} controllers", THESIS["goals"]])
            elif single:
                rows += [[f"{label}, {r['variant']}{_search(r)}", _row_cell(key, r), _thesis(key, r["variant"])]
                         for r in single]
        if not rows:
            page.text("No planning stages were given.")
            return
        if pooled:
            page.text("Where a scenario ran over several seeds (or repertoires), a row is a variant group: "
                      "per run (a seed on a repertoire, all its goals), mean ± 95 % t-interval over the runs.")
        page.table(["scenario", "ours", "thesis"], rows)
        for key, label in PLAN_SCENARIOS:
            for test in (summaries[key] or {}).get("tests") or []:
                page.text(f"{label}: {test['groups'][0]} against {test['groups'][1]}, run for run over "
                          f"{test['pairs']} pairs (the same repertoire and planner seed): " + "; ".join(
                              f"{name} {test[m]['mean_difference']:+.2f} (lower on {test[m]['first_lower']}, "
                              f"Wilcoxon p {test[m]['p']:.2g})" for m, name in (
                                  ("controllers", "controllers"), ("energy", "energy"),
                                  ("reached", "goals reached (share)"))) + ".")
        for key, caption in (("goals", "Eight goals (thesis figure 4.6)"), ("wall", "Wall (thesis figure 4.7)"),
                             ("uneven", "Uneven terrain: distance and energy (thesis figure 4.8)"),
                             ("changing", "Changing terrain (thesis figure 4.9)")):
            summary = summaries[key]
            if summary is None:
                continue
            folder = Path(get[key])
            if summary.get("repertoires"):  # the figures of the first repertoire's run
                folder = folder / next(iter(summary["repertoires"]))
                summary = _plan_summary(folder)
            firsts = {}
            for r in summary["rows"]:
                firsts.setdefault(r.get("group", r["variant"]), r["variant"])
            pngs = [folder / v / "trajectories.png" for v in firsts.values()] + [folder / "progress.png"]
            for png in pngs:
                if png.exists():
                    rel = png.relative_to(get[key])
                    name = f"{key}-{'-'.join(rel.parts)}"
                    page.image(_copy(png, out, name), f"{caption}: {rel.parent if rel.parent.name else key}")

    def _damage(self, page: Page, get: dict, out: Path) -> None:
        """Damage recovery: per scenario and variant group (over seeds), planning with and without
        learning from the damaged robot's moves (the plan's summary.json ``groups``)."""
        found = [(key, label, json.loads((Path(get[key]) / "summary.json").read_text()))
                 for key, label in DAMAGE_SCENARIOS if get.get(key) and (Path(get[key]) / "summary.json").exists()]
        if not found:
            return
        page.heading("Damage recovery: planning with a damaged leg (beyond the thesis)")
        page.text("The robot executes the intact robot's walking controllers with the damage of the plan's "
                  "robot. ``mcts`` plans with the repertoire's predictions as they are; ``rte`` (Reset-free "
                  "Trial and Error) corrects them after every controller with M-BOA's GP, whose prior mean is "
                  "the repertoire. Per run (a seed, all its goals): mean ± 95 % t-interval over the seeds. "
                  "Trials are the controllers executed (each 5 s of simulated walking); Intelligent Trial and "
                  "Error reports recovering a damaged hexapod in under two minutes.")
        rows = []
        for key, label, summary in found:
            damage = summary.get("robot", {}).get("damage") or []
            what = ", ".join(f"leg {d['leg']} {d['kind']}" for d in damage) or "none"
            for group, g in (summary.get("groups") or {}).items():
                rows.append([f"{label} ({what})", group, f"{g['reached']}/{g['goals']}", cell_ci(g["controllers"], 1),
                             cell_ci(g["sim_seconds"], 0), cell_ci(g["path_length"], 2),
                             cell_ci(g["prediction_error"], 3)])
        page.table(["scenario (damage)", "planner", "goals reached", "trials per run", "simulated s per run",
                    "path m per run", "prediction error m"], rows)
        for key, label, _ in found:
            png = Path(get[key]) / "prediction.png"
            if png.exists():
                page.image(_copy(png, out, f"{key}-prediction.png"), f"Damage, {label}: prediction error per trial")
            for png in sorted(Path(get[key]).glob("*-seed0/trajectories.png")):
                name = f"{key}-{png.parent.name}.png"
                page.image(_copy(png, out, name), f"Damage, {label}: {png.parent.name}")


def cell_ci(value, digits: int) -> str:
    """(mean, half width) as 'mean ± half' ('-' for None; no ± for a nan width)."""
    if value is None:
        return "-"
    mean, half = value
    return f"{mean:.{digits}f}" + ("" if half != half else f" ± {half:.{digits}f}")
