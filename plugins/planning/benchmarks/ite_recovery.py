"""Intelligent Trial and Error on the damaged hexapod: trials and simulated time to recover walking.

    .venv/bin/python plugins/planning/benchmarks/ite_recovery.py RUN [--damage removed:0 ... ] [--workers 2]

RUN: a complete hexapod layer-2 run folder (its controllers and their engine, timestep and
repertoires). For each damage condition (KIND:LEG, default: each leg removed in turn, leg 1
stuck, leg 0 shortened to half) M-BOA (qdframe_planning.adapt.mboa.ite_trials, ITE's kappa 0.05 and
stop at 90 % of the best prediction) searches the repertoire for the controller that walks
furthest forward, each trial a 5-cycle walk from a re-placed robot. The oracle: every controller
of the repertoire walked on the damaged robot (brute force). Prints per condition: trials,
simulated seconds of walking (trials x the controller's duration), the distance the chosen
controller walks, the damaged robot's best and the intact robot's best (the repertoire's), then
the median and range over the conditions. ITE reports recovering its hexapod in under two
minutes.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

DEFAULT = ["removed:0", "removed:1", "removed:2", "removed:3", "removed:4", "removed:5", "stuck:1", "shortened:0"]


def damage_of(text: str) -> list[dict]:
    kind, leg = text.split(":")
    return [{"leg": int(leg), "kind": kind}]


def walk_all(args) -> np.ndarray:
    """(n, 3) the achieved (dx, dy, dyaw) of every controller of run on the damaged robot."""
    run, condition = args
    from qdframe.storage.results import load_archive
    from qdframe_hexapod.world import HexapodRobot

    from qdframe_planning.adapt.mboa import displacement

    genomes = np.asarray(load_archive(run)["genome"], dtype=float)
    robot = HexapodRobot(walks=run, damage=damage_of(condition), reset_free=False)
    robot.build()
    out = np.array([displacement((0.0, 0.0, 0.0), robot.execute(g, (0.0, 0.0, 0.0)).pose) for g in genomes])
    seconds = robot.execute(genomes[0], (0.0, 0.0, 0.0)).seconds
    robot.close()
    return out, seconds


def main() -> None:
    from qdframe_planning.adapt.mboa import RepertoireGP, ite_trials
    from qdframe_planning.repertoire import load_actions

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--damage", nargs="+", default=DEFAULT, help="KIND:LEG conditions")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--max-trials", type=int, default=20)
    args = parser.parse_args()
    actions, _ = load_actions(__import__("pathlib").Path(args.run))
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        truth = list(pool.map(walk_all, [(args.run, c) for c in args.damage]))
    print(f"brute force: {len(args.damage)} conditions x {len(actions):,} controllers in "
          f"{time.perf_counter() - t0:.0f} s")
    print("| damage | trials | simulated s | chosen walks m | damaged best m | chosen / best | intact best m |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for condition, (achieved, seconds) in zip(args.damage, truth):
        gp = RepertoireGP(actions)
        trials = ite_trials(gp, lambda i: achieved[i], 0.0, max_trials=args.max_trials)
        chosen = max(p for _, p in trials)
        best = float(achieved[:, 0].max())
        rows.append((len(trials), len(trials) * seconds, chosen / best))
        print(f"| {condition} | {len(trials)} | {len(trials) * seconds:.0f} | {chosen:.2f} | {best:.2f} "
              f"| {chosen / best:.0%} | {actions[:, 0].max():.2f} |")
    r = np.array(rows)
    print(f"\nmedian [range] over {len(rows)} conditions: trials {np.median(r[:, 0]):.0f} "
          f"[{r[:, 0].min():.0f}, {r[:, 0].max():.0f}], simulated s {np.median(r[:, 1]):.0f} "
          f"[{r[:, 1].min():.0f}, {r[:, 1].max():.0f}], chosen / damaged best {np.median(r[:, 2]):.0%} "
          f"[{r[:, 2].min():.0%}, {r[:, 2].max():.0%}]")


if __name__ == "__main__":
    main()
