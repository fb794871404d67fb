"""qdframe-hexapod: an 18-DoF pybullet hexapod and its repertoires (a qdframe plugin).

The legged toolkit (robot: LeggedSpec and URDF; primitives, gait, fitness, baseline; tasks), the
physics engines behind one contract (engines/), the hexapod as a planning robot (world, replay),
and the DLLM reproduction study (study/).
"""

from qdframe.legacy import alias

# the import paths of the modules moved into engines/ and study/
MOVED = {
    "qdframe_hexapod.simulator": "qdframe_hexapod.engines",
    "qdframe_hexapod.pybullet_sim": "qdframe_hexapod.engines.pybullet_engine",
    "qdframe_hexapod.mujoco_sim": "qdframe_hexapod.engines.mujoco_engine",
    "qdframe_hexapod.dllm_report": "qdframe_hexapod.study.report",
    "qdframe_hexapod.layer1_study": "qdframe_hexapod.study.layer1",
    "qdframe_hexapod.versatility": "qdframe_hexapod.study.versatility",
    "qdframe_hexapod.thesis": "qdframe_hexapod.study.thesis",
    "qdframe_hexapod.verdicts": "qdframe_hexapod.study.verdicts",
}
alias(MOVED)
