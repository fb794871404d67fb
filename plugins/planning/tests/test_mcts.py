"""MCTS: progressive widening counts, rewards and discount, collisions, guidance, a known optimum."""

import math

import numpy as np
import pytest

from qdframe_planning.maps.arena import arena_from_dict
from qdframe_planning.search.guide import AStarGuide
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner, wrap_angle
from qdframe_planning.search.exhaustive import shortest_first_moves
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


# --- the planner's rules, one at a time, against values written out here -------------------------
def test_config_bounds_and_messages():
    ok = [dict(iterations=1, rollout_depth=0, candidates=1), dict(discount=1.0, alpha=1.0),
          dict(expansion="uniform", leaf="astar")]
    for kw in ok:
        MCTSConfig(**kw)
    counts = "iterations and candidates must be >= 1, rollout_depth >= 0"
    unit = "discount and alpha must be in (0, 1]"
    bad = [(dict(iterations=0), counts), (dict(rollout_depth=-1), counts), (dict(candidates=0), counts),
           (dict(discount=0.0), unit), (dict(discount=1.01), unit), (dict(alpha=0.0), unit), (dict(alpha=1.5), unit),
           (dict(expansion="greedy"), "expansion must be astar|uniform, leaf rollout|astar: greedy, rollout"),
           (dict(leaf="value"), "expansion must be astar|uniform, leaf rollout|astar: astar, value")]
    for kw, message in bad:
        with pytest.raises(ValueError) as err:
            MCTSConfig(**kw)
        assert str(err.value) == message, kw
    with pytest.raises(ValueError) as err:
        MCTSPlanner(np.zeros((0, 3)), NO_WALLS, OPEN)
    assert str(err.value) == "the repertoire has no actions"


def test_build_and_the_default_robot_radius():
    """build() is the planner of the given arena and config; a planner's walls are inflated by
    0.2 m unless told otherwise. Segments ending exactly on an inflated border, or on a raw wall
    from inside the inflation, collide (t = 1 is inside the segment)."""
    cfg = MCTSConfig(iterations=3, expansion="uniform")
    walls = np.array([[2.0, 0.0, 2.5, 4.0]])
    planner = cfg.build([[0.5, 0.0, 0.0]], walls, OPEN, 0.25)
    assert planner.config is cfg and planner.actions.tolist() == [[0.5, 0.0, 0.0]]
    p0 = np.array([[1.0, 1.0], [1.0, 1.0], [1.875, 1.0], [1.875, 1.0]])
    p1 = np.array([[1.75, 1.0], [1.7, 1.0], [2.0, 1.0], [1.95, 1.0]])
    assert planner.collides(p0, p1).tolist() == [True, False, True, False]
    default = MCTSPlanner([[0.5, 0.0, 0.0]], walls, OPEN)
    assert default.collides(np.array([[1.0, 1.0], [1.0, 1.0]]), np.array([[1.85, 1.0], [1.75, 1.0]])).tolist() == [True, False]


def test_wrap_angle_and_predict_against_the_rotation():
    a = np.array([-math.pi, math.pi, 4.0, -4.0, 7.5, 0.3])
    want = a - 2 * math.pi * np.floor((a + math.pi) / (2 * math.pi))  # into [-pi, pi)
    np.testing.assert_allclose(wrap_angle(a), want, atol=1e-12)
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)
    planner = MCTSPlanner([[2.0, 0.5, 0.4]], NO_WALLS, OPEN)
    x, y, yaw = 1.0, 2.0, 0.7
    want = [x + 2.0 * math.cos(yaw) - 0.5 * math.sin(yaw), y + 2.0 * math.sin(yaw) + 0.5 * math.cos(yaw), yaw + 0.4]
    np.testing.assert_allclose(planner.predict([x, y, yaw], 0), want, atol=1e-12)


