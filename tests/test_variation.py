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


def test_parameters_are_validated():
    for make, bad in [(PolynomialMutation, dict(eta=-1)), (PolynomialMutation, dict(rate=1.5)),
                      (PolynomialMutation, dict(rate=-0.1)), (SBX, dict(eta=-0.5)), (SBX, dict(rate=2.0)),
                      (SBX, dict(rate=-1.0)), (GaussianMutation, dict(sigma=-0.1)),
                      (GaussianMutation, dict(rate=1.1)), (GaussianMutation, dict(rate=-0.1))]:
        name = {PolynomialMutation: "polynomial", SBX: "sbx", GaussianMutation: "gaussian"}[make]
        with pytest.raises(ValueError, match=f"^{name}: need .* >= 0 and 0 <= rate <= 1, got"):
            make(**bad)
    for make in (PolynomialMutation, SBX):  # the edges are allowed
        make(eta=0.0, rate=0.0), make(eta=0.0, rate=1.0)
    GaussianMutation(sigma=0.0, rate=0.0), GaussianMutation(sigma=0.0, rate=1.0)


def test_default_rates_and_steps():
    """Defaults: polynomial mutates 3 % of genes; Gaussian every gene by N(0, (0.1 range)^2); SBX
    crosses 90 % of parents, half of their genes."""
    from scipy.stats import binomtest, kstest

    rng = np.random.default_rng(9)
    x = np.full((4000, 5), 0.5)
    changed = int((PolynomialMutation()(x, rng, LOW, HIGH) != x).sum())
    assert binomtest(changed, x.size, 0.03).pvalue > 1e-3
    low, high = np.full(5, -3.0), np.full(5, 7.0)
    steps = (GaussianMutation()(np.full((4000, 5), 2.0), rng, low, high) - 2.0).ravel()
    assert kstest(steps, "norm", args=(0.0, 1.0)).pvalue > 1e-3
    parents = rng.uniform(0.3, 0.7, (20_000, 2))  # distinct mates: a crossed gene always moves
    child = SBX()(parents, rng, np.zeros(2), np.ones(2))
    assert binomtest(int((child != parents).sum()), child.size, 0.45).pvalue > 1e-3


def test_gaussian_rate_and_absolute_sigma():
    """rate 0.3: 30 % of the genes move, each by N(0, sigma^2) with sigma absolute."""
    from scipy.stats import binomtest, kstest

    rng = np.random.default_rng(10)
    x = np.full((4000, 5), 50.0)
    y = GaussianMutation(sigma=2.0, rate=0.3, relative=False)(x, rng, np.zeros(5), np.full(5, 100.0))
    moved = y != x
    assert binomtest(int(moved.sum()), x.size, 0.3).pvalue > 1e-3
    assert kstest((y - x)[moved], "norm", args=(0.0, 2.0)).pvalue > 1e-3


def test_iso_line_defaults():
    """Default sigmas 0.01 and 0.2: along the line to the mate (length 1) the step is
    N(0, 0.2^2 + 0.01^2), across it N(0, 0.01^2)."""
    from scipy.stats import kstest

    rng = np.random.default_rng(12)
    parents = np.array([[0.0, 0.0], [1.0, 0.0]])
    kids = np.vstack([IsoLine()(parents, rng, np.full(2, -10.0), np.full(2, 10.0))[0] for _ in range(3000)])
    assert kstest(kids[:, 0], "norm", args=(0.0, np.hypot(0.2, 0.01))).pvalue > 1e-3
    assert kstest(kids[:, 1], "norm", args=(0.0, 0.01)).pvalue > 1e-3


def test_binary_operators_mate_with_another_parent_uniformly():
    """Four parents on distinct axes: iso 0 puts each child on the line to its mate, never its
    own parent; over many batches each of the three others is the mate a third of the time. A
    single parent is its own mate (the child stays on it)."""
    from scipy.stats import chisquare

    rng = np.random.default_rng(13)
    parents = np.eye(4) * np.arange(1, 5)
    counts = np.zeros((4, 4))
    for _ in range(1500):
        child = IsoLine(iso_sigma=0.0, line_sigma=1.0)(parents, rng, np.full(4, -100.0), np.full(4, 100.0))
        for i in range(4):
            step = child[i] - parents[i]
            mate = [j for j in range(4) if j != i and abs(step[j]) > 0]
            assert len(mate) == 1
            counts[i, mate[0]] += 1
    for i in range(4):
        assert chisquare(np.delete(counts[i], i)).pvalue > 1e-3
    one = np.array([[0.2, 0.7]])
    assert np.array_equal(SBX(rate=1.0)(one, rng, np.zeros(2), np.ones(2)), one)
    np.testing.assert_allclose(IsoLine(iso_sigma=0.0)(one, rng, np.zeros(2), np.ones(2)), one)


def test_a_gene_with_no_range_stays_on_it():
    rng = np.random.default_rng(14)
    low, high = np.array([0.0, 1.0]), np.array([1.0, 1.0])
    for op in (GaussianMutation(sigma=0.5, relative=False), IsoLine(iso_sigma=0.5),
               GaussianMutation(sigma=0.5, relative=False, bounds="clip")):
        y = op(np.tile([0.5, 1.0], (200, 1)), rng, low, high)
        assert np.all(y[:, 1] == 1.0) and np.all((y[:, 0] >= 0) & (y[:, 0] <= 1))


def test_clip_mode_is_the_unbounded_law_clipped():
    """bounds: clip keeps the former behaviour: SBX's unbounded spread and iso+line's step, then
    moved onto the bound: from 0.05 and 0.15 (mate), beta > 1 + 2 * 0.05 / 0.1 = 2 puts the child
    of 0.05 on 0, with the unbounded law's P(beta > 2) = 2^-(eta + 1) / 2."""
    from scipy.stats import binomtest

    rng = np.random.default_rng(15)
    genes, eta = 40_000, 2.0
    parents = np.vstack([np.full(genes, 0.05), np.full(genes, 0.15)])
    child = SBX(eta=eta, rate=1.0, bounds="clip")(parents, rng, np.zeros(genes), np.ones(genes))[0]
    crossed = child != 0.05
    assert binomtest(int((child[crossed] == 0).sum()), int(crossed.sum()), 2 ** -(eta + 1) / 2).pvalue > 1e-3
    kids = IsoLine(iso_sigma=0.0, line_sigma=1.0, bounds="clip")(np.array([[0.5], [0.9]]).repeat(1, 0), rng,
                                                                 np.zeros(1), np.ones(1))
    assert kids.min() >= 0 and kids.max() <= 1
