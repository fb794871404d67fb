"""How the next controller is chosen: the planners a plan's ``planner:`` names
(:mod:`~qdframe_planning.search.planners`), MCTS with progressive widening
(:mod:`~qdframe_planning.search.mcts`) guided by A* (:mod:`~qdframe_planning.search.astar`,
:mod:`~qdframe_planning.search.guide`), Reset-free Trial and Error
(:mod:`~qdframe_planning.search.rte`), and exhaustive search, the known answer of small problems
(:mod:`~qdframe_planning.search.exhaustive`)."""
