"""Property-based tests (hypothesis) of the invariants users rely on, each against an oracle
written here: exact rational cell arithmetic, a one-by-one insertion loop over a dict, brute-force
nearest centroids, Deb's analytic distributions, and circle geometry. The number of examples is
bounded by the profile (tests/conftest.py: "ci" unless HYPOTHESIS_PROFILE says otherwise)."""

import copy
import functools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from qdframe.containers.cvt import CVTGrid
from qdframe.containers.grid import Grid
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED, Individuals
from qdframe.operators.variation import SBX, GaussianMutation, IsoLine, PolynomialMutation

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@st.composite
def grids(draw, max_dim=3):
    dim = draw(st.integers(1, max_dim))
    shape = draw(st.lists(st.integers(1, 7), min_size=dim, max_size=dim))
    lows = draw(st.lists(finite, min_size=dim, max_size=dim))
    widths = draw(st.lists(st.floats(1e-2, 1e2), min_size=dim, max_size=dim))
    bounds = [(lo, lo + w) for lo, w in zip(lows, widths)]
    mode = draw(st.sampled_from(["clip", "reject"]))
    return Grid(shape=shape, bounds=bounds, out_of_bounds=mode, genome_dim=1)


def exact_cell(grid: Grid, d: np.ndarray) -> int | None:
    """The documented rule, in exact arithmetic: cell i of a dimension covers [low + i w,
    low + (i + 1) w), the last one includes high; outside the bounds: the edge cell (clip) or
    none (reject). None also where d lies within 1e-9 cells of a boundary (either side is fine)."""
    coords = []
    for v, lo, hi, s in zip(d, grid.low, grid.high, grid.shape):
        v, lo, hi = Fraction(float(v)), Fraction(float(lo)), Fraction(float(hi))
        if not lo <= v <= hi and grid.out_of_bounds == "reject":
            return -1
        pos = (min(max(v, lo), hi) - lo) * s / (hi - lo)
        if 0 < pos < s and abs(pos - round(pos)) < Fraction(1, 10 ** 9):
            return None
        coords.append(min(int(pos), s - 1))
    return int(np.ravel_multi_index(coords, grid.shape))


@given(grids(), st.data())
def test_grid_cells_follow_the_documented_rule(grid, data):
    n = data.draw(st.integers(1, 20))
    span = grid.high - grid.low
    d = np.array([[data.draw(st.floats(lo - 0.5 * w, hi + 0.5 * w)) for lo, hi, w in
                   zip(grid.low, grid.high, span)] for _ in range(n)])
    got = grid.cell_index(d)
    for i in range(n):
        expected = exact_cell(grid, d[i])
        if expected is not None:
            assert got[i] == expected, (d[i], grid.low, grid.high, grid.shape)


@given(grids())
def test_every_cell_centre_maps_to_its_own_cell_and_bounds_to_the_edges(grid):
    centres = grid.cell_centres()
    np.testing.assert_array_equal(grid.cell_index(centres), np.arange(grid.n_cells))
    corners = np.array([grid.low, grid.high])
    expected = [0, grid.n_cells - 1]  # the low corner in the first cell, the high one in the last
    np.testing.assert_array_equal(grid.cell_index(corners), expected)


def sequential_oracle(slots: list[int], fitness: list[float], before: dict[int, float]):
    """Statuses of inserting one by one, in order, into cells holding ``before``."""
    cells, statuses = dict(before), []
    for slot, f in zip(slots, fitness):
        if slot < 0:
            statuses.append(NOT_ADDED)
        elif slot not in cells:
            cells[slot] = f
            statuses.append(NEW)
        elif f > cells[slot]:
            cells[slot] = f
            statuses.append(IMPROVED)
        else:
            statuses.append(NOT_ADDED)
    return statuses, cells


def batch_of(descriptors, fitness, start=0):
    n = len(fitness)
    return Individuals(np.zeros((n, 1)), np.asarray(descriptors, dtype=float), np.asarray(fitness, dtype=float),
                       np.arange(start, start + n), -np.ones(n, dtype=np.int64))


fitness_values = st.integers(-3, 3).map(float)  # few values: ties happen often


