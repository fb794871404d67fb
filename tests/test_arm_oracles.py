"""The planar arm's documented default and its kinematics by hand (qdframe/tasks/arm.py)."""

import numpy as np

from qdframe.tasks.arm import PlanarArm


def test_the_default_arm_has_ten_joints_of_a_tenth_of_a_metre():
    arm = PlanarArm()
    assert arm.genome_dim == 10 and arm.genome_low.tolist() == [-np.pi] * 10
    bent = np.zeros((1, 10))
    bent[0, 5] = np.pi / 2  # the second half of the arm points up: (0.5, 0.5)
    ev = arm.evaluate(bent, np.zeros(1, dtype=np.uint64))
    np.testing.assert_allclose(ev.descriptors[0], [0.5, 0.5], atol=1e-12)
    assert ev.fitness[0] == -np.var(bent[0])
