import numpy as np
import pytest

from qdframe.operators.variation import SBX, GaussianMutation, IsoLine, PolynomialMutation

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


class _Uniforms:
    """A generator whose uniform draws all equal ``value``, its other draws from a real one.
    numpy's random() is uniform on the 2^53 multiples of 2^-53 in [0, 1): 0.0 and 0.5 are among
    the values it returns, so an operator must treat them as its law says."""

    def __init__(self, value: float, seed: int = 0):
        self.value, self._rng = value, np.random.default_rng(seed)

    def random(self, size):
        return np.full(size, self.value)

    def __getattr__(self, name):
        return getattr(self._rng, name)


def test_draws_on_the_thresholds_follow_the_rates():
    """A gene moves (a parent is crossed) when its uniform draw is < rate: rate 0 moves none even
    on a draw of 0.0 (polynomial, Gaussian) and disables SBX; SBX crosses a gene when its draw is
    < 0.5, exactly half of random()'s values, so not on a draw of 0.5 (0.25 crosses every gene)."""
    low, high = np.zeros(2), np.ones(2)
    x = np.array([[0.05, 0.1], [0.95, 0.9]])  # each the other's mate
    assert np.array_equal(PolynomialMutation(rate=0.0)(x, _Uniforms(0.0), low, high), x)
    assert np.array_equal(GaussianMutation(rate=0.0)(x, _Uniforms(0.0), low, high), x)
    assert np.array_equal(SBX(rate=0.0)(x, _Uniforms(0.0), low, high), x)
    assert np.array_equal(SBX(rate=1.0)(x, _Uniforms(0.5), low, high), x)
    assert np.all(SBX(rate=1.0)(x, _Uniforms(0.25), low, high) != x)


def test_mates_are_drawn_independently_for_each_parent():
    """Each parent's mate is uniform over the others, independently of the other parents' mates:
    with three parents on three axes (iso 0, so a child lies on the line to its mate) the mates
    of parents 0 and 1 take each of the 4 pairs {1, 2} x {0, 2} a quarter of the time (chi-square)."""
    from scipy.stats import chisquare

    rng = np.random.default_rng(16)
    parents = np.eye(3) * np.arange(1, 4)
    op = IsoLine(iso_sigma=0.0, line_sigma=1.0)
    counts = {}
    for _ in range(1200):
        child = op(parents, rng, np.full(3, -100.0), np.full(3, 100.0))
        pair = tuple(next(j for j in range(3) if j != i and child[i, j] != 0) for i in (0, 1))
        counts[pair] = counts.get(pair, 0) + 1
    assert sorted(counts) == [(1, 0), (1, 2), (2, 0), (2, 2)]
    assert chisquare(list(counts.values())).pvalue > 1e-3


def test_iso_line_draws_fresh_noise_for_each_parent_and_gene():
    """In one batch, the isotropic steps are i.i.d. N(0, iso_sigma^2) over parents and genes, and
    the line factors t i.i.d. N(0, line_sigma^2) over parents (KS tests). Parents at (i, i^2) / n:
    a child's step t (y - x) to its mate j points along (1, (i + j) / n), which names j, then t."""
    from scipy.stats import kstest

    rng = np.random.default_rng(17)
    n = 2000
    wide_low, wide_high = np.full(3, -10.0), np.full(3, 10.0)
    x = rng.random((n, 3))
    steps = IsoLine(iso_sigma=0.05, line_sigma=0.0)(x, rng, wide_low, wide_high) - x
    assert kstest(steps.ravel(), "norm", args=(0.0, 0.05)).pvalue > 1e-3
    i = np.arange(n)
    x = np.stack([i / n, (i / n) ** 2], axis=1)
    step = IsoLine(iso_sigma=0.0, line_sigma=0.3)(x, rng, wide_low[:2], wide_high[:2]) - x
    j = np.rint(n * step[:, 1] / step[:, 0]).astype(int) - i
    assert np.all((j >= 0) & (j < n) & (j != i))
    t = step[:, 0] * n / (j - i)
    np.testing.assert_allclose(step[:, 1], t * (j ** 2 - i ** 2) / n ** 2, rtol=1e-9, atol=1e-15)
    assert kstest(t, "norm", args=(0.0, 0.3)).pvalue > 1e-3


