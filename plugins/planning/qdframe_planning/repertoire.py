"""The repertoire a plan runs with: a complete run folder's final archive as planner actions.

actions (n, 3) = (descriptor x m, descriptor y m, the "yaw" extra rad): the displacement in the
robot's frame at the start of the controller and its change of yaw; genomes (n, g): the controllers
the robot executes; slots (n,): their container slots (for trajectory.json).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from qdframe.legacy import renamed
from qdframe_planning.errors import PlanError


def load_actions(run_dir: Path, min_distance: float = 0.0, with_slots: bool = False):
    """(actions (n, 3) = (dx, dy, dyaw), genomes (n, g)) of a complete run folder's archive, and the
    members' container slots (n,) when with_slots; controllers moving less than min_distance (m) are
    dropped. A PlanError when the archive cannot be planned with."""
    from qdframe.storage.results import load_archive

    archive = load_archive(run_dir)
    if len(archive["genome"]) == 0:
        raise PlanError(f"{run_dir}: the repertoire is empty (its final container has no controllers)")
    if "yaw" not in archive:
        raise PlanError(f"{run_dir}: the archive has no 'yaw' extra (final yaw in the start frame); "
                        "it is not a walking-controller repertoire")
    desc = np.asarray(archive["descriptor"], dtype=float)
    if desc.ndim != 2 or desc.shape[1] != 2:
        raise PlanError(f"{run_dir}: descriptors must be final (x, y), got shape {desc.shape}")
    actions = np.column_stack([desc, np.asarray(archive["yaw"], dtype=float)])
    genomes = np.asarray(archive["genome"], dtype=float)
    keep = np.hypot(actions[:, 0], actions[:, 1]) >= min_distance
    if not keep.any():
        raise PlanError(f"{run_dir}: no controller moves at least min_distance = {min_distance} m")
    if with_slots:
        return actions[keep], genomes[keep], np.asarray(archive["slot"])[keep]
    return actions[keep], genomes[keep]


__getattr__ = renamed(__name__, {"load_repertoire": "load_actions"})  # its name until the hexapod's leg repertoires took it
