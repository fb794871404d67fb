import numpy as np
import pytest

from qdframe.containers import Grid, Population
from qdframe.individuals import Individuals, find_ids
from qdframe.scores import Curiosity, LocalCompetition, Novelty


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
