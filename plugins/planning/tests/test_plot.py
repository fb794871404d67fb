"""The figures draw what they claim: walls, the A* path, one arrow per pose, GP curves."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from qdframe_planning.arena import arena_from_dict  # noqa: E402
from qdframe_planning.bo import SwingHeightBO  # noqa: E402
from qdframe_planning.mcts import MCTSConfig, MCTSPlanner  # noqa: E402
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