@given(grids(max_dim=2), st.data())
def test_grid_insertion_is_sequential(grid, data):
    before_n, n = data.draw(st.integers(0, 10)), data.draw(st.integers(1, 30))
    span = grid.high - grid.low

    def draw_batch(k):
        d = np.array([[data.draw(st.floats(lo - 0.2 * w, hi + 0.2 * w)) for lo, hi, w in
                       zip(grid.low, grid.high, span)] for _ in range(k)]).reshape(k, len(grid.shape))
        return d, [data.draw(fitness_values) for _ in range(k)]

    d0, f0 = draw_batch(before_n)
    _, cells = sequential_oracle(list(grid.cell_index(d0)) if before_n else [], f0, {})
    if before_n:
        grid.add(batch_of(d0, f0))
    d1, f1 = draw_batch(n)
    slots = [int(s) for s in grid.cell_index(d1)]
    statuses, final = sequential_oracle(slots, f1, cells)
    result = grid.add(batch_of(d1, f1, start=before_n))
    assert result.status.tolist() == statuses
    members = grid.members()
    got = dict(zip(grid.cell_index(members.descriptor).tolist(), members.fitness.tolist()))
    assert got == final


@functools.lru_cache(maxsize=None)
def tessellation(dim: int, seed: int) -> CVTGrid:
    return CVTGrid(cells=20, bounds=[(0.0, 1.0)] * dim, samples=400, kmeans_iterations=3, seed=seed, genome_dim=1)


@given(st.integers(2, 3), st.integers(0, 2 ** 31 - 1), st.data())
def test_cvt_cells_are_the_nearest_centroids(dim, seed, data):
    cvt = tessellation(dim, seed % 4)  # k-means is the slow part: a few tessellations, many queries
    d = np.array(data.draw(st.lists(st.lists(st.floats(0, 1), min_size=dim, max_size=dim),
                                    min_size=1, max_size=20)))
    distances = np.linalg.norm(d[:, None, :] - cvt.centroids[None, :, :], axis=2)
    nearest = distances.argmin(axis=1)
    best, second = np.sort(distances, axis=1)[:, :2].T
    clear = second - best > 1e-9  # ties between two centroids may go either way
    np.testing.assert_array_equal(cvt.cell_index(d)[clear], nearest[clear])


def polynomial_delta_cdf(delta: np.ndarray, eta: float, d1: float, d2: float) -> np.ndarray:
    """Deb's bounded polynomial mutation, one gene at normalised distances d1 (to low) and d2 (to
    high): the CDF of its normalised step delta in [-d1, d2], integrated from its two-sided
    density (u < 1/2 moves down, u >= 1/2 up)."""
    e = eta + 1.0
    a = (1 - d1) ** e  # delta = -d1 at u = 0
    b = (1 - d2) ** e  # delta = d2 at u = 1
    down = delta < 0
    cdf = np.empty_like(delta)
    # u from delta: (2u + (1 - 2u) a)^(1/e) - 1 = delta  ->  u = ((1 + delta)^e - a) / (2 (1 - a))
    cdf[down] = ((1 + delta[down]) ** e - a) / (2 * (1 - a))
    # 1 - (2 (1 - u) + 2 (u - 1/2) b)^(1/e) = delta  ->  u = 1 - ((1 - delta)^e - b) / (2 (1 - b))
    cdf[~down] = 1 - ((1 - delta[~down]) ** e - b) / (2 * (1 - b))
    return cdf


@pytest.mark.parametrize("eta, x0", [(15.0, 0.5), (5.0, 0.1), (20.0, 0.93), (2.0, 0.02)])
def test_polynomial_mutation_matches_debs_distribution(eta, x0):
    from scipy.stats import kstest

    rng = np.random.default_rng(7)
    low, high = np.zeros(1), np.ones(1)
    parents = np.full((40_000, 1), x0)
    child = PolynomialMutation(eta=eta, rate=1.0)(parents, rng, low, high)[:, 0]
    assert child.min() >= 0 and child.max() <= 1
    assert np.mean(child == 0.0) + np.mean(child == 1.0) < 1e-3  # no mass piled up on a bound
    result = kstest(child - x0, lambda t: polynomial_delta_cdf(np.atleast_1d(t).astype(float), eta, x0, 1 - x0))
    assert result.pvalue > 1e-3, result


