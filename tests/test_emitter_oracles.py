"""Emitters and schedulers against their definitions, computed by hand or written out here.

CMA-ES: one tell against Hansen's tutorial update written out below (eqs. of "The CMA Evolution
Strategy: A Tutorial", 2016, Table 1 defaults, c_m = 1, positive weights), for a 2-D state with
a rotated covariance. CMA-ME / CMA-MAE: each ranker, the two selection rules, the restart rules
and the resampling of out-of-bounds samples on batches of five whose answers are written in the
test. Schedulers: the Fixed split against its formula and the Bandit's UCB1 counts, rewards and
choices for three emitters computed by hand. Each test takes well under a second.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from qdframe.containers import Grid, Population
from qdframe.emitters import CMAES
from qdframe.schedulers import Bandit, Fixed
from qdframe.emitters.cma import CMAMAE, CMAME
from qdframe.schedulers.base import split
from qdframe.emitters.selection import Selection
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED, AddResult, Individuals

I8 = np.int8


def batch(genomes, descriptors, fitness, first_id=0):
    n = len(fitness)
    return Individuals(np.asarray(genomes, float), np.asarray(descriptors, float), np.asarray(fitness, float),
                       np.arange(first_id, first_id + n), np.full(n, -1))


class Loop:
    """What an emitter reads of the loop: its generator, bounds, containers and scores."""

    def __init__(self, feedback=None, *, seed=0, low=(-1.0, -1.0), high=(1.0, 1.0), container=None,
                 population=None, scores=None, soft_archive=None):
        self.rng = np.random.default_rng(seed)
        self.feedback = feedback
        self.container = container if container is not None else feedback
        self.population, self.soft_archive = population, soft_archive
        self.scores = scores or {}
        self.low, self.high = np.array(low, float), np.array(high, float)


def twin(rng):
    """A generator in the same state as rng (to replay its draws)."""
    other = np.random.default_rng()
    other.bit_generator.state = rng.bit_generator.state
    return other


def grid_with(genomes, fitness):
    """A 2-D 4x4 grid over [0, 1]^2 holding one member per genome (descriptor = genome)."""
    g = Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2)
    g.add(batch(genomes, genomes, fitness, first_id=100))
    return g


# --- CMA-ES ------------------------------------------------------------------------------------
def hansen_params(n, mu):
    """Table 1 of Hansen's tutorial, positive weights only (w_i for i <= mu, normalised)."""
    w = np.array([math.log(mu + 0.5) - math.log(i) for i in range(1, mu + 1)])
    w = w / w.sum()
    mueff = 1 / np.sum(w ** 2)
    cc = (4 + mueff / n) / (n + 4 + 2 * mueff / n)
    cs = (mueff + 2) / (n + mueff + 5)
    c1 = 2 / ((n + 1.3) ** 2 + mueff)
    cmu = min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff))
    damps = 1 + 2 * max(0, math.sqrt((mueff - 1) / (n + 1)) - 1) + cs
    return w, mueff, cc, cs, c1, cmu, damps


def hansen_tell(s, parents, lam, evaluated):
    """One generation of the tutorial's update from state s (dict of arrays), parents best
    first; C^-1/2 from the last eigendecomposition (B, D), which is refreshed when more than
    lam / (2 (c1 + cmu) n) evaluations passed since it was made (purecma's lazy rule)."""
    s = {k: np.array(v, dtype=float) for k, v in s.items()}
    n = s["mean"].size
    w, mueff, cc, cs, c1, cmu, damps = hansen_params(n, len(parents))
    chi = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n ** 2))
    evals = s["evals"] + evaluated
    y = (parents - s["mean"]) / s["sigma"]
    yw = sum(wi * yi for wi, yi in zip(w, y))
    B, D = s["basis"], s["scales"]
    c_inv_sqrt = B @ np.diag(1 / D) @ B.T
    ps = (1 - cs) * s["ps"] + math.sqrt(cs * (2 - cs) * mueff) * c_inv_sqrt @ yw
    g = evals / lam  # generations so far, this one included
    h = np.linalg.norm(ps) / math.sqrt(1 - (1 - cs) ** (2 * g)) / chi < 1.4 + 2 / (n + 1)
    pc = (1 - cc) * s["pc"] + h * math.sqrt(cc * (2 - cc) * mueff) * yw
    delta = (1 - h) * cc * (2 - cc)
    cov = (1 - c1 - cmu + delta * c1) * s["cov"] + c1 * np.outer(pc, pc) \
        + cmu * sum(wi * np.outer(yi, yi) for wi, yi in zip(w, y))
    sigma = s["sigma"] * math.exp(min(1.0, cs / damps * (np.linalg.norm(ps) / chi - 1)))
    out = dict(s, mean=s["mean"] + s["sigma"] * yw, ps=ps, pc=pc, cov=cov, sigma=sigma, evals=evals)
    if evals - s["eigen_evals"] > lam / (2 * (c1 + cmu) * n):
        values, vectors = np.linalg.eigh(cov)
        out.update(basis=vectors, scales=np.sqrt(values), eigen_evals=evals)
    return out, bool(h)


def rotated_state(evals=8, eigen_evals=8, ps=(0.3, -0.2)):
    rot = np.array([[math.cos(0.4), -math.sin(0.4)], [math.sin(0.4), math.cos(0.4)]])
    scales = np.array([0.5, 2.0])
    return {"mean": np.array([0.2, -0.1]), "sigma": 0.7, "cov": rot @ np.diag(scales ** 2) @ rot.T,
            "pc": np.array([0.1, 0.05]), "ps": np.array(ps), "basis": rot, "scales": scales,
            "evals": evals, "eigen_evals": eigen_evals}


def test_cmaes_parameters_are_hansens_defaults():
    es = CMAES(dim=2, sigma0=0.5, batch_size=4)
    w, mueff, cc, cs, c1, cmu, damps = es.params(2)
    # by hand: ln 2.5 - ln 1 = 0.91629, ln 2.5 - ln 2 = 0.22314, normalised
    np.testing.assert_allclose(w, [0.804163, 0.195837], atol=1e-6)
    assert mueff == pytest.approx(1.459790, abs=1e-6)
    assert (cc, cs, c1, cmu, damps) == pytest.approx((0.634052, 0.408969, 0.161946, 0.016589, 1.408969), abs=1e-6)
    assert es.chi_n == pytest.approx(math.sqrt(2) * (1 - 1 / 8 + 1 / 84), rel=1e-15)
    assert es.params(1)[5] == 0.0  # one parent: no rank-mu update
    # damps's sqrt((mueff - 1) / (n + 1)) - 1 term is positive only when mueff > n + 2
    for n, mu in ((1, 12), (2, 2), (3, 1), (5, 7), (40, 30)):
        got = CMAES(dim=n, sigma0=1.0, batch_size=2 * mu).params(mu)
        for a, b in zip(got, hansen_params(n, mu)):
            np.testing.assert_allclose(a, b, rtol=1e-13, atol=0)
    assert CMAES(dim=1, sigma0=1, batch_size=2).params(12)[6] > 1 + CMAES(dim=1, sigma0=1, batch_size=2).params(12)[3]


