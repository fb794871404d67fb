"""The MPC loop with a kinematic executor: near goal, around a wall, unreachable goals, swing policies."""

import numpy as np
import pytest

from qdframe_planning.maps.arena import arena_from_dict
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner
from qdframe_planning.mpc import run_goals, run_mpc
from qdframe_planning.adapt.adaptations import FixedSwing, make_swing_policy
from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire

ACTIONS = arc_repertoire(1500, seed=0)


def setup(arena_dict, iterations=500, noise=(0.03, 0.03), seed=0, terrain=False, **cfg):
    arena = arena_from_dict(arena_dict)
    planner = MCTSPlanner(ACTIONS, arena.walls, arena.bounds, robot_radius=0.2,
                          config=MCTSConfig(iterations=iterations, **cfg))
    executor = KinematicExecutor(ACTIONS, arena.walls, arena.start, bounds=arena.bounds, noise=noise, seed=seed,
                                 terrain=arena.terrain_obstacles() if terrain else None)
    return arena, planner, executor


WALL = {"size": [8, 8], "walls": [{"min": [3.8, 0.0], "max": [4.2, 5.5]}], "start": [1.0, 1.0, 0.0],
        "goals": [[7.0, 1.0]]}


def test_reaches_a_near_goal_and_records_the_trajectory():
    arena, planner, executor = setup({"size": [4, 4], "start": [1.0, 1.0, 0.0], "goals": [[2.5, 2.0]]})
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, executor,
                 swing="min_swing", max_steps=10, seed=0)
    assert ep.status == "reached", ep.message
    assert 1 <= len(ep.steps) <= 4
    assert np.hypot(*(ep.poses[-1, :2] - arena.goals[0])) <= arena.goal_radius
    assert ep.poses.shape == (len(ep.steps) + 1, 3)
    np.testing.assert_allclose(ep.poses[-1], executor.pose)
    assert ep.swing.tolist() == [0.4] * len(ep.steps) and ep.energy == pytest.approx(0.6 * len(ep.steps))
    # the executed pose is the prediction plus a little noise
    errors = [np.hypot(*(s.pose[:2] - s.predicted_pose[:2])) for s in ep.steps]
    assert max(errors) < 0.2


def test_goes_around_a_wall_with_and_without_a_star_expansion():
    for expansion, leaf in (("astar", "rollout"), ("uniform", "astar")):
        arena, planner, executor = setup(WALL, expansion=expansion, leaf=leaf)
        ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, executor,
                     swing="max_swing", max_steps=30, seed=1)
        assert ep.status == "reached", (expansion, leaf, ep.message)
        ys = ep.poses[:, 1]
        xs = ep.poses[:, 0]
        crossing = (xs[:-1] < 4.0) != (xs[1:] < 4.0)
        assert crossing.any() and (ys[1:][crossing] > 5.5).all()  # crossed x = 4 above the wall only
        assert ep.collisions <= 1
        assert ep.astar_path is not None and ep.astar_path[:, 1].max() > 5.5


def test_blind_search_with_rollouts_does_not_get_round_the_wall_in_time():
    arena, planner, executor = setup(WALL, expansion="uniform", leaf="rollout")
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, executor,
                 swing="max_swing", max_steps=12, seed=1)
    assert ep.status == "step_cap" and ep.message == "goal not reached in 12 controllers"


def test_unreachable_goal_ends_with_a_message_without_moving():
    closed = {"size": [6, 4], "walls": [{"min": [2.8, 0.0], "max": [3.2, 4.0]}], "start": [1.0, 1.0, 0.0],
              "goals": [[5.0, 1.0]]}
    arena, planner, executor = setup(closed)
    calls = []
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius,
                 lambda a, x: calls.append(a), max_steps=5)
    assert ep.status == "unreachable" and not calls and not ep.steps
    assert ep.message == "no path from (1, 1) to goal (5, 1): A* found none on the 10x10 grid"
    near_wall = dict(closed, walls=[{"min": [2.8, 0.0], "max": [3.2, 2.0]}], goals=[[3.3, 1.0]])
    arena, planner, executor = setup(near_wall)
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, executor)
    assert ep.status == "unreachable" and "goal (3.3, 1) lies in a blocked cell of the 10x10 grid" in ep.message


UNEVEN = {"size": [8, 3], "terrain": [{"min": [2.5, 0.0], "max": [5.5, 3.0], "spacing": 0.1,
                                       "size": [0.04, 0.08], "height": [0.01, 0.07], "seed": 2}],
          "start": [0.6, 1.5, 0.0], "goals": [[7.4, 1.5]]}


