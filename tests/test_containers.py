import warnings

import numpy as np
import pytest

from qdframe.containers import Archive, CVTGrid, Grid, Population
from qdframe.containers.base import Store
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED, Individuals


def grid(**kw):
    return Grid(shape=kw.pop("shape", [4, 4]), bounds=[(0, 1), (0, 1)], genome_dim=2, **kw)


class TestGrid:
    def test_cells_have_equal_width_and_edges_are_included(self):
        g = Grid(shape=[4], bounds=[(0, 1)])
        d = np.array([[0.0], [0.2499], [0.25], [0.5], [0.75], [0.9999], [1.0]])
        assert g.cell_index(d).tolist() == [0, 0, 1, 2, 3, 3, 3]

    def test_out_of_bounds_clipped_on_both_sides(self):
        g = Grid(shape=[4], bounds=[(0, 1)], out_of_bounds="clip")
        assert g.cell_index(np.array([[-5.0], [7.0]])).tolist() == [0, 3]

    def test_out_of_bounds_rejected(self, batch):
        g = Grid(shape=[4], bounds=[(0, 1)], out_of_bounds="reject", genome_dim=2)
        r = g.add(batch([[-0.1], [1.1], [0.5]], [1, 1, 1]))
        assert r.status.tolist() == [NOT_ADDED, NOT_ADDED, NEW]

    def test_statuses_follow_sequential_insertion(self, batch):
        g = grid()
        r = g.add(batch([[0.1, 0.1], [0.12, 0.1], [0.11, 0.1], [0.9, 0.9]], [1.0, 2.0, 1.5, 0.0]))
        assert r.status.tolist() == [NEW, IMPROVED, NOT_ADDED, NEW]
        assert len(g) == 2
        m = g.members()
        assert sorted(m.fitness.tolist()) == [0.0, 2.0]
        assert 1 in m.id.tolist()  # the fitter of the cell won
        r2 = g.add(batch([[0.1, 0.1], [0.1, 0.1]], [2.0, 3.0], start_id=10))
        assert r2.status.tolist() == [NOT_ADDED, IMPROVED]  # a tie does not replace

    def test_matches_one_by_one_insertion(self, batch):
        rng = np.random.default_rng(0)
        d = rng.random((300, 2))
        f = rng.integers(0, 5, 300).astype(float)  # many ties
        g1, g2 = grid(), grid()
        r1 = g1.add(batch(d, f))
        seq = [g2.add(batch(d[i:i + 1], f[i:i + 1], start_id=i)).status[0] for i in range(300)]
        assert r1.status.tolist() == seq
        assert np.array_equal(g1.store.arrays["id"], g2.store.arrays["id"])

    def test_nan_rejected(self, batch):
        g = grid()
        r = g.add(batch([[np.nan, 0.1], [0.5, 0.5]], [1.0, np.nan]))
        assert r.status.tolist() == [NOT_ADDED, NOT_ADDED]

    def test_state_roundtrip(self, batch):
        g = grid()
        g.add(batch(np.random.default_rng(1).random((50, 2)), np.arange(50)))
        h = grid()
        h.load_state(g.state())
        assert len(h) == len(g)
        assert np.array_equal(h.members().fitness, g.members().fitness)


