"""A 12-DoF quadruped for qdframe: the robot of docs/tutorials/robot-plugin.md."""
