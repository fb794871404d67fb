"""qdframe-planning: MCTS + A* planning, MPC and Bayesian swing-height adaptation (a qdframe plugin)."""