class TestCVT:
    def test_centroids_deterministic_and_restored(self, batch):
        a = CVTGrid(cells=30, bounds=[(0, 1), (0, 1)], samples=1000, seed=3, genome_dim=2)
        b = CVTGrid(cells=30, bounds=[(0, 1), (0, 1)], samples=1000, seed=3, genome_dim=2)
        assert np.array_equal(a.centroids, b.centroids)
        a.add(batch(np.random.default_rng(0).random((200, 2)), np.arange(200)))
        c = CVTGrid(cells=30, bounds=[(0, 1), (0, 1)], samples=1000, seed=4, genome_dim=2)
        c.load_state(a.state())
        assert np.array_equal(c.centroids, a.centroids)
        assert len(c) == len(a) and c.coverage() == a.coverage()

    def test_nearest_centroid(self):
        c = CVTGrid(cells=10, bounds=[(0, 1), (0, 1)], samples=500, genome_dim=2)
        idx = c.cell_index(c.centroids + 1e-9)
        assert idx.tolist() == list(range(10))


    def test_default_tessellation_is_the_documented_k_means(self):
        """Without samples, kmeans_iterations and seed (the recipe reference's defaults: 25,000,
        20, 0), the centroids are scikit-learn's k-means, random init, one run, of 25,000 uniform
        samples from numpy's generator seeded 0, in the given bounds; called here directly."""
        from sklearn.cluster import KMeans

        bounds = [(-2.0, 3.0), (10.0, 11.0)]
        x = np.random.default_rng(0).uniform([-2.0, 10.0], [3.0, 11.0], size=(25000, 2))
        km = KMeans(n_clusters=8, init="random", n_init=1, max_iter=20, random_state=0).fit(x)
        np.testing.assert_array_equal(CVTGrid(cells=8, bounds=bounds).centroids, km.cluster_centers_)
        # a run of k-means cut at 2 iterations: the iteration count is passed on
        x = np.random.default_rng(5).uniform([-2.0, 10.0], [3.0, 11.0], size=(3000, 2))
        km = KMeans(n_clusters=40, init="random", n_init=1, max_iter=2, random_state=5).fit(x)
        c = CVTGrid(cells=40, bounds=bounds, samples=3000, kmeans_iterations=2, seed=5)
        np.testing.assert_array_equal(c.centroids, km.cluster_centers_)

    def test_as_many_samples_as_cells_puts_a_centroid_on_each_sample(self):
        """k-means with k = n points: each point is its own cluster, so the centroids are the
        samples themselves (the smallest sample count allowed); one cell is allowed too, its
        centroid the samples' mean."""
        x = np.random.default_rng(7).uniform([0.0, -1.0, 5.0], [1.0, 1.0, 6.0], size=(6, 3))
        c = CVTGrid(cells=6, bounds=[(0, 1), (-1, 1), (5, 6)], samples=6, seed=7)
        assert c.descriptor_dim == 3
        np.testing.assert_allclose(np.sort(c.centroids, axis=0), np.sort(x, axis=0), rtol=0, atol=1e-12)
        x = np.random.default_rng(1).uniform(0.0, 1.0, size=(50, 1))
        one = CVTGrid(cells=1, bounds=[(0, 1)], samples=50, seed=1)
        np.testing.assert_allclose(one.centroids, [[x.mean()]], rtol=0, atol=1e-12)
        assert one.cell_index(np.array([[0.0], [1.0]])).tolist() == [0, 0]

    def test_bad_sizes_and_bounds_are_named(self):
        for kw in ({"cells": 0}, {"cells": -3}, {"cells": 11, "samples": 10}):
            with pytest.raises(ValueError, match=r"^cvt: need 1 <= cells <= samples, got cells="):
                CVTGrid(bounds=[(0, 1)], **{"samples": 100, **kw})
        with pytest.raises(ValueError, match=r"^cvt: bounds are required"):
            CVTGrid(cells=3, samples=10)
        with pytest.raises(ValueError, match=r"^cvt: bounds are required"):
            CVTGrid(cells=3, samples=10, descriptor_low=[0.0])
        with pytest.raises(ValueError, match=r"^cvt: learning_rate < 1 needs a finite threshold_min"):
            CVTGrid(cells=3, bounds=[(0, 1)], samples=10, learning_rate=0.5)

    def test_bounds_default_to_the_tasks_descriptor_range(self):
        given = CVTGrid(cells=5, bounds=[(-2.0, 3.0), (10.0, 11.0)], samples=200, seed=2)
        task = CVTGrid(cells=5, descriptor_low=[-2.0, 10.0], descriptor_high=[3.0, 11.0], samples=200, seed=2)
        np.testing.assert_array_equal(task.centroids, given.centroids)

    def test_non_finite_descriptors_have_no_cell(self, batch):
        c = CVTGrid(cells=10, bounds=[(0, 1), (0, 1)], samples=500, genome_dim=2)
        d = np.array([[0.3, 0.7], [np.nan, 0.5], [0.9, np.inf], [0.1, 0.2]])
        nearest = np.linalg.norm(d[[0, 3], None] - c.centroids[None], axis=2).argmin(axis=1)
        assert c.cell_index(d).tolist() == [nearest[0], -1, -1, nearest[1]]
        assert nearest[0] != nearest[1]
        assert c.add(batch(d, [1.0, 1.0, 1.0, 1.0])).status.tolist() == [NEW, NOT_ADDED, NOT_ADDED, NEW]

    def test_a_restored_tessellation_maps_to_the_restored_centroids(self, batch):
        a = CVTGrid(cells=30, bounds=[(0, 1), (0, 1)], samples=1000, seed=3, genome_dim=2)
        c = CVTGrid(cells=30, bounds=[(0, 1), (0, 1)], samples=1000, seed=4, genome_dim=2)
        c.load_state(a.state())
        q = np.random.default_rng(9).random((200, 2))
        brute = np.linalg.norm(q[:, None] - a.centroids[None], axis=2).argmin(axis=1)
        assert c.cell_index(q).tolist() == brute.tolist()

    def test_without_genome_dim_it_holds_descriptors_only(self):
        """genome_dim defaults to 0: a tessellation used for its cells alone stores genomes of width 0."""
        from qdframe.individuals import Individuals

        c = CVTGrid(cells=4, bounds=[(0, 1)], samples=40)
        d = np.array([[0.1], [0.9]])
        c.add(Individuals(np.zeros((2, 0)), d, np.ones(2), np.arange(2), -np.ones(2, dtype=np.int64)))
        assert len(c) == 2 and c.members().genome.shape == (2, 0)

    def test_soft_archive_thresholds_on_a_cvt(self, batch):
        """CMA-MAE's threshold rule on a one-cell CVT, written out: t starts at threshold_min 0;
        f = 1 > 0 takes the cell, t = 0 + 0.5 (1 - 0) = 0.5; 0.4 < 0.5 does not; 0.8 > 0.5 takes
        it from the fitter elite, t = 0.5 + 0.5 (0.8 - 0.5) = 0.65."""
        c = CVTGrid(cells=1, bounds=[(0, 1)], samples=20, learning_rate=0.5, threshold_min=0.0, genome_dim=2)
        r = c.add(batch([[0.2], [0.5], [0.7]], [1.0, 0.4, 0.8]))
        assert r.status.tolist() == [NEW, NOT_ADDED, IMPROVED]
        assert c.members().fitness.tolist() == [0.8]
        assert c.thresholds.tolist() == pytest.approx([0.65])


