"""qdframe: a modular Quality-Diversity framework following Cully & Demiris's unifying framework."""

from qdframe import legacy as _legacy  # noqa: F401  (the moved modules' old import paths)

__version__ = "0.1.0"
