import numpy as np
import pytest

from qdframe.containers import Grid, Population
from qdframe.individuals import Individuals, find_ids
from qdframe.operators.scores import Curiosity, LocalCompetition, Novelty


def members(desc, fit=None, ids=None):
    d = np.asarray(desc, dtype=float)
    n = len(d)
    return Individuals(np.zeros((n, 1)), d, np.zeros(n) if fit is None else np.asarray(fit, float),
                       np.arange(n) if ids is None else np.asarray(ids), -np.ones(n, dtype=np.int64))


def pop(m):
    p = Population(size=len(m), genome_dim=1, descriptor_dim=m.descriptor.shape[1])
    p.add(m)
    return p


def score(cls, m, others=(), **kw):
    p = pop(m)
    return cls(**kw).compute(p.members(), p, [p, *map(pop, others)])


def test_novelty_is_mean_distance_to_k_nearest_others():
    m = members([[0.0], [1.0], [3.0]])
    nov = score(Novelty, m, k=2)
    assert nov == pytest.approx([2.0, 1.5, 2.5])


def test_duplicates_get_zero_novelty_but_never_count_themselves():
    m = members([[0.0], [0.0], [0.0], [5.0]])
    nov = score(Novelty, m, k=2)
    assert nov[:3] == pytest.approx([0.0, 0.0, 0.0])
    assert nov[3] == pytest.approx(5.0)
    single = members([[0.0], [2.0]])
    assert score(Novelty, single, k=1) == pytest.approx([2.0, 2.0])


def test_novelty_against_all_includes_the_population():
    own = members([[0.0], [10.0]], ids=[0, 1])
    other = members([[0.0], [10.0], [0.5]], ids=[0, 1, 7])  # holds the same individuals too
    assert score(Novelty, own, [other], k=1, against="all")[0] == pytest.approx(0.5)
    assert score(Novelty, own, [other], k=1, against="members")[0] == pytest.approx(10.0)


def test_local_competition_share_of_neighbours_beaten():
    m = members([[0.0], [1.0], [2.0], [10.0]], fit=[3.0, 1.0, 2.0, 0.0])
    lc = score(LocalCompetition, m, k=2)
    assert lc[0] == pytest.approx(1.0)  # beats both neighbours 1 and 2
    assert lc[1] == pytest.approx(0.0)
    assert lc[2] == pytest.approx(0.5)


def test_find_ids():
    assert find_ids(np.array([5, 3, 9]), np.array([9, 4, 5])).tolist() == [2, -1, 0]


def test_curiosity_credits_the_right_parent_even_when_offspring_are_shuffled():
    g = Grid(shape=[10], bounds=[(0, 1)], genome_dim=1)
    parents = members([[0.05], [0.55], [0.95]], ids=[100, 200, 300])
    g.add(parents)
    cur = Curiosity(reward=1.0, penalty=0.5)
    # offspring of 300 (added), 100 (not added), 300 (not added), 200 (added), shuffled order
    parent_id = np.array([300, 100, 300, 200])
    added = np.array([True, False, False, True])
    perm = np.array([2, 0, 3, 1])
    cur.credit(g, parent_id[perm], added[perm])
    values = cur.compute(None, g, [g])
    by_id = dict(zip(g.members().id.tolist(), values.tolist()))
    assert by_id == {100: -0.5, 200: 1.0, 300: 0.5}


def test_curiosity_resets_for_a_new_occupant():
    g = Grid(shape=[2], bounds=[(0, 1)], genome_dim=1)
    g.add(members([[0.1]], fit=[0.0], ids=[1]))
    Curiosity().credit(g, np.array([1]), np.array([True]))
    assert Curiosity().compute(None, g, [g]).tolist() == [1.0]
    g.add(members([[0.1]], fit=[5.0], ids=[2]))
    assert Curiosity().compute(None, g, [g]).tolist() == [0.0]


def brute_knn(points, ids, others, other_ids, k):
    """For each point: the distances and indices (into others) of its k nearest others, never
    the same individual (same id), by sorting all of them."""
    out = []
    for p, i in zip(points, ids):
        d = [(float(np.linalg.norm(p - q)), j) for j, (q, oid) in enumerate(zip(others, other_ids)) if oid != i]
        out.append(sorted(d)[:k])
    return out


@pytest.mark.parametrize("against", ["all", "members", None])
def test_novelty_and_local_competition_against_brute_force(against):
    """Random 2-D points, fitness with ties, a population holding some of the same individuals:
    novelty = mean distance to the k nearest other individuals, local competition = share of
    them strictly beaten; ``against`` defaults to all, and k to 15. With all, the containers are
    pooled as they are: an individual held by both (its id twice) is two neighbours of the others,
    and neither copy is a neighbour of itself."""
    rng = np.random.default_rng(11)
    own = members(rng.random((25, 2)), fit=rng.integers(0, 4, 25), ids=np.arange(25))
    extra = members(np.vstack([own.descriptor[:5], rng.random((10, 2))]),
                    fit=np.r_[own.fitness[:5], rng.integers(0, 4, 10)], ids=np.r_[np.arange(5), np.arange(100, 110)])
    kw = {} if against is None else {"against": against}
    use_all = against != "members"
    if use_all:
        d = np.vstack([own.descriptor, extra.descriptor])
        f, ids = np.r_[own.fitness, extra.fitness], np.r_[own.id, extra.id]
    else:
        d, f, ids = own.descriptor, own.fitness, own.id
    near = brute_knn(own.descriptor, own.id, d, ids, 15)
    nov = score(Novelty, own, [extra], **kw)
    lc = score(LocalCompetition, own, [extra], **kw)
    assert nov == pytest.approx([np.mean([dist for dist, _ in n]) for n in near])
    assert lc == pytest.approx([np.mean([own.fitness[i] > f[j] for _, j in n]) for i, n in enumerate(near)])


def test_local_competition_with_few_or_no_neighbours():
    """Fewer than k others: the share of those there are; no other individual: 0."""
    m = members([[0.0], [1.0], [2.0]], fit=[2.0, 1.0, 1.0])
    assert score(LocalCompetition, m, k=5) == pytest.approx([1.0, 0.0, 0.0])
    assert score(LocalCompetition, members([[0.0]], fit=[3.0]), k=3).tolist() == [0.0]
    assert score(LocalCompetition, members([[0.0], [1.0]], fit=[2.0, 1.0]), k=3).tolist() == [1.0, 0.0]
    assert score(Novelty, members([[0.0], [4.0]]), k=3) == pytest.approx([4.0, 4.0])


def test_curiosity_defaults_reward_1_and_penalty_half():
    g = Grid(shape=[10], bounds=[(0, 1)], genome_dim=1)
    g.add(members([[0.05], [0.55]], ids=[1, 2]))
    cur = Curiosity()
    cur.credit(g, np.array([1, 1, 2, 2, 2, 99]), np.array([True, True, False, True, False, True]))
    by_id = dict(zip(g.members().id.tolist(), cur.compute(None, g, [g]).tolist()))
    assert by_id == {1: 2.0, 2: 0.0}  # 99 is not in the container: no credit


@pytest.mark.parametrize("cls, name", [(Novelty, "novelty"), (LocalCompetition, "local_competition")])
@pytest.mark.parametrize("k", [0, -3])
def test_a_neighbour_count_below_one_is_refused_by_name(cls, name, k):
    with pytest.raises(ValueError) as err:
        cls(k=k)
    assert str(err.value) == f"{name}: k must be >= 1, got {k}"
    assert cls(k=1).k == 1