@given(st.floats(0.0, 60.0), st.integers(0, 2 ** 31 - 1))
def test_polynomial_offspring_stay_in_bounds(eta, seed):
    rng = np.random.default_rng(seed)
    low, high = np.array([-2.0, 0.0, 5.0]), np.array([-1.0, 1e-3, 50.0])
    parents = rng.uniform(low, high, (200, 3))
    child = PolynomialMutation(eta=eta, rate=0.5)(parents, rng, low, high)
    assert np.all(child >= low) and np.all(child <= high)


OPERATORS = {
    "polynomial": lambda scale: PolynomialMutation(eta=5.0 / scale, rate=1.0),
    "gaussian": lambda scale: GaussianMutation(sigma=scale, rate=1.0),
    "iso_line": lambda scale: IsoLine(iso_sigma=scale, line_sigma=3 * scale),
    "sbx": lambda scale: SBX(eta=1.0 / scale, rate=1.0),
}


@given(st.sampled_from(sorted(OPERATORS)), st.floats(0.01, 3.0), st.integers(0, 2 ** 31 - 1),
       st.lists(st.tuples(finite, st.floats(1e-3, 1e3)), min_size=1, max_size=4))
def test_offspring_stay_in_bounds_without_piling_up_on_them(name, scale, seed, bounds):
    """Parents strictly inside, many of them close to a bound, steps of up to 3 ranges: every
    child is in bounds and (continuous operators, each gene changed) almost none lies exactly on
    a bound, as clipping would put them (test_clip_piles_offspring_up_on_the_bound)."""
    rng = np.random.default_rng(seed)
    low = np.array([lo for lo, _ in bounds])
    high = low + np.array([w for _, w in bounds])
    near = rng.random((300, len(bounds))) < 0.5
    share = np.where(near, rng.uniform(1e-6, 0.02, (300, len(bounds))), rng.uniform(0.02, 0.98, (300, len(bounds))))
    share = np.where(rng.random(share.shape) < 0.5, share, 1 - share)
    parents = low + share * (high - low)
    assume(np.all((parents > low) & (parents < high)))
    child = OPERATORS[name](scale)(parents, rng, low, high)
    assert np.all((child >= low) & (child <= high))
    assert np.mean((child == low) | (child == high)) < 0.01


def test_clip_piles_offspring_up_on_the_bound():
    """bounds: clip (pyribs's convention) moves every step past a bound onto it: from 0.01 with
    sigma 0.5 that is P(N(0.01, 0.5) < 0) = Phi(-0.02) of the children, on the bound 0."""
    from scipy.stats import norm

    rng = np.random.default_rng(4)
    parents = np.full((20_000, 1), 0.01)
    child = GaussianMutation(sigma=0.5, relative=False, bounds="clip")(parents, rng, np.zeros(1), np.full(1, 10.0))
    assert np.mean(child == 0.0) == pytest.approx(norm.cdf(-0.02), abs=0.012)


@pytest.mark.parametrize("x0, sigma", [(0.05, 0.2), (0.5, 0.7), (0.97, 0.05)])
def test_reflected_gaussian_matches_the_folded_normal(x0, sigma):
    """Reflecting at 0 and 1 folds N(x0, sigma^2) with period 2: y <= t for x in [2k - t, 2k + t],
    so P(Y <= t) = sum_k Phi((2k + t - x0) / sigma) - Phi((2k - t - x0) / sigma)."""
    from scipy.stats import kstest, norm

    rng = np.random.default_rng(5)
    child = GaussianMutation(sigma=sigma, relative=True)(np.full((30_000, 1), x0), rng, np.zeros(1), np.ones(1))[:, 0]
    k = np.arange(-6, 7)[:, None]
    cdf = lambda t: (norm.cdf((2 * k + t - x0) / sigma) - norm.cdf((2 * k - t - x0) / sigma)).sum(axis=0)  # noqa: E731
    assert kstest(child, lambda t: cdf(np.atleast_1d(t))).pvalue > 1e-3


