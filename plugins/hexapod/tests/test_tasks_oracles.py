"""The hexapod tasks against values written here: the layer-1 task's defaults and descriptor box,
the physics tasks' base defaults, and a walk task's controllers looked up in the repertoires it
was given (a one-primitive repertoire per leg: constant yaw -pi/8 phi, elevation 0). No physics."""

import math

import numpy as np
import pytest
from hexapod_cases import FORWARD

from qdframe_hexapod.tasks import HexapodPrimitiveTask, HexapodWalkTask, _PhysicsTask
from stand_ins import one_primitive_repertoires  # plugins/hexapod/tests


def test_the_primitive_task_defaults_to_leg_0_and_its_unit_cube():
    task = HexapodPrimitiveTask()
    assert task.leg == 0
    np.testing.assert_array_equal(task.descriptor_low, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(task.descriptor_high, [1.0, 1.0, 1.0])
    np.testing.assert_array_equal(task.genome_low, [-1.0, -1.0, -1.0])
    np.testing.assert_array_equal(task.genome_high, [1.0, 1.0, 1.0])
    assert task.genome_dim == task.descriptor_dim == 3


def test_a_physics_task_reads_orientation_as_a_direction_by_default():
    class Plain(_PhysicsTask):
        def __init__(self):
            super().__init__(1 / 240, False, 0.03, 0.1, "pybullet")

    task = Plain()
    assert task.orientation == "direction" and task.fitness_low == -math.pi
    assert task.fitness_name == "-|arrival-orientation error| (rad)"


def test_walk_controllers_come_from_the_repertoires_given(tmp_path):
    """Each leg's repertoire holds one primitive, (a1, a2, phi) = (0, 0, phi_leg): whatever the
    genome asks, that leg's yaw holds -pi/8 phi_leg, its elevation and extension 0."""
    phis = [-0.6, -0.3, 0.0, 0.2, 0.5, 0.9]
    sources = one_primitive_repertoires(tmp_path, phis)
    task = HexapodWalkTask(repertoires=sources, timestep=1 / 120, cycles=1)
    traj = task.trajectories(np.stack([FORWARD, FORWARD[::-1]]))
    assert traj.shape == (2, 120, 18)
    for leg, phi in enumerate(phis):
        np.testing.assert_allclose(traj[:, :, 3 * leg], -math.pi / 8 * phi, rtol=0, atol=1e-15)
        np.testing.assert_allclose(traj[:, :, 3 * leg + 1:3 * leg + 3], 0.0, rtol=0, atol=1e-15)


class Scripted:
    def __init__(self, poses):
        self.poses = list(poses)

    def run(self, traj):
        from qdframe_hexapod.engines.contract import RunResult

        pose = np.array(self.poses.pop(0), dtype=float)
        return RunResult(pose=pose, world_pose=pose, start_world_pose=np.zeros(3), flipped=False, launched=False,
                         max_tilt=0.0, max_rise=0.0, collisions=0, wall_contacts=0, steps=1)


@pytest.mark.parametrize("orientation", ["direction", "axis"])
def test_min_distance_decides_where_the_tangent_is_read(orientation):
    """min_distance 0.5 m: a walk ending 0.32 m away is scored against the start orientation
    (theta = yaw = 0.4), one ending 0.6 m away against its arc's tangent 2 atan2(y, x)."""
    task = HexapodWalkTask(min_distance=0.5, timestep=1 / 120, cycles=1, orientation=orientation)
    task.simulator = Scripted([(0.3, 0.1, 0.4), (0.6, 0.0, 0.4)])
    ev = task.evaluate(np.full((2, 12), 0.5))
    np.testing.assert_allclose(ev.extras["orientation_error"], [0.4, 0.4], atol=1e-12)
    np.testing.assert_allclose(ev.fitness, [-0.4, -0.4], atol=1e-12)
    task.simulator = Scripted([(0.6, 0.3, 0.4)])
    tangent = 2 * math.atan2(0.3, 0.6)
    ev = task.evaluate(np.full((1, 12), 0.5))
    np.testing.assert_allclose(ev.extras["orientation_error"], [0.4 - tangent], atol=1e-12)


def test_min_distance_zero_is_taken():
    """min_distance >= 0 m: 0 (every walk scored against its arc's tangent) is a legal setting."""
    assert HexapodWalkTask(min_distance=0.0).min_distance == 0.0
    with pytest.raises(ValueError, match=r"^min_distance must be >= 0 m, got -0\.01$"):
        HexapodWalkTask(min_distance=-0.01)
