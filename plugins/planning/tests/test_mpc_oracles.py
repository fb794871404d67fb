"""run_mpc and run_goals against scripted planners, robots and swing policies: every pose, action,
swing value and stop written out by hand, never recomputed with the loop's own code.

The stop rule, recomputed step by step: before each controller, stop when |pose - goal| <= radius
(reached); stop when no grid path is left (unreachable); else plan, execute the planned controller,
record it. After max_steps controllers the episode is "step_cap" unless the last pose is within the
radius.
"""

import time
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.sparse import lil_matrix
from scipy.sparse.csgraph import dijkstra

from qdframe_planning.maps.grid import OccupancyGrid
from qdframe_planning.mpc import run_goals, run_mpc

OPEN = OccupancyGrid(np.zeros((10, 10), dtype=bool), (0.0, 0.0, 10.0, 10.0))  # 1 m cells, no wall


class Planner:
    """Returns the scripted actions in order; records the pose, goal, radius, rng and guide of each call."""

    def __init__(self, actions, predictions=None, draw=False, sleep=0.0):
        self.actions, self.predictions = list(actions), predictions
        self.calls, self.draws, self.draw, self.sleep = [], [], draw, sleep

    def plan(self, pose, goal, goal_radius, rng, guide):
        self.calls.append(SimpleNamespace(pose=np.array(pose), goal=np.array(goal), dtypes=(pose.dtype, goal.dtype),
                                          radius=goal_radius, rng=rng, guide=guide))
        if self.draw:
            self.draws.append(rng.random())
        if self.sleep:
            time.sleep(self.sleep)
        i = len(self.calls) - 1
        predicted = self.predictions[i] if self.predictions is not None else np.array([-1.0, -2.0, -3.0])
        return SimpleNamespace(action=self.actions[i % len(self.actions)], predicted_pose=predicted)


class Learner(Planner):
    """A planner with observe(action, before, after), as rte.py's."""

    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.observed = []

    def observe(self, action, before, after):
        self.observed.append((action, np.array(before), np.array(after)))


class Robot:
    """Reports the scripted results in order (pose, collisions[, energy]); records (action, x)."""

    def __init__(self, results):
        self.results, self.calls = list(results), []

    def __call__(self, action, x):
        self.calls.append((action, x))
        return self.results[len(self.calls) - 1]


class Swing:
    """Suggests the scripted x values in order; records observe(x, collisions)."""

    def __init__(self, xs):
        self.xs, self.observed, self.n = list(xs), [], 0

    def suggest(self):
        self.n += 1
        return self.xs[self.n - 1]

    def observe(self, x, collisions):
        self.observed.append((x, collisions))


def test_stops_at_the_first_pose_within_the_goal_radius_boundary_included():
    # goal (5, 5), radius 0.5: the distances after each controller are 3, 1, 0.5 (exactly: stop), 0
    poses = [(2.0, 5.0, 0.1), (4.0, 5.0, 0.2), (4.5, 5.0, 0.3), (5.0, 5.0, 0.4)]
    robot = Robot([(np.array(p), 0) for p in poses])
    planner = Planner([4, 1, 3, 2])
    ep = run_mpc(planner, OPEN, (0.0, 5.0, 0.0), (5.0, 5.0), 0.5, robot, swing="max_swing", max_steps=10)
    assert ep.status == "reached" and ep.message == "goal reached in 3 controllers"
    assert len(ep.steps) == 3 and len(robot.calls) == 3 and len(planner.calls) == 3
    np.testing.assert_array_equal(ep.poses, [(0.0, 5.0, 0.0)] + poses[:3])
    # each plan starts from the pose the robot reported last, towards the same goal and radius
    np.testing.assert_array_equal([c.pose for c in planner.calls], [(0.0, 5.0, 0.0)] + poses[:2])
    for c in planner.calls:
        np.testing.assert_array_equal(c.goal, (5.0, 5.0))
        assert c.radius == 0.5
        # the A* guide towards this goal on this grid, and one generator for the whole episode
        assert c.guide.grid is OPEN and c.rng is planner.calls[0].rng
        np.testing.assert_array_equal(c.guide.goal, (5.0, 5.0))
        np.testing.assert_array_equal(c.guide.waypoint((4.5, 5.5)), (5.0, 5.0))  # one cell from the goal's


def test_a_start_within_the_radius_runs_no_controller():
    robot, planner = Robot([]), Planner([0])
    ep = run_mpc(planner, OPEN, (5.0, 5.5, 1.0), (5.0, 5.0), 0.5, robot, max_steps=10)  # distance 0.5
    assert ep.status == "reached" and ep.message == "goal reached in 0 controllers"
    assert not ep.steps and not robot.calls and not planner.calls
    np.testing.assert_array_equal(ep.poses, [(5.0, 5.5, 1.0)])