def test_the_plan_reports_what_it_did():
    """One action 0.5 m ahead, the goal 1 m ahead: the tree is root -> one child -> the goal child
    (depth 2); the predicted pose is the action's; visits are integers; a goal given as a (1, 2)
    row is the same goal; the time is what the call took."""
    import time

    planner = MCTSPlanner([[0.5, 0.0, 0.0]], NO_WALLS, OPEN, config=MCTSConfig(iterations=30, expansion="uniform"))
    before = time.perf_counter()
    plan = planner.plan([1.0, 1.0, 0.0], [2.0, 1.0], 0.1, rng=0)
    took = time.perf_counter() - before
    assert plan.max_depth == 2 and plan.nodes == 3
    np.testing.assert_allclose(plan.predicted_pose, [1.5, 1.0, 0.0])
    assert plan.root_visits.dtype.kind == "i" and plan.root_actions.dtype.kind == "i"
    assert 0.0 <= plan.seconds <= took
    row = planner.plan([1.0, 1.0, 0.0], np.array([[2.0, 1.0]]), 0.1, rng=0)
    assert row.root_values.tolist() == plan.root_values.tolist() and row.max_depth == 2


def test_landing_exactly_on_the_goal_radius_reaches_it():
    planner = MCTSPlanner([[0.5, 0.0, 0.0]], NO_WALLS, OPEN, config=MCTSConfig(iterations=5, expansion="uniform"))
    plan = planner.plan([1.0, 1.0, 0.0], [2.0, 1.0], 0.5, rng=0)  # lands 0.5 m from the goal
    assert plan.root_values.tolist() == [1000.0] and plan.nodes == 2


class FixedDistance:
    """A guide whose path length to the goal is given (the A* leaf value reads only that)."""

    def __init__(self, d):
        self.d = d

    def distance(self, xy):
        assert len(xy) == 2
        return self.d

    def waypoint(self, xy):
        return np.zeros(2)


@pytest.mark.parametrize("d, discount", [(2.25, 0.9), (0.5, 0.9), (0.1, 0.9), (np.inf, 1.0), (np.inf, 0.9), (1.0, 0.5)])
def test_astar_leaf_value_is_the_documented_estimate(d, discount):
    """leaf="astar": r_goal discount ** (max(moves, 1) - 1), moves = max(d - goal_radius, 0) / stride,
    stride the 90th percentile of the displacement lengths (nine 0.5 m steps, (0.3, 0.4), and one of
    1.3 m); 0 when the goal is unreachable. One iteration: the root's child is worth discount x it."""
    actions = np.array([[0.3, 0.4, 1.0]] * 9 + [[1.2, 0.5, 0.0]])
    lengths = np.hypot(actions[:, 0], actions[:, 1])
    stride = np.quantile(lengths, 0.9)
    assert stride == pytest.approx(0.5 + 0.1 * 0.8)  # linear interpolation between the 9th and 10th of 10
    cfg = MCTSConfig(iterations=1, expansion="uniform", leaf="astar", discount=discount)
    planner = MCTSPlanner(actions, NO_WALLS, (-50, -50, 50, 50), config=cfg)
    moves = max(d - 0.25, 0.0) / stride
    leaf = 1000.0 * discount ** (max(moves, 1.0) - 1.0) if math.isfinite(moves) else 0.0
    plan = planner.plan([0.0, 0.0, 0.0], [30.0, 0.0], 0.25, rng=0, guide=FixedDistance(d))
    assert plan.root_values[0] == pytest.approx(discount * leaf)
    # uniform expansion with an A* leaf: the guide's waypoint does not choose the actions
    firsts = {MCTSPlanner(np.eye(3) * 0.3, NO_WALLS, OPEN, config=cfg).plan(
        [2.0, 2.0, 0.0], [3.5, 3.5], 0.1, rng=seed, guide=FixedDistance(1.0)).root_actions[0] for seed in range(12)}
    assert len(firsts) > 1


def test_guided_expansion_never_repeats_an_action_even_with_one_candidate():
    """candidates=1: the one sampled action is taken unless already tried (then the untried nearest
    the waypoint); a root child per action at most, whatever the draws."""
    actions = np.array([[0.3, 0.0, 0.0], [0.0, 0.3, 0.0], [-0.3, 0.0, 0.0], [0.0, -0.3, 0.0]])
    cfg = MCTSConfig(iterations=16, alpha=1.0, candidates=1, expansion="astar")
    planner = MCTSPlanner(actions, NO_WALLS, OPEN, config=cfg)
    for seed in range(20):
        plan = planner.plan([2.0, 2.0, 0.0], [3.9, 3.9], 0.05, rng=seed, guide=FixedWaypoint([2.0, 2.5]))
        assert len(set(plan.root_actions.tolist())) == len(plan.root_actions) == 4


