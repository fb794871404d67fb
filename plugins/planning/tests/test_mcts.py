"""MCTS: progressive widening counts, rewards and discount, collisions, guidance, a known optimum."""

import math

import numpy as np
import pytest

from qdframe_planning.arena import arena_from_dict
from qdframe_planning.guide import AStarGuide
from qdframe_planning.mcts import MCTSConfig, MCTSPlanner, wrap_angle
from qdframe_planning.reference import shortest_first_moves
from qdframe_planning.synthetic import arc_repertoire

OPEN = (0.0, 0.0, 4.0, 4.0)
NO_WALLS = np.zeros((0, 4))


def expected_children(iterations, alpha):
    """Root children under simple progressive widening: the root has k visits at iteration k."""
    c = 0
    for n in range(iterations):
        if n == 0 or n**alpha > c:
            c += 1
    return c


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.7])
def test_progressive_widening_counts(alpha):
    planner = MCTSPlanner(arc_repertoire(3000, 1), NO_WALLS, (0, 0, 20, 20),
                          config=MCTSConfig(iterations=400, alpha=alpha, expansion="uniform"))
    plan = planner.plan([10, 10, 0], [19, 19], 0.25, rng=0)
    k = len(plan.root_actions)
    assert k == expected_children(400, alpha)
    assert abs(k - 400**alpha) <= 1.5  # grows like N ** alpha
    assert len(set(plan.root_actions.tolist())) == k  # never the same action twice
    assert plan.root_visits.sum() == 400  # every iteration passes through one root child


def test_predict_rotates_the_displacement_by_yaw():
    planner = MCTSPlanner([[1.0, 0.5, 0.3]], NO_WALLS, OPEN)
    np.testing.assert_allclose(planner.predict([1.0, 1.0, math.pi / 2], 0), [0.5, 2.0, math.pi / 2 + 0.3])
    assert planner.predict([0, 0, 3.0], 0)[2] == pytest.approx(wrap_angle(3.3))


@pytest.mark.parametrize("discount", [0.9, 0.5])
def test_goal_reward_is_discounted(discount):
    # one action, 0.5 m forward; the goal is 1 m ahead: reached on the second move
    planner = MCTSPlanner([[0.5, 0.0, 0.0]], NO_WALLS, OPEN,
                          config=MCTSConfig(iterations=50, discount=discount, r_goal=1000.0, expansion="uniform"))
    plan = planner.plan([1.0, 1.0, 0.0], [2.0, 1.0], 0.1, rng=0)
    assert plan.action == 0 and plan.root_visits.tolist() == [50]
    assert plan.root_values[0] == pytest.approx(discount * 1000.0)


def test_collision_reward_and_configurable_values():
    walls = np.array([[1.6, 0.0, 1.8, 4.0]])
    cfg = MCTSConfig(iterations=20, r_collision=-7.0, expansion="uniform")
    planner = MCTSPlanner([[0.5, 0.0, 0.0]], walls, OPEN, robot_radius=0.2, config=cfg)
    plan = planner.plan([1.0, 1.0, 0.0], [3.0, 1.0], 0.1, rng=0)
    assert plan.root_values[0] == pytest.approx(-7.0)  # hits the inflated wall (x >= 1.4): terminal
    assert plan.nodes == 2


def test_collision_checks():
    walls = np.array([[1.9, 0.0, 2.1, 3.0]])  # a thin wall
    p = MCTSPlanner(np.zeros((1, 3)), walls, OPEN, robot_radius=0.2)
    p0 = np.array([[1.0, 1.0], [1.0, 1.0], [1.0, 3.5], [3.0, 1.0], [1.75, 1.0], [1.75, 1.0], [0.5, 0.5]])
    p1 = np.array([[3.0, 1.0], [1.6, 1.0], [3.0, 3.5], [3.0, 2.0], [1.0, 1.0], [2.5, 1.0], [0.1, 0.5]])
    # crosses the wall; stops short of the inflation; passes above it (3.5 > 3.0 + 0.2); clear;
    # starts inside the inflation and moves away (allowed); starts there and crosses the wall; leaves
    # the arena shrunk by the radius (x < 0.2)
    assert p.collides(p0, p1).tolist() == [True, False, False, False, False, True, True]


def test_deterministic_given_a_seed():
    arena = arena_from_dict({"size": [8, 8], "walls": [{"min": [3.8, 0], "max": [4.2, 5.5]}],
                             "start": [1, 1, 0], "goals": [[7, 1]]})
    guide = AStarGuide(arena.occupancy(), arena.goals[0])
    planner = MCTSPlanner(arc_repertoire(2000, 0), arena.walls, arena.bounds, config=MCTSConfig(iterations=300))
    a = planner.plan(arena.start, arena.goals[0], 0.25, rng=5, guide=guide)
    b = planner.plan(arena.start, arena.goals[0], 0.25, rng=np.random.default_rng(5), guide=guide)
    c = planner.plan(arena.start, arena.goals[0], 0.25, rng=6, guide=guide)
    assert a.action == b.action
    np.testing.assert_array_equal(a.root_actions, b.root_actions)
    np.testing.assert_array_equal(a.root_visits, b.root_visits)
    assert not np.array_equal(a.root_actions, c.root_actions)


