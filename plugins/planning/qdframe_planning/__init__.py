"""qdframe-planning: MCTS + A* planning, MPC and Bayesian swing-height adaptation (a qdframe plugin).

Public API (one concept per module), by folder:
- maps/: arena (load_arena(path), arena_from_dict(data, source), Arena, TerrainRegion, ArenaError),
  gridmap (GridMap: walls from an ASCII or Moving AI grid map), grid (OccupancyGrid: walls inflated
  by the robot radius, default 10 x 10 cells), geometry (boxes, segments)
- search/: planners (the planner contract, registry kind "planner": Planner, RunPlanner, Decision),
  mcts (MCTSConfig, planner "mcts"; MCTSPlanner(actions, walls, bounds, robot_radius, config).plan(...)
  -> SearchResult), astar (astar(blocked, start, goal, cell_size) -> GridPath | None, cost_to_go), guide
  (AStarGuide(grid, goal): next A* waypoint from any position), rte (Reset-free Trial and Error),
  exhaustive (shortest_first_moves: the known answer of small problems)
- adapt/: adaptations (the adaptation contract, registry kind "adaptation": GPUCB, FixedSwing,
  MinSwing, MaxSwing, make_swing_policy(name)), bo (SwingHeightBO, GaussianProcess, objective,
  energy_per_step), mboa (M-BOA's model of a damaged robot)
- mpc: run_mpc(...) -> Episode, run_goals(...), Execute (the seam to a physics robot)
- plan: plan files, load_plan(path) -> Plan (validated); errors: PlanError
- repertoire: load_actions(run_dir) -> actions (n, 3), genomes
- runner: run_plan(plan, out) (the robot, the adapted parameter, the variants' MPC runs)
- outputs: trajectory.json, summary.json / summary.md, figures
- synthetic: arc_repertoire(n), KinematicExecutor (a stand-in robot for tests and benchmarks)
- plot (imported on demand, it loads matplotlib): plot_episode, plot_bo
See docs/planning.md for the decisions behind each.
"""

from qdframe.legacy import alias, renamed
from qdframe_planning.adapt.adaptations import GPUCB, FixedSwing, MaxSwing, MinSwing, SwingPolicy, make_swing_policy
from qdframe_planning.maps.arena import Arena, ArenaError, TerrainRegion, arena_from_dict, load_arena
from qdframe_planning.search.astar import GridPath, astar, cost_to_go
from qdframe_planning.adapt.bo import GaussianProcess, SwingHeightBO, energy_per_step, objective
from qdframe_planning.maps.grid import OccupancyGrid
from qdframe_planning.maps.gridmap import GridMap
from qdframe_planning.search.guide import AStarGuide
from qdframe_planning.search.mcts import MCTSConfig, MCTSPlanner, SearchResult
from qdframe_planning.mpc import Episode, Execute, Step, run_goals, run_mpc
from qdframe_planning.search.planners import Decision, Planner, RunPlanner
from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire

# the import paths of the modules moved into maps/, search/ and adapt/
MOVED = {f"qdframe_planning.{old}": f"qdframe_planning.{new}" for old, new in {
    "arena": "maps.arena", "gridmap": "maps.gridmap", "geometry": "maps.geometry", "grid": "maps.grid",
    "astar": "search.astar", "mcts": "search.mcts", "rte": "search.rte", "guide": "search.guide",
    "reference": "search.exhaustive", "planners": "search.planners",
    "mboa": "adapt.mboa", "bo": "adapt.bo", "adaptations": "adapt.adaptations"}.items()}
alias(MOVED)

# names renamed so as not to clash (with pathlib.Path, plan.Plan, qdframe's executors)
RENAMED = {"Path": "GridPath", "Plan": "SearchResult", "Executor": "Execute"}

__getattr__ = renamed(__name__, RENAMED)

__all__ = [
    "Arena", "ArenaError", "TerrainRegion", "arena_from_dict", "load_arena", "GridMap",
    "GridPath", "astar", "cost_to_go",
    "GaussianProcess", "SwingHeightBO", "energy_per_step", "objective",
    "OccupancyGrid", "AStarGuide", "MCTSConfig", "MCTSPlanner", "SearchResult",
    "Decision", "Planner", "RunPlanner",
    "Episode", "Execute", "Step", "run_goals", "run_mpc",
    "GPUCB", "FixedSwing", "MaxSwing", "MinSwing", "SwingPolicy", "make_swing_policy",
    "KinematicExecutor", "arc_repertoire",
]
