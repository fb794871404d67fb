import numpy as np
import pytest

from qdframe.selectors import Pareto, ScoreProportionate, Tournament, Uniform, pareto_ranks


def test_uniform_covers_all_members():
    idx = Uniform().select(5000, {}, 10, np.random.default_rng(0))
    counts = np.bincount(idx, minlength=10)
    assert counts.min() > 400 and counts.max() < 600


def test_score_proportionate_follows_shifted_scores():
    s = {"fitness": np.array([-1.0, 0.0, 2.0])}  # weights 0, 1, 3
    idx = ScoreProportionate().select(8000, s, 3, np.random.default_rng(0))
    counts = np.bincount(idx, minlength=3) / 8000
    assert counts[0] == 0
    assert counts[2] == pytest.approx(0.75, abs=0.03)


def test_tournament_prefers_high_scores():
    s = {"novelty": np.arange(10.0)}
    idx = Tournament(score="novelty", size=3).select(4000, s, 10, np.random.default_rng(1))
    assert idx.mean() > 6.0
    # the expected best-of-3 index is about 6.7 for 10 uniform members
    exp = sum(i * ((i + 1) ** 3 - i ** 3) / 1000 for i in range(10))
    assert idx.mean() == pytest.approx(exp, abs=0.15)


def test_pareto_ranks():
    obj = np.array([[2, 1], [1, 1], [1, 1], [0, 3], [0, 3], [1, 2], [0, 0]], float)
    assert pareto_ranks(obj).tolist() == [0, 1, 1, 0, 0, 0, 2]


def test_pareto_ranks_against_brute_force():
    rng = np.random.default_rng(3)
    obj = rng.integers(0, 6, size=(60, 2)).astype(float)
    ranks = pareto_ranks(obj)
    remaining = set(range(60))
    r = 0
    while remaining:
        front = {i for i in remaining if not any(
            np.all(obj[j] >= obj[i]) and np.any(obj[j] > obj[i]) for j in remaining)}
        assert all(ranks[i] == r for i in front)
        remaining -= front
        r += 1


def test_pareto_selector_favours_the_front():
    s = {"novelty": np.array([1.0, 0.0, 0.5]), "local_competition": np.array([1.0, 0.0, 0.5])}
    idx = Pareto().select(3000, s, 3, np.random.default_rng(0))
    counts = np.bincount(idx, minlength=3)
    assert counts[0] > counts[2] > counts[1]


def test_pareto_selection_probabilities_match_the_tournament_they_describe():
    """Two different scores, six members: the chance of each being picked, computed by brute
    force over all pairs of a binary tournament on brute-force Pareto ranks (lower rank wins,
    a tie is a coin toss), against 60,000 picks."""
    from scipy.stats import chisquare

    nov = np.array([0.9, 0.1, 0.5, 0.7, 0.3, 0.2])
    lc = np.array([0.1, 0.9, 0.5, 0.2, 0.8, 0.1])
    m = len(nov)
    dominated_by = lambda i, j: nov[j] >= nov[i] and lc[j] >= lc[i] and (nov[j] > nov[i] or lc[j] > lc[i])  # noqa: E731
    ranks, left, r = np.full(m, -1), set(range(m)), 0
    while left:
        front = {i for i in left if not any(dominated_by(i, j) for j in left)}
        for i in front:
            ranks[i] = r
        left -= front
        r += 1
    assert ranks.tolist() == [0, 0, 0, 0, 0, 1]  # member 5 is dominated by 0, 2, 3 and 4
    p = np.zeros(m)
    for a in range(m):
        for b in range(m):
            if ranks[a] < ranks[b]:
                p[a] += 1
            elif ranks[b] < ranks[a]:
                p[b] += 1
            else:
                p[a] += 0.5
                p[b] += 0.5
    p /= m * m
    n = 60_000
    picks = Pareto().select(n, {"novelty": nov, "local_competition": lc}, m, np.random.default_rng(3))
    counts = np.bincount(picks, minlength=m)
    assert chisquare(counts, p * n).pvalue > 1e-3