def test_the_step_cap_counts_controllers_and_the_last_one_may_still_reach():
    far = [(np.array([1.0 + i, 1.0, 0.0]), 0) for i in range(6)]  # never within 0.5 of (9, 9)
    robot = Robot(far)
    ep = run_mpc(Planner([0]), OPEN, (0.5, 1.0, 0.0), (9.0, 9.0), 0.5, robot, swing="max_swing", max_steps=4)
    assert ep.status == "step_cap" and ep.message == "goal not reached in 4 controllers"
    assert len(ep.steps) == 4 and len(robot.calls) == 4
    # the fourth (last allowed) controller lands on the goal: reached, not step_cap
    robot = Robot(far[:3] + [(np.array([9.0, 9.2, 0.0]), 0)])
    ep = run_mpc(Planner([0]), OPEN, (0.5, 1.0, 0.0), (9.0, 9.0), 0.5, robot, swing="max_swing", max_steps=4)
    assert ep.status == "reached" and ep.message == "goal reached in 4 controllers" and len(ep.steps) == 4
    # no controller at all allowed: the start is all there is
    ep = run_mpc(Planner([0]), OPEN, (0.5, 1.0, 0.0), (9.0, 9.0), 0.5, Robot([]), max_steps=0)
    assert ep.status == "step_cap" and ep.message == "goal not reached in 0 controllers" and not ep.steps


def test_the_planned_controller_is_executed_with_the_suggested_swing_and_recorded():
    poses = [(1.0, 1.0, 0.5), (2.0, 1.0, -0.5), (3.0, 2.0, 3.0)]
    robot = Robot([(np.array(poses[0]), 2, 0.7), (np.array(poses[1]), 0), (np.array(poses[2]), 1, None)])
    predictions = [np.array([1.1, 0.9, 0.4]), np.array([2.2, 1.1, -0.4]), np.array([3.3, 2.2, 2.9])]
    planner, swing = Learner([7, 2, 5], predictions), Swing([0.1, 0.25, 0.4])
    ep = run_mpc(planner, OPEN, (0.5, 0.5, 0.0), (8.5, 8.5), 0.5, robot, swing=swing, max_steps=3)
    assert robot.calls == [(7, 0.1), (2, 0.25), (5, 0.4)]
    assert [s.action for s in ep.steps] == [7, 2, 5]
    assert [s.swing_x for s in ep.steps] == [0.1, 0.25, 0.4]
    assert [s.collisions for s in ep.steps] == [2, 0, 1] and ep.collisions == 3
    # the robot's energy when it reports one, else the thesis's 1 - x
    assert [s.energy for s in ep.steps] == pytest.approx([0.7, 0.75, 0.6])
    assert ep.energy == pytest.approx(0.7 + 0.75 + 0.6)
    for step, p, pred in zip(ep.steps, poses, predictions):
        np.testing.assert_array_equal(step.pose, p)
        np.testing.assert_array_equal(step.predicted_pose, pred)
    np.testing.assert_array_equal(ep.swing, [0.1, 0.25, 0.4])
    assert swing.observed == [(0.1, 2), (0.25, 0), (0.4, 1)]
    # the planner learns each controller's move: world poses before and after it
    befores = [(0.5, 0.5, 0.0)] + poses[:2]
    assert [a for a, _, _ in planner.observed] == [7, 2, 5]
    for (_, before, after), b, a in zip(planner.observed, befores, poses):
        np.testing.assert_array_equal(before, b)
        np.testing.assert_array_equal(after, a)


ROOM = np.zeros((10, 10), dtype=bool)
ROOM[6, 6:9] = ROOM[8, 6:9] = ROOM[6:9, 6] = ROOM[6:9, 8] = True  # a closed ring around cell (7, 7)


def test_a_pose_with_no_grid_path_left_ends_the_episode_before_planning_again():
    grid = OccupancyGrid(ROOM, (0.0, 0.0, 10.0, 10.0))
    robot = Robot([(np.array([2.5, 2.5, 0.0]), 0), (np.array([7.5, 7.5, 0.0]), 1), (np.array([0.5, 0.5, 0.0]), 0)])
    planner = Planner([3])
    ep = run_mpc(planner, grid, (0.5, 2.5, 0.0), (0.5, 9.5), 0.3, robot, swing="max_swing", max_steps=5)
    assert ep.status == "unreachable"
    assert ep.message == "no grid path to the goal from (7.5, 7.5) where the robot ended"
    assert len(ep.steps) == 2 and len(planner.calls) == 2 and len(robot.calls) == 2
    np.testing.assert_array_equal(ep.poses[-1], (7.5, 7.5, 0.0))