@pytest.mark.parametrize("pose, waypoint, best", [([0.5, 2.0, 0.0], [0.5, 1.1], 2), ([2.0, 0.5, math.pi / 2], [3.0, 0.6], 2),
                                                   ([2.0, 0.5, math.pi / 2], [1.0, 0.6], 1)])
def test_guided_expansion_lands_from_the_pose(pose, waypoint, best):
    """Landings are the pose plus the action's displacement rotated by the yaw: forward (1, 0),
    left (0, 1), right (0, -1) in the robot's frame; the first child is the one landing nearest."""
    actions = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])
    planner = MCTSPlanner(actions, NO_WALLS, OPEN, robot_radius=0.0, config=MCTSConfig(iterations=1, candidates=100))
    plan = planner.plan(pose, [3.9, 3.9], 0.01, rng=0, guide=FixedWaypoint(waypoint))
    assert plan.root_actions.tolist() == [best]


def rollout_by_hand(planner, pose, goal, goal_radius, seed):
    """The rollout's definition, one move at a time: rollout_depth uniform actions (drawn as the
    planner draws them), the first collision or goal ends it, discounted by its move index."""
    cfg = planner.config
    idx = np.random.default_rng(seed).integers(len(planner.actions), size=cfg.rollout_depth)
    p = np.asarray(pose, dtype=float)
    for t, a in enumerate(idx):
        new = planner.predict(p, int(a))
        if planner.collides(p[None, :2], new[None, :2])[0]:
            return cfg.r_collision * cfg.discount ** t
        if math.hypot(new[0] - goal[0], new[1] - goal[1]) <= goal_radius:
            return cfg.r_goal * cfg.discount ** t
        p = new
    return 0.0


def test_rollouts_follow_their_definition():
    """Turning actions (so headings compound), walls, exact goal-radius landings, and rollouts
    that meet nothing (worth 0)."""
    square = MCTSPlanner([[1.0, 0.0, math.pi / 2]], NO_WALLS, (-5, -5, 5, 5),
                         config=MCTSConfig(rollout_depth=6, discount=0.5))
    # a unit square: (1, 0), (1, 1), (0, 1), ... from the origin facing +x; from facing +y: (0, 1), (-1, 1), ...
    assert square._rollout([0.0, 0.0, 0.0], [0.0, 1.0], 0.01, np.random.default_rng(0)) == pytest.approx(1000.0 * 0.5 ** 2)
    assert square._rollout([0.0, 0.0, math.pi / 2], [-1.0, 1.0], 0.01, np.random.default_rng(0)) == pytest.approx(1000.0 * 0.5)
    exact = MCTSPlanner([[0.5, 0.0, 0.0]], NO_WALLS, OPEN, config=MCTSConfig(rollout_depth=3, discount=0.5))
    assert exact._rollout([1.0, 1.0, 0.0], [2.0, 1.0], 0.5, np.random.default_rng(0)) == 1000.0  # 0.5 m away: reached
    assert square._rollout([0.0, 0.0, 0.0], [3.0, 3.0], 0.5, np.random.default_rng(0)) == 0.0
    actions = np.array([[0.5, 0.0, 0.6], [0.4, 0.1, -0.9], [0.25, 0.0, 0.0], [0.3, -0.2, 2.0]])
    walls = np.array([[2.0, 1.0, 2.5, 3.0]])
    planner = MCTSPlanner(actions, walls, (0, 0, 4, 4), robot_radius=0.1, config=MCTSConfig(rollout_depth=25, discount=0.9))
    events = set()
    for seed in range(40):
        for pose in ([1.0, 2.0, 0.0], [0.5, 0.5, 1.0]):
            want = rollout_by_hand(planner, pose, [1.5, 2.2], 0.3, seed)
            got = planner._rollout(pose, [1.5, 2.2], 0.3, np.random.default_rng(seed))
            assert got == pytest.approx(want, abs=1e-9)
            events.add(np.sign(want))
    assert events == {-1.0, 0.0, 1.0}  # collisions, goals and neither all occurred
