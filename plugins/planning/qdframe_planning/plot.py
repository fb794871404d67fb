"""Thesis-style figures (4.7, 4.9) with matplotlib: an episode on its arena, and the BO model.

The callers choose the backend; these functions only draw on the axes they are given (or a new one).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, Rectangle

from .arena import Arena
from .bo import SwingHeightBO
from .mpc import Episode


def draw_arena(arena: Arena, ax=None):
    """The arena's border, terrain regions (tan) and walls (grey) on ax (a new figure if None)."""
    if ax is None:
        ax = plt.figure(figsize=(6, 6 * arena.height / arena.width)).add_subplot()
    x0, y0, x1, y1 = arena.bounds
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, color="k"))
    for r in arena.terrain:
        ax.add_patch(Rectangle(r.box[:2], r.box[2] - r.box[0], r.box[3] - r.box[1], color="tan", alpha=0.4))
    for w in arena.walls:
        ax.add_patch(Rectangle(w[:2], w[2] - w[0], w[3] - w[1], color="0.4"))
    return ax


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
        blue, orange = np.array([0.12, 0.47, 0.71]), np.array([1.0, 0.5, 0.05])
        t = (0.4 - episode.swing) / 0.4  # 0: lowest swing, 1: highest
        colours += [tuple(blue + (orange - blue) * v) for v in t]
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
    ax.set_xlabel("x (swing height 1 - x)")
    ax.legend(loc="lower left")
    return ax


def plot_episodes(arena: Arena, episodes, ax=None, swing_colours: bool = False, goal_radius: float | None = None):
    """Several episodes on one arena (thesis figure 4.6: one trajectory per goal; 4.7, 4.9a for one).

    Each episode: its poses with heading arrows (coloured by swing height when swing_colours, else one
    colour per episode), its goal circle, and the first episode's A* path (red) when there is one goal.
    """
    ax = draw_arena(arena, ax)
    blue, orange = np.array([0.12, 0.47, 0.71]), np.array([1.0, 0.5, 0.05])
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, ep in enumerate(episodes):
        if ep.astar_path is not None and (len(episodes) == 1 or i == 0 and len(episodes) <= 2):
            ax.plot(*ep.astar_path.T, color="tab:red", lw=1.5, label="A* path")
        poses = ep.poses
        ax.plot(poses[:, 0], poses[:, 1], color="0.6", lw=0.8, zorder=2)
        if swing_colours and ep.steps:
            t = (0.4 - ep.swing) / 0.4
            colours = ["k"] + [tuple(blue + (orange - blue) * v) for v in t]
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
    a.set_ylabel("distance to goal, m")
    b.set_xlabel("controllers executed")
    b.set_ylabel("total energy (1 - x per controller)")
    a.legend()
    b.legend()
    fig.tight_layout()
    return fig
