"""Layer 2: walking controllers composed of layer-1 primitives (thesis section 3.3.1), any leg count.

Genome (2 L,) in [0, 1] for L legs (12 for the hexapod): [p_s of legs 0..L-1, p_e of legs
0..L-1]. Per leg the controller picks from
that leg's repertoire the primitive nearest in descriptor space to
    swing  (p_s -> p_e, height 1 - x)   and   stance (p_e -> p_s, height x or 0),
where x in [0, 0.4] is the swing-height parameter and ``coupling`` chooses the stance height:
  "swing_only" (default): stance height 0 whatever x; only the swing is lowered;
  "thesis":               stance height x, as the thesis pairs them (section 3.4).
The default is the one that keeps layer-2 predictions true (docs/hexapod-physics.md: varying x
moves final points much less with "swing_only").
The legs in ``swing_first`` start with their swing, the others with their stance (two-phase gaits:
the hexapod's tripods TRIPOD_SWING_FIRST = (0, 2, 4) and (1, 3, 5), a quadruped's diagonal pairs);
``cycles`` cycles at 1 Hz. Without repertoires the exact inverse map is used (an ideal repertoire).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Sequence

import numpy as np
from scipy.spatial import cKDTree

from qdframe_hexapod import primitives
from qdframe_hexapod.robot import JOINTS_PER_LEG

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
    """Descriptor queries (n, L, 3) of the swing and of the stance of genomes (n, 2 L)."""
    if not 0.0 <= swing_height <= SWING_HEIGHT_MAX:
        raise ValueError(f"swing_height must be in [0, {SWING_HEIGHT_MAX}], got {swing_height}")
    if coupling not in ("swing_only", "thesis"):
        raise ValueError(f"coupling must be 'swing_only' or 'thesis', got {coupling!r}")
    g = np.asarray(genomes, dtype=float)
    g = g.reshape(-1, g.shape[-1])
    if g.shape[1] % 2:
        raise ValueError(f"a walking genome has 2 genes per leg, got {g.shape[1]}")
    n_legs = g.shape[1] // 2
    p_s, p_e = g[:, :n_legs], g[:, n_legs:]
    stance_h = swing_height if coupling == "thesis" else 0.0
    swing = np.stack([p_s, p_e, np.full_like(p_s, 1.0 - swing_height)], axis=-1)
    stance = np.stack([p_e, p_s, np.full_like(p_s, stance_h)], axis=-1)
    return swing, stance


def select_primitives(queries: np.ndarray, repertoires: Sequence[Repertoire] | None) -> np.ndarray:
    """Genotypes (n, L, 3) for descriptor queries (n, L, 3): nearest per leg, or exact if None."""
    if repertoires is None:
        return primitives.genotypes_from_descriptors(queries.reshape(-1, 3)).reshape(queries.shape)
    if len(repertoires) != queries.shape[1]:
        raise ValueError(f"need {queries.shape[1]} repertoires, got {len(repertoires)}")
    out = np.empty_like(queries)
    for leg, rep in enumerate(repertoires):
        out[:, leg] = rep.nearest(queries[:, leg])
    return out


def walk_trajectories(genomes: np.ndarray, timestep: float, *,
                      repertoires: Sequence[Repertoire] | None = None, swing_height: float = 0.0,
                      coupling: Coupling = "swing_only", cycles: int = 5,
                      swing_first: Sequence[int] = TRIPOD_SWING_FIRST) -> np.ndarray:
    """Joint targets (n, cycles / timestep, 3 L) rad of walking genomes (n, 2 L); the legs in
    swing_first start with their swing."""
    swing_q, stance_q = primitive_queries(genomes, swing_height, coupling)
    n, n_legs = swing_q.shape[:2]
    t = primitives.half_cycle_times(timestep)
    half = len(t)
    swing = primitives.joint_angles(select_primitives(swing_q, repertoires).reshape(-1, 3), t)
    stance = primitives.joint_angles(select_primitives(stance_q, repertoires).reshape(-1, 3), t)
    swing = swing.reshape(n, n_legs, half, JOINTS_PER_LEG)
    stance = stance.reshape(n, n_legs, half, JOINTS_PER_LEG)
    first = swing_first_mask(swing_first, n_legs)
    head = np.where(first[None, :, None, None], swing, stance)
    tail = np.where(first[None, :, None, None], stance, swing)
    cycle = np.concatenate([head, tail], axis=2)  # (n, L, 2 half, 3)
    traj = np.tile(cycle, (1, 1, cycles, 1))  # (n, L, steps, 3)
    return traj.transpose(0, 2, 1, 3).reshape(n, cycles * 2 * half, JOINTS_PER_LEG * n_legs)


def swing_first_mask(swing_first: Sequence[int], n_legs: int) -> np.ndarray:
    """(L,) bool: True for the legs that start with their swing."""
    legs = list(swing_first)
    if not all(0 <= leg < n_legs for leg in legs):
        raise ValueError(f"swing_first {tuple(legs)} names legs outside 0..{n_legs - 1}")
    first = np.zeros(n_legs, dtype=bool)
    first[legs] = True
    return first
