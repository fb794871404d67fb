import numpy as np
import pytest

from qdframe.containers import Archive, CVTGrid, Grid, Population
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED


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


class TestPopulation:
    def test_generational_replaces(self, batch):
        p = Population(size=3, genome_dim=2, descriptor_dim=2)
        p.add(batch([[0, 0], [1, 1], [2, 2], [3, 3]]))
        assert p.members().id.tolist() == [0, 1, 2]
        p.add(batch([[5, 5], [6, 6], [7, 7]], start_id=10))
        assert p.members().id.tolist() == [10, 11, 12]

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
    d = np.array([[np.nan, 0.5], [0.6, 0.1], [0.1, np.inf], [0.9, 0.9]])
    assert g.cell_index(d).tolist() == [-1, 2 * 4 + 0, -1, 3 * 4 + 3]  # row-major: x cell * 4 + y cell
    coords, inside = g.cell_coords(d)
    assert inside.tolist() == [False, True, False, True]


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