class TestArchive:
    def arch(self, **kw):
        return Archive(threshold=kw.pop("threshold", 0.1), k=kw.pop("k", 1),
                       descriptor_low=[0, 0], descriptor_high=[1, 1], genome_dim=2, **kw)

    def test_novelty_threshold(self, batch):
        a = self.arch()
        a.add(batch([[0.5, 0.5]]))
        r = a.add(batch([[0.55, 0.5], [0.8, 0.5]], start_id=1))
        assert r.status.tolist() == [NOT_ADDED, NEW]

    def test_duplicates_in_one_batch_added_once(self, batch):
        a = self.arch(k=3)
        r = a.add(batch([[0.2, 0.2], [0.2, 0.2], [0.2, 0.2]]))
        assert r.status.tolist() == [NEW, NOT_ADDED, NOT_ADDED]

    def test_sequential_semantics_vs_one_by_one(self, batch):
        rng = np.random.default_rng(2)
        d = rng.random((400, 2))
        a, b = self.arch(threshold=0.05, k=3), self.arch(threshold=0.05, k=3)
        a.add(batch(d[:50]))
        b.add(batch(d[:50]))
        r = a.add(batch(d[50:], start_id=50))
        seq = [b.add(batch(d[i:i + 1], start_id=i)).status[0] for i in range(50, 400)]
        assert r.status.tolist() == seq

    def test_include_batch_counts_other_newcomers(self, batch):
        # two close newcomers far from the archive: each sees the other when the batch counts
        a = self.arch(threshold=0.1, k=1, include_batch=True)
        a.add(batch([[0.0, 0.0]]))
        r = a.add(batch([[0.9, 0.9], [0.92, 0.9]], start_id=1))
        assert r.status.tolist() == [NOT_ADDED, NOT_ADDED]
        b = self.arch(threshold=0.1, k=1, include_batch=False)
        b.add(batch([[0.0, 0.0]]))
        assert b.add(batch([[0.9, 0.9], [0.92, 0.9]], start_id=1)).status.tolist() == [NEW, NOT_ADDED]

    def test_replace_mode(self, batch):
        a = self.arch(mode="replace", threshold=0.1)
        a.add(batch([[0.5, 0.5]], [1.0]))
        r = a.add(batch([[0.52, 0.5], [0.51, 0.5], [0.9, 0.9]], [0.5, 2.0, 0.0], start_id=1))
        assert r.status.tolist() == [NOT_ADDED, IMPROVED, NEW]
        assert len(a) == 2 and sorted(a.members().fitness.tolist()) == [0.0, 2.0]

    @pytest.mark.parametrize("include_batch", [False, True])
    @pytest.mark.parametrize("threshold", [0.0, 0.03, 0.1, 0.3])
    def test_replace_mode_matches_one_by_one_reference(self, batch, include_batch, threshold):
        # Duplicated descriptors (in the batch and of members) and coarse fitness make distance
        # and fitness ties common.
        rng = np.random.default_rng(int(threshold * 100) + include_batch)
        a = self.arch(mode="replace", threshold=threshold, include_batch=include_batch)
        members_d, members_f, next_id = np.empty((0, 2)), np.empty(0), 0
        for _ in range(6):
            d = rng.random((60, 2))
            d[rng.integers(0, 60, 15)] = d[rng.integers(0, 60, 15)]
            if members_d.shape[0]:
                d[rng.integers(0, 60, 5)] = members_d[rng.integers(0, members_d.shape[0], 5)]
            f = rng.integers(0, 4, 60).astype(float)
            want, members_d, members_f = _replace_reference(members_d, members_f, d, f, threshold,
                                                            include_batch)
            r = a.add(batch(d, f, start_id=next_id))
            next_id += 60
            assert r.status.tolist() == want
            got = a.members()
            assert np.array_equal(got.descriptor, members_d) and np.array_equal(got.fitness, members_f)

    def test_replace_mode_distance_ties(self, batch):
        # exact binary distances: an archive member and an equally near newcomer -> the member;
        # two equally near newcomers -> the earlier one
        a = self.arch(mode="replace", threshold=0.375)
        a.add(batch([[0.25, 0.25]], [0.0]))
        r = a.add(batch([[0.75, 0.25], [0.5, 0.25]], [0.0, 1.0], start_id=1))
        assert r.status.tolist() == [NEW, IMPROVED] and r.slot.tolist() == [1, 0]
        b = self.arch(mode="replace", threshold=0.375)
        r = b.add(batch([[0.25, 0.5], [1.0, 0.5], [0.625, 0.5]], [0.0, 0.0, 1.0]))
        assert r.status.tolist() == [NEW, NEW, IMPROVED] and r.slot.tolist() == [0, 1, 0]

    def test_passive_grid_coverage(self, batch):
        a = Archive(threshold=0.0, k=1, coverage_shape=[2, 2], coverage_bounds=[(0, 1), (0, 1)],
                    genome_dim=2)
        a.add(batch([[0.1, 0.1], [0.2, 0.2], [0.9, 0.1]]))
        assert a.coverage() == pytest.approx(0.5)

    def test_threshold_adaptation(self, batch):
        a = self.arch(threshold=0.01, adapt_threshold=True, adapt_high=2)
        a.add(batch(np.random.default_rng(0).random((20, 2))))
        assert a.threshold > 0.01

    def test_state_roundtrip(self, batch):
        a = self.arch(threshold=0.05)
        a.add(batch(np.random.default_rng(0).random((100, 2))))
        b = self.arch(threshold=0.5)
        b.load_state(a.state())
        assert len(b) == len(a) and b.threshold == a.threshold
        assert np.array_equal(b.members().descriptor, a.members().descriptor)


    def test_defaults_are_novelty_mode_with_15_neighbours(self, batch):
        """Archive(threshold) alone: novelty mode (a close, fitter newcomer is not added: replace
        mode would put it in its neighbour's place) with k = 15 (the recipe reference's default):
        the threshold is set between a newcomer's brute-force mean distance to its 15 and to its
        16 nearest members, so only k = 15 accepts it."""
        a = Archive(threshold=0.1, descriptor_low=[0, 0], descriptor_high=[1, 1], genome_dim=2)
        a.add(batch([[0.5, 0.5]], [0.0]))
        assert a.add(batch([[0.52, 0.5]], [5.0], start_id=1)).status.tolist() == [NOT_ADDED]
        assert a.members().fitness.tolist() == [0.0]
        ring = np.array([[0.5 + r * np.cos(t), 0.5 + r * np.sin(t)]
                         for r, t in zip(np.linspace(0.05, 0.45, 30), np.linspace(0, 12, 30))])
        b = Archive(threshold=0.0, descriptor_low=[0, 0], descriptor_high=[1, 1], genome_dim=2)
        assert b.add(batch(ring)).status.tolist() == [NEW] * 30
        q = np.array([[0.5, 0.5]])
        dist = np.sort(np.linalg.norm(ring - q, axis=1))
        m15, m16 = dist[:15].mean(), dist[:16].mean()
        assert m16 > m15  # the 16th neighbour is farther than the mean of the first 15
        b.threshold = (m15 + m16) / 2
        assert b.add(batch(q, start_id=30)).status.tolist() == [NOT_ADDED]
        b.threshold = m15 - 1e-9
        assert b.add(batch(q, start_id=31)).status.tolist() == [NEW]

    def test_novelty_must_exceed_the_threshold(self, batch):
        """Exact binary distances: a newcomer whose novelty equals the threshold is not added, by
        itself or after an earlier newcomer of its batch (one by one: the second sees the first
        0.25 away, nearer than the member)."""
        a = self.arch(threshold=0.25)
        a.add(batch([[0.0, 0.0]]))
        assert a.add(batch([[0.25, 0.0]], start_id=1)).status.tolist() == [NOT_ADDED]
        assert a.add(batch([[0.5, 0.0]], start_id=2)).status.tolist() == [NEW]
        b = self.arch(threshold=0.25)
        b.add(batch([[1.0, 1.0]]))
        assert b.add(batch([[0.0, 0.0], [0.25, 0.0]], start_id=1)).status.tolist() == [NEW, NOT_ADDED]

    def test_include_batch_distances_skip_only_the_newcomer_itself(self, batch):
        """include_batch, k = 1: three newcomers 0.5 apart (more newcomers than descriptor
        dimensions) are each 0.5 from the nearest other, past the threshold: all new. In one
        dimension the batch counts as well: two newcomers 0.02 apart block each other."""
        a = self.arch(threshold=0.1, include_batch=True)
        a.add(batch([[1.0, 1.0]]))
        r = a.add(batch([[0.0, 0.0], [0.5, 0.0], [0.0, 0.5]], start_id=1))
        assert r.status.tolist() == [NEW, NEW, NEW]
        line = Archive(threshold=0.1, k=1, include_batch=True, coverage_bounds=[(0, 1)], genome_dim=2)
        line.add(batch([[0.0]]))
        assert line.add(batch([[0.9], [0.92]], start_id=1)).status.tolist() == [NOT_ADDED, NOT_ADDED]
        assert line.add(batch([[0.5]], start_id=3)).status.tolist() == [NEW]

    def test_include_batch_counts_each_newcomer_once(self, batch):
        """include_batch, k = 2, one member at (0.9, 0.9): newcomers A (0, 0) and B (0.3, 0) have
        as their two nearest the other newcomer (0.3) and the member (1.27 and 1.08): novelties
        0.79 and 0.69, both above 0.5, so both are added (B must not count A twice)."""
        a = self.arch(threshold=0.5, k=2, include_batch=True)
        a.add(batch([[0.9, 0.9]]))
        assert a.add(batch([[0.0, 0.0], [0.3, 0.0]], start_id=1)).status.tolist() == [NEW, NEW]

    def test_non_finite_newcomers_are_rejected_alone(self, batch):
        for mode in ("novelty", "replace"):
            a = self.arch(mode=mode)
            r = a.add(batch([[0.2, 0.2], [np.nan, 0.5], [0.5, 0.5], [0.8, np.inf]], [1.0, 1.0, np.nan, 1.0]))
            assert r.status.tolist() == [NEW, NOT_ADDED, NOT_ADDED, NOT_ADDED]
            assert a.members().id.tolist() == [0]

    def test_replace_mode_pairs_exactly_at_a_small_threshold(self, batch):
        """threshold 2^-14, two newcomers exactly 2^-14 apart (exact in binary): the second is
        within the threshold of the first, so it replaces it (fitter), one by one."""
        t = 2.0 ** -14
        a = self.arch(mode="replace", threshold=t)
        r = a.add(batch([[0.5, 0.5], [0.5 + t, 0.5]], [0.0, 1.0]))
        assert r.status.tolist() == [NEW, IMPROVED] and r.slot.tolist() == [0, 0]
        assert len(a) == 1 and a.members().fitness.tolist() == [1.0]

    @pytest.mark.parametrize("order", [[0, 1, 2], [1, 0, 2]])
    def test_replace_mode_tie_goes_to_the_earlier_newcomer(self, batch, order):
        """(0.625, 0.5) is 0.375 from both (0.25, 0.5) and (1.0, 0.5), added as new before it:
        it replaces the earlier of the two, whichever order they come in."""
        d = np.array([[0.25, 0.5], [1.0, 0.5], [0.625, 0.5]])[order]
        a = self.arch(mode="replace", threshold=0.375)
        r = a.add(batch(d, [0.0, 0.0, 1.0]))
        assert r.status.tolist() == [NEW, NEW, IMPROVED] and r.slot.tolist() == [0, 1, 0]

    def test_replace_mode_tie_goes_to_the_earliest_among_many(self, batch):
        """A 9 x 9 lattice 1/8 apart (all new at threshold 1/16) in shuffled orders, then a newcomer
        exactly halfway between two lattice points: it replaces the earlier of the two in the
        batch (the one-by-one rule's nearest entry, the earliest on a tie)."""
        lattice = np.stack(np.meshgrid(np.arange(9) / 8, np.arange(9) / 8), -1).reshape(-1, 2)
        halfway = np.array([[0.5 + 1 / 16, 0.5]])
        for seed in range(10):
            d = np.vstack([lattice[np.random.default_rng(seed).permutation(81)], halfway])
            a = self.arch(mode="replace", threshold=1 / 16)
            r = a.add(batch(d, np.r_[np.zeros(81), 1.0]))
            tied = [i for i in range(81) if np.linalg.norm(d[i] - halfway[0]) == 1 / 16]
            assert len(tied) == 2 and r.status.tolist() == [NEW] * 81 + [IMPROVED]
            assert r.slot[81] == min(tied)

    def test_threshold_adaptation_follows_its_rule(self, batch):
        """Defaults adapt_high 4, adapt_stall 10, the rule written out: x1.05 after a batch adding
        more than 4, x0.95 after 10 batches in a row adding none (the count restarting then and
        after any batch that adds). Newcomers 0.1 apart on a fresh lattice are always added;
        a copy of a member never is."""
        a = self.arch(threshold=0.01, adapt_threshold=True)
        fresh = iter(np.stack(np.meshgrid(np.arange(30) / 30, np.arange(30) / 30), -1).reshape(-1, 2))
        ids = iter(range(1, 10 ** 6))
        for i in range(10):  # a fresh archive's count starts at 0: empty batches add none
            assert a.threshold == pytest.approx(0.01, rel=1e-12)
            a.add(batch(np.empty((0, 2))))
        assert a.threshold == pytest.approx(0.01 * 0.95, rel=1e-12)
        a.threshold = 0.01
        a.add(batch([[0.99, 0.99]]))  # adds one: neither rule applies

        def feed(added, rejected=0):
            d = [next(fresh) for _ in range(added)] + [a.members().descriptor[0]] * rejected
            b = batch(np.array(d).reshape(-1, 2), start_id=next(ids) * 100)
            assert a.add(b).added.sum() == added

        t = 0.01
        feed(5, 1)  # 5 added of 6: more than 4
        t *= 1.05
        assert a.threshold == pytest.approx(t, rel=1e-12)
        feed(4, 3)
        assert a.threshold == pytest.approx(t, rel=1e-12)
        for _ in range(9):
            feed(0, 2)
        assert a.threshold == pytest.approx(t, rel=1e-12)
        feed(0, 1)  # the 10th in a row
        t *= 0.95
        assert a.threshold == pytest.approx(t, rel=1e-12)
        for _ in range(5):
            feed(0, 1)
        feed(1)  # an addition restarts the count
        for _ in range(9):
            feed(0, 1)
        assert a.threshold == pytest.approx(t, rel=1e-12)
        feed(0, 1)
        t *= 0.95
        assert a.threshold == pytest.approx(t, rel=1e-12)
        for _ in range(6):
            feed(0, 1)
        b = self.arch(threshold=0.5, adapt_threshold=True)  # the count survives a checkpoint
        b.load_state(a.state())
        a = b
        for _ in range(3):
            feed(0, 1)
        assert a.threshold == pytest.approx(t, rel=1e-12)
        feed(0, 1)  # 6 + 4 = 10
        assert a.threshold == pytest.approx(t * 0.95, rel=1e-12)

    def test_bad_parameters_are_named(self):
        with pytest.raises(ValueError, match=r"^archive: need threshold >= 0 and k >= 1, got -0.1, 15"):
            Archive(threshold=-0.1, coverage_bounds=[(0, 1)])
        with pytest.raises(ValueError, match=r"^archive: need threshold >= 0 and k >= 1, got 0.1, 0"):
            Archive(threshold=0.1, k=0, coverage_bounds=[(0, 1)])
        with pytest.raises(ValueError, match=r"^archive: bounds are required"):
            Archive(threshold=0.1)
        with pytest.raises(ValueError, match=r"^archive: coverage_shape has 1 entries but the task's "
                                             r"descriptors have 2 dimensions \(one entry per descriptor"):
            Archive(threshold=0.1, coverage_shape=[4], descriptor_low=[0, 0], descriptor_high=[1, 1])
        with pytest.raises(ValueError, match=r"^archive: coverage_shape has 3 entries but coverage_bounds "
                                             r"has 2 dimensions"):
            Archive(threshold=0.1, coverage_shape=[4, 4, 4], coverage_bounds=[(0, 1), (0, 1)])

    def test_coverage_grid_defaults_to_ten_cells_a_side(self, batch):
        a = self.arch(threshold=0.0)
        a.add(batch([[0.05, 0.05], [0.95, 0.95], [0.99, 0.99]]))
        assert a.coverage() == pytest.approx(2 / 100)

    def test_without_genome_dim_it_holds_descriptors_only(self):
        from qdframe.individuals import Individuals

        a = Archive(threshold=0.1, coverage_bounds=[(0, 1)])
        a.add(Individuals(np.zeros((2, 0)), np.array([[0.1], [0.9]]), np.ones(2), np.arange(2),
                          -np.ones(2, dtype=np.int64)))
        assert len(a) == 2 and a.members().genome.shape == (2, 0)


