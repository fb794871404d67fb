"""Planners: the components a plan file's ``planner:`` names (registry kind ``planner``).

A planner component is a class registered with ``registry.add("planner", NAME, cls)`` and
constructed from the plan file's parameters, which qdframe.recipes.schema checks as it does every
component's: keyword parameters with annotations, ``Literal`` for choices. An optional class
attribute ``aliases`` maps other accepted parameter names to its own (``mcts``: ``C`` ->
``exploration``). Once per run the component builds the planner the MPC loop calls::

    build(actions, walls, bounds, robot_radius) -> run planner
        actions (n, 3): the repertoire's (dx m, dy m, dyaw rad), displacement in the robot's frame
        walls (w, 4): wall boxes (xmin, ymin, xmax, ymax) in metres; bounds (4,): the arena's
        robot_radius: metres
    run_planner.plan(pose (3,), goal (2,), goal_radius, rng, guide) -> decision
        pose (x, y, yaw) in m and rad; rng: a numpy Generator; guide: the goal's astar guide
        (guide.AStarGuide: next A* waypoint and path length from any position)
        decision.action: int, the repertoire index to execute next
        decision.predicted_pose: (3,), where the repertoire says the robot lands
    run_planner.observe(action, pose_before (3,), pose_after (3,))   optional: called by the MPC
        loop after each executed controller with the world poses before and after it

Registered by this plugin: ``mcts`` (mcts.MCTSConfig, building mcts.MCTSPlanner) and ``rte``
(rte.RTEConfig: MCTS over the repertoire corrected from the robot's moves, for damage recovery). A plugin adds its
own without touching this package (plugins/planning/tests/astar_follower.py, plain A* path following).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from qdframe_planning.search.guide import AStarGuide


class Decision(Protocol):
    action: int
    predicted_pose: np.ndarray


class RunPlanner(Protocol):
    def plan(self, pose, goal, goal_radius: float, rng: np.random.Generator, guide: AStarGuide) -> Decision: ...


class Planner(Protocol):
    def build(self, actions, walls, bounds, robot_radius: float) -> RunPlanner: ...
