"""Reset-free Trial and Error (Chatzilygeroudis, Vassiliades and Mouret 2018): MCTS over the
repertoire as M-BOA's GP corrects it (registered as planner ``rte``).

The planner is mcts.MCTSPlanner with every controller's predicted displacement replaced by the
GP's posterior mean (mboa.RepertoireGP). After each executed controller the MPC loop calls
``observe(action, pose_before, pose_after)``: the displacement the robot actually made, in its
frame at the start of the controller, becomes a trial of that controller, and the next plan uses
the corrected predictions. The robot is never reset: every trial is a step towards the goal, and
what a trial teaches carries over to the neighbouring controllers in descriptor space and to the
later goals of the run. With no trial observed it plans exactly as ``mcts``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from qdframe_planning.adapt.mboa import RepertoireGP, displacement
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner


@dataclass(frozen=True)
class RTEConfig(MCTSConfig):
    """``mcts``'s parameters, and M-BOA's GP (mboa.py) correcting the repertoire's predicted
    displacements from the trials.

    Parameters:
        length_scale: the Matern 5/2 kernel's length scale over the controllers' predicted (dx,
            dy), in units of the repertoire's span (the larger of the dx and dy ranges) (> 0)
        signal_std_xy: prior standard deviation of the dx and dy corrections (m, > 0)
        signal_std_yaw: prior standard deviation of the dyaw correction (rad, > 0)
        noise: observation noise variance as a fraction of the signal variance (fraction, > 0)
    """

    length_scale: float = 0.15
    signal_std_xy: float = 0.2
    signal_std_yaw: float = 0.6
    noise: float = 0.1

    def __post_init__(self):
        super().__post_init__()
        if min(self.length_scale, self.signal_std_xy, self.signal_std_yaw, self.noise) <= 0:
            raise ValueError("length_scale, signal_std_xy, signal_std_yaw and noise must be > 0")

    def build(self, actions, walls, bounds, robot_radius: float) -> "RTEPlanner":
        return RTEPlanner(actions, walls, bounds, robot_radius, self)


class RTEPlanner(MCTSPlanner):
    """MCTSPlanner whose actions (n, 3) are the GP's posterior means; ``gp`` holds the trials."""

    def __init__(self, actions, walls, bounds, robot_radius: float, config: RTEConfig):
        super().__init__(actions, walls, bounds, robot_radius, config)
        self.gp = RepertoireGP(self.actions, length_scale=config.length_scale, noise=config.noise,
                               signal_std=(config.signal_std_xy, config.signal_std_xy, config.signal_std_yaw))

    def observe(self, action: int, pose_before, pose_after) -> None:
        """Controller action took the robot from pose_before to pose_after (world (x, y, yaw))."""
        self.gp.observe(action, displacement(pose_before, pose_after))
        self.set_actions(self.gp.mean)