@pytest.mark.parametrize("eta, x, y", [(2.0, 0.1, 0.3), (15.0, 0.02, 0.05), (0.5, 0.3, 0.31)])
def test_bounded_sbx_spread_is_cut_at_the_bound(eta, x, y):
    """Deb's bounded SBX, the child of x next to the bound 0 (mate y > x): its spread
    beta = (mid - child) / half the distance follows the unbounded law (P(beta <= b) = b^(eta+1)/2
    below 1, 1 - b^-(eta+1)/2 above) cut at beta_max = 1 + 2 x / (y - x), where the child
    reaches 0, and renormalised by its mass there."""
    from scipy.stats import kstest

    rng = np.random.default_rng(6)
    genes, e = 20_000, eta + 1
    parents = np.vstack([np.full(genes, x), np.full(genes, y)])
    child = SBX(eta=eta, rate=1.0)(parents, rng, np.zeros(genes), np.full(genes, 10.0))[0]
    crossed = child != x
    assert 0.45 < crossed.mean() < 0.55 and child.min() > 0
    beta = ((x + y) / 2 - child[crossed]) / ((y - x) / 2)
    beta_max = 1 + 2 * x / (y - x)
    unbounded = lambda b: np.where(b <= 1, 0.5 * b ** e, 1 - 0.5 * b ** -e)  # noqa: E731
    assert kstest(beta, lambda b: unbounded(np.minimum(b, beta_max)) / unbounded(beta_max)).pvalue > 1e-3


@pytest.mark.parametrize("eta", [2.0, 15.0])
def test_sbx_spread_factor_follows_its_eta(eta):
    """Deb and Agrawal's spread beta = |c1 - c2| / |p1 - p2| has density 0.5 (eta + 1) beta^eta
    below 1 and 0.5 (eta + 1) / beta^(eta + 2) above: P(beta <= b) = b^(eta + 1) / 2 for b <= 1,
    1 - b^-(eta + 1) / 2 above. Two parents far from the bounds, crossed on every gene."""
    from scipy.stats import kstest

    rng = np.random.default_rng(3)
    genes = 20_000  # two parents (each the other's only mate), every gene a separate trial
    parents = np.vstack([np.full(genes, 0.49), np.full(genes, 0.51)])
    child = SBX(eta=eta, rate=1.0)(parents, rng, np.full(genes, -10.0), np.full(genes, 10.0)).ravel()
    crossed = (child != 0.49) & (child != 0.51)  # each gene is crossed with probability 0.5
    assert 0.45 < crossed.mean() < 0.55
    beta = np.abs(child[crossed] - 0.5) / 0.01  # child = midpoint -+ beta * half the distance
    cdf = lambda b: np.where(b <= 1, 0.5 * b ** (eta + 1), 1 - 0.5 * b ** -(eta + 1))  # noqa: E731
    assert kstest(beta, cdf).pvalue > 1e-3


@given(st.floats(-6.0, 6.0).filter(lambda k: abs(k) > 1e-3), st.floats(0.15, 1.0), st.floats(-3.0, 3.0))
def test_arrival_orientation_fitness_is_the_arc_tangent_error(curvature, share, offset):
    """A walk along a circle through the start, tangent to +x there (centre (0, 1/k)), ends with
    the circle's tangent heading: its fitness is 0; turned by offset more, it is -|offset|
    wrapped. The circle's end point and tangent come from its centre, not from the code's formula."""
    qdframe_hexapod = pytest.importorskip("qdframe_hexapod.fitness", reason="needs the hexapod plugin (pip install -e plugins/hexapod)")
    radius = 1.0 / abs(curvature)
    angle = share * 1.9 * np.pi  # along the circle, less than a full turn
    centre = np.array([0.0, 1.0 / curvature])
    start_dir = -centre / np.linalg.norm(centre)  # from the centre to the start
    rot = angle * np.sign(curvature)
    c, s = np.cos(rot), np.sin(rot)
    radial = np.array([c * start_dir[0] - s * start_dir[1], s * start_dir[0] + c * start_dir[1]])
    end = centre + radius * radial
    tangent = np.array([-radial[1], radial[0]]) * np.sign(curvature)  # direction of travel
    heading = np.arctan2(tangent[1], tangent[0])
    assume(np.hypot(*end) > qdframe_hexapod.MIN_DISTANCE + 1e-6)
    fitness = qdframe_hexapod.arc_fitness(np.array([end[0]]), np.array([end[1]]), np.array([heading + offset]))[0]
    wrapped = (offset + np.pi) % (2 * np.pi) - np.pi
    assert fitness == pytest.approx(-abs(wrapped), abs=1e-6) or abs(abs(wrapped) - np.pi) < 1e-6


