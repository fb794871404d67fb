"""Where a plan runs: arenas (:mod:`~qdframe_planning.maps.arena`), walls given as grid maps
(:mod:`~qdframe_planning.maps.gridmap`), the occupancy grid A* searches
(:mod:`~qdframe_planning.maps.grid`) and 2-D box geometry (:mod:`~qdframe_planning.maps.geometry`)."""
