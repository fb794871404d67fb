"""The GP against scikit-learn and a hand computation; BO behaviour on flat and uneven ground."""

import numpy as np
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel

from qdframe_planning.adapt.bo import GaussianProcess, SwingHeightBO, energy_per_step, objective


def sklearn_posterior(gp, x, y, xs):
    kernel = ConstantKernel(gp.signal_variance, "fixed") * RBF(gp.length_scale, "fixed")
    reg = GaussianProcessRegressor(kernel, alpha=gp.noise_variance, optimizer=None, normalize_y=False)
    reg.fit(x[:, None], y - x)
    mean, std = reg.predict(xs[:, None], return_std=True)
    return mean + xs, std


@pytest.mark.parametrize("seed", range(4))
def test_gp_matches_sklearn(seed):
    rng = np.random.default_rng(seed)
    gp = GaussianProcess(length_scale=rng.uniform(0.05, 0.2), signal_variance=rng.uniform(0.01, 0.1),
                         noise_variance=rng.uniform(1e-3, 0.05))
    x = rng.uniform(0, 0.4, 5)
    y = x - 0.1 * rng.integers(0, 5, 5)
    xs = np.linspace(0, 0.4, 81)
    mean, std = gp.fit(x, y).predict(xs)
    ref_mean, ref_std = sklearn_posterior(gp, x, y, xs)
    np.testing.assert_allclose(mean, ref_mean, atol=1e-10, rtol=0)
    np.testing.assert_allclose(std, ref_std, atol=1e-10, rtol=0)


def test_gp_one_point_by_hand():
    l, s2, n2 = 0.1, 0.04, 0.01
    gp = GaussianProcess(l, s2, n2).fit([0.4], [0.1])
    xs = np.array([0.4, 0.3, 0.0])
    k = s2 * np.exp(-((xs - 0.4) ** 2) / (2 * l * l))
    mean, std = gp.predict(xs)
    np.testing.assert_allclose(mean, xs + k / (s2 + n2) * (0.1 - 0.4), atol=1e-14)
    np.testing.assert_allclose(std, np.sqrt(s2 - k * k / (s2 + n2)), atol=1e-14)
    prior_mean, prior_std = GaussianProcess(l, s2, n2).predict(xs)
    np.testing.assert_allclose(prior_mean, xs)
    np.testing.assert_allclose(prior_std, np.sqrt(s2))


def test_ucb_uses_std_not_variance():
    bo = SwingHeightBO(kappa=0.2)
    bo.observe(0.4, 2)
    mean, std = bo.gp.predict(bo.grid)
    np.testing.assert_allclose(bo.acquisition(bo.grid), mean + 0.2 * std)
    assert not np.allclose(bo.acquisition(bo.grid), mean + 0.2 * std**2)


def test_objective_and_energy():
    assert objective(0.3, 2) == pytest.approx(0.1)
    np.testing.assert_allclose(energy_per_step([0.0, 0.4]), [1.0, 0.6])


def test_bo_keeps_minimum_swing_when_nothing_collides():
    bo = SwingHeightBO()
    for _ in range(12):
        x = bo.suggest()
        assert x == pytest.approx(0.4)
        bo.observe(x, 0)


def terrain_collisions(x):
    """Obstacles of two heights: four hits above x = 0.25, one in (0.15, 0.25], none below."""
    return 4 if x > 0.25 else (1 if x > 0.15 else 0)


def test_bo_climbs_gradually_when_collisions_start_and_comes_back_down():
    bo = SwingHeightBO()
    xs = []
    for t in range(30):
        x = bo.suggest()
        xs.append(x)
        bo.observe(x, terrain_collisions(x) if 5 <= t < 20 else 0)
    xs = np.array(xs)
    assert (xs[:5] == 0.4).all()  # flat ground: minimum swing
    on_terrain = xs[5:20]
    assert on_terrain.min() < 0.3  # it raised the swing (lower x) ...
    first_change = 5 + int(np.argmax(on_terrain < 0.4))
    assert first_change <= 9  # ... within a few controllers
    assert np.median(on_terrain) <= 0.25 and on_terrain.min() > 0.05  # ... but not to the maximum
    assert xs[-1] == 0.4 and (xs[25:] == 0.4).all()  # back on flat ground: minimum swing again


