import numpy as np
import pytest

from qdframe.operators.selectors import FromPopulation, Pareto, Random, ScoreProportionate, Tournament, Uniform, pareto_ranks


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


def test_defaults_are_the_documented_ones():
    """Tournament and roulette read the fitness by default, from the container; a tournament is
    binary: best of 2 over 10 members has P(i) = ((i + 1)^2 - i^2) / 100."""
    from scipy.stats import chisquare

    f = {"fitness": np.arange(10.0)}
    for sel in (Uniform(), ScoreProportionate(), Tournament(), Pareto()):
        assert sel.source == "container"
    assert Tournament().needs == ("fitness",) and ScoreProportionate().needs == ("fitness",)
    picks = Tournament().select(20_000, f, 10, np.random.default_rng(2))
    p = np.array([((i + 1) ** 2 - i ** 2) / 100 for i in range(10)])
    assert chisquare(np.bincount(picks, minlength=10), p * 20_000).pvalue > 1e-3
    assert FromPopulation().source == "population" and FromPopulation().needs == ("novelty",)
    picks = FromPopulation().select(20_000, {"novelty": np.arange(10.0)}, 10, np.random.default_rng(2))
    assert chisquare(np.bincount(picks, minlength=10), p * 20_000).pvalue > 1e-3


def test_tournament_size_is_validated():
    assert Tournament(size=1).size == 1  # size 1 is uniform selection
    with pytest.raises(ValueError, match="tournament: size must be >= 1, got 0"):
        Tournament(size=0)


def test_a_nan_score_loses_every_tournament():
    """Member 0's score is NaN, member 1's is -1: 0 wins only a tournament of (0, 0), 1/4."""
    picks = Tournament().select(20_000, {"fitness": np.array([np.nan, -1.0])}, 2, np.random.default_rng(4))
    assert np.mean(picks == 0) == pytest.approx(0.25, abs=0.015)


def test_score_proportionate_edge_cases():
    """Equal scores, or none finite: uniform over all members (no warning); NaN weighs like the
    lowest finite score (0 after the shift); small totals stay proportional."""
    import warnings

    rng = np.random.default_rng(5)
    for s in (np.full(4, 2.0), np.full(4, np.nan), np.full(4, -np.inf)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            picks = ScoreProportionate().select(8_000, {"fitness": s}, 4, rng)
        assert picks.shape == (8_000,)
        assert np.bincount(picks, minlength=4) / 8_000 == pytest.approx(np.full(4, 0.25), abs=0.02)
    picks = ScoreProportionate().select(8_000, {"fitness": np.array([np.nan, 1.0, 3.0])}, 3, rng)
    assert set(picks.tolist()) == {2}  # weights 0, 0, 2
    picks = ScoreProportionate().select(8_000, {"fitness": np.array([0.0, 0.1, 0.3])}, 3, rng)
    assert np.bincount(picks, minlength=3) / 8_000 == pytest.approx([0, 0.25, 0.75], abs=0.02)


def test_pareto_treats_nan_as_worst():
    """A NaN objective ranks below every finite one: (NaN, 0) is dominated by (1, 0), so the ranks
    are 0, 0, 1. Over the 9 equally likely pairs, member 2 is picked only from (2, 2); 0 from
    (0, 0), (0, 2), (2, 0) and half of (0, 1) and (1, 0): 4/9, and 1 likewise."""
    scores = {"novelty": np.array([1.0, 0.0, np.nan]), "local_competition": np.array([0.0, 1.0, 0.0])}
    picks = Pareto().select(40_000, scores, 3, np.random.default_rng(6))
    p = np.array([4 / 9, 4 / 9, 1 / 9])
    assert np.bincount(picks, minlength=3) / 40_000 == pytest.approx(p, abs=0.012)


def test_pareto_ranks_of_fronts_with_duplicates_and_ties_on_one_objective():
    """Brute force (a point's rank is 1 + the highest rank of the points dominating it) on points
    sharing one objective's value, and duplicates."""
    rng = np.random.default_rng(8)
    for _ in range(20):
        obj = rng.integers(0, 3, size=(15, 2)).astype(float)
        dom = lambda i, j: np.all(obj[j] >= obj[i]) and np.any(obj[j] > obj[i])  # noqa: E731
        ranks = {}
        for i in sorted(range(15), key=lambda i: -obj[i].sum()):  # dominators have larger sums
            ranks[i] = max([ranks[j] + 1 for j in range(15) if dom(i, j)], default=0)
        assert pareto_ranks(obj).tolist() == [ranks[i] for i in range(15)]
        assert pareto_ranks(obj).dtype == np.int64


def test_random_selector_picks_no_parents():
    assert Random().random_genomes and not Uniform().random_genomes
    with pytest.raises(RuntimeError, match="^the random selector draws genomes, not parents$"):
        Random().select(3, {}, 5, np.random.default_rng(0))


def test_from_population_passes_its_size_on():
    """FromPopulation(size=3) is a best-of-3 tournament: P(i) = ((i + 1)^3 - i^3) / 1000 over 10."""
    from scipy.stats import chisquare

    picks = FromPopulation(size=3).select(20_000, {"novelty": np.arange(10.0)}, 10, np.random.default_rng(3))
    p = np.array([((i + 1) ** 3 - i ** 3) / 1000 for i in range(10)])
    assert chisquare(np.bincount(picks, minlength=10), p * 20_000).pvalue > 1e-3


def test_pareto_nan_is_below_negative_scores():
    """(NaN, 0) against (-1, 0): NaN counts as -inf, so member 0 dominates and wins 3/4 of the
    tournaments (read as 0, NaN would dominate instead)."""
    scores = {"novelty": np.array([-1.0, np.nan]), "local_competition": np.array([0.0, 0.0])}
    picks = Pareto().select(20_000, scores, 2, np.random.default_rng(7))
    assert np.mean(picks == 0) == pytest.approx(0.75, abs=0.015)