@pytest.mark.parametrize("evals, eigen_evals, ps, hsig", [
    (8, 8, (0.3, -0.2), True),      # no new eigendecomposition (4 evaluations since: fewer than 5.6)
    (8, 2, (0.3, -0.2), True),      # 10 since: a new one
    # hsig's statistic |ps| / sqrt(1 - (1 - cs)^(2 g)) / chi_n either side of 1.4 + 2 / 3, at the
    # first generation (g = 1: 2.054, 2.087) and the third (2.048, 2.077)
    (0, 0, (0.4, -0.2), True),
    (0, 0, (0.48, -0.24), False),
    (8, 8, (1.35, -0.675), True),
    (8, 8, (1.42, -0.71), False),
    (8, 8, (30.0, -20.0), False),   # a long path: sigma's factor capped at e
])
def test_cmaes_tell_is_one_step_of_hansens_update(evals, eigen_evals, ps, hsig):
    state = rotated_state(evals, eigen_evals, ps)
    es = CMAES(dim=2, sigma0=0.5, batch_size=4)
    es.load_state(state)
    parents = np.array([[0.9, 0.4], [-0.3, 1.2]])
    es.tell(parents, 4)
    want, h = hansen_tell(state, parents, 4, 4)
    assert h == hsig
    if ps[0] > 10:
        assert es.sigma == pytest.approx(0.7 * math.e, rel=1e-12)
    for k in ("mean", "sigma", "cov", "pc", "ps", "evals", "eigen_evals", "scales"):
        np.testing.assert_allclose(getattr(es, k), want[k], rtol=1e-12, atol=1e-14, err_msg=k)
    # eigenvectors up to their signs
    np.testing.assert_allclose(np.abs(es.basis.T @ want["basis"]), np.eye(2), atol=1e-12)
    assert np.array_equal(es.cov, es.cov.T)


def test_cmaes_one_parent_and_a_second_generation():
    state = rotated_state(4, 0)
    es = CMAES(dim=2, sigma0=0.5, batch_size=4)
    es.load_state(state)
    p1, p2 = np.array([[1.5, -0.5]]), np.array([[0.1, 0.2], [0.4, -0.9], [1.0, 1.0]])
    es.tell(p1, 4)
    want, _ = hansen_tell(state, p1, 4, 4)
    es.tell(p2, 4)
    want, _ = hansen_tell(want, p2, 4, 4)
    for k in ("mean", "sigma", "cov", "pc", "ps", "evals", "eigen_evals", "scales"):
        np.testing.assert_allclose(getattr(es, k), want[k], rtol=1e-12, atol=1e-14, err_msg=k)


