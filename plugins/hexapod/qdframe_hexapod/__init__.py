"""qdframe-hexapod: an 18-DoF pybullet hexapod and its repertoires (a qdframe plugin)."""
