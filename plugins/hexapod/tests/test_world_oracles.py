"""The planning robot (world.py) against values written here: its defaults, its refusals of a
timestep the engine cannot integrate or that does not divide the half cycle, the footprint of a
leg pointing straight out of its hip (|hip| + reach + foot, a yaw of exactly 0), controllers
looked up in the repertoires it was given (a one-primitive repertoire per leg: constant yaw
-pi/8 phi, elevation 0), another robot's legs and gait (the quadruped's trot: legs 0 and 3 lift
first), and the trip rule at its edges (an onset at step 1, at the controller's first step after
a ramp, a normal exactly at side_normal). No physics except one world built without boxes."""

import math

import numpy as np
import pytest
import yaml
from hexapod_cases import FORWARD

from qdframe_hexapod.robot import PEXOD, LeggedSpec
from qdframe_hexapod.engines.contract import RunResult
from qdframe_hexapod.world import HexapodRobot, damaged_spec, footprint_radius
from stand_ins import ScriptedEngine, one_primitive_repertoires  # plugins/hexapod/tests

DT = 1 / 120  # half cycles of 60 steps
LIFT = math.pi / 4




def ends_at(pose):
    return RunResult(pose=np.zeros(3), world_pose=np.array(pose, dtype=float), start_world_pose=np.zeros(3),
                     flipped=False, launched=False, max_tilt=0.0, max_rise=0.0, collisions=0, wall_contacts=0,
                     steps=1)


def scripted(script, results, **kw):
    robot = HexapodRobot(timestep=DT, cycles=1, **kw)
    robot.simulator, robot.obstacle_ids = ScriptedEngine(script, results, joint_angle=0.0), frozenset({7})
    return robot


def test_the_defaults_before_anything_is_built():
    """pybullet, 5 cycles, no transition, no boxes and no contacts yet (the class docstring's)."""
    robot = HexapodRobot()
    assert robot.engine == "pybullet" and robot.cycles == 5 and robot.transition_steps == 0
    assert robot.wall_ids == frozenset() and robot.obstacle_ids == frozenset()
    assert robot.last_other_contacts == 0 and robot.simulator is None


def test_a_timestep_the_engine_cannot_take_or_that_does_not_divide_the_half_cycle_is_refused():
    """1/30 s is above pybullet's 1/40 s bound and 1/70 s above MuJoCo's 1/80 s (pybullet takes
    it); 0.015 s is within the bound but 0.5 / 0.015 is not a whole number of steps (1.5 / 0.015
    would be)."""
    with pytest.raises(ValueError, match=r"above the 0\.025 s \(40 Hz\) that pybullet"):
        HexapodRobot(timestep=1 / 30)
    with pytest.raises(ValueError, match=r"above the 0\.0125 s \(80 Hz\) that mujoco"):
        HexapodRobot(timestep=1 / 70, engine="mujoco")
    with pytest.raises(ValueError, match=r"^timestep 0\.015 s must divide 0\.5 s$"):
        HexapodRobot(timestep=0.015)
    assert HexapodRobot(timestep=1 / 70).timestep == 1 / 70  # pybullet takes it


def test_the_footprint_of_a_leg_pointing_straight_out_of_its_hip():
    """One left leg at hip (0, 1) with no splay points along its hip's direction at yaw 0: its
    foot edge is 1 + coxa + femur + foot radius from the centre, farther than at any other yaw
    (a yaw of 0 is on the 33-point grid over +-pi/8; 34 or 50 points miss it by 0.012 rad or more,
    3.5e-5 m here), and farther than the body's corner."""
    spec = LeggedSpec(hips=((0.0, 1.0),), splays=(0.0,), coxa_length=0.5, femur_length=0.5, foot_radius=0.02)
    assert footprint_radius(spec) == pytest.approx(1.0 + 1.0 + 0.02, rel=1e-12, abs=0)
    # splayed by the whole yaw range, the farthest yaw is the range's edge -pi/8 (the grid's first)
    edge = LeggedSpec(hips=((0.0, 1.0),), splays=(math.pi / 8,), coxa_length=0.5, femur_length=0.5, foot_radius=0.02)
    assert footprint_radius(edge) == pytest.approx(2.02, rel=1e-12, abs=0)