class TestPopulation:
    def test_generational_replaces(self, batch):
        p = Population(size=3, genome_dim=2, descriptor_dim=2)
        p.add(batch([[0, 0], [1, 1], [2, 2], [3, 3]]))
        assert p.members().id.tolist() == [0, 1, 2]
        p.add(batch([[5, 5], [6, 6], [7, 7]], start_id=10))
        assert p.members().id.tolist() == [10, 11, 12]

    def test_plus_keeps_the_most_novel_by_15_neighbours(self, batch):
        """plus replacement with the default k = 15: the 10 survivors of 10 members and 12
        newcomers are the 10 with the largest mean distance to their 15 nearest others in the
        pool, computed here by brute force (k = 16 would keep another set: checked)."""
        rng = np.random.default_rng(4)
        old, new = rng.random((10, 2)), rng.random((12, 2))

        def most_novel(pool, k):
            d = np.linalg.norm(pool[:, None] - pool[None], axis=2)
            np.fill_diagonal(d, np.inf)
            novelty = np.sort(d, axis=1)[:, :k].mean(axis=1)
            return sorted(np.argsort(-novelty)[:10].tolist())

        pool = np.vstack([old, new])
        assert most_novel(pool, 15) != most_novel(pool, 16)
        p = Population(size=10, replacement="plus", genome_dim=2, descriptor_dim=2)
        p.add(batch(old))
        p.add(batch(new, start_id=10))
        assert sorted(p.members().id.tolist()) == most_novel(pool, 15)
        assert p.coverage() == 1.0

    def test_size_coverage_and_dimensions(self, batch):
        with pytest.raises(ValueError, match=r"^population: size must be >= 1, got 0$"):
            Population(size=0)
        p = Population(size=4, genome_dim=2, descriptor_dim=1)
        p.add(batch([[0.1], [0.2], [0.3]]))
        assert p.coverage() == 3 / 4
        bare = Population(size=2)  # genome_dim and descriptor_dim default to 0: nothing but ids and fitness
        bare.add(Individuals(np.zeros((2, 0)), np.zeros((2, 0)), np.ones(2), np.arange(2), -np.ones(2, dtype=np.int64)))
        assert len(bare) == 2 and bare.members().genome.shape == (2, 0) and bare.members().descriptor.shape == (2, 0)

    def test_plus_keeps_most_novel(self, batch):
        p = Population(size=2, replacement="plus", k=1, genome_dim=2, descriptor_dim=2)
        p.add(batch([[0, 0], [0.01, 0], [5, 5]]))
        assert 2 in p.members().id.tolist() and len(p) == 2


