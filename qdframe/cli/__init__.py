"""The ``qdframe`` command line (:mod:`~qdframe.cli.main`), its built-in commands
(:mod:`~qdframe.cli.commands`) and the reference it prints (:mod:`~qdframe.cli.reference`)."""

from qdframe.cli.main import main

__all__ = ["main"]