@given(st.integers(0, 2 ** 31 - 1), st.integers(0, 6))
def test_a_loop_restored_into_a_fresh_object_asks_the_same(seed, generations):
    """state() then load_state() into a newly built loop: the next ask() is identical."""
    from qdframe.recipes.build import build
    from qdframe.recipes.recipe import resolve

    raw = {"seed": seed, "task": {"type": "sphere", "dim": 6}, "container": {"type": "grid", "shape": [8, 8]},
           "selector": {"type": "uniform"}, "variation": [{"type": "polynomial", "eta": 10, "rate": 0.5}],
           "batch_size": 12, "budget": {"generations": 10}}
    recipe = resolve(raw)
    first = build(recipe)
    algo, task = first.algorithm, first.task
    for _ in range(generations + 1):
        genomes = algo.ask()
        algo.tell(task.evaluate(genomes, algo.seeds))
    meta, arrays = algo.state()
    fresh = build(recipe).algorithm
    fresh.load_state(meta, {k: v.copy() for k, v in arrays.items()})
    np.testing.assert_array_equal(fresh.ask(), algo.ask())
    np.testing.assert_array_equal(fresh.seeds, algo.seeds)


def archive_oracle(mode, threshold, k, before, batches):
    """Archive insertion as documented, one newcomer at a time: entries are (descriptor, fitness)
    pairs; novelty mode adds a newcomer whose mean distance to its k nearest entries (the
    archive and the batch's earlier additions; infinite when there are none) exceeds the
    threshold; replace mode adds it when its nearest entry is farther than the threshold, else
    it replaces that entry when strictly fitter. Within a batch, distances are to the entries
    as they were before the batch plus the batch's new entries (a replacement changes an
    entry's content, not where the rest of the batch sees it). Returns the statuses per batch and the
    final entries."""
    where = [np.asarray(d, float) for d, _ in before]  # where each entry is seen
    content = [(np.asarray(d, float), f) for d, f in before]
    out = []
    for batch in batches:
        seen = list(where)
        statuses = []
        for d, f in batch:
            d = np.asarray(d, float)
            dist = np.array([np.linalg.norm(d - e) for e in seen])
            if mode == "novelty":
                novelty = np.sort(dist)[:k].mean() if dist.size else np.inf
                if novelty > threshold:
                    seen.append(d), content.append((d, f)), statuses.append(NEW)
                else:
                    statuses.append(NOT_ADDED)
                continue
            if not dist.size or dist.min() > threshold:
                seen.append(d), content.append((d, f)), statuses.append(NEW)
                continue
            j = int(np.argmin(dist))
            if f > content[j][1]:
                content[j] = (d, f)
                statuses.append(IMPROVED)
            else:
                statuses.append(NOT_ADDED)
        where = [d for d, _ in content]  # after the batch, an entry is where its content is
        out.append(statuses)
    return out, content


@given(st.sampled_from(["novelty", "replace"]), st.floats(0.05, 0.4), st.integers(1, 4),
       st.integers(0, 2 ** 31 - 1), st.integers(0, 12), st.lists(st.integers(1, 15), min_size=1, max_size=3))
def test_archive_insertion_is_the_documented_sequence(mode, threshold, k, seed, n_before, sizes):
    from qdframe.containers.archive import Archive

    rng = np.random.default_rng(seed)
    make = lambda n: [(rng.random(2), float(rng.integers(0, 4))) for _ in range(n)]  # noqa: E731
    batches = [[b] for b in make(n_before)] + [make(n) for n in sizes]  # a filled archive first
    statuses, content = archive_oracle(mode, threshold, k, [], batches)
    archive = Archive(threshold=threshold, k=k, mode=mode, genome_dim=1,
                      descriptor_low=[0.0, 0.0], descriptor_high=[1.0, 1.0])
    start = 0
    for batch, expected in zip(batches, statuses):
        got = archive.add(batch_of([d for d, _ in batch], [f for _, f in batch], start))
        start += len(batch)
        assert got.status.tolist() == expected, (batch, expected)
    members = archive.members()
    got = sorted(zip(map(tuple, members.descriptor.tolist()), members.fitness.tolist()))
    assert got == sorted((tuple(d.tolist()), f) for d, f in content)


@given(st.sampled_from(["generational", "plus"]), st.integers(1, 8), st.integers(1, 4), st.integers(0, 2 ** 31 - 1),
       st.lists(st.integers(1, 12), min_size=1, max_size=3))