def test_an_episode_that_cannot_start_keeps_its_start_and_goal():
    grid = OccupancyGrid(ROOM, (0.0, 0.0, 10.0, 10.0))
    for goal, words in (((6.5, 6.5), "lies in a blocked cell of the 10x10 grid"),  # a wall cell
                        ((7.5, 7.5), "no path from (0.5, 2.5) to goal (7.5, 7.5): A* found none")):
        robot, planner = Robot([]), Planner([0])
        ep = run_mpc(planner, grid, [0.5, 2.5, 0.25], goal, 0.3, robot)
        assert ep.status == "unreachable" and words in ep.message
        assert ep.astar_path is None and not ep.steps and not robot.calls and not planner.calls
        np.testing.assert_array_equal(ep.start, (0.5, 2.5, 0.25))
        np.testing.assert_array_equal(ep.goal, goal)
        np.testing.assert_array_equal(ep.poses, [(0.5, 2.5, 0.25)])


# 1 m wide, 0.1 m tall cells: a column move costs 1 m, a row move 0.1 m. From cell (3, 2) to (1, 4) the
# fewest moves go left round the block at (2, 2) (4.2 m); the shortest path in metres goes down and
# right (2.4 m). The path kept must be the shortest in metres.
FLAT = np.array([[0, 1, 1, 1, 1],
                 [0, 0, 0, 0, 0],
                 [0, 0, 1, 0, 0],
                 [0, 0, 0, 1, 0],
                 [0, 0, 0, 0, 0]], dtype=bool)


def metric_optimum(blocked, start, goal, cell_size):
    """Brute force: Dijkstra (scipy) on the graph of the 8 moves between free cells, no corner cutting."""
    rows, cols = blocked.shape
    g = lil_matrix((rows * cols, rows * cols))
    for r in range(rows):
        for c in range(cols):
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    nr, nc = r + dr, c + dc
                    if (dr, dc) == (0, 0) or not (0 <= nr < rows and 0 <= nc < cols):
                        continue
                    if blocked[r, c] or blocked[nr, nc] or (dr and dc and (blocked[r, nc] or blocked[nr, c])):
                        continue
                    g[r * cols + c, nr * cols + nc] = np.hypot(dc * cell_size[0], dr * cell_size[1])
    return dijkstra(g.tocsr(), indices=start[0] * cols + start[1])[goal[0] * cols + goal[1]]


def test_the_recorded_a_star_path_is_the_shortest_in_metres_on_non_square_cells():
    grid = OccupancyGrid(FLAT, (0.0, 0.0, 5.0, 0.5))
    assert grid.cell_size == (1.0, 0.1)
    best = metric_optimum(FLAT, (3, 2), (1, 4), (1.0, 0.1))
    assert best == pytest.approx(2.4)
    ep = run_mpc(Planner([0]), grid, (2.5, 0.35, 0.0), (4.5, 0.15), 0.01, Robot([(np.array([4.5, 0.15, 0.0]), 0)]),
                 max_steps=1)
    path = ep.astar_path
    np.testing.assert_allclose(path[0], (2.5, 0.35))
    np.testing.assert_allclose(path[-1], (4.5, 0.15))
    assert np.hypot(*np.diff(path, axis=0).T).sum() == pytest.approx(best)


def test_inputs_of_any_shape_and_integer_values_become_float_poses():
    """The start, goal and robot poses are read as 3, 2 and 3 floats whatever their shape: the plan's
    results.json writes them with tolist(), so integers would come out as 1 instead of 1.0."""
    robot = Robot([([[2, 1, 0]], 0), (np.array([[4], [1], [1]]), 0)])
    planner = Learner([1, 0])
    ep = run_mpc(planner, OPEN, [[1, 1, 0]], [[4, 1]], 0.5, robot, swing="max_swing", max_steps=5)
    assert ep.status == "reached" and len(ep.steps) == 2
    for value, shape in ((ep.start, (3,)), (ep.goal, (2,)), (ep.steps[0].pose, (3,)), (ep.steps[1].pose, (3,))):
        assert value.shape == shape and all(type(v) is float for v in value.tolist())
    np.testing.assert_array_equal(ep.poses, [(1.0, 1.0, 0.0), (2.0, 1.0, 0.0), (4.0, 1.0, 1.0)])
    assert [c.dtypes for c in planner.calls] == [(np.float64, np.float64)] * 2
    for _, before, after in planner.observed:
        assert before.dtype == after.dtype == np.float64 and before.shape == after.shape == (3,)
    # an integer start or goal that cannot start an episode is still recorded as floats
    grid = OccupancyGrid(ROOM, (0.0, 0.0, 10.0, 10.0))
    for goal in ([[6, 6]], [[7, 7]]):  # a wall cell; the closed room
        ep = run_mpc(planner, grid, [[0, 2, 0]], goal, 0.3, Robot([]))
        assert ep.status == "unreachable"
        assert all(type(v) is float for v in ep.start.tolist() + ep.goal.tolist())
        assert ep.start.shape == (3,) and ep.goal.shape == (2,)