def test_bo_raises_the_swing_on_uneven_terrain_only():
    arena, planner, executor = setup(UNEVEN, iterations=300, terrain=True)
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, executor,
                 swing="bo", max_steps=40, seed=0)
    assert ep.status == "reached", ep.message
    start_x = ep.poses[:-1, 0]  # where each controller started
    on_terrain = (start_x > 2.6) & (start_x < 5.0)
    assert ep.swing[0] == 0.4 and on_terrain.sum() >= 3
    assert ep.swing[on_terrain].mean() < 0.33  # higher swing (lower x) on the terrain
    assert ep.swing[start_x < 2.0].mean() > 0.38  # lowest swing on flat ground before it
    assert ep.swing[-1] > ep.swing[on_terrain].min()  # and lower again after it


def test_adaptation_saves_energy_against_max_swing_and_collisions_against_min_swing():
    results = {}
    for policy in ("bo", "min_swing", "max_swing"):
        arena, planner, executor = setup(UNEVEN, iterations=300, terrain=True)
        ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, executor,
                     swing=policy, max_steps=40, seed=0)
        assert ep.status == "reached", (policy, ep.message)
        results[policy] = ep
    bo, low, high = results["bo"], results["min_swing"], results["max_swing"]
    assert high.collisions == 0 and low.collisions > bo.collisions
    assert bo.energy / len(bo.steps) < high.energy / len(high.steps)


def test_swing_policies_by_name():
    assert make_swing_policy("min_swing").suggest() == 0.4
    assert make_swing_policy("max_swing").suggest() == 0.0
    assert make_swing_policy("fixed", value=0.25).suggest() == 0.25
    assert make_swing_policy("bo").suggest() == pytest.approx(0.4)
    with pytest.raises(ValueError, match="unknown swing policy 'best'"):
        make_swing_policy("best")
    with pytest.raises(ValueError, match=r"must be in \[0.0, 0.4\]"):
        FixedSwing(0.5)


def test_run_goals_chains_episodes_and_keeps_the_policy():
    arena, planner, executor = setup({"size": [5, 5], "start": [1.0, 1.0, 0.0],
                                      "goals": [[2.5, 1.5], [2.5, 3.5], [1.0, 3.5]]}, iterations=300)
    bo = make_swing_policy("bo")
    episodes = run_goals(planner, arena.occupancy(), arena.start, arena.goals, arena.goal_radius, executor,
                         swing=bo, max_steps=10, seed=0)
    assert [e.status for e in episodes] == ["reached"] * 3
    for prev, nxt in zip(episodes, episodes[1:]):
        np.testing.assert_array_equal(nxt.start, prev.poses[-1])
    n_steps = sum(len(e.steps) for e in episodes)
    assert len(bo.observations[0]) == min(5, n_steps)


def test_robot_pushed_into_a_closed_room_ends_unreachable():
    # a room closed on all sides at the right; the goal is outside it
    room = {"size": [8, 4], "walls": [{"min": [5.0, 1.0], "max": [7.6, 1.2]}, {"min": [5.0, 2.8], "max": [7.6, 3.0]},
                                      {"min": [5.0, 1.0], "max": [5.2, 3.0]}, {"min": [7.4, 1.0], "max": [7.6, 3.0]}],
            "start": [1.0, 2.0, 0.0], "goals": [[3.0, 2.0]]}
    arena, planner, _ = setup(room, iterations=50)
    teleport = lambda action, x: (np.array([6.3, 2.0, 0.0]), 0)  # noqa: E731 (the robot slips into the room)
    ep = run_mpc(planner, arena.occupancy((16, 8)), arena.start, arena.goals[0], arena.goal_radius, teleport,
                 swing="max_swing", max_steps=5)
    assert ep.status == "unreachable" and len(ep.steps) == 1
    assert ep.message == "no grid path to the goal from (6.3, 2) where the robot ended"


def test_a_non_finite_pose_from_the_executor_is_an_error():
    arena, planner, _ = setup({"size": [4, 4], "start": [1.0, 1.0, 0.0], "goals": [[3.0, 3.0]]}, iterations=20)
    with pytest.raises(ValueError, match="non-finite pose"):
        run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius,
                lambda a, x: (np.array([np.nan, 1.0, 0.0]), 0), swing="max_swing")
