"""Damage recovery: M-BOA's GP against scikit-learn, the frame of a move, and RTE on a robot whose
controllers all go somewhere else than the repertoire says."""

import math

import numpy as np
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

from qdframe_planning.maps.arena import arena_from_dict
from qdframe_planning.adapt.mboa import RepertoireGP, displacement, matern52
from qdframe_planning.search.mcts import MCTSConfig
from qdframe_planning.mpc import run_mpc
from qdframe_planning.search.rte import RTEConfig
from qdframe_planning.synthetic import KinematicExecutor, arc_repertoire


def test_matern52_is_scikit_learns():
    r = np.linspace(0, 3, 31)
    x = np.column_stack([r, np.zeros_like(r)])
    expected = Matern(length_scale=1.0, nu=2.5)(x[:1], x)[0]
    np.testing.assert_allclose(matern52(r), expected, rtol=1e-12)


def test_posterior_is_scikit_learns_gp_on_the_residuals():
    rng = np.random.default_rng(3)
    actions = np.column_stack([rng.uniform(-1, 1, 60), rng.uniform(-0.5, 0.5, 60), rng.uniform(-1, 1, 60)])
    ls, std, noise = 0.2, np.array([0.2, 0.1, 0.5]), 0.1
    gp = RepertoireGP(actions, length_scale=ls, signal_std=std, noise=noise)
    tried = [5, 17, 17, 40, 2]
    achieved = actions[tried] + rng.normal(0, 0.1, (len(tried), 3))
    for i, a in zip(tried, achieved):
        gp.observe(i, a)
    span = max(np.ptp(actions[:, 0]), np.ptp(actions[:, 1]))
    x = actions[:, :2] / span
    for k in range(3):
        kernel = ConstantKernel(std[k] ** 2, "fixed") * Matern(ls, "fixed", nu=2.5) + WhiteKernel(noise * std[k] ** 2, "fixed")
        sk = GaussianProcessRegressor(kernel, optimizer=None).fit(x[tried], achieved[:, k] - actions[tried, k])
        mean, sd = sk.predict(x, return_std=True)
        np.testing.assert_allclose(gp.mean[:, k], actions[:, k] + mean, atol=1e-9)
        # scikit-learn's std includes the observation noise; ours is the latent function's
        np.testing.assert_allclose(gp.std[:, k] ** 2 + noise * std[k] ** 2, sd ** 2, atol=1e-9)


def test_yaw_residuals_wrap():
    actions = np.array([[0.3, 0.0, 3.0], [0.3, 0.1, 0.0]])
    gp = RepertoireGP(actions, noise=1e-6)
    gp.observe(0, [0.3, 0.0, -3.0])  # 2 pi - 6 = 0.283 rad past +pi, not -6 rad
    assert gp.mean[0, 2] == pytest.approx(3.0 + (2 * math.pi - 6.0) - 2 * math.pi, abs=1e-4)


def test_displacement_is_in_the_frame_at_the_start():
    rng = np.random.default_rng(0)
    for _ in range(20):
        before = np.array([*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi)])
        d = np.array([*rng.uniform(-1, 1, 2), rng.uniform(-1, 1)])
        rot = np.array([[math.cos(before[2]), -math.sin(before[2])], [math.sin(before[2]), math.cos(before[2])]])
        after = np.array([*(before[:2] + rot @ d[:2]), before[2] + d[2]])
        np.testing.assert_allclose(displacement(before, after), d, atol=1e-12)


ACTIONS = arc_repertoire(1200, seed=0)
# the damaged robot: every controller goes 40 % shorter and turns 0.5 rad further to the right
# (rotated (dx, dy), dyaw - 0.5): smooth over the descriptor space, as a lost leg's effect is
ANGLE = -0.5
DAMAGED = np.column_stack([0.6 * (np.cos(ANGLE) * ACTIONS[:, 0] - np.sin(ANGLE) * ACTIONS[:, 1]),
                           0.6 * (np.sin(ANGLE) * ACTIONS[:, 0] + np.cos(ANGLE) * ACTIONS[:, 1]),
                           ACTIONS[:, 2] + ANGLE])