def _replace_reference(members_d, members_f, d, f, threshold, include_batch):
    """Replace-mode insertion one newcomer at a time, the spec: its nearest entry is the archive
    member nearest before the batch, or the nearest newcomer added as new so far when strictly
    closer (the earliest on a tie); it is new when that is farther than threshold and, with
    include_batch, no other newcomer is within it; else it replaces that entry when strictly
    fitter. Returns the statuses and the members after the batch."""
    before = members_d.copy()
    members_d, members_f = members_d.copy(), members_f.copy()
    fresh: dict[int, np.ndarray] = {}  # slot -> descriptor of a newcomer added as new
    status = []
    for j in range(d.shape[0]):
        d1, s1 = np.inf, -1
        if before.shape[0]:
            dist = np.linalg.norm(before - d[j], axis=1)
            s1 = int(dist.argmin())
            d1 = dist[s1]
        for s, at in fresh.items():
            if np.linalg.norm(at - d[j]) < d1:
                d1, s1 = np.linalg.norm(at - d[j]), s
        others = np.delete(d, j, axis=0)
        blocked = include_batch and np.linalg.norm(others - d[j], axis=1).min() <= threshold
        if d1 > threshold and not blocked:
            fresh[members_d.shape[0]] = d[j]
            members_d, members_f = np.vstack([members_d, d[j]]), np.append(members_f, f[j])
            status.append(NEW)
        elif d1 <= threshold and f[j] > members_f[s1]:
            members_d[s1], members_f[s1] = d[j], f[j]
            status.append(IMPROVED)
        else:
            status.append(NOT_ADDED)
    return status, members_d, members_f


