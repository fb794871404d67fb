"""Containers: where individuals live. Registered names in brackets.

- :class:`Grid` [grid]: the N-dimensional grid of MAP-Elites.
- :class:`CVTGrid` [cvt]: a centroidal Voronoi tessellation (CVT-MAP-Elites).
- :class:`Archive` [archive]: the unstructured, novelty-threshold archive.
- :class:`Population` [population]: the NS population that classic NS selects parents from.

Every ``add(batch)`` returns an :class:`~qdframe.individuals.AddResult` with one status per
individual: NOT_ADDED, IMPROVED or NEW.
"""

from qdframe.containers.archive import Archive
from qdframe.containers.base import Container, Store
from qdframe.containers.cvt import CVTGrid
from qdframe.containers.grid import Grid
from qdframe.containers.population import Population

__all__ = ["Archive", "CVTGrid", "Container", "Grid", "Population", "Store"]
