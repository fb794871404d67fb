"""Registers the planning plugin's components with qdframe."""

from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Command ``plan`` and pipeline stage ``plan`` (runner.py: MPC with a robot), planners ``mcts`` and
    ``rte`` (planners.py), adaptations ``gp_ucb``, ``fixed``, ``min_swing``, ``max_swing`` (adaptations.py)."""
    from qdframe_planning.adapt.adaptations import ADAPTATIONS
    from qdframe_planning.commands import PlanCommand, PlanStage
    from qdframe_planning.search.mcts import MCTSConfig
    from qdframe_planning.search.rte import RTEConfig

    registry.add("command", "plan", PlanCommand())
    registry.add("stage", "plan", PlanStage)
    registry.add("planner", "mcts", MCTSConfig)
    registry.add("planner", "rte", RTEConfig)
    for name, cls in ADAPTATIONS.items():
        registry.add("adaptation", name, cls)
