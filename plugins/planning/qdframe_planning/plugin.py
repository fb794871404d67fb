"""Registers the planning plugin's components with qdframe."""

from qdframe.plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Planning components are added here as they are built."""