def test_cmaes_eigendecomposition_runs_on_one_blas_thread(monkeypatch):
    from threadpoolctl import threadpool_info, threadpool_limits

    seen, eigh = [], np.linalg.eigh

    def counting(a):
        seen.append([i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"])
        return eigh(a)

    monkeypatch.setattr(np.linalg, "eigh", counting)
    es = CMAES(dim=2, sigma0=0.5, batch_size=4)
    es.load_state(rotated_state(8, 2))
    with threadpool_limits(limits=2, user_api="blas"):
        es.tell(np.array([[0.9, 0.4], [-0.3, 1.2]]), 4)
        after = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    assert seen and all(n == [1] * len(n) for n in seen) and after == [2] * len(after)


def test_cmaes_ask_samples_mean_plus_sigma_b_d_z():
    es = CMAES(dim=2, sigma0=0.5, batch_size=4)
    s = rotated_state()
    es.load_state(s)
    rng = np.random.default_rng(7)
    z = twin(rng).standard_normal((5, 2))
    x = es.ask(5, rng)
    np.testing.assert_allclose(x, s["mean"] + s["sigma"] * (s["basis"] @ np.diag(s["scales"]) @ z.T).T, rtol=1e-14)


def test_cmaes_reset_no_parents_and_checks():
    es = CMAES(dim=3, sigma0=0.25, batch_size=6)
    assert es.dim == 3 and es.sigma0 == 0.25 and es.batch_size == 6
    np.testing.assert_array_equal(es.mean, np.zeros(3))
    es = CMAES(dim=2, sigma0=0.25, batch_size=6)
    es.load_state(rotated_state())
    before = es.state()
    es.tell(np.zeros((0, 2)), 6)  # nobody taken: only the evaluations count
    after = es.state()
    assert after["evals"] == before["evals"] + 6
    assert all(np.array_equal(after[k], before[k]) for k in before if k != "evals")
    x0 = np.array([1.0, 2.0])
    es.reset(x0)
    x0[0] = 9.0  # the mean is a copy
    np.testing.assert_array_equal(es.mean, [1.0, 2.0])
    assert es.sigma == 0.25 and es.evals == 0 and es.eigen_evals == 0
    for k, v in (("cov", np.eye(2)), ("basis", np.eye(2)), ("scales", np.ones(2)), ("pc", np.zeros(2)),
                 ("ps", np.zeros(2))):
        np.testing.assert_array_equal(getattr(es, k), v, err_msg=k)
    for kwargs in ({"dim": 0, "sigma0": 1, "batch_size": 2}, {"dim": 1, "sigma0": 0, "batch_size": 2},
                   {"dim": 1, "sigma0": 1, "batch_size": 1}):
        with pytest.raises(ValueError) as e:
            CMAES(**kwargs)
        assert str(e.value) == (f"cma-es: need dim >= 1, sigma0 > 0 and batch_size >= 2, got "
                                f"{kwargs['dim']}, {kwargs['sigma0']}, {kwargs['batch_size']}")


def test_cmaes_stop_rules_at_their_bounds():
    es = CMAES(dim=2, sigma0=1.0, batch_size=4)
    assert not es.converged()
    es.scales = np.array([1e7, 1.0])  # condition number exactly 1e14: not above
    assert not es.converged()
    es.scales = np.array([1.0000001e7, 1.0])
    assert es.converged()
    es.scales, es.sigma = np.array([1.0, 1.0]), 1e-11  # largest deviation exactly 1e-11: not below
    assert not es.converged()
    es.sigma = 0.999e-11
    assert es.converged()
    es.scales, es.sigma = np.array([0.5, 2.0]), 0.6e-11  # 1.2e-11: the largest scale counts
    assert not es.converged()


def test_cmaes_state_is_every_array_and_a_copy():
    es = CMAES(dim=2, sigma0=0.5, batch_size=4)
    s = rotated_state(evals=12, eigen_evals=4)
    es.load_state(s)
    out = es.state()
    assert set(out) == {"mean", "sigma", "cov", "pc", "ps", "basis", "scales", "evals", "eigen_evals"}
    for k, v in s.items():
        np.testing.assert_array_equal(out[k], v, err_msg=k)
    assert isinstance(es.evals, int) and isinstance(es.sigma, float)
    s["mean"][0] = 99.0  # the loaded arrays are the emitter's own
    assert es.mean[0] == 0.2


# --- CMA-ME: rankers ------------------------------------------------------------------------------
# five samples: fitness, improvement value, container status, batch status, descriptor
FIT = [0.3, 0.9, 0.1, 0.5, np.nan]
VALUE = [0.2, -0.4, 0.7, 0.2, np.nan]
STATUS = [IMPROVED, NEW, NEW, NOT_ADDED, NOT_ADDED]
BATCH_STATUS = [IMPROVED, NEW, NEW, IMPROVED, NOT_ADDED]
DESC = [[0.1, 0.2], [0.5, 0.1], [0.9, 0.9], [0.2, 0.3], [np.nan, np.nan]]
GENOMES = [[0.1, 0.1], [0.2, -0.3], [-0.5, 0.4], [0.6, 0.6], [-0.9, -0.2]]


def emitter(feedback=None, **kw):
    kw = {"genome_dim": 2, "genome_low": [-1, -1], "genome_high": [1, 1], "descriptor_low": [0, 0],
          "descriptor_high": [1, 2], **kw}
    em = CMAME(**kw)
    em.setup(5, Loop(feedback if feedback is not None else grid_with([[0.5, 0.5]], [1.0])))
    return em


def result(status=STATUS, batch_status=BATCH_STATUS, value=VALUE):
    return AddResult(np.array(status, I8), np.zeros(len(status), np.int64), np.array(value, float),
                     None if batch_status is None else np.array(batch_status, I8))


@pytest.mark.parametrize("ranker, statuses, order, ranked", [
    # imp: value, nan last, ties in batch order (0 before 3)
    ("imp", "batch", [2, 0, 3, 1, 4], [0.7, 0.2, 0.2, -0.4, -np.inf]),
    ("obj", "batch", [1, 3, 0, 2, 4], [0.9, 0.5, 0.3, 0.1, -np.inf]),
    # rd: descriptor @ direction (-1, 1): 0.1, -0.4, 0.0, 0.1, nan
    ("rd", "batch", [0, 3, 2, 1, 4], [0.1, 0.1, 0.0, -0.4, -np.inf]),
    # two stages on the batch statuses (new 1, 2; improved 0, 3; not added 4), then the value
    ("2imp", "batch", [2, 1, 0, 3, 4], [[2, 0.7], [2, -0.4], [1, 0.2], [1, 0.2], [0, -np.inf]]),
    ("2obj", "batch", [1, 2, 3, 0, 4], [[2, 0.9], [2, 0.1], [1, 0.5], [1, 0.3], [0, -np.inf]]),
    ("2rd", "batch", [2, 1, 0, 3, 4], [[2, 0.0], [2, -0.4], [1, 0.1], [1, 0.1], [0, -np.inf]]),
    # on the container's own statuses 3 is not added: after 0, before 4
    ("2obj", "sequential", [1, 2, 0, 3, 4], [[2, 0.9], [2, 0.1], [1, 0.3], [0, 0.5], [0, -np.inf]]),
    ("2imp", "sequential", [2, 1, 0, 3, 4], [[2, 0.7], [2, -0.4], [1, 0.2], [0, 0.2], [0, -np.inf]]),
])
def test_rankers_by_hand(ranker, statuses, order, ranked):
    em = emitter(ranker=ranker, statuses=statuses)
    em.direction = np.array([-1.0, 1.0])
    got_order, got = em.ranking(batch(GENOMES, DESC, FIT), result())
    assert got_order.tolist() == order
    np.testing.assert_allclose(got, np.array(ranked, float), rtol=0, atol=1e-15)


def test_ties_keep_the_batch_order():
    n = 40  # above numpy's insertion-sort size, two alternating values: an unstable sort reorders them
    em = emitter(ranker="obj")
    order, _ = em.ranking(batch(np.zeros((n, 2)), np.zeros((n, 2)), np.tile([1.0, 0.0], n // 2)),
                          AddResult(np.zeros(n, I8), np.zeros(n, np.int64), np.zeros(n)))
    assert order.tolist() == list(range(0, n, 2)) + list(range(1, n, 2))
    em = emitter(ranker="2obj")
    status = np.tile([NEW, NOT_ADDED], n // 2).astype(I8)
    order, _ = em.ranking(batch(np.zeros((n, 2)), np.zeros((n, 2)), np.ones(n)),
                          AddResult(status, np.zeros(n, np.int64), np.zeros(n)))
    assert order.tolist() == list(range(0, n, 2)) + list(range(1, n, 2))


def test_statuses_batch_falls_back_to_the_containers_own():
    em = emitter(statuses="batch")
    np.testing.assert_array_equal(em.status(result()), BATCH_STATUS)
    np.testing.assert_array_equal(em.status(result(batch_status=None)), STATUS)
    np.testing.assert_array_equal(emitter(statuses="sequential").status(result()), STATUS)


# --- CMA-ME: selection, restarts ----------------------------------------------------------------
def weighted(parents):
    """The new mean from the old one: sum w_i x_i (c_m = 1, weights ln(mu + 1/2) - ln i)."""
    mu = len(parents)
    w = np.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
    return (w / w.sum()) @ np.asarray(parents, float)


@pytest.mark.parametrize("selection, statuses, parents", [
    ("filter", "batch", [2, 1, 0, 3]),     # four added against the grid before the batch
    ("filter", "sequential", [2, 1, 0]),   # three by the container's own statuses
    ("mu", "batch", [2, 1]),               # 5 // 2
])
def test_selection_takes_the_top_ranked(selection, statuses, parents):
    em = emitter(ranker="2imp", selection=selection, statuses=statuses, restart_after=None)
    em.tell(batch(GENOMES, DESC, FIT), result(), Loop(grid_with([[0.5, 0.5]], [1.0])))
    np.testing.assert_allclose(em.es.mean, weighted(np.array(GENOMES)[parents]), rtol=1e-14)
    assert em.es.evals == 5 and em.restarts == 0 and em.stall == 0


def test_nothing_added_moves_nothing_and_restarts_after_the_set_generations():
    feedback = grid_with([[0.1, 0.9], [0.6, 0.2], [0.9, 0.9]], [1.0, 2.0, 3.0])
    loop = Loop(feedback, seed=11)
    em = emitter(feedback, ranker="2imp", restart_after=3, sigma0=0.3)
    none = result(status=[NOT_ADDED] * 5, batch_status=[NOT_ADDED] * 5)
    em.es.sigma = 0.2
    for stall in (1, 2):
        em.tell(batch(GENOMES, DESC, FIT), none, loop)
        assert em.stall == stall and em.restarts == 0 and em.es.sigma == 0.2 and em.es.evals == 5 * stall
        np.testing.assert_array_equal(em.es.mean, [0.0, 0.0])
    slots = feedback.slots()
    pick = slots[twin(loop.rng).integers(slots.size)]
    em.direction[:] = [1.0, 1.0]
    em.tell(batch(GENOMES, DESC, FIT), none, loop)  # the third: a restart from a uniform elite
    assert em.restarts == 1 and em.stall == 0 and np.isnan(em.direction).all()
    np.testing.assert_array_equal(em.es.mean, feedback.store.arrays["genome"][pick])
    assert em.es.sigma == 0.3 and em.es.evals == 0
    np.testing.assert_array_equal(em.es.cov, np.eye(2))
    # an addition resets the count
    em.tell(batch(GENOMES, DESC, FIT), none, loop)
    em.tell(batch(GENOMES, DESC, FIT), result(), loop)
    assert em.stall == 0 and em.restarts == 1


def test_the_papers_rule_restarts_at_the_first_empty_generation_and_null_never():
    none = result(status=[NOT_ADDED] * 5, batch_status=[NOT_ADDED] * 5, value=[0.1, 0.2, 0.3, 0.4, 0.5])
    em = emitter(restart_after=1)
    em.tell(batch(GENOMES, DESC, FIT), none, Loop(grid_with([[0.5, 0.5]], [1.0])))
    assert em.restarts == 1
    em = emitter(restart_after=None)
    for _ in range(5):
        em.tell(batch(GENOMES, DESC, FIT), none, Loop(grid_with([[0.5, 0.5]], [1.0])))
    assert em.restarts == 0 and em.stall == 5
    assert CMAMAE(genome_dim=2, genome_low=[-1, -1], genome_high=[1, 1]).restart_after is None


def test_restart_from_x0_when_the_feedback_container_is_empty():
    empty = Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2)
    em = emitter(empty, x0=[0.25, -0.75])
    em.es.mean[:] = 0.9
    loop = Loop(empty)
    state = loop.rng.bit_generator.state
    em.restart(loop)
    np.testing.assert_array_equal(em.es.mean, [0.25, -0.75])
    assert em.restarts == 1 and loop.rng.bit_generator.state == state


def test_flat_ranking_restarts_a_batch_of_one_does_not():
    em = emitter(ranker="obj", selection="mu", restart_after=None)
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]))
    em.tell(batch(GENOMES, DESC, [0.4] * 5), result(), loop)  # best and worst equal: converged
    assert em.restarts == 1
    em.tell(batch(GENOMES, DESC, [0.4, 0.4, 0.4, 0.4, 0.4 - 1e-9]), result(), loop)
    assert em.restarts == 1
    em.tell(batch(GENOMES[:1], DESC[:1], [0.4]), result(STATUS[:1], BATCH_STATUS[:1], VALUE[:1]), loop)
    assert em.restarts == 1
    em.tell(batch(GENOMES[:2], DESC[:2], [0.4, 0.4]), result(STATUS[:2], BATCH_STATUS[:2], VALUE[:2]), loop)
    assert em.restarts == 2  # two equal samples are already flat
    # two stages: status and value both equal at the ends
    em = emitter(ranker="2obj", restart_after=None)
    em.tell(batch(GENOMES, DESC, [0.4] * 5), result(batch_status=[NEW] * 5), loop)
    assert em.restarts == 1
    em.tell(batch(GENOMES, DESC, [0.4] * 5), result(), loop)
    assert em.restarts == 1
    em.tell(batch(GENOMES[:0], DESC[:0], []), result([], [], []), loop)  # nothing told: nothing done
    assert em.restarts == 1 and em.es.evals == 5


def test_converged_cma_es_restarts():
    em = emitter(ranker="2imp", restart_after=None, sigma0=0.4)
    em.es.sigma = 1e-13  # and samples of that spread: below 1e-11 after the update
    em.tell(batch(1e-13 * np.array(GENOMES), DESC, FIT), result(), Loop(grid_with([[0.5, 0.5]], [1.0])))
    assert em.restarts == 1 and em.es.sigma == 0.4


# --- CMA-ME: sampling ------------------------------------------------------------------------------
def test_random_direction_is_drawn_once_per_restart_scaled_by_the_descriptor_span():
    em = emitter(ranker="2rd")
    np.testing.assert_array_equal(em.span, [1.0, 2.0])
    assert em.direction.shape == (2,) and np.isnan(em.direction).all()
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), seed=4)
    replay = twin(loop.rng)
    direction = replay.standard_normal(2) * [1.0, 2.0]
    x, parents = em.ask(3, loop)
    np.testing.assert_array_equal(em.direction, direction)
    assert parents.dtype == np.int64 and parents.tolist() == [-1, -1, -1]
    x2, _ = em.ask(3, loop)  # kept
    np.testing.assert_array_equal(em.direction, direction)
    # no direction for the other rankers, and no draw for it
    em = emitter(ranker="2imp")
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), seed=4)
    replay = twin(loop.rng)
    x, _ = em.ask(3, loop)
    assert np.isnan(em.direction).all()
    np.testing.assert_allclose(x, np.clip(0.5 * replay.standard_normal((3, 2)), -1, 1))