def test_stuck_angles_are_floats():
    _, stuck = damaged_spec(PEXOD, [{"leg": 2, "kind": "stuck", "angles": [1, 0, 0]}])
    assert stuck[2].dtype == np.float64 and stuck[2].tolist() == [1.0, 0.0, 0.0]


def test_controllers_come_from_the_repertoires_given(tmp_path):
    """Each leg's repertoire holds one primitive, (a1, a2, phi) = (0, 0, phi_leg): whatever the
    controller asks, that leg's yaw holds -pi/8 phi_leg and its elevation and extension 0
    (primitives' formula), where the exact inverse map would swing the legs."""
    phis = [-0.6, -0.3, 0.0, 0.2, 0.5, 0.9]
    sources = one_primitive_repertoires(tmp_path, phis)
    robot = HexapodRobot(repertoires=sources, engine="mujoco", timestep=DT, cycles=1)
    try:
        robot.build()
        traj = robot.trajectory(FORWARD, 0.0)
    finally:
        robot.close()
    assert traj.shape == (120, 18)
    for leg, phi in enumerate(phis):
        np.testing.assert_allclose(traj[:, 3 * leg], -math.pi / 8 * phi, rtol=0, atol=1e-15)
        np.testing.assert_allclose(traj[:, 3 * leg + 1:3 * leg + 3], 0.0, rtol=0, atol=1e-15)


def test_the_quadruped_reads_its_four_repertoires_and_trots(tmp_path):
    """QuadrupedRobot: a quadruped_walk run folder names 4 layer-1 runs (6 would be wrong for it);
    its trot lifts legs 0 and 3 in the first half cycle (elevation -pi/4 sin 2 pi t, the highest
    swing a2 = -1) while legs 1 and 2 press (a2 = +1)."""
    from qdframe_quadruped.tasks import QuadrupedRobot

    run = tmp_path / "layer2"
    run.mkdir()
    legs = [str(tmp_path / f"leg{i}") for i in range(4)]
    (run / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "quadruped_walk", "repertoires": legs}}))
    assert QuadrupedRobot(walks=str(run)).repertoire_sources == legs
    robot = QuadrupedRobot(timestep=DT, cycles=1)
    traj = robot.trajectory(np.array([0.2] * 4 + [0.8] * 4), 0.0)
    t = np.arange(60) * DT
    assert traj.shape == (120, 12)
    for leg, sign in ((0, -1), (3, -1), (1, 1), (2, 1)):
        np.testing.assert_allclose(traj[:60, 3 * leg + 1], sign * LIFT * np.sin(2 * math.pi * t), atol=1e-12)
        np.testing.assert_allclose(traj[60:, 3 * leg + 1], -sign * LIFT * np.sin(2 * math.pi * t), atol=1e-12)


def test_an_onset_at_the_second_step_is_counted():
    """Step 0's contacts are where the robot stands; one appearing at step 1 (leg 0 swinging, a
    side) is a trip."""
    robot = scripted({1: [(1, 7, 0.1)]}, [ends_at([0.1, 0.0, 0.0])])
    assert robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0).collisions == 1 and robot.last_other_contacts == 0


def test_a_normal_exactly_at_side_normal_is_not_a_side():
    """|n_z| < side_normal is a side: 0.5 against side_normal 0.5 is a top (another contact)."""
    robot = scripted({10: [(1, 7, -0.5)], 20: [(2, 7, 0.4999)]}, [ends_at([0.1, 0.0, 0.0])], side_normal=0.5)
    assert robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0).collisions == 1 and robot.last_other_contacts == 1


def test_a_swing_begins_at_the_controllers_first_step_after_the_ramp():
    """Going on from the pose it reported with a 0.1 s transition (12 steps at 1/120 s): steps 0-11
    are the ramp (nothing swings), step 12 is the controller's first, where legs 0, 2, 4 swing."""
    robot = scripted({}, [ends_at([0.1, 0.0, 0.0]), ends_at([0.2, 0.0, 0.0])], transition=0.1)
    first = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0)
    robot.simulator.script = {11: [(4, 7, 0.0)], 12: [(1, 7, 0.0)]}
    step = robot.execute(FORWARD, first.pose, 0.0)
    assert robot.simulator.calls[1]["reset"] is False and len(robot.simulator.calls[1]["traj"]) == 132
    assert step.collisions == 1 and robot.last_other_contacts == 1
