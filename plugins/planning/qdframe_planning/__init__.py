"""qdframe-planning: MCTS + A* planning, MPC and Bayesian swing-height adaptation (a qdframe plugin).

Public API (one concept per module):
- arena: load_arena(path), arena_from_dict(data, source), Arena, TerrainRegion, ArenaError
- gridmap: GridMap (walls from an ASCII or Moving AI grid map), parse_rows, read_movingai
- grid: OccupancyGrid (walls inflated by the robot radius, default 10 x 10 cells)
- astar: astar(blocked, start, goal, cell_size) -> Path | None, cost_to_go(blocked, goal, cell_size)
- guide: AStarGuide(grid, goal): next A* waypoint and path-length estimate from any position
- planners: the planner contract (registry kind "planner"): Planner, RunPlanner, Decision
- mcts: MCTSConfig (planner "mcts"), MCTSPlanner(actions, walls, bounds, robot_radius, config).plan(...) -> Plan
- bo: SwingHeightBO, GaussianProcess, objective, energy_per_step
- adaptations: the adaptation contract (registry kind "adaptation"): GPUCB, FixedSwing, MinSwing,
  MaxSwing, make_swing_policy(name)
- mpc: run_mpc(...) -> Episode, run_goals(...), Executor (the seam to a physics robot)
- synthetic: arc_repertoire(n), KinematicExecutor (a stand-in robot for tests and benchmarks)
- reference: shortest_first_moves (exhaustive search, the known answer of small problems)
- plan: plan files, load_plan(path) -> Plan (validated), PlanError
- repertoire: load_repertoire(run_dir) -> actions (n, 3), genomes
- runner: run_plan(plan, out) (the robot, the adapted parameter, the variants' MPC runs)
- outputs: trajectory.json, summary.json / summary.md, figures
- plot (imported on demand, it loads matplotlib): plot_episode, plot_bo
See docs/planning.md for the decisions behind each.
"""

from .adaptations import GPUCB, FixedSwing, MaxSwing, MinSwing, SwingPolicy, make_swing_policy
from .arena import Arena, ArenaError, TerrainRegion, arena_from_dict, load_arena
from .astar import Path, astar, cost_to_go
from .bo import GaussianProcess, SwingHeightBO, energy_per_step, objective
from .grid import OccupancyGrid
from .gridmap import GridMap
from .guide import AStarGuide
from .mcts import MCTSConfig, MCTSPlanner, Plan
from .mpc import Episode, Executor, Step, run_goals, run_mpc
from .planners import Decision, Planner, RunPlanner
from .synthetic import KinematicExecutor, arc_repertoire

__all__ = [
    "Arena", "ArenaError", "TerrainRegion", "arena_from_dict", "load_arena", "GridMap",
    "Path", "astar", "cost_to_go",
    "GaussianProcess", "SwingHeightBO", "energy_per_step", "objective",
    "OccupancyGrid", "AStarGuide", "MCTSConfig", "MCTSPlanner", "Plan",
    "Decision", "Planner", "RunPlanner",
    "Episode", "Executor", "Step", "run_goals", "run_mpc",
    "GPUCB", "FixedSwing", "MaxSwing", "MinSwing", "SwingPolicy", "make_swing_policy",
    "KinematicExecutor", "arc_repertoire",
]