def test_out_of_bounds_samples_are_drawn_again():
    em = emitter(sigma0=0.9, x0=[0.6, 0.0])  # bounds [-1, 1]^2: about a third of samples fall out
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), seed=2)
    replay = twin(loop.rng)
    x, _ = em.ask(6, loop)
    want = [0.6, 0.0] + 0.9 * replay.standard_normal((6, 2))
    draws = 1
    while True:
        out = np.flatnonzero(np.any(np.abs(want) > 1, axis=1))
        if out.size == 0:
            break
        want[out] = [0.6, 0.0] + 0.9 * replay.standard_normal((out.size, 2))
        draws += 1
    assert draws > 2
    np.testing.assert_allclose(x, want, rtol=1e-14)
    assert loop.rng.bit_generator.state == replay.bit_generator.state


def test_a_sample_on_the_bound_is_inside():
    em = emitter(x0=[1.0, -1.0])
    em.es.sigma = 0.0  # every sample is the mean, on the corner of the genome box
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), seed=2)
    replay = twin(loop.rng)
    x, _ = em.ask(3, loop)
    replay.standard_normal((3, 2))  # one draw, none again
    assert loop.rng.bit_generator.state == replay.bit_generator.state
    np.testing.assert_array_equal(x, [[1.0, -1.0]] * 3)


def test_samples_still_out_after_100_draws_are_clipped():
    em = emitter(sigma0=0.01, x0=[5.0, 0.0])
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), seed=2)
    replay = twin(loop.rng)
    x, _ = em.ask(4, loop)
    for _ in range(101):  # the first draw and 100 more
        last = [5.0, 0.0] + 0.01 * replay.standard_normal((4, 2))
    assert loop.rng.bit_generator.state == replay.bit_generator.state
    np.testing.assert_allclose(x, np.clip(last, -1, 1), rtol=1e-14)
    assert np.all(x[:, 0] == 1.0)


@pytest.mark.parametrize("bounds", ["clip", "ignore"])
def test_clip_and_ignore_draw_once(bounds):
    em = emitter(sigma0=0.9, x0=[0.6, 0.0], bounds=bounds)
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), seed=2)
    replay = twin(loop.rng)
    x, _ = em.ask(6, loop)
    want = [0.6, 0.0] + 0.9 * replay.standard_normal((6, 2))
    assert np.any(np.abs(want) > 1)
    np.testing.assert_allclose(x, np.clip(want, -1, 1) if bounds == "clip" else want, rtol=1e-14)


