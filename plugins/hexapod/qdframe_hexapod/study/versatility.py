"""Versatility of the layer-1 repertoires (thesis section 4.1.3, figure 4.3).

Layer 2 only asks for primitives of height 1 (swings) and 0 (stances), so a leg's candidates
are the primitives some such query can reach: those nearest to at least one point of a dense
lattice on the faces h = 0 and h = 1 of the descriptor cube. A candidate is *used* when at
least one controller of the final layer-2 repertoire selects it (swing or stance). Versatility
is used / candidates, per leg.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from qdframe.storage.results import RunDir, load_archive

from qdframe_hexapod import gait
from qdframe_hexapod.tasks import load_leg_repertoire


def face_queries(resolution: int = 200) -> np.ndarray:
    """(2 * resolution^2, 3) lattice points on the faces h = 0 and h = 1 of [0, 1]^3."""
    u = (np.arange(resolution) + 0.5) / resolution
    ps, pe = (a.ravel() for a in np.meshgrid(u, u, indexing="ij"))
    return np.concatenate([np.column_stack([ps, pe, np.full_like(ps, h)]) for h in (0.0, 1.0)])


def versatility(layer2_run: str | Path, resolution: int = 200) -> dict:
    """Per leg: candidates, used, versatility; from a layer-2 run whose recipe names its
    repertoires (task.repertoires)."""
    recipe = RunDir(layer2_run).read_recipe()
    task = recipe["task"]
    sources = task.get("repertoires")
    if not sources:
        raise ValueError(f"{layer2_run}: the run names no layer-1 repertoires (task.repertoires)")
    repertoires = [load_leg_repertoire(s) for s in sources]
    genomes = load_archive(layer2_run)["genome"]
    swing, stance = gait.primitive_queries(genomes, task.get("swing_height", 0.0),
                                           task.get("coupling", "swing_only"))
    faces = face_queries(resolution)
    legs = []
    for leg, rep in enumerate(repertoires):
        candidates = np.unique(rep.tree.query(faces)[1])
        chosen = np.unique(rep.tree.query(np.vstack([swing[:, leg], stance[:, leg]]))[1])
        used = np.intersect1d(chosen, candidates)
        legs.append({"leg": leg, "repertoire": int(len(rep.descriptors)),
                     "candidates": int(candidates.size), "used": int(used.size),
                     "versatility": float(used.size / candidates.size)})
    return {"legs": legs, "mean": float(np.mean([leg["versatility"] for leg in legs])),
            "controllers": int(len(genomes))}
