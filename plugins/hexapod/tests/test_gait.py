
import numpy as np
import pytest

from hexapod_cases import FORWARD
from qdframe_hexapod import primitives as P
from qdframe_hexapod.baseline import baseline_trajectories
from qdframe_hexapod.gait import Repertoire, primitive_queries, select_primitives, swing_first_mask, walk_trajectories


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


def servo_angles(a1, a2, phi, t):
    """The thesis's servo signals as joint angles [yaw, elevation, extension] (primitives.py)."""
    import math

    s1 = math.pi / 8 * (a1 * (math.cos(2 * math.pi * t) - 1) + phi)
    s2 = math.pi / 4 * a2 * math.sin(2 * math.pi * t)
    return [-s1, s2, -s2]


@pytest.mark.parametrize("coupling, height", [("thesis", 0.25), ("swing_only", 0.4), ("swing_only", 0.0)])
def test_walk_against_an_explicit_loop(coupling, height):
    """Four legs, legs 0 and 3 swinging first, two cycles, a different small repertoire per leg:
    each step's joint targets from brute-force nearest primitives and the servo formulas."""
    rng = np.random.default_rng(7)
    legs, dt, cycles, first = 4, 0.125, 2, (0, 3)
    reps = []
    for _ in range(legs):
        d = rng.random((25, 3))
        reps.append(Repertoire(P.genotypes_from_descriptors(d), d))
    genomes = rng.random((2, 2 * legs))
    got = walk_trajectories(genomes, dt, repertoires=reps, swing_height=height, coupling=coupling,
                            cycles=cycles, swing_first=first)
    half = 4  # 0.5 s / 0.125 s
    assert got.shape == (2, cycles * 2 * half, 3 * legs)
    stance_h = height if coupling == "thesis" else 0.0
    for n, g in enumerate(genomes):
        for leg in range(legs):
            p_s, p_e = g[leg], g[legs + leg]
            picks = []
            for q in ([p_s, p_e, 1 - height], [p_e, p_s, stance_h]):  # swing, stance
                i = int(np.argmin(np.linalg.norm(reps[leg].descriptors - q, axis=1)))
                picks.append(reps[leg].genotypes[i])
            order = picks if leg in first else picks[::-1]
            for step in range(cycles * 2 * half):
                k = step % (2 * half)
                a1, a2, phi = order[k // half]
                expected = servo_angles(a1, a2, phi, (k % half) * dt)
                assert got[n, step, 3 * leg:3 * leg + 3].tolist() == pytest.approx(expected, abs=1e-12)


def test_without_repertoires_the_exact_inverse_is_used():
    """No repertoire: the primitive whose descriptor is exactly the query, (a1, a2, phi) =
    (p_e - p_s, 1 - 2 h, 1 - 2 p_s) for the swing (p_s, p_e, 1)."""
    g = np.array([[0.2, 0.9]])  # one leg
    traj = walk_trajectories(g, 0.25, cycles=1, swing_first=(0,))
    assert traj[0, 1].tolist() == pytest.approx(servo_angles(0.7, -1.0, 0.6, 0.25), abs=1e-12)
    assert traj[0, 3].tolist() == pytest.approx(servo_angles(-0.7, 1.0, -0.8, 0.25), abs=1e-12)  # stance


def test_gait_arguments_are_checked():
    g = np.random.default_rng(0).random((1, 12))
    assert primitive_queries(g, 0.4)[0].shape == (1, 6, 3)  # the maximum is allowed
    with pytest.raises(ValueError, match=r"^swing_height must be in \[0, 0.4\], got -0.1$"):
        primitive_queries(g, -0.1)
    with pytest.raises(ValueError, match="^coupling must be 'swing_only' or 'thesis', got 'both'$"):
        primitive_queries(g, 0.1, "both")
    with pytest.raises(ValueError, match="^a walking genome has 2 genes per leg, got 11$"):
        primitive_queries(g[:, :11])
    d = np.random.default_rng(1).random((5, 3))
    with pytest.raises(ValueError, match="^need 6 repertoires, got 2$"):
        walk_trajectories(g, 0.01, repertoires=[Repertoire(P.genotypes_from_descriptors(d), d)] * 2)
    for bad in ((0, 6), (-1,)):
        with pytest.raises(ValueError, match=r"names legs outside 0\.\.5$"):
            walk_trajectories(g, 0.01, swing_first=bad)
    message = "^a repertoire needs as many genotypes as descriptors, at least one$"
    with pytest.raises(ValueError, match=message):
        Repertoire(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(ValueError, match=message):
        Repertoire(np.zeros((2, 3)), np.zeros((3, 3)))
    assert walk_trajectories(g, 0.01).shape == (1, 500, 18)  # 5 cycles by default


def test_a_repertoire_of_integer_arrays_holds_floats():
    """Integer genotypes and descriptors (corners of the genome box, (p_s, p_e, h) = ((1 - phi) / 2,
    p_s + a1, (1 - a2) / 2) worked out by hand) are held as floats: a genotype that nearest returns
    can be adjusted in place to a fraction (an integer array would truncate 0.25 to 0)."""
    genotypes = np.array([[1, -1, 1], [0, 1, -1]])
    desc = np.array([[0, 1, 1], [1, 1, 0]])
    rep = Repertoire(genotypes, desc)
    assert rep.genotypes.dtype == np.float64 and rep.descriptors.dtype == np.float64
    got = rep.nearest([[0.1, 0.9, 0.8], [0.9, 0.8, 0.1]])
    got[:, 2] = 0.25
    assert got.tolist() == [[1.0, -1.0, 0.25], [0.0, 1.0, 0.25]]


def test_queries_of_a_single_genome_with_integer_genes():
    """A single genome (2 L,) is a batch of one, and integer genes (0 / 1, the ends of [0, 1]) give
    the float queries of the module's formula: swing (p_s, p_e, 1 - x), stance (p_e, p_s, 0)."""
    genome = np.array([0, 1, 1, 0])  # two legs: p_s = (0, 1), p_e = (1, 0)
    swing, stance = primitive_queries(genome, 0.25)
    assert swing.tolist() == [[[0.0, 1.0, 0.75], [1.0, 0.0, 0.75]]]
    assert stance.tolist() == [[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
    swing, stance = primitive_queries(genome, 0.25, "thesis")
    assert stance.tolist() == [[[1.0, 0.0, 0.25], [0.0, 1.0, 0.25]]]


def test_exact_primitives_keep_the_queries_shape():
    """Without repertoires each query (n, L, 3) gets the genotype of the exact inverse
    (a1, a2, phi) = (p_e - p_s, 1 - 2 h, 1 - 2 p_s), in the same (n, L, 3) layout."""
    q = np.random.default_rng(3).random((2, 4, 3))
    got = select_primitives(q, None)
    assert got.shape == (2, 4, 3)
    for n in range(2):
        for leg in range(4):
            p_s, p_e, h = q[n, leg]
            assert got[n, leg].tolist() == pytest.approx([p_e - p_s, 1 - 2 * h, 1 - 2 * p_s], abs=1e-15)


def test_swing_first_mask_is_a_boolean_mask():
    """(L,) bool: it selects the swing-first legs when used as an index."""
    mask = swing_first_mask((0, 2, 4), 6)
    assert mask.dtype == np.bool_
    assert np.arange(6)[mask].tolist() == [0, 2, 4]
    assert np.arange(4)[swing_first_mask((3,), 4)].tolist() == [3]
