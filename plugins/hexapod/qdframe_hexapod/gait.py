"""Layer 2: tripod walking controllers composed of layer-1 primitives (thesis section 3.3.1).

Genome (12,) in [0, 1]: [p_s of legs 0..5, p_e of legs 0..5]. Per leg the controller picks from
that leg's repertoire the primitive nearest in descriptor space to
    swing  (p_s -> p_e, height 1 - x)   and   stance (p_e -> p_s, height x or 0),
where x in [0, 0.4] is the swing-height parameter and ``coupling`` chooses the stance height:
  "swing_only" (default): stance height 0 whatever x; only the swing is lowered;
  "thesis":               stance height x, as the thesis pairs them (section 3.4).
The default is the one that keeps layer-2 predictions true (docs/hexapod-physics.md: varying x
moves final points much less with "swing_only").
Tripods TRIPOD_SWING_FIRST = (0, 2, 4) start with their swing, (1, 3, 5) with their stance;
``cycles`` cycles at 1 Hz. Without repertoires the exact inverse map is used (an ideal repertoire).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Sequence

import numpy as np
from scipy.spatial import cKDTree

from . import primitives
from .robot import N_JOINTS, N_LEGS

TRIPOD_SWING_FIRST = (0, 2, 4)
SWING_HEIGHT_MAX = 0.4
Coupling = Literal["swing_only", "thesis"]


@dataclass
class Repertoire:
    """One leg's layer-1 repertoire: genotypes (m, 3) and their descriptors (m, 3)."""

    genotypes: np.ndarray
    descriptors: np.ndarray
    tree: cKDTree = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.genotypes = np.asarray(self.genotypes, dtype=float).reshape(-1, 3)
        self.descriptors = np.asarray(self.descriptors, dtype=float).reshape(-1, 3)
        if len(self.genotypes) == 0 or len(self.genotypes) != len(self.descriptors):
            raise ValueError("a repertoire needs as many genotypes as descriptors, at least one")
        self.tree = cKDTree(self.descriptors)

    def nearest(self, queries: np.ndarray) -> np.ndarray:
        """Genotypes (k, 3) of the primitives nearest to descriptor queries (k, 3)."""
        _, idx = self.tree.query(np.asarray(queries, dtype=float).reshape(-1, 3))
        return self.genotypes[idx]


def primitive_queries(genomes: np.ndarray, swing_height: float = 0.0,
                      coupling: Coupling = "swing_only") -> tuple[np.ndarray, np.ndarray]:
    """Descriptor queries (n, 6, 3) of the swing and of the stance of genomes (n, 12)."""
    if not 0.0 <= swing_height <= SWING_HEIGHT_MAX:
        raise ValueError(f"swing_height must be in [0, {SWING_HEIGHT_MAX}], got {swing_height}")
    if coupling not in ("swing_only", "thesis"):
        raise ValueError(f"coupling must be 'swing_only' or 'thesis', got {coupling!r}")
    g = np.asarray(genomes, dtype=float).reshape(-1, 2 * N_LEGS)
    p_s, p_e = g[:, :N_LEGS], g[:, N_LEGS:]
    stance_h = swing_height if coupling == "thesis" else 0.0
    swing = np.stack([p_s, p_e, np.full_like(p_s, 1.0 - swing_height)], axis=-1)
    stance = np.stack([p_e, p_s, np.full_like(p_s, stance_h)], axis=-1)
    return swing, stance


def select_primitives(queries: np.ndarray, repertoires: Sequence[Repertoire] | None) -> np.ndarray:
    """Genotypes (n, 6, 3) for descriptor queries (n, 6, 3): nearest per leg, or exact if None."""
    if repertoires is None:
        return primitives.genotypes_from_descriptors(queries.reshape(-1, 3)).reshape(queries.shape)
    if len(repertoires) != N_LEGS:
        raise ValueError(f"need {N_LEGS} repertoires, got {len(repertoires)}")
    out = np.empty_like(queries)
    for leg, rep in enumerate(repertoires):
        out[:, leg] = rep.nearest(queries[:, leg])
    return out


def walk_trajectories(genomes: np.ndarray, timestep: float, *,
                      repertoires: Sequence[Repertoire] | None = None, swing_height: float = 0.0,
                      coupling: Coupling = "swing_only", cycles: int = 5) -> np.ndarray:
    """Joint targets (n, cycles / timestep, 18) rad of walking genomes (n, 12)."""
    swing_q, stance_q = primitive_queries(genomes, swing_height, coupling)
    n = swing_q.shape[0]
    t = primitives.half_cycle_times(timestep)
    half = len(t)
    swing = primitives.joint_angles(select_primitives(swing_q, repertoires).reshape(-1, 3), t)
    stance = primitives.joint_angles(select_primitives(stance_q, repertoires).reshape(-1, 3), t)
    swing = swing.reshape(n, N_LEGS, half, 3)
    stance = stance.reshape(n, N_LEGS, half, 3)
    first = np.zeros(N_LEGS, dtype=bool)
    first[list(TRIPOD_SWING_FIRST)] = True
    head = np.where(first[None, :, None, None], swing, stance)
    tail = np.where(first[None, :, None, None], stance, swing)
    cycle = np.concatenate([head, tail], axis=2)  # (n, 6, 2 half, 3)
    traj = np.tile(cycle, (1, 1, cycles, 1))  # (n, 6, steps, 3)
    return traj.transpose(0, 2, 1, 3).reshape(n, cycles * 2 * half, N_JOINTS)
