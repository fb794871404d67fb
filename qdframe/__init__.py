"""qdframe: a modular Quality-Diversity framework following Cully & Demiris's unifying framework."""

__version__ = "0.1.0"