def test_window_of_five_forgets_old_observations():
    bo = SwingHeightBO(window=5)
    bo.observe(0.4, 10)
    bo.observe(0.35, 10)
    assert bo.suggest() < 0.3
    for x in (0.1, 0.1, 0.1, 0.1, 0.1):
        bo.observe(x, 0)
    x_obs, y_obs = bo.observations
    np.testing.assert_allclose(x_obs, [0.1] * 5)
    np.testing.assert_allclose(y_obs, [0.1] * 5)
    fresh = GaussianProcess().fit(x_obs, y_obs)
    np.testing.assert_allclose(bo.gp.predict(bo.grid)[0], fresh.predict(bo.grid)[0], atol=1e-14)
    assert bo.suggest() == pytest.approx(0.4)  # the collisions at 0.35-0.4 are forgotten


def test_settings_are_checked_with_one_message():
    GaussianProcess(noise_variance=0.0)  # noise-free observations are allowed
    gp_message = "length_scale and signal_variance must be > 0, noise_variance >= 0"
    for kw in (dict(length_scale=0.0), dict(signal_variance=0.0), dict(length_scale=-1.0),
               dict(noise_variance=-1e-9), dict(length_scale=1.0, signal_variance=1.0, noise_variance=-0.5)):
        with pytest.raises(ValueError) as err:
            GaussianProcess(**kw)
        assert str(err.value) == gp_message, kw
    SwingHeightBO(window=1, grid_size=2, low=0.1, high=0.2)
    bo_message = "need low < high, window >= 1, grid_size >= 2"
    for kw in (dict(low=0.2, high=0.2), dict(low=0.3, high=0.2), dict(window=0), dict(grid_size=1)):
        with pytest.raises(ValueError) as err:
            SwingHeightBO(**kw)
        assert str(err.value) == bo_message, kw


def test_the_default_bo_and_its_parts():
    """Defaults: x on a 401-point grid of [0, 0.4] (steps of 0.001), a window of 5 observations, the
    default GP unless one is given, and the BO's own collision penalty in its observations."""
    bo = SwingHeightBO()
    np.testing.assert_array_equal(bo.grid, np.linspace(0.0, 0.4, 401))
    for i in range(7):
        bo.observe(0.05 * i, 0)
    assert bo.observations[0].tolist() == pytest.approx([0.1, 0.15, 0.2, 0.25, 0.3])
    mine = GaussianProcess(length_scale=0.05)
    assert SwingHeightBO(gp=mine).gp is mine
    harsh = SwingHeightBO(penalty=0.5)
    harsh.observe(0.3, 2)
    assert harsh.observations[1].tolist() == [pytest.approx(0.3 - 0.5 * 2)]


def test_gp_inputs_of_any_shape_and_type():
    """Inputs are flattened and read as floats: a column of observations, a scalar query, and
    integer queries give what the flat float ones do (against the one-point formula)."""
    l, s2, n2 = 0.1, 0.04, 0.01
    flat = GaussianProcess(l, s2, n2).fit([0.4, 0.1], [0.1, 0.1])
    column = GaussianProcess(l, s2, n2).fit(np.array([[0.4], [0.1]]), np.array([[0.1], [0.1]]))
    xs = np.array([0.0, 0.25, 0.4])
    for a, b in zip(flat.predict(xs), column.predict(xs[:, None])):
        np.testing.assert_allclose(a, b, atol=1e-15)
    mean, std = flat.predict(0.25)
    assert mean.shape == std.shape == (1,)
    prior_mean, prior_std = GaussianProcess(l, s2, n2).predict(np.array([0, 1]))
    assert prior_mean.dtype == np.float64 and prior_mean.tolist() == [0.0, 1.0] and prior_std.tolist() == [0.2, 0.2]
    one = GaussianProcess(l, s2, n2).fit([0], [0])  # integer observations
    k = s2 * np.exp(-(0.3 ** 2) / (2 * l * l))
    np.testing.assert_allclose(one.predict([0.3])[0], [0.3 + k / (s2 + n2) * (0.0 - 0.0)], atol=1e-15)