class FixedWaypoint:
    def __init__(self, xy):
        self.xy = np.asarray(xy, dtype=float)

    def waypoint(self, xy):
        return self.xy


def test_guided_expansion_takes_the_action_nearest_the_waypoint_outside_walls():
    walls = np.array([[1.2, 0.9, 1.4, 1.1]])
    # from (0, 1) facing +x: lands at (1.25, 1) in the wall, (1.0, 1.3), (0.5, 1.0), (0.2, 0.2)
    actions = np.array([[1.25, 0.0, 0.0], [1.0, 0.3, 0.0], [0.5, 0.0, 0.0], [0.2, -0.8, 0.0]])
    planner = MCTSPlanner(actions, walls, OPEN, robot_radius=0.0,
                          config=MCTSConfig(iterations=1, candidates=200))
    plan = planner.plan([0.0, 1.0, 0.0], [3.0, 3.0], 0.1, rng=0, guide=FixedWaypoint([1.3, 1.0]))
    assert plan.root_actions.tolist() == [1]
    with pytest.raises(ValueError, match="need an AStarGuide"):
        planner.plan([0.0, 1.0, 0.0], [3.0, 3.0], 0.1, rng=0)


def known_problem(wall, start, goal):
    """8 moves of 0.5 m (no turning) in a 3 x 3 m room with one wall; robot radius 0.1, goal radius 0.25."""
    angles = np.arange(8) * np.pi / 4
    actions = np.column_stack([0.5 * np.cos(angles), 0.5 * np.sin(angles), np.zeros(8)])
    planner = MCTSPlanner(actions, np.array([wall]), (0.0, 0.0, 3.0, 3.0), robot_radius=0.1)
    arena = arena_from_dict({"size": [3, 3], "walls": [{"min": wall[:2], "max": wall[2:]}],
                             "start": start, "goals": [goal]})
    guide = AStarGuide(arena.occupancy((12, 12), robot_radius=0.1), goal)
    return planner, np.array(start, dtype=float), np.array(goal, dtype=float), guide


def test_mcts_finds_the_known_optimum():
    # the goal is 1 m to the right behind a wall from y = 0.7 to 1.3: 4 moves over or under it
    planner, start, goal, _ = known_problem([1.4, 0.7, 1.6, 1.3], [1.0, 1.0, 0.0], [2.0, 1.0])
    depth, best = shortest_first_moves(planner, start, goal, 0.25)
    assert depth == 4 and best == {2, 6}  # straight up or down; straight right (0) hits the wall
    planner.config = MCTSConfig(iterations=1000, expansion="uniform")
    for seed in range(5):
        assert planner.plan(start, goal, 0.25, rng=seed).action in best


def test_astar_guidance_solves_the_deceptive_problem():
    # wall from y = 0.5 to 2.0, start level with its lower part: going down (5 moves) beats going up
    planner, start, goal, guide = known_problem([1.4, 0.5, 1.6, 2.0], [1.0, 1.0, 0.0], [2.0, 1.0])
    depth, best = shortest_first_moves(planner, start, goal, 0.25)
    assert depth == 5 and best == {5, 6}
    planner.config = MCTSConfig(iterations=1000, expansion="astar")
    guided = [planner.plan(start, goal, 0.25, rng=seed, guide=guide).action in best for seed in range(10)]
    planner.config = MCTSConfig(iterations=1000, expansion="uniform")
    blind = [planner.plan(start, goal, 0.25, rng=seed).action in best for seed in range(10)]
    assert all(guided) and sum(blind) <= 5


def test_reference_search_refuses_what_it_cannot_solve():
    planner, start, goal, _ = known_problem([1.4, 0.7, 1.6, 1.3], [1.0, 1.0, 0.0], [2.0, 1.0])
    with pytest.raises(ValueError, match="no sequence of at most 2 moves"):
        shortest_first_moves(planner, start, goal, 0.25, max_depth=2)
    turning = MCTSPlanner([[0.5, 0.0, 0.1]], NO_WALLS, OPEN)
    with pytest.raises(ValueError, match="do not turn"):
        shortest_first_moves(turning, start, goal, 0.25)


def test_kinematic_executor_blocks_moves_by_the_planner_rule():
    from qdframe_planning.synthetic import KinematicExecutor

    walls = np.array([[1.9, 0.0, 2.1, 3.0]])
    actions = np.array([[1.0, 0.0, 0.0], [-0.5, 0.0, 0.0]])
    planner = MCTSPlanner(actions, walls, OPEN, robot_radius=0.2)
    for start in ([1.0, 1.0, 0.0], [1.75, 1.0, 0.0], [0.3, 1.0, 0.0], [3.0, 1.0, 0.0]):
        for a in (0, 1):
            ex = KinematicExecutor(actions, walls, start, bounds=OPEN, robot_radius=0.2, noise=(0.0, 0.0))
            pose, collisions = ex(a, 0.0)
            predicted = planner.predict(start, a)
            expected = bool(planner.collides(np.array([start[:2]]), predicted[None, :2])[0])
            assert collisions == int(expected)
            np.testing.assert_allclose(pose, start if expected else predicted)