ARENA = {"size": [8, 8], "start": [1.0, 1.0, 0.0], "goals": [[6.5, 6.5]]}


def drive(config, seed):
    arena = arena_from_dict(ARENA)
    planner = config.build(ACTIONS, arena.walls, arena.bounds, 0.2)
    robot = KinematicExecutor(DAMAGED, arena.walls, arena.start, bounds=arena.bounds, noise=(0.01, 0.01), seed=seed)
    ep = run_mpc(planner, arena.occupancy(), arena.start, arena.goals[0], arena.goal_radius, robot,
                 swing="max_swing", max_steps=25, seed=seed)
    errors = [np.hypot(*(s.pose[:2] - s.predicted_pose[:2])) for s in ep.steps]
    return ep, errors


def test_rte_learns_the_damage_and_plain_mcts_does_not():
    runs = {name: [drive(cfg, seed) for seed in range(3)]
            for name, cfg in (("mcts", MCTSConfig(iterations=300)), ("rte", RTEConfig(iterations=300)))}
    for (ep_m, err_m), (ep_r, err_r) in zip(runs["mcts"], runs["rte"]):
        assert ep_r.status == "reached", ep_r.message
        # the first move of both is planned from the repertoire as it is: its error is the damage's
        a = ep_r.steps[0].action
        assert err_r[0] == pytest.approx(np.hypot(*(DAMAGED[a, :2] - ACTIONS[a, :2])), abs=0.05)
    # after three trials RTE's predictions are about half as wrong as the repertoire's
    late_rte = np.median(np.concatenate([err[3:] for _, err in runs["rte"]]))
    all_mcts = np.median(np.concatenate([err for _, err in runs["mcts"]]))
    assert all_mcts > 0.3 and late_rte < 0.7 * all_mcts, (late_rte, all_mcts)
    assert sum(len(ep.steps) for ep, _ in runs["rte"]) < sum(len(ep.steps) for ep, _ in runs["mcts"])


def test_rte_without_trials_plans_as_mcts():
    arena = arena_from_dict(ARENA)
    a = MCTSConfig(iterations=200, expansion="uniform").build(ACTIONS, arena.walls, arena.bounds, 0.2)
    b = RTEConfig(iterations=200, expansion="uniform").build(ACTIONS, arena.walls, arena.bounds, 0.2)
    pa = a.plan(arena.start, arena.goals[0], 0.25, np.random.default_rng(7))
    pb = b.plan(arena.start, arena.goals[0], 0.25, np.random.default_rng(7))
    assert pa.action == pb.action and np.array_equal(pa.root_visits, pb.root_visits)


@pytest.mark.parametrize("bad", [{"length_scale": 0}, {"noise": -1}, {"signal_std_yaw": 0}])
def test_rte_refuses_non_positive_gp_parameters(bad):
    with pytest.raises(ValueError):
        RTEConfig(**bad)


def test_ite_stops_by_its_rule_and_finds_a_good_controller_of_the_damaged_robot():
    from qdframe_planning.adapt.mboa import ite_trials

    forward = DAMAGED[:, 0]  # what each controller really does forward; brute-force best below
    gp = RepertoireGP(ACTIONS)
    seen = []
    trials = ite_trials(gp, lambda i: seen.append(i) or DAMAGED[i], 0.0, max_trials=20)
    assert [i for i, _ in trials] == seen and len(trials) < 20
    assert [p for _, p in trials] == pytest.approx(forward[seen].tolist())
    # the stop rule, recomputed here from the GP after each prefix of the trials
    check = RepertoireGP(ACTIONS)
    for k, (i, _) in enumerate(trials):
        best_seen = max(p for _, p in trials[:k]) if k else -np.inf
        assert best_seen < 0.9 * check.mean[:, 0].max()  # it went on: not yet 90 % of the prediction
        check.observe(i, DAMAGED[i])
    assert max(p for _, p in trials) >= 0.9 * check.mean[:, 0].max()
    assert max(p for _, p in trials) >= 0.8 * forward.max()