# --- CMA-ME: construction, setup, state --------------------------------------------------------
def test_defaults_are_the_papers():
    me = CMAME(genome_dim=2, genome_low=[-1, 0], genome_high=[3, 4])
    assert (me.sigma0, me.ranker, me.selection, me.restart_after, me.statuses, me.bounds) == \
        (0.5, "2imp", "filter", 1, "batch", "resample")
    np.testing.assert_array_equal(me.x0, [1.0, 2.0])  # the centre of the genome bounds
    assert me.span is None and me.direction.shape == (0,) and me.restarts == 0 and me.stall == 0
    mae = CMAMAE(genome_dim=2, genome_low=[-1, 0], genome_high=[3, 4])
    assert (mae.sigma0, mae.ranker, mae.selection, mae.restart_after, mae.statuses, mae.bounds) == \
        (0.5, "imp", "mu", None, "batch", "resample")
    np.testing.assert_array_equal(mae.x0, [1.0, 2.0])
    mae = CMAMAE(sigma0=0.2, x0=[0.1, 0.2], ranker="2rd", selection="filter", restart_after=4,
                 statuses="sequential", bounds="clip", genome_dim=2, descriptor_low=[0, 1], descriptor_high=[2, 5])
    assert (mae.sigma0, mae.ranker, mae.selection, mae.restart_after, mae.statuses, mae.bounds) == \
        (0.2, "2rd", "filter", 4, "sequential", "clip")
    np.testing.assert_array_equal(mae.x0, [0.1, 0.2])
    np.testing.assert_array_equal(mae.span, [2.0, 4.0])
    np.testing.assert_array_equal(mae.low, [-np.inf, -np.inf])
    np.testing.assert_array_equal(mae.high, [np.inf, np.inf])


@pytest.mark.parametrize("kwargs, message", [
    ({"sigma0": 0}, "sigma0 must be > 0, got 0"),
    ({"sigma0": -0.5}, "sigma0 must be > 0, got -0.5"),
    ({"restart_after": 0}, "restart_after must be >= 1 or null, got 0"),
    ({"genome_low": None}, "x0 is required when the genome has no finite bounds"),
    ({"genome_high": [1, np.inf]}, "x0 is required when the genome has no finite bounds"),
    ({"x0": [0, 0, 0]}, "x0 must have 2 values (the genome), got 3"),
    ({"ranker": "rd", "descriptor_low": None}, "ranker 'rd' needs the task's descriptor range"),
    ({"ranker": "2rd", "descriptor_high": None}, "ranker '2rd' needs the task's descriptor range"),
])
def test_bad_parameters_get_their_message(kwargs, message):
    kw = {"genome_dim": 2, "genome_low": [-1, -1], "genome_high": [1, 1], "descriptor_low": [0, 0],
          "descriptor_high": [1, 1], **kwargs}
    with pytest.raises(ValueError) as e:
        CMAME(**kw)
    assert str(e.value) == message
    assert CMAME(**{**kw, "x0": [0.0, 0.0]}) if "x0 is" in message else True
    assert CMAME(**{**kw, "restart_after": 1}).restart_after == 1 if "restart_after" in kwargs else True


def test_setup_builds_the_cma_es_and_checks_the_feedback_container():
    em = CMAME(sigma0=0.3, x0=[0.1, 0.2], genome_dim=2)
    em.setup(1, Loop(grid_with([[0.5, 0.5]], [1.0])))  # a batch of one: a CMA-ES of two
    assert (em.es.dim, em.es.sigma0, em.es.batch_size) == (2, 0.3, 2)
    np.testing.assert_array_equal(em.es.mean, [0.1, 0.2])
    em.setup(7, Loop(grid_with([[0.5, 0.5]], [1.0])))
    assert em.es.batch_size == 7
    pop = Population(size=4, genome_dim=2, descriptor_dim=2)
    for ranker in ("imp", "2imp"):
        with pytest.raises(ValueError) as e:
            CMAME(ranker=ranker, x0=[0, 0], genome_dim=2).setup(4, Loop(pop))
        assert str(e.value) == (f"ranker {ranker!r} needs improvement values, which only cell containers "
                                f"(grid, cvt) report")
    CMAME(ranker="obj", x0=[0, 0], genome_dim=2).setup(4, Loop(pop))
    mae = CMAMAE(x0=[0, 0], genome_dim=2)
    for soft in (None, Grid(shape=[2, 2], bounds=[(0, 1), (0, 1)], genome_dim=2)):
        with pytest.raises(ValueError) as e:
            mae.setup(4, Loop(grid_with([[0.5, 0.5]], [1.0]), soft_archive=soft))
        assert str(e.value) == ("cma_mae needs a soft_archive with thresholds (a grid or cvt with "
                                "learning_rate < 1 and threshold_min)")
    soft = Grid(shape=[2, 2], bounds=[(0, 1), (0, 1)], genome_dim=2, learning_rate=0.1, threshold_min=0.0)
    mae.setup(6, Loop(soft, soft_archive=soft))
    assert mae.es.batch_size == 6 and mae.es.sigma0 == 0.5


def test_emitter_state_restores_the_run():
    def run(em, loop, gens):
        out = []
        for g in range(gens):
            x, _ = em.ask(5, loop)
            fit = -np.sum(x * x, axis=1)
            status = np.where(np.arange(5) < (0, 0, 2, 1)[g % 4], NEW, NOT_ADDED).astype(I8)
            em.tell(batch(x, x, fit), AddResult(status, np.zeros(5, np.int64), fit, status), loop)
            out.append(x)
        return out

    feedback = grid_with([[0.1, 0.9], [0.6, 0.2]], [1.0, 2.0])
    a, la = emitter(feedback, ranker="2rd", restart_after=2), Loop(feedback, seed=3)
    run(a, la, 7)
    assert a.restarts > 0
    a.stall = 1
    state = a.state()
    assert int(state["restarts"]) == a.restarts and int(state["stall"]) == 1
    np.testing.assert_array_equal(state["direction"], a.direction)
    b, lb = emitter(feedback, ranker="2rd", restart_after=2), Loop(feedback)
    b.load_state(state)
    lb.rng.bit_generator.state = la.rng.bit_generator.state
    assert (b.restarts, b.stall) == (a.restarts, 1)
    for xa, xb in zip(run(a, la, 6), run(b, lb, 6)):
        np.testing.assert_array_equal(xa, xb)
    assert (b.restarts, b.stall) == (a.restarts, a.stall)


# --- the selection emitter ----------------------------------------------------------------------
class Picker:
    """A selector that takes the given indices and records what it was given."""

    def __init__(self, picks, needs=(), source="container", random_genomes=False):
        self.picks, self.needs, self.source, self.random_genomes = np.array(picks), tuple(needs), source, random_genomes
        self.calls = []

    def select(self, n, values, m, rng):
        self.calls.append((n, values, m))
        return self.picks[:n]


class Recorder:
    def __init__(self):
        self.calls = []

    def compute(self, members, source, containers):
        self.calls.append((members, source, containers))
        return members.fitness * 10


