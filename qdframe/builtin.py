"""Registers qdframe's built-in components through the same plugin hook as any third party."""

from .plugins import hookimpl


@hookimpl
def qdframe_register(registry):
    """Built-in containers, scores, selectors, variation operators and executors."""