def test_grid_defaults_clip_and_its_errors_name_the_grid():
    """Documented: out of bounds defaults to clip (into the edge cells); the errors say "grid:"
    and what is wrong."""
    from qdframe.containers.grid import Grid

    g = Grid(shape=[4, 2], bounds=[(0, 1), (0, 1)], genome_dim=1)
    assert g.cell_index(np.array([[-5.0, 0.2], [7.0, 0.9]])).tolist() == [0, 7]
    with pytest.raises(ValueError, match=r"^grid: every entry of shape must be >= 1, got \[3, 0\]$"):
        Grid(shape=[3, 0], bounds=[(0, 1), (0, 1)])
    with pytest.raises(ValueError, match=r"^grid: shape has 2 entries but bounds has 1 dimensions \(shape and"):
        Grid(shape=[3, 2], bounds=[(0, 1)])
    with pytest.raises(ValueError, match=r"^grid: shape has 1 entries but the task's descriptors have 2 dimensions"):
        Grid(shape=[3], descriptor_low=[0, 0], descriptor_high=[1, 1])
    with pytest.raises(ValueError, match=r"^grid: bounds are required \(the task gives no descriptor range\)$"):
        Grid(shape=[3])
    assert Grid(shape=[3], descriptor_low=[2.0], descriptor_high=[5.0]).cell_index(np.array([[4.5]])).tolist() == [2]