def test_selection_takes_the_picked_members_and_varies_them_in_order():
    grid = grid_with([[0.1, 0.1], [0.6, 0.1], [0.1, 0.6], [0.9, 0.9]], [1.0, 2.0, 3.0, 4.0])
    pop = Population(size=3, genome_dim=2, descriptor_dim=2)
    pop.add(batch([[0.3, 0.3], [0.4, 0.4]], [[0.3, 0.3], [0.4, 0.4]], [5.0, 6.0], first_id=200))
    score = Recorder()
    picker = Picker([3, 0, 3], needs=["fitness"])
    seen = []

    def op(f):
        def apply(g, rng, lo, hi):
            seen.append((rng, lo, hi))
            return f(g)
        return apply

    em = Selection(selector=picker, variation=[op(lambda g: g + 1), op(lambda g: g * 2)])
    loop = Loop(grid, population=pop, scores={"fitness": score}, low=(-3, -4), high=(5, 6))
    em.setup(3, loop)
    genomes, parents = em.ask(3, loop)
    assert len(seen) == 2 and all(r is loop.rng and lo is loop.low and hi is loop.high for r, lo, hi in seen)
    slots = grid.slots()
    assert picker.calls[0][0] == 3 and picker.calls[0][2] == slots.size == 4
    np.testing.assert_array_equal(picker.calls[0][1]["fitness"], 10 * grid.store.arrays["fitness"][slots])
    members, source, containers = score.calls[0]
    assert source is grid and containers == [grid, pop]
    np.testing.assert_array_equal(members.id, grid.store.arrays["id"][slots])
    chosen = slots[[3, 0, 3]]
    np.testing.assert_array_equal(genomes, (grid.store.arrays["genome"][chosen] + 1) * 2)
    np.testing.assert_array_equal(parents, grid.store.arrays["id"][chosen])
    # no population: the containers are the container alone; from the population
    loop = Loop(grid, scores={"fitness": score})
    em.ask(2, loop)
    assert score.calls[-1][2] == [grid]
    picker = Picker([1, 1], source="population")  # needs no score: given none
    genomes, parents = Selection(selector=picker).ask(2, Loop(grid, population=pop))
    np.testing.assert_array_equal(genomes, [[0.4, 0.4], [0.4, 0.4]])
    assert parents.tolist() == [201, 201] and picker.calls == [(2, {}, 2)]
    assert Selection(selector=Picker([0])).variation == []


@pytest.mark.parametrize("random_genomes, empty", [(True, False), (False, True)])
def test_random_selector_or_empty_source_gives_uniform_genomes(random_genomes, empty):
    grid = Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2) if empty else \
        grid_with([[0.1, 0.1], [0.6, 0.1]], [1.0, 2.0])
    picker = Picker([0, 0, 0], random_genomes=random_genomes)
    em = Selection(selector=picker, variation=[lambda g, rng, lo, hi: g + 100])
    loop = Loop(grid, low=(-1, 2), high=(0, 3))
    want = twin(loop.rng).uniform([-1, 2], [0, 3], size=(3, 2))
    genomes, parents = em.ask(3, loop)
    np.testing.assert_array_equal(genomes, want)  # no variation of random genomes
    assert parents.dtype == np.int64 and parents.tolist() == [-1, -1, -1] and picker.calls == []


def test_selection_setup_refuses_what_the_loop_lacks():
    loop = Loop(grid_with([[0.5, 0.5]], [1.0]), scores={"fitness": Recorder()})
    with pytest.raises(ValueError) as e:
        Selection(selector=Picker([0], needs=["fitness", "novelty", "curiosity"])).setup(4, loop)
    assert str(e.value) == "selector needs score(s) ['novelty', 'curiosity'] that are not configured"
    Selection(selector=Picker([0], needs=["fitness"])).setup(4, loop)
    with pytest.raises(ValueError) as e:
        Selection(selector=Picker([0], source="population")).setup(4, loop)
    assert str(e.value) == "selector draws from the population, but none is configured"
    loop.population = Population(size=2, genome_dim=2, descriptor_dim=2)
    Selection(selector=Picker([0], source="population")).setup(4, loop)


# --- schedulers ------------------------------------------------------------------------------------
def test_split_is_floors_then_the_remainder_round_robin():
    # 7 at 2:1:1 is 3.5, 1.75, 1.75: floors 3, 1, 1 and two left over
    assert split(7, np.array([2.0, 1.0, 1.0]), 0).tolist() == [4, 2, 1]
    assert split(7, np.array([2.0, 1.0, 1.0]), 1).tolist() == [3, 2, 2]
    assert split(7, np.array([2.0, 1.0, 1.0]), 2).tolist() == [4, 1, 2]
    assert split(7, np.array([2.0, 1.0, 1.0]), 5).tolist() == [4, 1, 2]  # from 5 % 3
    assert split(9, np.array([1.0, 2.0]), 0).tolist() == [3, 6]  # exact: nothing left over
    assert split(10, np.array([0.5, 0.25, 0.25]), 0).dtype == np.int64


def test_fixed_scheduler_counts_state_and_checks():
    f = Fixed(batch_size=7, shares=[2.0, 1.0, 1.0])
    assert f.nominal.tolist() == [4, 2, 1]
    assert [f.counts(g).tolist() for g in range(4)] == [[4, 2, 1], [3, 2, 2], [4, 1, 2], [4, 2, 1]]
    for _ in range(3):
        f.tell(f.counts(0), np.zeros(3))
    assert f.chosen().tolist() == [3, 3, 3] and f.chosen().dtype == np.int64
    g = Fixed(batch_size=7, shares=[2.0, 1.0, 1.0])
    g.load_state(f.state())
    assert g.chosen().tolist() == [3, 3, 3] and int(f.state()["generations"]) == 3
    fixed = Fixed(batch_size=10, batches=[7, 3])
    assert fixed.shares.tolist() == [1.0, 1.0] and fixed.nominal.tolist() == [7, 3]
    c = fixed.counts(0)
    c[0] = 0  # the caller's copy
    assert fixed.counts(1).tolist() == [7, 3]
    assert Fixed().nominal.tolist() == [1] and Fixed(batch_size=5).counts(3).tolist() == [5]
    assert Fixed(batch_size=4, batches=[None, None]).nominal.tolist() == [2, 2]


@pytest.mark.parametrize("kwargs, message", [
    ({"batch_size": 10, "shares": [1.0, 0.0]}, "every emitter share must be > 0, got [1.0, 0.0]"),
    ({"batch_size": 10, "shares": [1.0, -1.0]}, "every emitter share must be > 0, got [1.0, -1.0]"),
    ({"batch_size": 10, "batches": [7, None]}, "give a batch to every emitter or to none (then shares split batch_size)"),
    ({"batch_size": 10, "batches": [10, 0]}, "the emitters' batches [10, 0] must be >= 1 and add up to batch_size 10"),
    ({"batch_size": 10, "batches": [6, 3]}, "the emitters' batches [6, 3] must be >= 1 and add up to batch_size 10"),
    ({"batch_size": 2, "shares": [1.0, 1.0, 1.0]}, "batch_size 2 leaves an emitter no genome at shares [1.0, 1.0, 1.0]"),
])
def test_fixed_refusals(kwargs, message):
    with pytest.raises(ValueError) as e:
        Fixed(**kwargs)
    assert str(e.value) == message


