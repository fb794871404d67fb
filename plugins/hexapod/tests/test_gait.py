
import numpy as np
import pytest

from hexapod_cases import FORWARD
from qdframe_hexapod import primitives as P
from qdframe_hexapod.baseline import baseline_trajectories
from qdframe_hexapod.gait import Repertoire, primitive_queries, walk_trajectories


def test_repertoire_nearest():
    d = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.5], [1.0, 1.0, 1.0]])
    rep = Repertoire(P.genotypes_from_descriptors(d), d)
    got = rep.nearest(np.array([[0.4, 0.6, 0.5], [0.9, 0.8, 1.0]]))
    np.testing.assert_allclose(got, P.genotypes_from_descriptors(d[[1, 2]]))


def test_walk_trajectory_layout():
    g = np.random.default_rng(0).random((3, 12))
    traj = walk_trajectories(g, 1 / 240)
    assert traj.shape == (3, 1200, 18)
    p_s, p_e = g[:, :6], g[:, 6:]
    yaw0 = traj[:, 0, 0::3]
    start = np.where(np.isin(np.arange(6), [0, 2, 4]), p_s, p_e)  # tripod {0,2,4} swings first
    np.testing.assert_allclose(0.5 + yaw0 / (2 * P.YAW_SCALE), start, atol=1e-12)
    # swing-first legs lift (elevation < 0) in the first half cycle, the others press down
    elev_quarter = traj[0, 60, 1::3]
    assert (elev_quarter[[0, 2, 4]] < 0).all() and (elev_quarter[[1, 3, 5]] > 0).all()
    np.testing.assert_allclose(traj[:, :240], traj[:, 240:480])  # periodic, 1 Hz


def test_swing_height_couplings():
    swing, stance = primitive_queries(FORWARD[None], 0.3, "thesis")
    assert np.allclose(swing[..., 2], 0.7) and np.allclose(stance[..., 2], 0.3)
    swing, stance = primitive_queries(FORWARD[None], 0.3, "swing_only")
    assert np.allclose(swing[..., 2], 0.7) and np.allclose(stance[..., 2], 0.0)
    with pytest.raises(ValueError):
        primitive_queries(FORWARD[None], 0.5)


def test_repertoire_walk_close_to_exact():
    grid = np.stack(np.meshgrid(*[np.linspace(0, 1, 11)] * 3, indexing="ij"), -1).reshape(-1, 3)
    reps = [Repertoire(P.genotypes_from_descriptors(grid), grid)] * 6
    g = FORWARD[None]
    np.testing.assert_allclose(walk_trajectories(g, 0.01, repertoires=reps),
                               walk_trajectories(g, 0.01), atol=1e-12)  # grid holds 0.2 and 0.8


def test_baseline_yaw_bounded():
    g = np.random.default_rng(0).uniform(-1, 1, (4, 18))
    traj = baseline_trajectories(g, 1 / 240)
    assert traj.shape == (4, 1200, 18)
    assert np.abs(traj[..., 0::3]).max() <= P.YAW_SCALE + 1e-12
    assert np.isclose(np.abs(traj[..., 0::3]).max(), P.YAW_SCALE)  # random genomes hit the bound
    # unclipped joints follow the periodic functions over full cycles
    np.testing.assert_allclose(traj[:, :240, 1::3], traj[:, 240:480, 1::3], atol=1e-12)
