"""The figures draw what they claim: walls, the A* path, one arrow per pose, GP curves."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from qdframe_planning.maps.arena import arena_from_dict  # noqa: E402
from qdframe_planning.adapt.bo import SwingHeightBO  # noqa: E402
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner  # noqa: E402
from qdframe_planning.mpc import run_mpc  # noqa: E402
from qdframe_planning.plot import plot_bo, plot_episode  # noqa: E402
from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire  # noqa: E402


def test_plot_episode_and_bo(tmp_path):
    arena = arena_from_dict({"size": [4, 4], "walls": [{"min": [1.8, 0], "max": [2.2, 2.5]}],
                             "terrain": [{"min": [0, 3.0], "max": [4, 4]}],
                             "start": [0.6, 0.6, 0], "goals": [[3.4, 0.6]]})
    actions = arc_repertoire(500, seed=0)
    planner = MCTSPlanner(actions, arena.walls, arena.bounds, config=MCTSConfig(iterations=200))
    bo = SwingHeightBO()
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius,
                 KinematicExecutor(actions, arena.walls, arena.start), swing=bo, max_steps=6)
    ax = plot_episode(arena, ep)
    rects = [p for p in ax.patches if isinstance(p, Rectangle)]
    assert len(rects) == 1 + 1 + 1  # border, terrain, wall
    assert ax.collections[0].get_offsets().shape == (len(ep.steps) + 1, 2)  # one arrow per pose
    np.testing.assert_allclose(ax.lines[0].get_xydata(), ep.astar_path)
    ax.figure.savefig(tmp_path / "episode.png")
    ax = plot_bo(bo)
    assert len(ax.lines) == 2 and ax.collections[-1].get_offsets().shape == (min(5, len(ep.steps)), 2)
    assert (tmp_path / "episode.png").stat().st_size > 1000


def test_plot_progress_accumulates_energy():
    import matplotlib

    matplotlib.use("Agg")
    from qdframe_planning.mpc import Episode, Step
    from qdframe_planning.plot import plot_progress

    steps = [Step(0, 0.4, np.array([i + 1.0, 0, 0]), np.zeros(3), 0, 0.6, 0.0) for i in range(3)]
    ep = Episode("reached", "", np.zeros(3), np.array([3.0, 0.0]), None, steps)
    fig = plot_progress({"a": [ep]})
    energy = fig.axes[1].lines[0].get_ydata()
    np.testing.assert_allclose(energy, [0, 0.6, 1.2, 1.8])
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), [3, 2, 1, 0])


def test_plot_episodes_says_what_its_marks_mean():
    """Axes in metres, a legend for walls, terrain, the A* path and reached / missed goals, a
    colour bar for the swing parameter whose colours are those of the poses, and a title
    without internal names."""
    from matplotlib.colors import to_rgba

    from qdframe_planning.mpc import Episode, Step
    from qdframe_planning.plot import SWING, display_title, plot_episodes

    arena = arena_from_dict({"size": [4, 4], "walls": [{"min": [1.8, 0], "max": [2.2, 2.5]}],
                             "terrain": [{"min": [0, 3.0], "max": [4, 4]}],
                             "start": [0.6, 0.6, 0], "goals": [[3.4, 0.6], [3.4, 3.4]]})
    steps = [Step(0, x, np.array([1.0 + i, 0.6, 0]), np.zeros(3), 0, 1 - x, 0.0) for i, x in enumerate((0.0, 0.4))]
    reached = Episode("reached", "", np.array([0.6, 0.6, 0]), np.array([3.4, 0.6]),
                      np.array([[0.6, 0.6], [3.4, 0.6]]), steps)
    missed = Episode("max_steps", "", np.array([0.6, 0.6, 0]), np.array([3.4, 3.4]), None, steps)
    ax = plot_episodes(arena, [reached, missed], swing_colours=True)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (m)", "y (m)")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["poses after each controller", "A* path", "wall", "uneven terrain",
                      "goal reached", "goal missed"]
    bar = [a for a in ax.figure.axes if a is not ax][0]
    assert "swing parameter x" in bar.get_xlabel()
    # the poses after the controllers at x = 0 and x = 0.4: the colour bar's two ends
    colours = ax.collections[0].get_facecolors()
    np.testing.assert_allclose(colours[1], to_rgba(SWING(0.0)))
    np.testing.assert_allclose(colours[2], to_rgba(SWING(1.0)))
    assert display_title("planning-wall", "main") == "Planning wall"
    assert display_title("snake-goals", "mcts_astar") == "Snake goals: mcts astar"