def test_fixed_accepts_the_edges():
    assert Fixed(batch_size=3, shares=[1.0, 1.0, 1.0]).nominal.tolist() == [1, 1, 1]
    assert Fixed(batch_size=2, batches=[1, 1]).counts(0).tolist() == [1, 1]
    # whole-number shares (a recipe's ``share: 2``) are shares all the same, and said as such
    f = Fixed(batch_size=7, shares=[2, 1, 1])
    assert f.shares.dtype == float and f.counts(1).tolist() == [3, 2, 2]
    with pytest.raises(ValueError) as e:
        Fixed(batch_size=7, shares=[2, 0])
    assert str(e.value) == "every emitter share must be > 0, got [2.0, 0.0]"


def test_bandit_ucb1_by_hand():
    """Three emitters, one active, zeta 1, batches of 10. Rewards: added / 10."""
    b = Bandit(active=1, zeta=1.0, batch_size=10, shares=[1.0] * 3)
    assert b.nominal.tolist() == [10, 10, 10] and b.scores().tolist() == [np.inf] * 3
    steps = [  # (expected counts, added)
        ([10, 0, 0], 4), ([0, 10, 0], 9), ([0, 0, 10], 1),
        # N = 3: bonus sqrt(2 ln 3) = 1.482304 each: 1.882304, 2.382304, 1.582304
        ([0, 10, 0], 5),
        # N = 4: sqrt(2 ln 4) = 1.665109, sqrt(ln 4) = 1.177410: 2.065109, 0.7 + 1.177410, 1.765109
        ([10, 0, 0], 0),
    ]
    for want, added in steps:
        counts = b.counts(0)
        assert counts.tolist() == want
        b.tell(counts, counts * added // 10)
    np.testing.assert_allclose(b.rewards, [0.4, 1.4, 0.1])
    assert b.selections.tolist() == [2, 2, 1] and b.chosen().tolist() == [2, 2, 1]
    # N = 5: sqrt(ln 5) = 1.268636, sqrt(2 ln 5) = 1.794123: 1.468636, 1.968636, 1.894123
    np.testing.assert_allclose(b.scores(), [0.2 + 1.268636, 0.7 + 1.268636, 0.1 + 1.794123], atol=1e-6)
    assert b.counts(0).tolist() == [0, 10, 0]
    after_one = Bandit(active=1, batch_size=10, shares=[1.0] * 3)
    after_one.tell(np.array([10, 0, 0]), np.array([4, 0, 0]))
    assert after_one.scores().tolist() == [0.4, np.inf, np.inf]  # ln 1 = 0


def test_bandit_defaults_and_batches_of_one():
    b = Bandit()
    assert (b.active, b.zeta, b.batch_size) == (1, 1.0, 1) and b.nominal.tolist() == [1]
    b = Bandit(active=3, batch_size=3, shares=[1.0] * 3)
    assert b.counts(0).tolist() == [1, 1, 1]
    b.tell(np.array([1, 1, 1]), np.array([1, 0, 1]))  # one genome each is still a generation each
    assert b.chosen().tolist() == [1, 1, 1] and b.chosen().dtype == np.int64
    np.testing.assert_array_equal(b.rewards, [1.0, 0.0, 1.0])
    with warnings.catch_warnings():  # the untried emitters' 0 / 0 stays quiet
        warnings.simplefilter("error")
        assert Bandit(batch_size=4, shares=[1.0, 1.0]).scores().tolist() == [np.inf, np.inf]
        b = Bandit(active=2, batch_size=4, shares=[1.0] * 3)
        b.tell(np.array([2, 2, 0]), np.array([1, 2, 0]))  # N = 2, the third untried: 2 ln 2 / 0
        np.testing.assert_allclose(b.scores(), [0.5 + math.sqrt(2 * math.log(2)), 1 + math.sqrt(2 * math.log(2)), np.inf])


def test_bandit_shares_the_batch_among_the_best_first():
    b = Bandit(active=2, zeta=0.0, batch_size=9, shares=[1.0] * 3)
    assert b.nominal.tolist() == [4, 4, 4]
    b.tell(np.array([5, 4, 0]), np.array([1, 2, 0]))  # 0.2, 0.5
    b.tell(np.array([0, 0, 9]), np.array([0, 0, 9]))  # 1.0
    # zeta 0: the means alone, 1.0 > 0.5 > 0.2; the first chosen takes the remainder
    assert b.counts(0).tolist() == [0, 4, 5]
    b = Bandit(active=3, zeta=0.0, batch_size=11, shares=[1.0] * 3)
    b.tell(np.array([4, 4, 3]), np.array([2, 2, 3]))  # 0.5, 0.5, 1.0: ties to the lower index
    assert b.counts(0).tolist() == [4, 3, 4]


class Scripted:
    """An emitter whose genomes do not matter (the test gives their results); keeps what it was told."""

    restarts = 0

    def __init__(self):
        self.told = []

    def setup(self, batch_size, loop):
        pass

    def ask(self, n, loop):
        return np.zeros((n, 2)), np.full(n, -1, dtype=np.int64)

    def tell(self, batch, result, loop):
        self.told.append(result.status.tolist())

    def state(self):
        return {}


def test_bandit_rewards_what_the_result_archive_gains_not_the_soft_archive():
    """Issue 34: a soft archive (learning rate 0.5, threshold_min 0) takes all four genomes of
    each generation, so rewarding what the feedback container took gives each emitter 1 a
    generation and UCB1 takes them in turn. The reward is the share of an emitter's genomes the
    result container (``container``) took as new or improved. A 4x4 grid over [0, 1]^2."""
    from qdframe.algorithm import QDAlgorithm
    from qdframe.task import Evaluation

    emitters = [Scripted(), Scripted()]
    algo = QDAlgorithm(
        container=Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2),
        soft_archive=Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2, learning_rate=0.5,
                          threshold_min=0.0),
        genome_low=np.zeros(2), genome_high=np.ones(2), batch_size=4, init_size=0, seed=0,
        emitters=emitters, scheduler=Bandit(active=1, zeta=1.0, batch_size=4, shares=[1.0, 1.0]))
    steps = [  # (expected counts, descriptors, fitness)
        # e0, one cell: thresholds 0 -> 2 -> 2.5 -> 2.7 -> 2.75 (soft: all four), the grid: new once
        ([4, 0], [[0.1, 0.1]] * 4, [4.0, 3.0, 2.9, 2.8]),
        # e1, four empty cells: new in both. Rewards 1/4 and 4/4; N = 2, bonus sqrt(2 ln 2) = 1.177410
        # each: 1.427410 < 2.177410 (the soft archive's rewards, 1 and 1, would tie: e0 again)
        ([0, 4], [[0.4, 0.1], [0.6, 0.1], [0.9, 0.1], [0.1, 0.9]], [1.0, 1.0, 1.0, 1.0]),
        # e1: two improve cells of step 2 (2 > threshold 0.5 and > 1), two pass e0's threshold 2.75
        # but not its elite 4: the grid takes 2 of 4
        ([0, 4], [[0.4, 0.1], [0.6, 0.1], [0.1, 0.1], [0.1, 0.1]], [2.0, 2.0, 2.76, 2.77]),
    ]
    for want, descriptors, fitness in steps:
        genomes = algo.ask()
        assert algo._pending[2].tolist() == want
        algo.tell(Evaluation(np.asarray(fitness), np.asarray(descriptors)))
    soft_all = [[NEW, IMPROVED, IMPROVED, IMPROVED]]
    assert emitters[0].told == soft_all and emitters[1].told == [[NEW] * 4, [IMPROVED] * 4]
    b = algo.scheduler
    assert b.selections.tolist() == [1, 2]
    np.testing.assert_allclose(b.rewards, [1 / 4, 4 / 4 + 2 / 4])
    s = algo.emitter_stats  # the reward is the metrics' new + improved over evaluations
    assert (s["e1_new"], s["e1_improved"], s["e1_evaluations"], s["e1_chosen"]) == (0, 2, 4, 2)
    # N = 3: e0 0.25 + sqrt(2 ln 3) = 1.732304, e1 0.75 + sqrt(ln 3) = 1.798147
    np.testing.assert_allclose(b.scores(), [1.732304, 1.798147], atol=1e-6)
    assert b.counts(0).tolist() == [0, 4]


