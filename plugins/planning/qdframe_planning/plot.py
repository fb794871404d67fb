"""Thesis-style figures (4.7, 4.9) with matplotlib: an episode on its arena, and the BO model.

The callers choose the backend; these functions only draw on the axes they are given (or a new one).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LinearSegmentedColormap, Normalize
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Rectangle

from qdframe_planning.maps.arena import Arena
from qdframe_planning.adapt.bo import SwingHeightBO
from qdframe_planning.mpc import Episode


# the swing parameter x of thesis figure 4.9a: blue at x = 0.4 (lowest swing), orange at 0 (highest)
SWING = LinearSegmentedColormap.from_list("swing", [(1.0, 0.5, 0.05), (0.12, 0.47, 0.71)])
SWING_RANGE = Normalize(0.0, 0.4)


def draw_arena(arena: Arena, ax=None):
    """The arena's border, terrain regions (tan) and walls (grey) on ax (a new figure if None),
    with axes in metres."""
    if ax is None:
        ax = plt.figure(figsize=(6, 6 * arena.height / arena.width)).add_subplot()
    x0, y0, x1, y1 = arena.bounds
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, color="k"))
    for r in arena.terrain:
        ax.add_patch(Rectangle(r.box[:2], r.box[2] - r.box[0], r.box[3] - r.box[1], color="tan", alpha=0.4))
    for w in arena.walls:
        ax.add_patch(Rectangle(w[:2], w[2] - w[0], w[3] - w[1], color="0.4"))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def swing_colour(x: np.ndarray) -> list[tuple]:
    """The colour of each swing parameter x (SWING over [0, 0.4])."""
    return [tuple(c) for c in SWING(SWING_RANGE(np.asarray(x, dtype=float)))]


def add_legend(ax, arena: Arena, episodes, swing_colours: bool) -> None:
    """What the marks mean: walls, terrain, the A* path, reached and missed goals, and the swing
    colour scale (a colour bar) when poses are coloured by swing."""
    handles = [Line2D([], [], color="0.6", marker=".", lw=0.8, label="poses after each controller")]
    if any(ep.astar_path is not None for ep in episodes):
        handles.append(Line2D([], [], color="tab:red", lw=1.5, label="A* path"))
    if len(arena.walls):
        handles.append(Patch(color="0.4", label="wall"))
    if len(arena.terrain):
        handles.append(Patch(color="tan", alpha=0.4, label="uneven terrain"))
    for status, colour in (("reached", "tab:green"), ("missed", "tab:red")):
        if any((ep.status == "reached") == (status == "reached") for ep in episodes):
            handles.append(Line2D([], [], color=colour, marker="o", ls="", markerfacecolor="none",
                                  markersize=10, label=f"goal {status}"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
    if swing_colours:
        bar = ax.figure.colorbar(plt.cm.ScalarMappable(SWING_RANGE, SWING), ax=ax, shrink=0.6,
                                 location="bottom", pad=0.12)
        bar.set_label("swing parameter x (0: highest swing, 0.4: lowest)")


def display_title(name: str, variant: str) -> str:
    """A figure title from a plan's and a variant's names: 'planning-wall', 'mcts_astar' ->
    'Planning wall: mcts astar'; the default variant 'main' is left out."""
    words = name.replace("-", " ").replace("_", " ").strip()
    title = words[:1].upper() + words[1:]
    return title if variant == "main" else f"{title}: {variant.replace('_', ' ')}"


def plot_episode(arena: Arena, episode: Episode, ax=None, swing_colours: bool = True):
    """Walls (grey), terrain (light brown), the A* path (red), poses with heading arrows, goal circle.

    Poses after each controller are coloured from blue (x = 0.4, lowest swing) to orange (x = 0,
    highest) when swing_colours, as in thesis figure 4.9a. Returns the axes.
    """
    ax = draw_arena(arena, ax)
    if episode.astar_path is not None:
        ax.plot(*episode.astar_path.T, color="tab:red", lw=1.5, label="A* path")
    poses = episode.poses
    ax.plot(poses[:, 0], poses[:, 1], color="0.6", lw=0.8, zorder=2)
    colours = ["k"]
    if swing_colours and episode.steps:
        colours += swing_colour(episode.swing)
    else:
        colours += ["tab:blue"] * len(episode.steps)
    ax.quiver(poses[:, 0], poses[:, 1], np.cos(poses[:, 2]), np.sin(poses[:, 2]), color=colours,
              angles="xy", scale=25, width=0.006, zorder=3)
    ax.add_patch(Circle(episode.goal, arena.goal_radius, fill=False, color="tab:green", lw=2))
    ax.set_xlim(arena.bounds[0], arena.bounds[2])
    ax.set_ylim(arena.bounds[1], arena.bounds[3])
    ax.set_aspect("equal")
    ax.set_title(f"{episode.status}: {len(episode.steps)} controllers, {episode.collisions} collisions")
    return ax


def plot_bo(bo: SwingHeightBO, ax=None):
    """The GP mean +- 2 std, the UCB acquisition and the observations in the window (thesis 4.9b)."""
    if ax is None:
        ax = plt.figure(figsize=(5, 3)).add_subplot()
    mean, std = bo.gp.predict(bo.grid)
    ax.plot(bo.grid, mean, color="tab:blue", label="mean")
    ax.fill_between(bo.grid, mean - 2 * std, mean + 2 * std, color="tab:blue", alpha=0.2)
    ax.plot(bo.grid, bo.acquisition(bo.grid), color="tab:orange", label="UCB")
    x, y = bo.observations
    ax.scatter(x, y, color="k", zorder=3, label="observations")
    ax.set_xlabel("swing parameter x (swing height 1 - x)")
    ax.set_ylabel("objective x - penalty x collisions")
    ax.legend(loc="lower left")
    return ax


def plot_episodes(arena: Arena, episodes, ax=None, swing_colours: bool = False, goal_radius: float | None = None):
    """Several episodes on one arena (thesis figure 4.6: one trajectory per goal; 4.7, 4.9a for one).

    Each episode: its poses with heading arrows (coloured by swing height when swing_colours, else one
    colour per episode), its goal circle (green: reached, red: missed), and the first episode's A*
    path (red) when there is one goal; a legend of these and the swing colour bar.
    """
    ax = draw_arena(arena, ax)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, ep in enumerate(episodes):
        if ep.astar_path is not None and (len(episodes) == 1 or i == 0 and len(episodes) <= 2):
            ax.plot(*ep.astar_path.T, color="tab:red", lw=1.5, label="A* path")
        poses = ep.poses
        ax.plot(poses[:, 0], poses[:, 1], color="0.6", lw=0.8, zorder=2)
        if swing_colours and ep.steps:
            colours = ["k"] + swing_colour(ep.swing)
        else:
            colours = [cycle[i % len(cycle)]] * len(poses)
        ax.scatter(poses[:, 0], poses[:, 1], c=colours, s=12, zorder=3)
        ax.quiver(poses[:, 0], poses[:, 1], np.cos(poses[:, 2]), np.sin(poses[:, 2]), color=colours,
                  angles="xy", scale=25, width=0.005, zorder=3)
        ax.add_patch(Circle(ep.goal, arena.goal_radius if goal_radius is None else goal_radius, fill=False,
                            color="tab:green" if ep.status == "reached" else "tab:red", lw=1.5))
    ax.set_xlim(arena.bounds[0], arena.bounds[2])
    ax.set_ylim(arena.bounds[1], arena.bounds[3])
    ax.set_aspect("equal")
    add_legend(ax, arena, episodes, swing_colours)
    return ax


def plot_progress(episodes_by_variant: dict):
    """Thesis figure 4.8b, c: distance to the goal and total energy per controller, one line per variant
    (the episodes of a variant are concatenated: the distance is to each controller's current goal)."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.5))
    for name, episodes in episodes_by_variant.items():
        dist, energy = [], [0.0]
        for ep in episodes:
            d = np.hypot(*(ep.poses[:, :2] - ep.goal).T)
            dist += list(d if not dist else d[1:])
            for s in ep.steps:
                energy.append(energy[-1] + s.energy)
        a.plot(np.arange(len(dist)), dist, marker=".", label=name)
        b.plot(np.arange(len(energy)), energy, marker=".", label=name)
    a.set_xlabel("controllers executed")
    a.set_ylabel("distance to the current goal (m)")
    a.set_title("distance to the goal")
    b.set_xlabel("controllers executed")
    b.set_ylabel("total energy (1 - x per controller, arbitrary units)")
    b.set_title("energy")
    a.legend()
    b.legend()
    fig.tight_layout()
    return fig


def plot_prediction(episodes_by_variant: dict, groups: dict):
    """The planner's prediction error |achieved - predicted position| (m) per controller executed
    (a variant's episodes concatenated), one line per group: the median over its variants (seeds)
    at each controller, with their range shaded. groups: variant name -> group name."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    by_group: dict[str, list[np.ndarray]] = {}
    for name, episodes in episodes_by_variant.items():
        err = [np.hypot(*(s.pose[:2] - s.predicted_pose[:2])) for ep in episodes for s in ep.steps]
        by_group.setdefault(groups.get(name, name), []).append(np.array(err))
    for group, runs in by_group.items():
        n = max(len(r) for r in runs)
        table = np.full((len(runs), n), np.nan)
        for i, r in enumerate(runs):
            table[i, :len(r)] = r
        k = np.arange(1, n + 1)
        line, = ax.plot(k, np.nanmedian(table, axis=0), marker=".", label=f"{group} ({len(runs)} run{'s' * (len(runs) > 1)})")
        if len(runs) > 1:
            ax.fill_between(k, np.nanmin(table, axis=0), np.nanmax(table, axis=0), color=line.get_color(), alpha=0.2)
    ax.set_xlabel("controllers executed")
    ax.set_ylabel("prediction error (m)")
    ax.set_title("where the planner expected the robot vs where it went")
    ax.legend()
    fig.tight_layout()
    return fig
