import inspect

import numpy as np
import pytest

from hexapod_cases import FORWARD
from qdframe.plugins import load_registry
from qdframe.robot import Step
from qdframe_hexapod.planner_robot import HexapodRobot

WALL = ((0.45, 0.0, 0.1), (0.02, 0.4, 0.1))  # across the path of a forward walk from the origin
STONE = ((0.45, 3.0, 0.03), (0.05, 0.3, 0.03))  # across the path of one from (0, 3)


def test_registered_with_keyword_only_typed_parameters():
    assert load_registry().get("robot", "hexapod") is HexapodRobot
    for param in list(inspect.signature(HexapodRobot.__init__).parameters.values())[1:]:
        assert param.kind is inspect.Parameter.KEYWORD_ONLY and param.annotation is not param.empty


def test_radius_covers_the_feet():
    assert 0.25 < HexapodRobot().radius < 0.32


def test_execute_counts_walls_and_obstacles_apart():
    robot = HexapodRobot()
    with pytest.raises(RuntimeError):
        robot.execute(FORWARD, (0, 0, 0), 0.0)
    robot.build([WALL], [STONE])
    try:
        blocked = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.0)
        stone = robot.execute(FORWARD, (0.0, 3.0, 0.0), 0.0)
        free = robot.execute(FORWARD, (0.0, -3.0, 0.0), 0.2)
    finally:
        robot.close()
    assert isinstance(blocked, Step)
    assert blocked.wall_contacts > 0 and blocked.collisions == 0
    assert blocked.pose[0] < 0.45  # the wall stops it
    assert stone.collisions > 0 and stone.wall_contacts == 0
    assert free.valid and free.collisions == 0 and free.wall_contacts == 0
    assert free.pose[0] > 0.5 and abs(free.pose[1] + 3.0) < 0.1  # world pose


def test_single_layer_controller():
    robot = HexapodRobot(controller="single_layer")
    robot.build([], [])
    try:
        step = robot.execute(np.zeros(18), (1.0, 1.0, 0.5), 0.3)
    finally:
        robot.close()
    assert step.valid and np.allclose(step.pose, [1.0, 1.0, 0.5], atol=0.02)
    with pytest.raises(ValueError):
        HexapodRobot(controller="fly")
