"""A plan run's output documents and figures.

- ``VARIANT/trajectory.json`` (``trajectory_doc``): the variant's planner and adaptation
  ({"type", **parameters}), max_steps, seed, seconds; per goal: start, status, message, the A* path
  (k, 2) m and per controller: action (index in the repertoire), its container slot, swing x, pose
  after it (3,), predicted pose (3,), collisions, wall contacts, valid, energy, planning and
  execution seconds; and the variant's summary rows.
- ``summary.json`` / ``summary.md`` (``summary_markdown``): per variant and goal a row: variant,
  its group and seed, planner and adaptation type (and the planner's ``iterations`` and
  ``expansion`` when it has them), goal, status, controllers, executed path length, the A*
  optimum, the straight line, collisions, wall contacts, invalid controllers, energy, mean x,
  planning s per step, final distance (m), simulated seconds (None when the robot does not say),
  the median prediction error (m, |achieved - predicted| position per controller); then totals
  per variant and, for groups run over several seeds, ``group_table``'s means with 95 % intervals.
- a plan run on several repertoires (the ``plan`` stage given a foreach stage's runs): each run in
  ``NAME/`` (NAME its repertoire folder's name) and a pooled ``summary.json`` / ``summary.md``
  (``pooled_summary``, ``pooled_markdown``): every row with its ``repertoire``, groups over all
  repertoires and planner seeds, and each repertoire's own groups.
- figures (``write_figures``): ``VARIANT/trajectories.png`` (thesis figures 4.6, 4.7, 4.9a),
  ``VARIANT/bo-NNN.png`` (the GP before controller NNN, figure 4.9b; adaptations with a GP model
  only), ``progress.png`` (distance to the goal and total energy per controller, 4.8b, c) and
  ``prediction.png`` (the planner's prediction error per controller, per group over its seeds).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from qdframe_planning.mpc import Episode

ROW_PLANNER_PARAMS = ("iterations", "expansion")  # planner parameters copied into the summary rows


def path_length(points: np.ndarray) -> float:
    """Length (m) of the polyline through points (k, >= 2)."""
    p = np.asarray(points, dtype=float)[:, :2]
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) > 1 else 0.0


def astar_optimum(episode: Episode) -> float | None:
    """Length of the A* grid path with its end cells replaced by the real start and goal (m)."""
    if episode.astar_path is None:
        return None
    pts = np.vstack([episode.start[:2], episode.astar_path[1:-1], episode.goal])
    return path_length(pts)


def trajectory_doc(variant, episodes: list[Episode], per_goal: list[list[dict]], seconds: float,
                   slots: np.ndarray) -> dict:
    """The trajectory.json document of a variant (plan.Variant); per_goal: the robot's records of
    each controller (wall_contacts, valid, execute_seconds), one list per episode."""
    goals, summary = [], []
    planner_fields = {k: variant.planner[k] for k in ROW_PLANNER_PARAMS if k in variant.planner}
    for ep, recs in zip(episodes, per_goal):
        steps = [{"action": s.action, "slot": int(slots[s.action]), "swing_x": s.swing_x, "pose": s.pose.tolist(),
                  "predicted_pose": s.predicted_pose.tolist(), "collisions": s.collisions,
                  "energy": s.energy, "plan_seconds": s.plan_seconds, **r}
                 for s, r in zip(ep.steps, recs)]
        sim = [r.get("sim_seconds") for r in recs]
        errors = [float(np.hypot(*(st.pose[:2] - st.predicted_pose[:2]))) for st in ep.steps]
        row = {"variant": variant.name, "group": variant.group, "seed": variant.seed,
               "planner": variant.planner["type"], **planner_fields,
               "adaptation": variant.adaptation["type"],
               "goal": ep.goal.tolist(), "status": ep.status, "steps": len(ep.steps),
               "path_length": path_length(ep.poses), "astar_length": astar_optimum(ep),
               "straight_line": float(np.hypot(*(ep.goal - ep.start[:2]))),
               "collisions": ep.collisions, "wall_contacts": int(sum(r["wall_contacts"] for r in recs)),
               "invalid": int(sum(not r["valid"] for r in recs)), "energy": ep.energy,
               "mean_x": float(ep.swing.mean()) if ep.steps else None,
               "plan_seconds_mean": float(np.mean([s.plan_seconds for s in ep.steps])) if ep.steps else None,
               "final_distance": float(np.hypot(*(ep.poses[-1, :2] - ep.goal))),
               "sim_seconds": float(sum(sim)) if sim and None not in sim else None,
               "prediction_error": float(np.median(errors)) if errors else None}
        summary.append(row)
        goals.append({"goal": ep.goal.tolist(), "start": ep.start.tolist(), "status": ep.status,
                      "message": ep.message,
                      "astar_path": None if ep.astar_path is None else ep.astar_path.tolist(), "steps": steps})
    return {"variant": variant.name, "planner": variant.planner, "adaptation": variant.adaptation,
            "max_steps": variant.max_steps, "seed": variant.seed, "seconds": seconds,
            "goals": goals, "summary": summary}


def summary_markdown(summary: dict) -> str:
    """summary.md: the rows of summary (the summary.json document) and totals per variant."""
    lines = [f"# {summary['name']}", "",
             f"plan `{summary['plan']}`, arena `{summary['arena']}`, repertoire `{summary['repertoire']}` "
             f"({summary['actions']} controllers), robot `{summary['robot']['type']}` (radius "
             f"{summary['robot_radius']:.3f} m)", "",
             "| variant | planner | adaptation | goal | status | controllers | path m | A* m | straight m "
             "| collisions | wall contacts | energy | mean x | plan s / step |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def f(v, fmt="{:.2f}"):
        return "-" if v is None else fmt.format(v)

    for r in summary["rows"]:
        lines.append(f"| {r['variant']} | {r['planner']} | {r['adaptation']} | ({r['goal'][0]:g}, {r['goal'][1]:g}) "
                     f"| {r['status']} | {r['steps']} | {f(r['path_length'])} | {f(r['astar_length'])} "
                     f"| {f(r['straight_line'])} | {r['collisions']} | {r['wall_contacts']} | {f(r['energy'])} "
                     f"| {f(r['mean_x'])} | {f(r['plan_seconds_mean'], '{:.3f}')} |")
    by = {}
    for r in summary["rows"]:
        by.setdefault(r["variant"], []).append(r)
    lines += ["", "| variant | reached | controllers | collisions | wall contacts | energy |", "|---|---|---|---|---|---|"]
    for name, rs in by.items():
        lines.append(f"| {name} | {sum(r['status'] == 'reached' for r in rs)}/{len(rs)} | {sum(r['steps'] for r in rs)} | "
                     f"{sum(r['collisions'] for r in rs)} | {sum(r['wall_contacts'] for r in rs)} | "
                     f"{sum(r['energy'] for r in rs):.2f} |")
    lines += group_table(summary["rows"])
    lines += _tests_table(summary.get("tests") or [])
    return "\n".join(lines) + "\n"


def mean_interval(values) -> tuple[float, float]:
    """(mean, half width of its 95 % Student-t interval; nan for fewer than 2 values)."""
    from scipy import stats

    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return float(v.mean()) if len(v) else float("nan"), float("nan")
    return float(v.mean()), float(stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v)))


def group_stats(rows: list[dict]) -> dict[str, dict]:
    """Per group of several seeds: runs, goals reached and per run (a seed's run, all its goals):
    the fraction of goals reached, controllers, simulated s, path length, path / A* optimum (summed
    over the goals), energy, energy per controller, median prediction error, each as (mean, 95 %
    half width). A run is a variant (a row's ``variant``); groups of one run are left out."""
    runs: dict[str, dict[str, list]] = {}
    for r in rows:
        runs.setdefault(r.get("group", r["variant"]), {}).setdefault(r["variant"], []).append(r)
    out = {}
    for group, by_run in runs.items():
        if len(by_run) < 2:
            continue
        per = list(by_run.values())

        def each(f):
            vals = [f(rs) for rs in per]
            return None if any(v is None for v in vals) else mean_interval(vals)

        out[group] = {
            "runs": len(per), "goals": sum(len(rs) for rs in per),
            "reached": sum(r["status"] == "reached" for rs in per for r in rs),
            "reached_fraction": each(lambda rs: np.mean([r["status"] == "reached" for r in rs])),
            "controllers": each(lambda rs: sum(r["steps"] for r in rs)),
            "sim_seconds": each(lambda rs: None if any(r.get("sim_seconds") is None for r in rs)
                                else sum(r["sim_seconds"] for r in rs)),
            "path_length": each(lambda rs: sum(r["path_length"] for r in rs)),
            "path_ratio": each(lambda rs: None if any(r["astar_length"] is None for r in rs)
                               else sum(r["path_length"] for r in rs) / sum(r["astar_length"] for r in rs)),
            "energy": each(lambda rs: sum(r["energy"] for r in rs)),
            "energy_per_step": each(lambda rs: sum(r["energy"] for r in rs) / max(sum(r["steps"] for r in rs), 1)),
            "prediction_error": each(lambda rs: None if any(r.get("prediction_error") is None for r in rs)
                                     else float(np.median([r["prediction_error"] for r in rs]))),
        }
    return out


def paired_tests(rows: list[dict]) -> list[dict]:
    """Each pair of variant groups compared run for run: a run (all its goals) of one group is
    paired with the other's run on the same repertoire with the same planner seed (the same
    terrain, goals and repertoire; only the variant differs). Per metric (controllers, energy:
    sums over the run's goals; reached: its share of goals reached) the mean difference first
    minus second, how many pairs the first is lower on, and the two-sided Wilcoxon signed-rank p
    (scipy; 1.0 when every difference is 0). Pairs of groups with fewer than 2 shared runs are
    left out."""
    from scipy import stats

    runs: dict[str, dict[tuple, dict]] = {}
    for r in rows:
        group = r.get("group", r["variant"])
        run = runs.setdefault(group, {}).setdefault((r.get("repertoire"), r.get("seed")),
                                                     {"controllers": 0, "energy": 0.0, "reached": []})
        run["controllers"] += r["steps"]
        run["energy"] += r["energy"]
        run["reached"].append(r["status"] == "reached")
    names, out = list(runs), []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            keys = [k for k in runs[a] if k in runs[b]]
            if len(keys) < 2:
                continue
            test = {"groups": [a, b], "pairs": len(keys)}
            for metric in ("controllers", "energy", "reached"):
                d = np.array([np.mean(runs[a][k][metric]) - np.mean(runs[b][k][metric]) for k in keys])
                p = 1.0 if not d.any() else float(stats.wilcoxon(d).pvalue)
                test[metric] = {"mean_difference": float(d.mean()), "first_lower": int((d < 0).sum()), "p": p}
            out.append(test)
    return out


def _tests_table(tests: list[dict]) -> list[str]:
    """Markdown lines of paired_tests (nothing when there are none)."""
    if not tests:
        return []
    lines = ["", "Variant against variant, run for run (the same repertoire and planner seed): mean difference "
             "first minus second, the pairs the first is lower on, two-sided Wilcoxon signed-rank p:", "",
             "| first | second | pairs | controllers | energy | goals reached (share) |", "|---|---|---|---|---|---|"]
    for t in tests:
        cells = [f"{t[m]['mean_difference']:+.2f}, lower on {t[m]['first_lower']}, p {t[m]['p']:.2g}"
                 for m in ("controllers", "energy", "reached")]
        lines.append(f"| {t['groups'][0]} | {t['groups'][1]} | {t['pairs']} | " + " | ".join(cells) + " |")
    return lines


def _ci(v, fmt="{:.2f}") -> str:
    """(mean, half width) as 'mean ± half' ('-' for None; no ± for a nan width)."""
    return "-" if v is None else (fmt.format(v[0]) + ("" if np.isnan(v[1]) else " ± " + fmt.format(v[1])))


def _between_table(stats: dict[str, dict]) -> list[str]:
    """Markdown lines of between_repertoires (nothing when it is empty)."""
    if not stats:
        return []
    lines = ["", "Between the repertoires (each counted once, by the mean of its runs; mean ± 95 % t-interval "
             "half width over the repertoires):", "",
             "| group | repertoires | reached per run | controllers | path / A* | energy | energy per step "
             "| prediction error m |", "|---|---|---|---|---|---|---|---|"]
    for group, g in stats.items():
        lines.append(f"| {group} | {g['repertoires']} | {_ci(g['reached_fraction'])} | "
                     f"{_ci(g['controllers'], '{:.1f}')} | {_ci(g['path_ratio'])} | {_ci(g['energy'], '{:.1f}')} "
                     f"| {_ci(g['energy_per_step'])} | {_ci(g['prediction_error'], '{:.3f}')} |")
    return lines


def group_table(rows: list[dict], title: str = "Over seeds") -> list[str]:
    """Markdown lines of group_stats (nothing when no group has several seeds)."""
    stats = group_stats(rows)
    if not stats:
        return []
    lines = ["", f"{title} (per run: all its goals; mean ± 95 % t-interval half width):", "",
             "| group | runs | goals reached | reached per run | controllers | simulated s | path m "
             "| path / A* | energy | energy per step | prediction error m |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for group, g in stats.items():
        lines.append(f"| {group} | {g['runs']} | {g['reached']}/{g['goals']} | {_ci(g['reached_fraction'])} "
                     f"| {_ci(g['controllers'], '{:.1f}')} | {_ci(g['sim_seconds'], '{:.0f}')} "
                     f"| {_ci(g['path_length'])} | {_ci(g['path_ratio'])} | {_ci(g['energy'], '{:.1f}')} "
                     f"| {_ci(g['energy_per_step'])} | {_ci(g['prediction_error'], '{:.3f}')} |")
    return lines


def pooled_summary(summaries: dict[str, dict]) -> dict:
    """One summary of a plan run on several repertoires (NAME -> run_plan's summary of its run in
    NAME/): every row with its ``repertoire`` NAME and its variant as NAME/VARIANT (its group kept),
    so ``groups`` pool a variant group over the repertoires and planner seeds; ``per_repertoire``:
    NAME -> that run's own groups; ``between_repertoires`` and ``tests``: see those functions."""
    first = next(iter(summaries.values()))
    rows = [{**r, "repertoire": name, "variant": f"{name}/{r['variant']}"}
            for name, s in summaries.items() for r in s["rows"]]
    per_repertoire = {name: s["groups"] for name, s in summaries.items()}
    return {"name": first["name"], "plan": first["plan"], "arena": first["arena"],
            "repertoires": {name: s["repertoire"] for name, s in summaries.items()},
            "actions": {name: s["actions"] for name, s in summaries.items()}, "robot": first["robot"],
            "robot_radius": first["robot_radius"], "rows": rows, "groups": group_stats(rows),
            "tests": paired_tests(rows),
            "per_repertoire": per_repertoire, "between_repertoires": between_repertoires(per_repertoire)}


def between_repertoires(per_repertoire: dict[str, dict]) -> dict[str, dict]:
    """Per variant group run on every repertoire (NAME -> group_stats of its runs), each metric
    as (mean, 95 % half width) over the repertoires, each counted once by its runs' mean: the
    runs on one repertoire share it, so this interval, not the pooled one, is the spread an
    evolutionary run adds. Empty for fewer than 2 repertoires."""
    stats = list(per_repertoire.values())
    if len(stats) < 2:
        return {}
    out = {}
    for group in [g for g in stats[0] if all(g in s for s in stats)]:
        out[group] = {"repertoires": len(stats)}
        for key, value in stats[0][group].items():
            if key in ("runs", "goals", "reached"):
                continue
            values = [s[group][key] for s in stats]
            out[group][key] = None if any(v is None for v in values) else mean_interval([v[0] for v in values])
    return out


def pooled_markdown(summary: dict) -> str:
    """summary.md of pooled_summary: the pooled groups, then each repertoire's (rows: NAME/summary.md)."""
    lines = [f"# {summary['name']}", "",
             f"plan `{summary['plan']}`, arena `{summary['arena']}`, robot `{summary['robot']['type']}` "
             f"(radius {summary['robot_radius']:.3f} m), on {len(summary['repertoires'])} repertoires "
             "(each run's rows in NAME/summary.md):", ""]
    lines += [f"- {name}: `{path}` ({summary['actions'][name]} controllers)"
              for name, path in summary["repertoires"].items()]
    rows = summary["rows"]
    lines += group_table(rows, f"Over the {len(summary['repertoires'])} repertoires and their seeds")
    lines += _between_table(summary.get("between_repertoires") or {})
    lines += _tests_table(summary.get("tests") or [])
    lines += group_table([{**r, "group": f"{r['repertoire']}: {r['group']}"} for r in rows],
                         "Per repertoire, over its seeds")
    return "\n".join(lines) + "\n"


def write_figures(plan, episodes_by_variant: dict, recorders: dict, out: Path) -> None:
    """The figures of a run of plan (plan.Plan) into out; recorders: runner.RecordingPolicy per variant."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from qdframe_planning.adapt.adaptations import FixedSwing
    from qdframe_planning.plot import display_title, plot_bo, plot_episodes, plot_prediction, plot_progress

    for name, episodes in episodes_by_variant.items():
        adaptation = recorders[name].inner
        swing_colours = not isinstance(adaptation, FixedSwing)
        ax = plot_episodes(plan.arena, episodes, swing_colours=swing_colours, goal_radius=plan.goal_radius)
        reached = sum(ep.status == "reached" for ep in episodes)
        ax.set_title(f"{display_title(plan.name, name)} ({reached}/{len(episodes)} goals reached)")
        ax.figure.savefig(out / name / "trajectories.png", dpi=120, bbox_inches="tight")
        plt.close(ax.figure)
        snaps = recorders[name].snapshots
        for i in plan.bo_figures:
            if i <= len(snaps):
                ax = plot_bo(snaps[i - 1])
                ax.set_title(f"{display_title(plan.name, name)}: the GP before controller {i}")
                ax.figure.savefig(out / name / f"bo-{i:03d}.png", dpi=120, bbox_inches="tight")
                plt.close(ax.figure)
    fig = plot_progress(episodes_by_variant)
    fig.suptitle(display_title(plan.name, "main"))
    fig.savefig(out / "progress.png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    fig = plot_prediction(episodes_by_variant, {v.name: v.group for v in plan.variants})
    fig.savefig(out / "prediction.png", dpi=120, bbox_inches="tight")
    plt.close(fig)


def plain(value: Any) -> Any:
    """value with numpy arrays and scalars, tuples and paths made JSON / YAML plain."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return value
