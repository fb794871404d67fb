"""The rover of docs/tutorials/rover as the cheap robot of the planning tests: a complete run folder of
its controllers, and plan files driving it (the tutorial's plugin and astar_follower.py on the path)."""

import json
import sys
from pathlib import Path

import numpy as np
import yaml

from qdframe.storage import checkpoint

HERE = Path(__file__).resolve().parent
ROVER = HERE.parents[2] / "docs" / "tutorials" / "rover"


def make_rover_run(folder: Path) -> Path:
    """A complete rover run folder: wheel-speed pairs on a 0.05 m/s grid evaluated by the rover task
    (2 s), those turning at most 2 rad (|v_right - v_left| <= 0.3 m/s): the planners' straight
    segment from start to end is then a fair model of the arc (a wrapped yaw hides a loop)."""
    sys.path.insert(0, str(ROVER))
    try:
        from rover_plugin import RoverTask
    finally:
        sys.path.remove(str(ROVER))
    v = np.linspace(-1, 1, 41)
    genomes = np.array([(a, b) for a in v for b in v if abs(a) + abs(b) > 0 and abs(a - b) <= 0.3 + 1e-9])
    ev = RoverTask(duration=2.0).evaluate(genomes, None)
    folder.mkdir(parents=True)
    n = len(genomes)
    checkpoint.save(folder / "container", {"generation": 0}, {
        "container/occupied": np.ones(n, bool), "container/genome": genomes,
        "container/descriptor": ev.descriptors, "container/fitness": ev.fitness,
        "container/extra/yaw": ev.extras["yaw"], "container/id": np.arange(n),
        "container/parent_id": -np.ones(n, int)})
    (folder / "run.json").write_text(json.dumps({"status": "complete"}))
    (folder / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "rover", "duration": 2.0}}))
    return folder


def plan_file(folder: Path, run: Path, **keys) -> Path:
    """folder/plan.yaml: the rover in the tutorial's arena (a wall x 1.8-2.2, y 0-2.6; goal (3.3, 0.7)),
    with the A* follower planner and a fixed swing unless keys say otherwise (None drops a key)."""
    plan = {"plugins": ["rover_plugin", "astar_follower"], "arena": str(ROVER / "arena.yaml"),
            "repertoire": str(run), "robot": {"type": "rover", "walks": "${repertoire}"},
            "planner": {"type": "astar_follow"}, "adaptation": {"type": "fixed", "value": 0.0},
            "max_steps": 40, **keys}
    path = folder / "plan.yaml"
    path.write_text(yaml.safe_dump({k: v for k, v in plan.items() if v is not None}))
    return path
