"""qdframe-planning: MCTS + A* planning, MPC and Bayesian swing-height adaptation (a qdframe plugin).

Public API (one concept per module):
- arena: load_arena(path), arena_from_dict(data, source), Arena, TerrainRegion, ArenaError
- grid: OccupancyGrid (walls inflated by the robot radius, default 10 x 10 cells)
- astar: astar(blocked, start, goal, cell_size) -> Path | None, cost_to_go(blocked, goal, cell_size)
- guide: AStarGuide(grid, goal): next A* waypoint and path-length estimate from any position
- mcts: MCTSPlanner(actions, walls, bounds, robot_radius, config).plan(...) -> Plan, MCTSConfig
- bo: SwingHeightBO, GaussianProcess, objective, energy_per_step
- swing: make_swing_policy(name) for "bo", "min_swing", "max_swing", "fixed"
- mpc: run_mpc(...) -> Episode, run_goals(...), Executor (the seam to a physics robot)
- synthetic: arc_repertoire(n), KinematicExecutor (a stand-in robot for tests and benchmarks)
- reference: shortest_first_moves (exhaustive search, the known answer of small problems)
- plot (imported on demand, it loads matplotlib): plot_episode, plot_bo
See docs/planning.md for the decisions behind each.
"""

from .arena import Arena, ArenaError, TerrainRegion, arena_from_dict, load_arena
from .astar import Path, astar, cost_to_go
from .bo import GaussianProcess, SwingHeightBO, energy_per_step, objective
from .grid import OccupancyGrid
from .guide import AStarGuide
from .mcts import MCTSConfig, MCTSPlanner, Plan
from .mpc import Episode, Executor, Step, run_goals, run_mpc
from .swing import FixedSwing, SwingPolicy, make_swing_policy
from .synthetic import KinematicExecutor, arc_repertoire

__all__ = [
    "Arena", "ArenaError", "TerrainRegion", "arena_from_dict", "load_arena",
    "Path", "astar", "cost_to_go",
    "GaussianProcess", "SwingHeightBO", "energy_per_step", "objective",
    "OccupancyGrid", "AStarGuide", "MCTSConfig", "MCTSPlanner", "Plan",
    "Episode", "Executor", "Step", "run_goals", "run_mpc",
    "FixedSwing", "SwingPolicy", "make_swing_policy",
    "KinematicExecutor", "arc_repertoire",
]
