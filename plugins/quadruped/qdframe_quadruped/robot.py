"""The quadruped: four 3-DoF legs from the hexapod plugin's URDF generator, and its trot.

Leg order: 0 left-front, 1 left-rear, 2 right-front, 3 right-rear (hips at x = +-0.10 m,
y = +-0.05 m); the legs' segments, servos and friction are the hexapod's. Joint vector (12,):
leg-major [yaw, elevation, extension] as in qdframe_hexapod.robot.
Trot: the diagonal pairs (0, 3) and (1, 2) alternate, (0, 3) swinging first.
"""

from qdframe_hexapod.robot import LeggedSpec

QUADRUPED = LeggedSpec(
    name="quadruped",
    body_size=(0.24, 0.14, 0.04),
    body_mass=0.8,
    hips=((0.10, 0.05), (-0.10, 0.05), (0.10, -0.05), (-0.10, -0.05)),
    splays=(-0.5, 0.5, -0.5, 0.5),  # front legs turned 0.5 rad forward, rear legs backward
)
TROT_SWING_FIRST = (0, 3)
