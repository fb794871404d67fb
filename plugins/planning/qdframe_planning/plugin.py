"""Registers the planning plugin's components with qdframe."""

from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Command ``plan`` and pipeline stage ``plan`` (plan.py: MCTS + A* MPC with a robot)."""
    from .commands import PlanCommand, PlanStage

    registry.add("command", "plan", PlanCommand())
    registry.add("stage", "plan", PlanStage)
