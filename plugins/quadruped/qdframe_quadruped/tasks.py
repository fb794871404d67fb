"""The quadruped's tasks and planning robot: the hexapod plugin's generic legged classes with this
robot's spec and gait.

A subclass only sets class attributes: ``spec`` (the robot), ``swing_first`` (the legs whose
gait starts with a swing) and ``walk_low`` / ``walk_high`` (the walks' descriptor box: the reach
of 5 cycles, measured by benchmarks/reach.py). Everything else (genomes, descriptors, fitness,
physics, the repertoire lookup) is the hexapod plugin's, documented there.
"""

import numpy as np
from qdframe_hexapod.tasks import PrimitiveTask, SingleLayerTask, WalkTask
from qdframe_hexapod.world import WalkingRobot

from .robot import QUADRUPED, TROT_SWING_FIRST

# benchmarks/reach.py: x in [-0.48, 0.46] m, y in [-0.58, 0.49] m (200 random walks, 81 side
# strides, 200 random baselines, none invalid): a 1.2 m square around the start.
REACH_LOW = np.array([-0.6, -0.6])
REACH_HIGH = np.array([0.6, 0.6])


class QuadrupedPrimitiveTask(PrimitiveTask):
    """Layer 1 for one quadruped leg (``leg`` 0..3, order in robot.py): genome (a1, a2, phi) in
    [-1, 1]^3 -> descriptor (p_s, p_e, h) in [0, 1]^3, kinematic, fitness 0."""

    spec = QUADRUPED


class QuadrupedWalkTask(WalkTask):
    """Layer 2: genome (8,) in [0, 1] (p_s of legs 0..3, then p_e), trot -> final (x, y) m in the
    start frame, fitness -|theta|; repertoires: the 4 layer-1 run folders, leg order of robot.py."""

    spec = QUADRUPED
    swing_first = TROT_SWING_FIRST
    walk_low = REACH_LOW
    walk_high = REACH_HIGH


class QuadrupedSingleLayerTask(SingleLayerTask):
    """Baseline: genome (12,) in [-1, 1] ([a1, a2, phi] per leg) -> the walks' descriptor and
    fitness; full 1 Hz cycles for ``duration`` s, no gait imposed."""

    spec = QUADRUPED
    walk_low = REACH_LOW
    walk_high = REACH_HIGH


class QuadrupedRobot(WalkingRobot):
    """The quadruped executing its layer-2 (quadruped_walk) controllers, for planners."""

    spec = QUADRUPED
    swing_first = TROT_SWING_FIRST
    walk_task = "quadruped_walk"