def test_population_replacement_against_its_definition(replacement, size, k, seed, sizes):
    """generational: the first ``size`` valid offspring become the population; plus: of the
    population and the valid offspring, the ``size`` with the largest mean distance to their k
    nearest others in that pool survive (earlier first on a tie). NaN descriptors never enter."""
    from qdframe.containers.population import Population

    rng = np.random.default_rng(seed)
    pop = Population(size=size, replacement=replacement, k=k, genome_dim=1, descriptor_dim=2)
    current, start = [], 0
    for n in sizes:
        d = rng.integers(0, 5, (n, 2)).astype(float) / 4  # duplicates happen
        d[rng.random(n) < 0.15] = np.nan
        valid = [i for i in range(n) if np.all(np.isfinite(d[i]))]
        if replacement == "generational":
            kept_new, current = valid[:size], [tuple(d[i]) for i in valid[:size]]
        else:
            pool = current + [tuple(d[i]) for i in valid]
            novelty = []
            for a, p in enumerate(pool):
                dist = sorted(np.linalg.norm(np.subtract(p, q)) for b, q in enumerate(pool) if b != a)[:k]
                novelty.append(np.mean(dist) if dist else 0.0)
            order = sorted(range(len(pool)), key=lambda a: (-novelty[a], a))[:size]
            kept = sorted(order)
            kept_new = [valid[a - len(current)] for a in kept if a >= len(current)]
            current = [pool[a] for a in kept]
        result = pop.add(batch_of(d, np.zeros(n), start))
        start += n
        assert np.flatnonzero(result.status == NEW).tolist() == kept_new
        assert [tuple(x) for x in pop.members().descriptor.tolist()] == current


@functools.lru_cache(maxsize=None)
def empty_cvt(seed: int) -> CVTGrid:
    return CVTGrid(cells=12, bounds=[(0.0, 1.0)] * 2, samples=300, kmeans_iterations=3, seed=seed, genome_dim=1)


@given(st.integers(0, 2 ** 31 - 1), st.lists(st.integers(1, 25), min_size=1, max_size=3))
def test_cvt_insertion_is_sequential_into_the_nearest_centroid(seed, sizes):
    """Each batch into a CVT: statuses and final elites of the one-by-one loop over the cells
    given by brute-force nearest centroids (the cell-index test checks those are the CVT's)."""
    rng = np.random.default_rng(seed)
    cvt = copy.deepcopy(empty_cvt(seed % 3))  # k-means is the slow part: three tessellations
    cells, start = {}, 0
    for n in sizes:
        d = rng.random((n, 2))
        f = rng.integers(-2, 3, n).astype(float)
        nearest = np.linalg.norm(d[:, None] - cvt.centroids[None], axis=2).argmin(axis=1)
        statuses, cells = sequential_oracle(nearest.tolist(), f.tolist(), cells)
        assert cvt.add(batch_of(d, f, start)).status.tolist() == statuses
        start += n
    members = cvt.members()
    got = dict(zip(np.linalg.norm(members.descriptor[:, None] - cvt.centroids[None], axis=2).argmin(axis=1).tolist(),
                   members.fitness.tolist()))
    assert got == cells


def test_polynomial_mutation_scales_with_the_range():
    """Bounds [-1, 3] (not starting at 0): the step divided by the range follows Deb's CDF at
    normalised distances 0.25 and 0.75; defaults eta 20 (rate 1 here)."""
    from scipy.stats import kstest

    rng = np.random.default_rng(8)
    low, high = np.full(1, -1.0), np.full(1, 3.0)
    child = PolynomialMutation(rate=1.0)(np.zeros((30_000, 1)), rng, low, high)[:, 0]
    assert child.min() > -1 and child.max() < 3
    cdf = lambda t: polynomial_delta_cdf(np.atleast_1d(t).astype(float), 20.0, 0.25, 0.75)  # noqa: E731
    assert kstest(child / 4.0, cdf).pvalue > 1e-3


def test_sbx_default_eta_is_15():
    from scipy.stats import kstest

    rng = np.random.default_rng(9)
    genes = 20_000
    parents = np.vstack([np.full(genes, 0.49), np.full(genes, 0.51)])
    child = SBX(rate=1.0)(parents, rng, np.full(genes, -10.0), np.full(genes, 10.0)).ravel()
    beta = np.abs(child[(child != 0.49) & (child != 0.51)] - 0.5) / 0.01
    assert kstest(beta, lambda b: np.where(b <= 1, 0.5 * b ** 16, 1 - 0.5 * b ** -16.0)).pvalue > 1e-3
