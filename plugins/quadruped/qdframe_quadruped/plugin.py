"""Registers the quadruped's components with qdframe (the module named by the entry point)."""

from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Tasks quadruped_primitive (layer 1), quadruped_walk (layer 2), quadruped_single_layer
    (baseline); robot quadruped (for planners)."""
    from .tasks import QuadrupedPrimitiveTask, QuadrupedRobot, QuadrupedSingleLayerTask, QuadrupedWalkTask

    registry.add("task", "quadruped_primitive", QuadrupedPrimitiveTask)
    registry.add("task", "quadruped_walk", QuadrupedWalkTask)
    registry.add("task", "quadruped_single_layer", QuadrupedSingleLayerTask)
    registry.add("robot", "quadruped", QuadrupedRobot)
