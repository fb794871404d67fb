import numpy as np
import pytest

from qdframe.variation import SBX, GaussianMutation, IsoLine, PolynomialMutation

LOW, HIGH = np.zeros(5), np.ones(5)


@pytest.mark.parametrize("op", [PolynomialMutation(rate=1.0), GaussianMutation(sigma=2.0),
                                IsoLine(iso_sigma=1.0, line_sigma=3.0), SBX(rate=1.0, eta=0.1)])
def test_offspring_stay_within_bounds(op):
    rng = np.random.default_rng(0)
    x = rng.random((500, 5))
    y = op(x, rng, LOW, HIGH)
    assert y.shape == x.shape
    assert y.min() >= 0.0 and y.max() <= 1.0
    assert not np.array_equal(x, y)


def test_polynomial_rate_is_per_gene():
    rng = np.random.default_rng(1)
    x = np.full((2000, 5), 0.5)
    y = PolynomialMutation(rate=0.03).__call__(x, rng, LOW, HIGH)
    assert (y != x).mean() == pytest.approx(0.03, abs=0.006)


def test_polynomial_larger_eta_smaller_steps():
    rng = np.random.default_rng(2)
    x = np.full((4000, 5), 0.5)
    small = np.abs(PolynomialMutation(eta=100, rate=1)(x, rng, LOW, HIGH) - x).mean()
    large = np.abs(PolynomialMutation(eta=2, rate=1)(x, rng, LOW, HIGH) - x).mean()
    assert small < large / 3


def test_sbx_disabled_copies_parents():
    rng = np.random.default_rng(0)
    x = rng.random((50, 5))
    assert np.array_equal(SBX(rate=0.0)(x, rng, LOW, HIGH), x)


def test_sbx_children_lie_around_parents():
    rng = np.random.default_rng(0)
    x = np.vstack([np.full((1, 5), 0.4), np.full((1, 5), 0.6)])
    kids = np.vstack([SBX(rate=1.0, eta=20)(x, rng, LOW, HIGH) for _ in range(500)])
    assert kids.mean() == pytest.approx(0.5, abs=0.02)


def test_gaussian_relative_sigma():
    rng = np.random.default_rng(3)
    x = np.full((5000, 2), 5.0)
    y = GaussianMutation(sigma=0.01, relative=True)(x, rng, np.zeros(2), np.full(2, 10.0))
    assert (y - x).std() == pytest.approx(0.1, rel=0.05)


def test_gaussian_steps_follow_their_normal_law():
    """Away from the bounds, offspring - parent is N(0, (sigma * range)^2) per gene (KS test)."""
    from scipy.stats import kstest

    rng = np.random.default_rng(4)
    low, high = np.zeros(4), np.full(4, 2.0)
    x = np.full((5000, 4), 1.0)
    steps = (GaussianMutation(sigma=0.05)(x, rng, low, high) - x).ravel()
    assert kstest(steps, "norm", args=(0.0, 0.05 * 2.0)).pvalue > 1e-3


def test_iso_line_moves_along_the_line_to_the_mate():
    """With no isotropic part, an offspring is x + t (y - x), its mate y, t ~ N(0, line_sigma^2)."""
    from scipy.stats import kstest

    rng = np.random.default_rng(5)
    low, high = np.full(3, -10.0), np.full(3, 10.0)
    parents = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, -1.0]])  # each is the other's only mate
    ts = []
    for _ in range(2000):
        child = IsoLine(iso_sigma=0.0, line_sigma=0.3)(parents, rng, low, high)
        d = parents[1] - parents[0]
        ts.append(np.dot(child[0] - parents[0], d) / np.dot(d, d))
        np.testing.assert_allclose(np.cross(child[0] - parents[0], d), 0.0, atol=1e-12)  # on the line
    assert kstest(ts, "norm", args=(0.0, 0.3)).pvalue > 1e-3
