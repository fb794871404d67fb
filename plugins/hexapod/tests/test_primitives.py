
import numpy as np
import pytest

from qdframe_hexapod import primitives as P


def test_known_genotypes():
    g = np.array([[0.5, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 1.0, -1.0], [0.25, 0.5, 0.5]])
    expected = np.array([[0.5, 1.0, 1.0], [0.0, 0.0, 0.5], [1.0, 0.0, 0.0], [0.25, 0.5, 0.25]])
    np.testing.assert_allclose(P.descriptors(g), expected)
    assert P.is_valid(g).all()


def test_inverse_map_round_trip():
    d = np.random.default_rng(0).random((1000, 3))
    g = P.genotypes_from_descriptors(d)
    assert P.is_valid(g).all()
    np.testing.assert_allclose(P.descriptors(g), d, atol=1e-12)
    np.testing.assert_allclose(P.genotypes_from_descriptors(P.descriptors(g)), g, atol=1e-12)


def test_descriptor_matches_commanded_angles():
    g = np.random.default_rng(1).uniform(-1, 1, (200, 3))
    g = g[P.is_valid(g)]
    a = P.joint_angles(g, np.array([0.0, 0.25, 0.5]))
    d = P.descriptors(g)
    p = 0.5 + a[:, :, 0] / (2 * P.YAW_SCALE)
    np.testing.assert_allclose(p[:, 0], d[:, 0], atol=1e-12)
    np.testing.assert_allclose(p[:, 2], d[:, 1], atol=1e-12)
    np.testing.assert_allclose(a[:, 1, 1], P.LIFT_SCALE * g[:, 1])  # peak elevation = pi/4 a2
    np.testing.assert_allclose(a[:, :, 2], -a[:, :, 1])  # tibia kept vertical
    assert np.abs(a[:, :, 0]).max() <= P.YAW_SCALE + 1e-12


def test_out_of_range_is_invalid():
    g = np.array([[1.0, 0.0, 0.0], [-0.6, 0.0, 0.0], [0.0, 1.5, 0.0], [0.5, 0.0, 0.0]])
    assert P.is_valid(g).tolist() == [False, False, False, True]
    assert P.descriptors(g)[0, 1] == pytest.approx(1.5)


def test_half_cycle_and_timestep_checks():
    assert len(P.half_cycle_times(1 / 240)) == 120
    assert P.half_cycle_times(0.01)[-1] == pytest.approx(0.49)
    with pytest.raises(ValueError):
        P.steps_per(0.5, 1 / 7)
