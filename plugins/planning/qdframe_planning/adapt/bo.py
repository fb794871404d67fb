"""Bayesian optimisation of the swing-height parameter x (thesis 3.4).

x in [0, 0.4] is the deviation from the largest leg amplitudes: swing height 1 - x, stance height x.
x = 0 is the highest swing (most energy, fewest collisions), x = 0.4 the lowest. Per executed
controller: observation y = x - 0.1 * collisions(x), energy 1 - x.

GP: prior mean m(x) = x (the energy prior), kernel k(a, b) = s2 exp(-(a - b)^2 / (2 l^2)), Gaussian
observation noise n2, fixed hyperparameters (no fitting: 5 points cannot identify them). Defaults:
- l = 0.1 (a quarter of the domain): collisions seen at x lower the estimate up to about 2l = 0.2
  away, so after collisions at 0.4 the mean favours x near 0.2-0.3 over x = 0: the swing rises step
  by step rather than jumping to the maximum;
- s2 = 0.04 (prior std 0.2 of y - x, two collisions): the size of the penalties to expect; it also
  caps the exploration bonus kappa * std at 0.04 (0.4 of one collision's penalty);
- n2 = 0.01 (std 0.1, one collision): repeated controllers at the same x differ by about one collision.
On a simulated step terrain (4 collisions above x = 0.25, 1 in (0.15, 0.25], none below) these climb
to x = 0.2-0.25 and return to 0.4 off the terrain; s2 = 0.09 overshot to x = 0.08 (docs/planning.md).
Only the `window` (5) most recent observations are kept, so the model forgets terrain left behind.
Acquisition: UCB mean + kappa * std (the latent std, without the noise), kappa = 0.2, maximised on a
grid of the domain; ties go to the largest x (the cheaper swing).
"""

from __future__ import annotations

from collections import deque

import numpy as np
from scipy.linalg import cho_factor, cho_solve, solve_triangular

COLLISION_PENALTY = 0.1


def objective(x: float, collisions: float, penalty: float = COLLISION_PENALTY) -> float:
    """Observed performance of swing parameter x with this many collisions: x - penalty * collisions."""
    return float(x) - penalty * float(collisions)


def energy_per_step(x):
    """Energy of one controller at swing parameter x (arbitrary units): 1 - x."""
    return 1.0 - np.asarray(x, dtype=float)


class GaussianProcess:
    """Closed-form GP on scalar inputs with prior mean m(x) = x and a fixed RBF kernel."""

    def __init__(self, length_scale: float = 0.1, signal_variance: float = 0.04, noise_variance: float = 0.01):
        if min(length_scale, signal_variance) <= 0 or noise_variance < 0:
            raise ValueError("length_scale and signal_variance must be > 0, noise_variance >= 0")
        self.length_scale = length_scale
        self.signal_variance = signal_variance
        self.noise_variance = noise_variance
        self.x = np.zeros(0)
        self._chol = None
        self._weights = np.zeros(0)

    def kernel(self, a, b) -> np.ndarray:
        """(len(a), len(b)) covariance matrix."""
        d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
        return self.signal_variance * np.exp(-0.5 * (d / self.length_scale) ** 2)

    def fit(self, x, y) -> "GaussianProcess":
        """Condition on observations x (n,), y (n,)."""
        self.x = np.asarray(x, dtype=float).reshape(-1)
        y = np.asarray(y, dtype=float).reshape(-1)
        if len(self.x):
            k = self.kernel(self.x, self.x) + self.noise_variance * np.eye(len(self.x))
            self._chol = cho_factor(k, lower=True)
            self._weights = cho_solve(self._chol, y - self.x)
        return self

    def predict(self, xs) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean (m,) and std (m,) of the latent function at xs (m,)."""
        xs = np.asarray(xs, dtype=float).reshape(-1)
        if len(self.x) == 0:
            return xs.copy(), np.full(xs.shape, np.sqrt(self.signal_variance))
        ks = self.kernel(self.x, xs)  # (n, m)
        mean = xs + ks.T @ self._weights
        v = solve_triangular(self._chol[0], ks, lower=True)
        var = self.signal_variance - np.sum(v * v, axis=0)
        return mean, np.sqrt(np.maximum(var, 0.0))


class SwingHeightBO:
    """suggest() the next x; observe(x, collisions) after running a controller with it."""

    def __init__(self, *, low: float = 0.0, high: float = 0.4, window: int = 5, kappa: float = 0.2,
                 grid_size: int = 401, penalty: float = COLLISION_PENALTY, gp: GaussianProcess | None = None):
        if not low < high or window < 1 or grid_size < 2:
            raise ValueError("need low < high, window >= 1, grid_size >= 2")
        self.grid = np.linspace(low, high, grid_size)
        self.kappa = kappa
        self.penalty = penalty
        self.gp = gp if gp is not None else GaussianProcess()
        self._x: deque[float] = deque(maxlen=window)
        self._y: deque[float] = deque(maxlen=window)

    @property
    def observations(self) -> tuple[np.ndarray, np.ndarray]:
        """(x (k,), y (k,)) the observations in the window, oldest first."""
        return np.array(self._x), np.array(self._y)

    def observe(self, x: float, collisions: float) -> None:
        self._x.append(float(x))
        self._y.append(objective(x, collisions, self.penalty))
        self.gp.fit(*self.observations)

    def acquisition(self, xs) -> np.ndarray:
        """UCB mean + kappa * std at xs (m,)."""
        mean, std = self.gp.predict(xs)
        return mean + self.kappa * std

    def suggest(self) -> float:
        ucb = self.acquisition(self.grid)
        return float(self.grid[len(ucb) - 1 - int(np.argmax(ucb[::-1]))])
