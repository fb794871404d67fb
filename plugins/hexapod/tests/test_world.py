"""HexapodRobot (world.py): the robot contract over the simulated world, on each engine."""

import math

import numpy as np
import pytest
from hexapod_cases import BACKWARD, FORWARD, TURN_LEFT

from qdframe.plugins import load_registry
from qdframe.robot import Robot, Step
from qdframe_hexapod.engines.contract import ENGINES
from qdframe_hexapod.world import HexapodRobot, footprint_radius

TIMESTEP = 1 / 120


def _patch(height, spacing=0.1, fill=0.8, seed=1):
    """Low boxes on a jittered grid around the origin (the arena terrain rule of the planning plugin)."""
    rng = np.random.default_rng(seed)
    boxes = []
    for x in np.arange(-1.15, 1.2, spacing):
        for y in np.arange(-0.75, 0.8, spacing):
            if rng.random() < fill:
                side = rng.uniform(0.03, 0.07, size=2)
                h = rng.uniform(*height)
                jitter = rng.uniform(-1, 1, size=2) * (spacing - side) / 2
                boxes.append(((x + jitter[0], y + jitter[1], h / 2), (side[0] / 2, side[1] / 2, h / 2)))
    return boxes


def test_registered_as_robot_hexapod():
    cls = load_registry().get("robot", "hexapod")
    assert cls is HexapodRobot and issubclass(cls, Robot)
    assert 0.25 < HexapodRobot().radius < 0.35
    assert HexapodRobot().radius == pytest.approx(footprint_radius() + 0.02)


@pytest.mark.parametrize("engine", ENGINES)
def test_rotated_start_rotates_the_walk_and_is_deterministic(engine):
    robot = HexapodRobot(timestep=TIMESTEP, engine=engine)
    robot.build([], [])
    base = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0)
    assert isinstance(base, Step) and base.valid and base.collisions == 0 and base.wall_contacts == 0
    assert base.pose[0] > 0.4  # forward is +x at yaw 0
    start = np.array([1.0, -0.5, 2.0])
    turned = robot.execute(FORWARD, start, 0.0)
    c, s = math.cos(start[2]), math.sin(start[2])
    expected = start[:2] + np.array([[c, -s], [s, c]]) @ base.pose[:2]
    assert np.linalg.norm(turned.pose[:2] - expected) < 0.05
    assert abs((turned.pose[2] - start[2] - base.pose[2] + np.pi) % (2 * np.pi) - np.pi) < 0.12  # physics is not exactly invariant
    again = robot.execute(FORWARD, start, 0.0)
    np.testing.assert_array_equal(again.pose, turned.pose)
    robot.close()


@pytest.mark.parametrize("engine", ENGINES)
def test_low_boxes_trip_a_low_swing_more_than_a_high_one(engine):
    robot = HexapodRobot(timestep=TIMESTEP, engine=engine)
    robot.build([], _patch((0.05, 0.07)))
    trips = {x: sum(robot.execute(g, (0.0, 0.0, 0.0), x).collisions for g in (FORWARD, BACKWARD))
             for x in (0.0, 0.4)}
    assert trips[0.0] > 0
    assert trips[0.4] > 1.3 * trips[0.0]
    robot.close()


@pytest.mark.parametrize("engine", ENGINES)
def test_walls_count_as_wall_contacts_not_collisions(engine):
    robot = HexapodRobot(timestep=TIMESTEP, engine=engine)
    wall = ((0.55, 0.0, 0.25), (0.05, 1.0, 0.25))  # across the forward walk
    robot.build([wall], [])
    step = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0)
    assert step.wall_contacts > 0 and step.collisions == 0
    assert step.pose[0] < 0.4  # stopped by the wall (a free walk goes 0.6 m)
    robot.close()


def test_walks_settings_come_from_the_layer2_run_folder(tmp_path):
    import yaml

    from qdframe.errors import UserError

    run = tmp_path / "layer2"
    run.mkdir()
    legs = [str(tmp_path / f"leg{i}") for i in range(6)]
    (run / "recipe.yaml").write_text(yaml.safe_dump(
        {"task": {"type": "hexapod_walk", "repertoires": legs, "timestep": 1 / 120, "coupling": "thesis"}}))
    robot = HexapodRobot(walks=str(run))
    assert robot.repertoire_sources == legs and robot.timestep == 1 / 120 and robot.coupling == "thesis"
    robot = HexapodRobot(walks=str(run), timestep=1 / 240, coupling="swing_only")  # explicit values win
    assert robot.timestep == 1 / 240 and robot.coupling == "swing_only" and robot.engine == "pybullet"
    (run / "recipe.yaml").write_text(yaml.safe_dump(
        {"task": {"type": "hexapod_walk", "repertoires": legs, "engine": "mujoco"}}))
    assert HexapodRobot(walks=str(run)).engine == "mujoco"  # walks run on the engine they were evolved on
    assert HexapodRobot(walks=str(run), engine="pybullet").engine == "pybullet"
    assert HexapodRobot(walks=str(run)).cycles == 5  # the walk task's default
    (run / "recipe.yaml").write_text(yaml.safe_dump(
        {"task": {"type": "hexapod_walk", "repertoires": legs, "cycles": 3}}))
    assert HexapodRobot(walks=str(run)).cycles == 3  # walked for as long as they were evolved
    assert HexapodRobot(walks=str(run), cycles=2).cycles == 2
    (run / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "hexapod_primitive", "leg": 0}}))
    with pytest.raises(UserError, match="not a hexapod_walk run"):
        HexapodRobot(walks=str(run))


@pytest.mark.parametrize("engine", ENGINES)
def test_reset_free_controllers_run_on_from_the_robots_state(engine):
    """Reset-free: the second controller goes on from where the first left the robot. Oracle: one
    simulator run of the first trajectory, then (no reset) the ramp from the joints' angles to the
    second's first targets, written here, and the second trajectory."""
    from qdframe_hexapod.engines import make_simulator

    robot = HexapodRobot(timestep=TIMESTEP, engine=engine, reset_free=True, transition=0.1)
    robot.build([], [])
    first = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0)
    second = robot.execute(TURN_LEFT, first.pose, 0.2)
    sim = make_simulator(engine, timestep=TIMESTEP)
    sim.run(robot.trajectory(FORWARD, 0.0), start_pose=(0.0, 0.0, 0.0))
    q, nxt = sim.joint_angles(), robot.trajectory(TURN_LEFT, 0.2)
    lead = round(0.1 / TIMESTEP)
    ramp = np.array([q + (nxt[0] - q) * ((i + 1) / lead) for i in range(lead)])  # pybullet is chaotic: same rounding
    expected = sim.run(np.vstack([ramp, nxt]), reset=False)
    sim.close()
    np.testing.assert_array_equal(second.pose, expected.world_pose)
    # it is not the re-placed robot's walk from the same pose: the robot was not settled anew
    replaced = HexapodRobot(timestep=TIMESTEP, engine=engine, reset_free=False)
    replaced.build([], [])
    assert np.abs(replaced.execute(TURN_LEFT, first.pose, 0.2).pose - second.pose).max() > 1e-3
    # asked for from another pose (a plan's from_start), it is placed and settled there
    fresh = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0)
    np.testing.assert_array_equal(fresh.pose, first.pose)
    robot.close()
    replaced.close()


def test_reset_free_refuses_a_negative_transition():
    from qdframe.errors import UserError

    with pytest.raises(UserError, match="transition: must be >= 0"):
        HexapodRobot(reset_free=True, transition=-0.1)