def test_plan_seconds_is_the_planners_own_time():
    planner = Planner([0], sleep=0.05)
    robot = Robot([(np.array([2.0 + i, 1.0, 0.0]), 0) for i in range(2)])
    t = time.perf_counter()
    ep = run_mpc(planner, OPEN, (1.0, 1.0, 0.0), (9.0, 9.0), 0.5, robot, swing="max_swing", max_steps=2)
    wall = time.perf_counter() - t
    assert len(ep.steps) == 2
    assert all(s.plan_seconds >= 0.05 for s in ep.steps)
    assert sum(s.plan_seconds for s in ep.steps) <= wall


def test_the_default_seed_is_0_and_run_goals_passes_one_stream_through_its_episodes():
    robot = Robot([(np.array([2.0, 1.0, 0.0]), 0), (np.array([3.0, 1.0, 0.0]), 0)] * 3)
    default, zero = Planner([0], draw=True), Planner([0], draw=True)
    run_mpc(default, OPEN, (1.0, 1.0, 0.0), (9.0, 9.0), 0.5, robot, swing="max_swing", max_steps=2)
    run_mpc(zero, OPEN, (1.0, 1.0, 0.0), (9.0, 9.0), 0.5, robot, swing="max_swing", max_steps=2, seed=0)
    assert default.draws == zero.draws == np.random.default_rng(0).random(2).tolist()
    # two goals, two controllers each: the four draws are the first four of default_rng(0), in order
    robot = Robot([(np.array(p), 0) for p in ((2.0, 1.0, 0.0), (3.0, 1.0, 0.0), (3.0, 3.0, 0.0), (3.0, 5.0, 0.0))])
    planner = Planner([0], draw=True)
    episodes = run_goals(planner, OPEN, (1.0, 1.0, 0.0), [(3.0, 1.0), (3.0, 5.0)], 0.5, robot, swing="max_swing",
                         max_steps=3)
    assert [e.status for e in episodes] == ["reached", "reached"]
    assert planner.draws == np.random.default_rng(0).random(4).tolist()
    robot.calls.clear()
    again = Planner([0], draw=True)
    run_goals(again, OPEN, (1.0, 1.0, 0.0), [(3.0, 1.0), (3.0, 5.0)], 0.5, robot, swing="max_swing", max_steps=3,
              seed=7)
    assert again.draws == np.random.default_rng(7).random(4).tolist()


def test_run_goals_starts_each_goal_where_the_last_ended_with_one_swing_policy():
    # goal 1 reached in 2 controllers, goal 2 hits the step cap (2), goal 3 reached in 1
    results = [((2.0, 1.0, 0.5), 1), ((3.0, 1.2, 0.6), 0),
               ((3.0, 2.0, 0.7), 0), ((3.0, 3.0, 0.8), 2),
               ((1.0, 3.0, 0.9), 0)]
    robot = Robot([(np.array(p), k) for p, k in results])
    swing = Swing([0.0, 0.1, 0.2, 0.3, 0.4])
    planner = Planner([6, 5, 4, 3, 2])
    episodes = run_goals(planner, OPEN, [[1, 1, 0]], [[3, 1], [3, 6], [1, 3]], 0.5, robot, swing=swing,
                         max_steps=2)
    assert [e.status for e in episodes] == ["reached", "step_cap", "reached"]
    assert [len(e.steps) for e in episodes] == [2, 2, 1]
    np.testing.assert_array_equal([e.start for e in episodes], [(1.0, 1.0, 0.0), (3.0, 1.2, 0.6), (3.0, 3.0, 0.8)])
    np.testing.assert_array_equal([e.goal for e in episodes], [(3.0, 1.0), (3.0, 6.0), (1.0, 3.0)])
    assert robot.calls == [(6, 0.0), (5, 0.1), (4, 0.2), (3, 0.3), (2, 0.4)]
    assert swing.observed == [(0.0, 1), (0.1, 0), (0.2, 0), (0.3, 2), (0.4, 0)]
    np.testing.assert_array_equal([c.pose for c in planner.calls], [(1.0, 1.0, 0.0), (2.0, 1.0, 0.5),
                                                                     (3.0, 1.2, 0.6), (3.0, 2.0, 0.7),
                                                                     (3.0, 3.0, 0.8)])
    np.testing.assert_array_equal([c.goal for c in planner.calls], [(3, 1), (3, 1), (3, 6), (3, 6), (1, 3)])
