"""synthetic.py's arc repertoire and kinematic robot against draws and moves written out one by one.

arc_repertoire: end points (dx, dy) are the generator's uniform pairs in [-1, 1]^2 scaled by reach, in
the order drawn, those at least min_distance from the origin kept, the first n of them.
KinematicExecutor: per controller, two normal draws (x, y noise of the move, world frame) then one
(yaw); the move is the action's (dx, dy) rotated by the yaw, written out with cos and sin.
"""

import math

import numpy as np
import pytest

from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire


def wrapped(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def arcs_by_hand(n, seed, reach, min_distance):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        dx, dy = rng.uniform(-1.0, 1.0) * reach[0], rng.uniform(-1.0, 1.0) * reach[1]
        if math.hypot(dx, dy) >= min_distance:
            out.append((dx, dy, wrapped(2 * math.atan2(dy, dx))))
    return np.array(out)


@pytest.mark.parametrize("n, seed, reach, min_distance", [(5, 0, (1.25, 0.8), 0.1), (40, 3, (0.3, 0.2), 0.25),
                                                           (7, 11, (2.0, 1.0), 0.0)])
def test_arc_end_points_are_the_accepted_draws_in_order(n, seed, reach, min_distance):
    got = arc_repertoire(n, seed=seed, reach=reach, min_distance=min_distance)
    np.testing.assert_allclose(got, arcs_by_hand(n, seed, reach, min_distance), rtol=0, atol=1e-12)


def test_arc_repertoire_seed_defaults_to_0():
    np.testing.assert_array_equal(arc_repertoire(20), arc_repertoire(20, seed=0))
    np.testing.assert_allclose(arc_repertoire(20), arcs_by_hand(20, 0, (1.25, 0.8), 0.1), rtol=0, atol=1e-12)


def test_min_distance_is_inclusive(monkeypatch):
    """A reach of 0 puts every end point at distance 0: with min_distance 0 all are kept (at least)."""
    real = np.random.default_rng

    class Bounded:  # fails, rather than hangs, if no draw is ever accepted
        def __init__(self, seed):
            self.g, self.calls = real(seed), 0

        def uniform(self, *args, **kwargs):
            self.calls += 1
            if self.calls > 5:
                raise AssertionError("arc_repertoire keeps drawing: no end point accepted")
            return self.g.uniform(*args, **kwargs)

    monkeypatch.setattr(np.random, "default_rng", Bounded)
    np.testing.assert_array_equal(arc_repertoire(4, seed=1, reach=(0.0, 0.0), min_distance=0.0), np.zeros((4, 3)))


def test_the_noise_is_added_to_the_rotated_move_draw_by_draw():
    actions = np.array([[0.4, 0.1, 0.2], [-0.2, 0.3, -1.0]])
    robot = KinematicExecutor(actions, np.zeros((0, 4)), [1.0, 2.0, 2.5], noise=(0.05, 0.1), seed=7)
    rng = np.random.default_rng(7)
    x, y, yaw = 1.0, 2.0, 2.5
    for a in (0, 1, 1, 0):
        dx, dy, dyaw = actions[a]
        nx, ny = rng.normal(0.0, 0.05), rng.normal(0.0, 0.05)
        nyaw = rng.normal(0.0, 0.1)
        x, y, yaw = (x + math.cos(yaw) * dx - math.sin(yaw) * dy + nx, y + math.sin(yaw) * dx + math.cos(yaw) * dy + ny,
                     wrapped(yaw + dyaw + nyaw))
        pose, hits = robot(a, 0.0)
        assert hits == 0
        np.testing.assert_allclose(pose, [x, y, yaw], rtol=0, atol=1e-12)


def test_a_move_ending_exactly_on_the_wall_touches_it():
    # the robot starts within its 0.5 m radius of the wall (x from 2.0): moving away or along is allowed,
    # but a move whose end is on the wall's face touches the wall itself (segment parameter t = 1)
    wall = np.array([[2.0, 0.0, 3.0, 2.0]])
    actions = np.array([[0.25, 0.0, 0.5], [0.125, 0.0, 0.5]])
    robot = KinematicExecutor(actions, wall, [1.75, 1.0, 0.0], robot_radius=0.5, noise=(0.0, 0.0))
    pose, hits = robot(0, 0.0)
    assert hits == 1 and pose.tolist() == [1.75, 1.0, 0.0]
    pose, hits = robot(1, 0.0)  # stops 0.125 m short of it
    assert hits == 0 and pose.tolist() == [1.875, 1.0, 0.5]


def terrain(*boxes):
    """(centres, half extents) of terrain boxes given as (x, y, half x, half y, height)."""
    b = np.array(boxes, float).reshape(-1, 5)
    return np.column_stack([b[:, :2], b[:, 4] / 2]), np.column_stack([b[:, 2:4], b[:, 4] / 2])


def test_a_box_as_tall_as_the_clearance_is_not_hit():
    # clearance max_clearance * (1 - x) = 0.5 * 0.5 = 0.25 m exactly; a box on the path
    actions = np.array([[1.0, 0.0, 0.0]])

    def hits(height):
        robot = KinematicExecutor(actions, np.zeros((0, 4)), [1.0, 1.0, 0.0], noise=(0.0, 0.0), max_clearance=0.5,
                                  terrain=terrain((1.5, 1.0, 0.05, 0.05, height)))
        return robot(0, 0.5)[1]

    assert hits(0.25) == 0 and hits(0.2500001) == 1 and hits(0.2499999) == 0


def test_a_box_exactly_foot_reach_from_the_path_is_not_within_it():
    """A box is hit when it is closer than foot_reach to the path (the strict rule grid.py's robot
    radius also follows); here its near side is 0.25 m from the path, exactly foot_reach."""
    actions = np.array([[1.0, 0.0, 0.0]])

    def hits(reach):
        robot = KinematicExecutor(actions, np.zeros((0, 4)), [1.0, 1.0, 0.0], noise=(0.0, 0.0), foot_reach=reach,
                                  terrain=terrain((1.5, 1.375, 0.1, 0.125, 1.0)))  # y from 1.25 to 1.5
        return robot(0, 0.0)[1]

    assert hits(0.25) == 0 and hits(0.2500001) == 1


@pytest.mark.xfail(strict=True, reason="known: _terrain_hits measures the distance from 20 evenly spaced points of "
                                      "the move, not from the path, so a box within foot_reach of the path between "
                                      "two of them is missed")
def test_a_box_within_foot_reach_of_the_path_between_two_samples_is_hit():
    # a 1 m move along y = 1; a 2 mm box 0.045 m beside its middle, within the 0.05 m reach of the path,
    # but 0.052 m from the nearest of the points at x = 1 + k / 19
    actions = np.array([[1.0, 0.0, 0.0]])
    robot = KinematicExecutor(actions, np.zeros((0, 4)), [1.0, 1.0, 0.0], noise=(0.0, 0.0),
                              terrain=terrain((1.5, 1.046, 0.001, 0.001, 1.0)))
    assert robot(0, 0.0)[1] == 1