def test_default_etas_and_bounds_away_from_zero():
    """Defaults eta = 20 (polynomial) and 15 (SBX), each against its published law. Polynomial
    mutation on [2, 4] from 2.5: the step over the range 2 follows Deb's bounded law at d1 = 0.25,
    d2 = 0.75 (CDF integrated by hand, as in test_properties); SBX from 0.49 and 0.51, far from
    bounds: the spread beta has P(beta <= b) = b^16 / 2 below 1, 1 - b^-16 / 2 above."""
    from scipy.stats import kstest

    rng = np.random.default_rng(18)
    e, d1, d2 = 21.0, 0.25, 0.75
    a, b = (1 - d1) ** e, (1 - d2) ** e

    def deb_cdf(delta):
        delta = np.atleast_1d(delta)
        down = ((1 + delta) ** e - a) / (2 * (1 - a))
        up = 1 - ((1 - delta) ** e - b) / (2 * (1 - b))
        return np.where(delta < 0, down, up)

    child = PolynomialMutation(rate=1.0)(np.full((400_000, 1), 2.5), rng, np.full(1, 2.0), np.full(1, 4.0))
    assert kstest((child[:, 0] - 2.5) / 2.0, deb_cdf).pvalue > 1e-3
    genes = 200_000
    parents = np.vstack([np.full(genes, 0.49), np.full(genes, 0.51)])
    child = SBX()(parents, rng, np.full(genes, -10.0), np.full(genes, 10.0)).ravel()
    crossed = (child != 0.49) & (child != 0.51)
    assert crossed.sum() > 0.4 * genes  # both parents crossed (90 % each), half their genes
    beta = np.abs(child[crossed] - 0.5) / 0.01
    cdf = lambda s: np.where(s <= 1, 0.5 * s ** 16, 1 - 0.5 * s ** -16.0)  # noqa: E731
    assert kstest(beta, cdf).pvalue > 1e-3


def test_sbx_clip_keeps_children_under_the_upper_bound():
    """bounds: clip, the mirror of test_clip_mode_is_the_unbounded_law_clipped: from 0.95 and 0.85
    (mate), beta > 2 puts the child of 0.95 past 1, so on 1, with P(beta > 2) = 2^-(eta + 1) / 2."""
    from scipy.stats import binomtest

    rng = np.random.default_rng(19)
    genes, eta = 40_000, 2.0
    parents = np.vstack([np.full(genes, 0.95), np.full(genes, 0.85)])
    child = SBX(eta=eta, rate=1.0, bounds="clip")(parents, rng, np.zeros(genes), np.ones(genes))[0]
    assert child.max() <= 1.0
    crossed = child != 0.95
    assert binomtest(int((child[crossed] == 1).sum()), int(crossed.sum()), 2 ** -(eta + 1) / 2).pvalue > 1e-3


def test_sbx_of_identical_mates_keeps_them_without_warnings():
    """A mate equal to its parent (a batch of one, duplicates) has no gap to spread: the child is
    the parent (to rounding), also on a bound where the room is 0 too, and no RuntimeWarning is raised."""
    import warnings

    rng = np.random.default_rng(20)
    one = np.array([[0.3, 1.0, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for parents in (one, np.repeat(one, 200, axis=0)):
            for bounds in ("deb", "clip"):
                child = SBX(rate=1.0, bounds=bounds)(parents, rng, np.zeros(3), np.ones(3))
                np.testing.assert_allclose(child, parents, rtol=0, atol=1e-15)