@pytest.mark.parametrize("mode", ["clip", "reject"])
def test_grid_a_nan_descriptor_has_no_cell_and_spoils_no_other(mode):
    from qdframe.containers.grid import Grid

    g = Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], out_of_bounds=mode, genome_dim=1)
    d = np.array([[np.nan, 0.5], [0.6, 0.1], [0.1, np.inf], [0.9, 0.9], [-np.inf, 0.2], [1e308, -1e308]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "invalid value encountered in cast" on the way
        cells = g.cell_index(d).tolist()
        coords, inside = g.cell_coords(d)
    far = 3 * 4 + 0 if mode == "clip" else -1  # 1e308 clips into the last x cell, -1e308 the first y cell
    assert cells == [-1, 2 * 4 + 0, -1, 3 * 4 + 3, -1, far]  # row-major: x cell * 4 + y cell
    assert inside.tolist() == [False, True, False, True, False, False]


def test_grid_passes_the_soft_archive_parameters_on(batch):
    """learning_rate < 1 needs threshold_min: given, the grid is CMA-MAE's soft archive (a
    newcomer must beat the cell's threshold, threshold_min at first); missing, "grid:" says so."""
    make_batch = batch
    from qdframe.containers.grid import Grid

    with pytest.raises(ValueError, match="^grid: learning_rate < 1 needs a finite threshold_min"):
        Grid(shape=[2], bounds=[(0, 1)], learning_rate=0.5)
    with pytest.raises(ValueError, match=r"^grid: learning_rate must be in \(0, 1\], got 2$"):
        Grid(shape=[2], bounds=[(0, 1)], learning_rate=2)
    g = Grid(shape=[2], bounds=[(0, 1)], learning_rate=0.5, threshold_min=1.0, genome_dim=2)
    assert g.add(make_batch([[0.2], [0.8]], [0.5, 1.5])).status.tolist() == [NOT_ADDED, NEW]


@pytest.mark.parametrize("make", [
    lambda: Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2),
    lambda: CVTGrid(cells=8, bounds=[(0, 1), (0, 1)], samples=200, genome_dim=2),
    lambda: Archive(threshold=0.1, k=1, coverage_bounds=[(0, 1), (0, 1)], genome_dim=2),
    lambda: Archive(threshold=0.1, k=1, mode="replace", coverage_bounds=[(0, 1), (0, 1)], genome_dim=2),
    lambda: Population(size=3, genome_dim=2, descriptor_dim=2),
    lambda: Population(size=3, replacement="plus", k=1, genome_dim=2, descriptor_dim=2),
], ids=["grid", "cvt", "archive", "archive-replace", "population", "population-plus"])
def test_add_result_follows_its_contract(batch, make):
    """AddResult's documented types: status (n,) int8, slot (n,) int64, -1 exactly where not
    added, and an added individual is found at its slot. A non-finite descriptor is never added;
    in the second batch a copy of a member (not added by the archive and the grid)."""
    c = make()
    for d, f, start in (([[0.1, 0.1], [np.nan, 0.5], [0.9, 0.9], [0.5, 0.5]], [1.0, 1.0, 2.0, 0.5], 0),
                        ([[0.1, 0.1], [0.3, 0.8]], [0.0, 3.0], 10)):
        r = c.add(batch(d, f, start_id=start))
        assert r.status.dtype == np.int8 and r.slot.dtype == np.int64
        assert r.status.shape == r.slot.shape == (len(d),)
        assert ((r.slot == -1) == (r.status == NOT_ADDED)).all()
        ids = c.store.arrays["id"]
        added = np.flatnonzero(r.status != NOT_ADDED)
        assert (ids[r.slot[added]] == start + added).all() and c.store.occupied[r.slot[added]].all()
        assert r.status[1] == NOT_ADDED or start == 10
        assert c.descriptor_dim == 2
        if r.batch_status is not None:
            assert r.batch_status.dtype == np.int8 and r.value.dtype == np.float64
    for d in (np.empty((0, 2)), np.array([[np.nan, 0.5], [0.5, np.inf]])):  # nothing to add
        r = c.add(batch(d, np.ones(len(d)), start_id=20))
        assert r.status.dtype == np.int8 and r.slot.dtype == np.int64
        assert r.status.tolist() == [NOT_ADDED] * len(d) and r.slot.tolist() == [-1] * len(d)
    assert all(isinstance(v, np.ndarray) for v in c.state().values())  # arrays only, for checkpoints


def test_cell_coverage_is_the_share_of_cells_filled(batch):
    g = Grid(shape=[4, 4], bounds=[(0, 1), (0, 1)], genome_dim=2)
    g.add(batch([[0.1, 0.1], [0.12, 0.1], [0.9, 0.9], [0.6, 0.1]]))
    assert g.coverage() == 3 / 16
    c = CVTGrid(cells=5, bounds=[(0, 1)], samples=50, genome_dim=2)
    c.add(batch(c.centroids[:2]))
    assert c.coverage() == 2 / 5


def test_plain_cells_batch_status_needs_strictly_fitter(batch):
    """Against the grid before the batch, a newcomer as fit as the cell's elite does not beat it
    (MAP-Elites keeps the incumbent on a tie), one fitter does."""
    g = Grid(shape=[2], bounds=[(0, 1)], genome_dim=2)
    g.add(batch([[0.1]], [1.0]))
    r = g.add(batch([[0.2], [0.3]], [1.0, 1.5], start_id=1))
    assert r.batch_status.tolist() == [NOT_ADDED, IMPROVED] and r.status.tolist() == [NOT_ADDED, IMPROVED]


def test_soft_cells_with_no_newcomer_above_the_threshold(batch):
    """CMA-MAE cells (threshold_min 0): a batch none of which beats its cell's threshold adds
    nothing and leaves the thresholds; the messages of the bad settings."""
    g = Grid(shape=[3], bounds=[(0, 1)], learning_rate=0.5, threshold_min=0.0, genome_dim=2)
    r = g.add(batch([[0.1], [0.5], [0.9]], [-1.0, 0.0, -0.5]))
    assert r.status.tolist() == [NOT_ADDED] * 3 and r.batch_status.tolist() == [NOT_ADDED] * 3
    assert r.value.tolist() == [-1.0, 0.0, -0.5] and len(g) == 0 and g.thresholds.tolist() == [0.0] * 3
    with pytest.raises(ValueError, match=r"^grid: learning_rate < 1 needs a finite threshold_min "
                                         r"\(the threshold of an empty cell\)$"):
        Grid(shape=[3], bounds=[(0, 1)], learning_rate=0.5)
    with pytest.raises(ValueError, match=r"^grid: threshold_min must be finite, got -inf$"):
        Grid(shape=[3], bounds=[(0, 1)], learning_rate=0.5, threshold_min=-np.inf)


def with_extras(descriptors, fitness, start_id=0):
    """A batch whose individuals carry two extras: a float (n, 3) trace and an int8 tag."""
    d = np.asarray(descriptors, dtype=float)
    n = d.shape[0]
    ids = np.arange(start_id, start_id + n, dtype=np.int64)
    return Individuals(np.zeros((n, 2)), d, np.asarray(fitness, dtype=float), ids, ids - 100,
                       {"trace": np.arange(3 * n, dtype=float).reshape(n, 3) + start_id,
                        "tag": (ids % 7).astype(np.int8)})


class TestStore:
    def test_extras_are_stored_with_their_individual(self):
        """Each member keeps the extras (shape and dtype) of the individual it is, through a
        replacement, the archive's growth and a state round trip."""
        g = Grid(shape=[4], bounds=[(0, 1)], genome_dim=2)
        g.add(with_extras([[0.1], [0.6], [0.62]], [1.0, 1.0, 2.0]))
        g.add(with_extras([[0.12], [0.9]], [0.5, 1.0], start_id=10))
        a = Archive(threshold=0.001, k=1, coverage_bounds=[(0, 1)], genome_dim=2)
        for start in range(0, 60, 20):  # 60 members: the store grows past 16 and 32
            a.add(with_extras(np.linspace(0, 1, 20)[:, None] + start / 1000, np.ones(20), start_id=start))
        restored = Grid(shape=[4], bounds=[(0, 1)], genome_dim=2)
        restored.load_state(g.state())
        for c, ids in ((g, [0, 2, 11]), (a, list(range(60))), (restored, [0, 2, 11])):
            m = c.members()
            assert sorted(m.id.tolist()) == ids
            assert set(m.extras) == {"trace", "tag"}
            assert m.extras["trace"].dtype == np.float64 and m.extras["tag"].dtype == np.int8
            for i, trace, tag in zip(m.id, m.extras["trace"], m.extras["tag"]):
                start = i - i % 10 if c is not a else i - i % 20
                assert trace.tolist() == [3 * (i - start) + start + j for j in range(3)]
                assert tag == i % 7
            assert (m.parent_id == m.id - 100).all()

    def test_scores_restart_at_zero_where_written(self):
        s = Store(4, 1, 1, growable=False)
        novelty = s.score("novelty")
        assert novelty.shape == (4,) and (novelty == 0).all() and s.score("novelty") is novelty
        assert "score/novelty" in s.state()
        novelty[:] = 5.0
        b = Individuals(np.zeros((1, 1)), np.zeros((1, 1)), np.ones(1), np.arange(1), -np.ones(1, dtype=np.int64))
        s.write(np.array([2]), b, np.array([0]))
        assert s.score("novelty").tolist() == [5.0, 5.0, 0.0, 5.0]

    def test_growth_doubles_and_keeps_everything(self):
        """The documented policy (doubling, at least 16 slots, or what is needed); the grown
        arrays keep their dtypes, contents and which slots are occupied."""
        s = Store(0, 2, 1, growable=True)
        assert s.capacity == 0
        s.ensure_capacity(0)
        assert s.capacity == 0
        s.ensure_capacity(1)
        assert s.capacity == 16
        b = Individuals(np.ones((3, 2)), np.ones((3, 1)), np.ones(3), np.array([7, 8, 9]), np.array([-1, 7, 7]))
        s.write(np.array([0, 1, 5]), b, np.arange(3))
        s.ensure_capacity(16)
        assert s.capacity == 16
        s.ensure_capacity(17)
        assert s.capacity == 32
        s.ensure_capacity(100)
        assert s.capacity == 100
        assert s.arrays["id"].dtype == np.int64 and s.arrays["parent_id"].dtype == np.int64
        assert s.occupied.dtype == bool and np.flatnonzero(s.occupied).tolist() == [0, 1, 5]
        assert s.arrays["id"][[0, 1, 5]].tolist() == [7, 8, 9]
        fixed = Store(4, 1, 1, growable=False)
        fixed.ensure_capacity(4)  # fits
        with pytest.raises(ValueError, match=r"^store of fixed capacity 4 cannot hold 5$"):
            fixed.ensure_capacity(5)

    def test_a_loaded_state_is_the_store_from_then_on(self):
        """After load_state, later writes show in the next state (occupied is the store's own,
        not a stale copy among the arrays)."""
        g = Grid(shape=[4], bounds=[(0, 1)], genome_dim=2)
        g.add(with_extras([[0.1]], [1.0]))
        h = Grid(shape=[4], bounds=[(0, 1)], genome_dim=2)
        h.load_state(g.state())
        h.add(with_extras([[0.9]], [1.0], start_id=5))
        k = Grid(shape=[4], bounds=[(0, 1)], genome_dim=2)
        k.load_state(h.state())
        assert sorted(k.members().id.tolist()) == [0, 5] and len(k) == 2
        assert set(h.state()) == set(g.state())
        p = Population(size=3, genome_dim=2, descriptor_dim=1)  # the base class's load_state
        p.add(with_extras([[0.1], [0.2]], [1.0, 1.0]))
        q = Population(size=3, genome_dim=2, descriptor_dim=1)
        q.load_state(p.state())
        assert q.members().id.tolist() == [0, 1] and q.members().extras["tag"].tolist() == [0, 1]


class TestContainerKnn:
    def brute(self, members, queries, k):
        dist = np.linalg.norm(queries[:, None] - members[None], axis=2)
        return np.sort(dist, axis=1)[:, :k]

    def test_padding_and_self_exclusion(self, batch):
        """Fewer members than k: padded with inf and slot -1 (an empty container: all padding).
        With query_ids, a query skips the member with its own id, not a duplicate with another."""
        g = Grid(shape=[10], bounds=[(0, 1)], genome_dim=2)
        dist, slot = g.knn(np.array([[0.5]]), 2)
        assert dist.tolist() == [[np.inf, np.inf]] and slot.tolist() == [[-1, -1]]
        assert slot.dtype == np.int64
        g.add(batch([[0.05], [0.45], [0.95]], [1.0, 1.0, 1.0]))  # ids 0, 1, 2 in cells 0, 4, 9
        dist, slot = g.knn(np.array([[0.45], [0.05]]), 4)
        assert slot.tolist() == [[4, 0, 9, -1], [0, 4, 9, -1]]
        np.testing.assert_allclose(dist[:, :3], self.brute(np.array([[0.05], [0.45], [0.95]]), np.array([[0.45], [0.05]]), 3))
        assert np.isinf(dist[:, 3]).all()
        dist, slot = g.knn(np.array([[0.45], [0.45]]), 2, query_ids=np.array([1, 7]))
        assert slot.tolist() == [[0, 9], [4, 0]]  # id 1 skips itself; id 7 (a copy) meets it at 0
        assert dist[1, 0] == 0.0

    def test_neighbours_follow_every_change(self, batch):
        """The cached k-d tree is rebuilt after each change: a generational replacement (clear,
        then write), a load_state after a query, a write after a load_state."""
        p = Population(size=2, genome_dim=2, descriptor_dim=1)
        p.add(batch([[0.1], [0.2]], [1.0, 1.0]))
        assert p.knn(np.array([[0.0]]), 1)[0].tolist() == [[pytest.approx(0.1)]]
        p.add(batch([[0.7], [0.8]], [1.0, 1.0], start_id=2))
        assert p.knn(np.array([[0.0]]), 1)[0].tolist() == [[pytest.approx(0.7)]]
        full = Grid(shape=[10], bounds=[(0, 1)], genome_dim=2)
        full.add(batch([[0.55]], [1.0]))
        g = Grid(shape=[10], bounds=[(0, 1)], genome_dim=2)
        g.add(batch([[0.05]], [1.0]))
        assert g.knn(np.array([[0.5]]), 1)[1].tolist() == [[0]]
        g.load_state(full.state())
        assert g.knn(np.array([[0.5]]), 1)[1].tolist() == [[5]]
        fresh = Grid(shape=[10], bounds=[(0, 1)], genome_dim=2)
        assert fresh.knn(np.array([[0.5]]), 1)[1].tolist() == [[-1]]
        fresh.load_state(full.state())
        fresh.add(batch([[0.95]], [1.0], start_id=3))
        assert fresh.knn(np.array([[1.0]]), 1)[1].tolist() == [[9]]


def test_bounds_are_checked_with_the_containers_name():
    for bounds, message in (([(0, 1, 2)], r"^grid: bounds must be a \(low, high\) pair per dimension, got \[\(0, 1, 2\)\]$"),
                            ([0, 1], r"^grid: bounds must be a \(low, high\) pair per dimension"),
                            ([(0, 1), (1, 1)], r"^grid: every bound needs low < high, got \[\[0.0, 1.0\], \[1.0, 1.0\]\]$"),
                            ([(2, 1)], r"^grid: every bound needs low < high")):
        with pytest.raises(ValueError, match=message):
            Grid(shape=[2] * (len(bounds) if np.ndim(bounds) == 2 else 1), bounds=bounds)
