"""Registers the hexapod plugin's components with qdframe."""

from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Hexapod tasks are added here as they are built."""
