"""M-BOA's model (Intelligent Trial and Error, Cully et al. 2015): a GP over the repertoire's
descriptor space whose prior mean is the repertoire's prediction, updated from trials.

Here the predicted performance of controller i is its whole displacement, actions[i] = (dx m,
dy m, dyaw rad) in the robot's frame at its start (the repertoire's descriptor and yaw extra), as
in Reset-free Trial and Error (Chatzilygeroudis, Vassiliades and Mouret 2018). Each output k has a
GP on the residual observed - predicted with the same input (the controller's descriptor (dx, dy)
divided by the repertoire's span, the larger extent of dx and dy) and kernel shape:

    cov_k(a, b) = s_k^2 matern52(|a - b| / length_scale),  noise variance  noise * s_k^2

so one Cholesky factor serves all three outputs. Posterior of controller i:

    mean_k(i) = actions[i, k] + c_i^T (K + noise I)^-1 r_k,  std_k(i) = s_k sqrt(1 - c_i^T (K + noise I)^-1 c_i)

with K the observed controllers' matern52 matrix, c_i their correlations with i and r_k the
observed residuals (yaw residuals wrapped to [-pi, pi)). Defaults: fitted by maximum likelihood
(scikit-learn) on the residuals of 250 controllers of a paper-scale repertoire on a hexapod with
one leg removed or stuck: length scales 0.10-0.29, s_xy 0.13-0.28 m, s_yaw 0.46-0.84 rad, noise
0.03-0.07 of the signal variance (docs/planning.md).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import cho_factor, cho_solve


def matern52(r: np.ndarray) -> np.ndarray:
    """Matérn 5/2 correlation of scaled distances r (any shape): (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r)."""
    s = math.sqrt(5.0) * np.asarray(r, dtype=float)
    return (1.0 + s + s * s / 3.0) * np.exp(-s)


def wrap(a):
    """Angle(s) wrapped to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def displacement(before, after) -> np.ndarray:
    """(3,) (dx, dy, dyaw) of a move from pose before (x, y, yaw) to after, in before's frame."""
    x0, y0, yaw0 = np.asarray(before, dtype=float)
    x1, y1, yaw1 = np.asarray(after, dtype=float)
    c, s = math.cos(yaw0), math.sin(yaw0)
    dx, dy = x1 - x0, y1 - y0
    return np.array([c * dx + s * dy, -s * dx + c * dy, float(wrap(yaw1 - yaw0))])


class RepertoireGP:
    """The repertoire's displacements, corrected by the trials observed so far.

    actions (n, 3): the repertoire's predictions (dx m, dy m, dyaw rad); length_scale: in units of
    the descriptor span; signal_std: (3,) prior std of each residual (m, m, rad); noise: observation
    noise variance as a fraction of the signal variance (> 0).
    """

    def __init__(self, actions, *, length_scale: float = 0.15, signal_std=(0.2, 0.2, 0.6), noise: float = 0.1):
        self.prior = np.asarray(actions, dtype=float).reshape(-1, 3)
        if length_scale <= 0 or noise <= 0 or min(signal_std) <= 0:
            raise ValueError("length_scale, signal_std and noise must be > 0")
        span = max(float(np.ptp(self.prior[:, 0])), float(np.ptp(self.prior[:, 1])), 1e-9)
        self.inputs = self.prior[:, :2] / span  # (n, 2)
        self.length_scale = float(length_scale)
        self.signal_std = np.asarray(signal_std, dtype=float).reshape(3)
        self.noise = float(noise)
        self.observed: list[int] = []  # controller of each trial
        self.residuals = np.zeros((0, 3))  # (t, 3) observed - predicted
        self._corr = np.zeros((len(self.prior), 0))  # (n, t) correlation of every controller with each trial
        self.mean = self.prior.copy()  # (n, 3) posterior mean
        self.std = np.tile(self.signal_std, (len(self.prior), 1))  # (n, 3) posterior std

    def observe(self, action: int, achieved) -> None:
        """A trial of controller action that moved the robot by achieved (3,) (dx, dy, dyaw) in its frame."""
        residual = np.asarray(achieved, dtype=float).reshape(3) - self.prior[action]
        residual[2] = wrap(residual[2])
        d = np.hypot(*(self.inputs - self.inputs[action]).T) / self.length_scale
        self.observed.append(int(action))
        self.residuals = np.vstack([self.residuals, residual])
        self._corr = np.column_stack([self._corr, matern52(d)])
        k = self._corr[self.observed] + self.noise * np.eye(len(self.observed))  # (t, t)
        chol = cho_factor(k, lower=True)
        self.mean = self.prior + self._corr @ cho_solve(chol, self.residuals)
        self.mean[:, 2] = wrap(self.mean[:, 2])
        explained = np.sum(self._corr * cho_solve(chol, self._corr.T).T, axis=1)  # c_i^T (K + noise I)^-1 c_i
        self.std = np.sqrt(np.maximum(1.0 - explained, 0.0))[:, None] * self.signal_std


def ite_trials(gp: RepertoireGP, trial, direction: float = 0.0, *, kappa: float = 0.05, stop: float = 0.9,
               max_trials: int = 20) -> list[tuple[int, float]]:
    """Intelligent Trial and Error's M-BOA loop for the task "walk as far as possible in direction
    (rad, the robot's frame)": performance = the displacement's projection on that direction, m.
    Each trial runs argmax(mean + kappa * std) of the performance (controllers not tried yet first
    among equals); trial(i) -> achieved (3,) (dx, dy, dyaw) from a re-placed robot. Stops (ITE's
    rule) when the best performance observed reaches ``stop`` times the best the GP predicts, or
    after max_trials (read as best - (1 - stop) |best| when the best prediction is negative: no
    controller is expected to walk that way). Returns [(controller, performance m)] in trial order."""
    u = np.array([math.cos(direction), math.sin(direction)])
    done: list[tuple[int, float]] = []
    while len(done) < max_trials:
        mean = gp.mean[:, :2] @ u
        std = np.sqrt((gp.std[:, :2] ** 2) @ (u ** 2))
        best = mean.max()
        if done and max(p for _, p in done) >= best - (1.0 - stop) * abs(best):
            break
        i = int(np.argmax(mean + kappa * std))
        achieved = np.asarray(trial(i), dtype=float)
        gp.observe(i, achieved)
        done.append((i, float(achieved[:2] @ u)))
    return done
