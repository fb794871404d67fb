import math

import numpy as np
import pytest

from qdframe_hexapod.fitness import arc_fitness, desired_orientation, orientation_error, orientation_fitness, wrap_angle


def test_wrap():
    np.testing.assert_allclose(wrap_angle([-math.pi, 3 * math.pi, 0.5, -7.0]),
                               [math.pi, math.pi, 0.5, -7.0 + 2 * math.pi])


@pytest.mark.parametrize("radius", [0.3, 1.0, 5.0, -0.4, -2.0])
def test_analytic_arcs(radius):
    alpha = np.linspace(-2.9, 2.9, 31)
    alpha = alpha[np.abs(radius * alpha) > 0.15]  # arc length, keep points away from the start
    x, y = radius * np.sin(alpha), radius * (1 - np.cos(alpha))  # centre (0, radius)
    heading = alpha  # the tangent, walking forwards or backwards along the arc
    np.testing.assert_allclose(arc_fitness(x, y, heading), 0.0, atol=1e-9)
    np.testing.assert_allclose(orientation_error(x, y, heading + 0.2), 0.2, atol=1e-9)
    np.testing.assert_allclose(arc_fitness(x, y, heading - 0.3), -0.3, atol=1e-9)


def test_straight_lines():
    x = np.array([1.0, 0.3, -0.5, -1.2])
    np.testing.assert_allclose(desired_orientation(x, np.zeros(4)), 0.0)
    np.testing.assert_allclose(arc_fitness(x, np.zeros(4), [0.0, 0.1, -0.2, math.pi]),
                               [0.0, -0.1, -0.2, -math.pi])


def test_lateral_edge_cases():
    # a half circle: ends facing backwards; +pi and -pi are the same orientation
    assert arc_fitness(0.0, 0.5, math.pi) == pytest.approx(0.0)
    assert arc_fitness(0.0, 0.5, -math.pi) == pytest.approx(0.0)
    assert arc_fitness(0.0, -0.5, math.pi) == pytest.approx(0.0)
    assert arc_fitness(0.0, 0.5, 0.0) == pytest.approx(-math.pi)
    # continuity across x = 0 on the side
    assert abs(arc_fitness(-1e-6, 0.5, math.pi)) < 1e-5
    assert abs(arc_fitness(1e-6, 0.5, math.pi)) < 1e-5


def test_near_start_scored_against_start_orientation():
    assert arc_fitness(0.05, 0.05, 0.1) == pytest.approx(-0.1)
    assert arc_fitness(0.0, 0.0, -0.4) == pytest.approx(-0.4)
    assert arc_fitness(0.05, 0.05, 0.1, min_distance=0.01) == pytest.approx(-(math.pi / 2 - 0.1))


def test_vectorised_shapes():
    rng = np.random.default_rng(0)
    x, y, yaw = rng.uniform(-1, 1, (3, 500))
    f = arc_fitness(x, y, yaw)
    assert f.shape == (500,)
    assert (f <= 0).all() and (f >= -math.pi).all()


def test_min_distance_default_is_a_tenth_of_a_metre():
    """0.15 m to the side is past the default 0.1 m: scored against the half circle's tangent
    (beta = pi); 0.05 m is within it: against the start orientation."""
    assert arc_fitness(0.0, 0.15, math.pi) == pytest.approx(0.0)
    assert arc_fitness(0.0, 0.05, math.pi) == pytest.approx(-math.pi)
    assert desired_orientation(np.array([0.0, 0.0]), np.array([0.15, 0.05])).tolist() == pytest.approx([math.pi, 0.0])
    assert orientation_error(0.3, 0.3, 0.0).tolist() == pytest.approx(-math.pi / 2)  # beta = 2 atan2(1, 1)


def test_float32_angles_are_wrapped_in_double_precision():
    """A float32 angle (a simulator's yaw, say) is converted to float64 before the arithmetic: the
    result is the double-precision wrap of its exact value, here math.remainder's (float32
    arithmetic would be off by about 1e-7)."""
    a = np.array([0.1, 3.0, -3.0, 7.0, -20.0, 1e-3], dtype=np.float32)
    out = wrap_angle(a)
    assert out.dtype == np.float64
    np.testing.assert_allclose(out, [math.remainder(float(v), 2 * math.pi) for v in a], rtol=0, atol=1e-14)


def test_a_run_ending_exactly_min_distance_away_is_scored_against_its_tangent():
    """(3, 4) is exactly 5 from the start (hypot is exact on the 3-4-5 triangle): at min_distance
    5 it is not closer than min_distance, so beta is the tangent-chord angle 2 atan2(4, 3); a hair
    further out, the start orientation 0."""
    assert float(desired_orientation(3.0, 4.0, min_distance=5.0)) == pytest.approx(2 * math.atan2(4.0, 3.0), abs=1e-12)
    assert float(desired_orientation(3.0, 4.0, min_distance=5.0 + 1e-9)) == 0.0
    assert float(arc_fitness(-3.0, -4.0, 0.0, min_distance=5.0)) == pytest.approx(-abs(math.remainder(2 * math.atan2(-4.0, -3.0), 2 * math.pi)), abs=1e-12)


def test_every_reading_takes_min_distance_and_direction_is_the_default():
    """Poses 0.2-0.4 m from the start, inside a min_distance of 0.5 m: beta is 0 for every reading,
    so the readings are those of the yaw alone, written out here (direction -|yaw|, unwrapped
    -|yaw|, axis -min(|yaw|, pi - |yaw|), yaw in (-pi, pi]); at the default 0.1 m they are read
    against the tangent, which differs. Without ``orientation`` the reading is direction's."""
    rng = np.random.default_rng(5)
    r, phi = rng.uniform(0.2, 0.4, 200), rng.uniform(-math.pi, math.pi, 200)
    x, y, yaw = r * np.cos(phi), r * np.sin(phi), rng.uniform(-math.pi, math.pi, 200)
    e = np.abs(yaw)
    expected = {"direction": -e, "unwrapped": -e, "axis": -np.minimum(e, math.pi - e)}
    for reading, want in expected.items():
        np.testing.assert_allclose(orientation_fitness(x, y, yaw, reading, min_distance=0.5), want, atol=1e-12)
        assert not np.allclose(orientation_fitness(x, y, yaw, reading), want, atol=1e-3)
    np.testing.assert_allclose(orientation_fitness(x, y, yaw, min_distance=0.5), -e, atol=1e-12)
    beta = 2 * np.arctan2(y, x)  # the tangent-chord angle, away from the start
    np.testing.assert_allclose(orientation_fitness(x, y, yaw), -np.abs(np.remainder(yaw - beta + math.pi, 2 * math.pi) - math.pi), atol=1e-9)
