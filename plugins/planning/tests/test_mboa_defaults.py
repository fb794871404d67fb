"""ite_trials's default exploration weight is ITE's kappa = 0.05 (Cully et al. 2015), checked on a
stand-in model whose means and deviations are written here: with 0.05 the surer controller wins,
with a kappa near 1 the uncertain one would."""

from __future__ import annotations

import numpy as np

from qdframe_planning.adapt.mboa import ite_trials


class Model:
    """What ite_trials reads of a GP: per-controller means and deviations, and observe()."""

    def __init__(self):
        # direction 0: performance = dx. 0: 1.00 +- 0.1; 1: 0.95 +- 0.9
        self.mean = np.array([[1.0, 0.0, 0.0], [0.95, 0.0, 0.0]])
        self.std = np.array([[0.1, 0.1, 0.1], [0.9, 0.9, 0.9]])

    def observe(self, i, achieved):
        pass


def test_the_default_kappa_is_ites_0_05():
    # 1.0 + 0.05 * 0.1 = 1.005 against 0.95 + 0.05 * 0.9 = 0.995: controller 0
    assert ite_trials(Model(), lambda i: (0.5, 0.0, 0.0), max_trials=1) == [(0, 0.5)]
    # kappa 1: 1.1 against 1.85: controller 1 (the rule itself, for contrast)
    assert ite_trials(Model(), lambda i: (0.5, 0.0, 0.0), kappa=1.0, max_trials=1) == [(1, 0.5)]
