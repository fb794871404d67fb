"""MCTSPlanner.set_actions reads any repertoire as float64: a float32 one predicts as its float64 values.

A repertoire can come as float32 (an archive or a model's mean saved so); the planner's predictions
and rollouts are float64 arithmetic whatever it is given, so the same values plan the same way.
"""

import math

import numpy as np

from qdframe_planning.search.mcts import MCTSPlanner

OPEN = (0.0, 0.0, 4.0, 4.0)
NO_WALLS = np.zeros((0, 4))


def test_a_float32_repertoire_predicts_as_its_float64_values():
    values = np.array([[0.1, 0.7, 0.3], [0.31, -0.2, -1.1]], dtype=np.float32)
    planner = MCTSPlanner([[1.0, 0.0, 0.0]], NO_WALLS, OPEN)
    planner.set_actions(values)
    assert planner.actions.dtype == np.float64
    assert planner.actions.tolist() == values.astype(np.float64).tolist()
    pose = [1.3, 0.9, 0.4]
    for a in range(2):
        dx, dy, dyaw = (float(v) for v in values[a])  # the float64 formula, by hand
        c, s = math.cos(0.4), math.sin(0.4)
        expected = [1.3 + c * dx - s * dy, 0.9 + s * dx + c * dy, (0.4 + dyaw + math.pi) % (2 * math.pi) - math.pi]
        got = planner.predict(pose, a)
        assert got.dtype == np.float64 and got.tolist() == expected
    assert planner._move.dtype == np.complex128 and planner._turn.dtype == np.complex128