def test_bandit_with_the_whole_batch_taken_alternates():
    """The Bandit alone: rewards of 1 each generation leave UCB1's bonus to decide, which
    favours the one tried less, so the emitters take turns."""
    b = Bandit(active=1, zeta=1.0, batch_size=8, shares=[1.0, 1.0])
    picks = []
    for _ in range(12):
        counts = b.counts(0)
        picks.append(int(np.argmax(counts)))
        b.tell(counts, counts.copy())  # all taken
    assert picks == [0, 1] * 6
    np.testing.assert_array_equal(b.rewards, [6.0, 6.0])


def bandit_over_two_cma_mae(seed, sigmas):
    """Chosen counts of a 1-active bandit over two CMA-MAE emitters (soft archive, learning
    rate 0.01) on the 10-D sphere, 60 generations of 16, and each emitter's new + improved."""
    from qdframe.recipes.build import build
    from qdframe.recipes.recipe import resolve

    recipe = resolve({"seed": seed, "task": {"type": "sphere", "dim": 10},
                      "container": {"type": "grid", "shape": [20, 20]},
                      "soft_archive": {"type": "grid", "shape": [20, 20], "learning_rate": 0.01,
                                       "threshold_min": 0.0},
                      "emitters": [{"type": "cma_mae", "sigma0": s} for s in sigmas],
                      "scheduler": {"type": "bandit", "active": 1, "zeta": 1.0},
                      "batch_size": 16, "init_size": 0, "budget": {"generations": 60}})
    built = build(recipe)
    algo, task = built.algorithm, built.task
    gained = np.zeros(2, dtype=np.int64)
    for _ in range(61):
        algo.tell(task.evaluate(algo.ask(), algo.seeds))
        gained += [algo.emitter_stats.get(f"{n}_new", 0) + algo.emitter_stats.get(f"{n}_improved", 0)
                   for n in algo.emitter_names]
    return algo.scheduler.chosen(), gained


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
@pytest.mark.parametrize("good", [0, 1])
def test_bandit_chooses_the_emitter_that_adds_to_the_result_archive(seed, good):
    """Issue 34: sigma0 0.5 against a useless 1e-4 (it adds a few cells at most). The soft
    archive takes nearly every genome of both, so the old reward (its share) made them take
    turns, 31 and 30 of 61 (measured, seeds 0-3, either position); on the result archive the
    better one is chosen at least twice as often (measured: 2.4 to 3.1 times over seeds 0-7
    with it first, 2.4 to 2.6 over seeds 0-3 with it second)."""
    sigmas = [1e-4, 1e-4]
    sigmas[good] = 0.5
    chosen, gained = bandit_over_two_cma_mae(seed, sigmas)
    assert chosen.sum() == 61  # init_size 0: generation 0 is the emitters' too
    assert gained[good] > 10 * gained[1 - good]
    assert chosen[good] >= 2 * chosen[1 - good]


def test_a_scheduler_without_state_saves_none():
    from qdframe.schedulers.base import Scheduler

    class Plain(Scheduler):  # a user's scheduler: counts and chosen only
        nominal = np.array([4])

        def counts(self, generation):
            return np.array([4])

    plain = Plain()
    assert plain.state() == {} and plain.load_state({}) is None and plain.tell(np.array([4]), np.array([1])) is None
    for method in (Scheduler().counts, Scheduler().chosen):
        with pytest.raises(NotImplementedError):
            method(0) if method.__name__ == "counts" else method()


def test_bandit_state_and_checks():
    b = Bandit(active=2, zeta=0.5, batch_size=9, shares=[1.0] * 3)
    for _ in range(4):
        c = b.counts(0)
        b.tell(c, c // 2)
    other = Bandit(active=2, zeta=0.5, batch_size=9, shares=[1.0] * 3)
    other.load_state(b.state())
    assert other.selections.dtype == np.int64 and other.rewards.dtype == float
    np.testing.assert_array_equal(other.selections, b.selections)
    np.testing.assert_array_equal(other.rewards, b.rewards)
    assert other.counts(0).tolist() == b.counts(0).tolist()
    assert (b.active, b.zeta, b.batch_size) == (2, 0.5, 9)
    chosen = b.chosen()
    chosen[:] = 0  # the caller's copy
    assert b.selections.sum() == 8
    assert Bandit(batch_size=3).nominal.tolist() == [3]
    assert Bandit(batch_size=4, batches=[None, None]).nominal.tolist() == [4, 4]
    Bandit(active=3, batch_size=3, shares=[1.0] * 3, zeta=0.0)


@pytest.mark.parametrize("kwargs, message", [
    ({"active": 0, "shares": [1.0, 1.0]}, "bandit: active must be between 1 and the 2 emitters, got 0"),
    ({"active": 3, "shares": [1.0, 1.0]}, "bandit: active must be between 1 and the 2 emitters, got 3"),
    ({"zeta": -0.1, "shares": [1.0, 1.0]}, "bandit: zeta must be >= 0, got -0.1"),
    ({"shares": [1.0, 2.0]}, "bandit: emitters get equal parts of batch_size; give no share or batch"),
    ({"batches": [5, None]}, "bandit: emitters get equal parts of batch_size; give no share or batch"),
    ({"active": 2, "batch_size": 1, "shares": [1.0, 1.0]}, "bandit: batch_size 1 is smaller than active 2"),
])
def test_bandit_refusals(kwargs, message):
    with pytest.raises(ValueError) as e:
        Bandit(**{"batch_size": 10, **kwargs})
    assert str(e.value) == message
