"""Registers the hexapod plugin's components with qdframe."""

from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Tasks hexapod_primitive (layer 1), hexapod_walk (layer 2), hexapod_single_layer (baseline);
    robot hexapod (for planners)."""
    from qdframe_hexapod.tasks import HexapodPrimitiveTask, HexapodSingleLayerTask, HexapodWalkTask

    registry.add("task", "hexapod_primitive", HexapodPrimitiveTask)
    registry.add("task", "hexapod_walk", HexapodWalkTask)
    registry.add("task", "hexapod_single_layer", HexapodSingleLayerTask)
    from qdframe_hexapod.world import HexapodRobot

    registry.add("robot", "hexapod", HexapodRobot)
    from qdframe_hexapod.study.layer1 import Layer1StudyCommand
    from qdframe_hexapod.replay import ReplayCommand

    registry.add("command", "replay", ReplayCommand())
    registry.add("command", "layer1-study", Layer1StudyCommand())
    from qdframe_hexapod.study.report import DllmReport

    registry.add("stage", "dllm_report", DllmReport)
