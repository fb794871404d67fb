"""The one loop composes MAP-Elites, CVT-MAP-Elites, NS, NSLC and curiosity from recipes."""

from pathlib import Path
import numpy as np
import pytest

from qdframe.algorithm import QDAlgorithm
from qdframe.containers import Grid
from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import load_archive, read_metrics
from qdframe.runs.run import start_run
from qdframe.operators.selectors import Random, Uniform
from qdframe.tasks import PlanarArm, Sphere
from qdframe.operators.variation import GaussianMutation

REPO = Path(__file__).resolve().parents[1]


def run(tmp_path, name, *overrides):
    recipe = load_recipe(REPO / "recipes" / f"{name}.yaml", list(overrides))
    return start_run(recipe, tmp_path / recipe["name"], progress=False).path


def test_ask_tell_by_hand():
    task = Sphere(dim=6)
    algo = QDAlgorithm(container=Grid(shape=[10, 10], bounds=list(zip(task.descriptor_low, task.descriptor_high)),
                                      genome_dim=6),
                       selector=Uniform(), variation=[GaussianMutation(sigma=0.1)],
                       genome_low=task.genome_low, genome_high=task.genome_high,
                       batch_size=32, init_size=64, seed=0)
    sizes = []
    for _ in range(20):
        genomes = algo.ask()
        assert genomes.min() >= -5.12 and genomes.max() <= 5.12
        algo.tell(task.evaluate(genomes, algo.seeds))
        sizes.append(len(algo.container))
    assert algo.evaluations == 64 + 19 * 32
    assert sizes[-1] > sizes[0]
    with pytest.raises(RuntimeError):
        algo.tell(task.evaluate(genomes, algo.seeds))


def test_map_elites_beats_random_search(tmp_path):
    me = read_metrics(run(tmp_path, "map-elites-arm", "budget.generations=30", "executor.type=serial"))
    rs = read_metrics(run(tmp_path, "map-elites-arm", "budget.generations=30", "executor.type=serial",
                          "selector.type=random", "variation=[]", "name=random"))
    assert me[-1]["evaluations"] == rs[-1]["evaluations"]
    assert me[-1]["size"] > 1.1 * rs[-1]["size"]
    assert me[-1]["qd_score"] > rs[-1]["qd_score"]


def test_novelty_search_grows_the_archive_and_spreads(tmp_path):
    path = run(tmp_path, "ns-arm", "budget.generations=15")
    rows = read_metrics(path)
    assert rows[-1]["size"] > rows[0]["size"] * 3
    assert rows[-1]["coverage"] > rows[0]["coverage"]
    d = load_archive(path)["descriptor"]
    first = d[: int(rows[0]["size"])]
    assert np.linalg.det(np.cov(d.T)) > np.linalg.det(np.cov(first.T))  # spread out


def test_nslc_and_curiosity_run_and_improve(tmp_path):
    for name in ("nslc-arm", "curiosity-arm"):
        rows = read_metrics(run(tmp_path, name, "budget.generations=10"))
        assert rows[-1]["size"] > rows[0]["size"]
        qd = np.array([r["qd_score"] for r in rows])  # offset: the arm's lowest fitness, -pi^2
        assert np.all(np.diff(qd) >= -1e-9) and qd[-1] > qd[0]  # elites only ever add to it


def test_curiosity_scores_are_stored_and_nonzero(tmp_path):
    from qdframe.storage import checkpoint
    path = run(tmp_path, "curiosity-arm", "budget.generations=5")
    _, arrays = checkpoint.load(path / "container")
    cur = arrays["container/score/curiosity"][arrays["container/occupied"]]
    assert (cur > 0).any() and (cur < 0).any()


def test_cvt_map_elites(tmp_path):
    rows = read_metrics(run(tmp_path, "cvt-map-elites-rastrigin", "budget.evaluations=4000",
                            "container.cells=100", "container.samples=2000"))
    assert rows[-1]["evaluations"] == 4000
    assert 0.2 < rows[-1]["coverage"] <= 1.0


def test_random_selector_draws_fresh_genomes():
    task = PlanarArm(dof=3)
    algo = QDAlgorithm(container=Grid(shape=[5, 5], bounds=[(-1, 1), (-1, 1)], genome_dim=3),
                       selector=Random(), variation=[], genome_low=task.genome_low,
                       genome_high=task.genome_high, batch_size=10, init_size=10, seed=1)
    algo.tell(task.evaluate(algo.ask(), algo.seeds))
    g = algo.ask()
    assert not np.isin(g, algo.container.members().genome).any()


# --- the loop's contract, by hand ---------------------------------------------------------------
from qdframe.containers import Archive, Population  # noqa: E402
from qdframe.emitters import Emitter  # noqa: E402
from qdframe.schedulers import Fixed  # noqa: E402
from qdframe.individuals import IMPROVED, NEW, NOT_ADDED  # noqa: E402
from qdframe.operators.scores import Curiosity  # noqa: E402
from qdframe.operators.selectors import Tournament  # noqa: E402
from qdframe.task import Evaluation, Status  # noqa: E402


def plane(genomes, fitness=None):
    """A task written here: the descriptor is the first two genes, fitness -|g|^2 (or given),
    and each individual carries twice its genome as an extra."""
    g = np.asarray(genomes, dtype=float)
    f = -(g ** 2).sum(axis=1) if fitness is None else np.broadcast_to(fitness, g.shape[:1])
    return Evaluation(fitness=f, descriptors=g[:, :2], extras={"double": 2 * g})


class Recording(Emitter):
    """Uniform genomes from the loop's bounds; records how many it was asked for and what it was told."""

    def __init__(self, fail=None):
        self.asks, self.told, self.fail = [], [], fail

    def setup(self, batch_size, loop):
        if self.fail:
            raise ValueError(self.fail)

    def ask(self, n, loop):
        self.asks.append(n)
        return loop.rng.uniform(loop.low, loop.high, size=(n, loop.low.size)), np.full(n, -1, dtype=np.int64)

    def tell(self, batch, result, loop):
        self.told.append((batch, result))


class Scripted:
    """A scheduler whose counts are given per generation; records what it is told."""

    def __init__(self, counts):
        self.script, self.nominal, self.told = [np.array(c) for c in counts], np.array([1, 1]), []

    def counts(self, generation):
        return self.script[generation].copy()

    def tell(self, counts, added):
        self.told.append((counts.tolist(), added.tolist()))

    def chosen(self):
        return np.zeros(2, dtype=np.int64)


def loop(**kw):
    args = dict(container=Archive(threshold=0.0, k=1, coverage_bounds=[(-1, 1), (-1, 1)], genome_dim=3),
                genome_low=[-1.0] * 3, genome_high=[1.0] * 3, batch_size=4, init_size=5, seed=7)
    if "emitters" not in kw:
        args.update(selector=Uniform(), variation=[GaussianMutation(sigma=0.05)])
    return QDAlgorithm(**{**args, **kw})


def test_the_constructor_names_what_is_wrong():
    grid = dict(container=Grid(shape=[2, 2], bounds=[(-1, 1), (-1, 1)], genome_dim=3))
    with pytest.raises(ValueError, match=r"^give either a selector \(and variation\) or a list of emitters$"):
        loop(emitters=None, selector=None)
    with pytest.raises(ValueError, match=r"^give either a selector \(and variation\) or a list of emitters$"):
        loop(emitters=[Recording()], selector=Uniform())
    with pytest.raises(ValueError, match=r"^the scheduler shares 3 ways, there are 2 emitters$"):
        loop(emitters=[Recording(), Recording()], scheduler=Fixed(batch_size=6, shares=[1, 1, 1]))
    with pytest.raises(ValueError, match=r"^emitters\[1\]: does not fit$"):
        loop(emitters=[Recording(), Recording(fail="does not fit")])
    with pytest.raises(ValueError, match=r"^selector needs score\(s\) \['novelty'\] that are not configured$"):
        loop(selector=Tournament(score="novelty"), **grid)
    algo = loop(selector=Tournament(score="fitness"), **grid)  # fitness is always a score
    algo.tell(plane(algo.ask()))
    algo.tell(plane(algo.ask()))
    assert algo.evaluations == 9


def test_ids_count_individuals_in_evaluation_order_across_a_restore():
    """Ids are 0, 1, ... in evaluation order (results.load_archive's docstring), parents are
    earlier ids (-1 for the initial batch), and a loop restored from state() goes on as the
    original does (ask, seeds, ids, evaluations). The archive keeps every distinct newcomer."""
    a = loop()
    for _ in range(3):
        a.tell(plane(a.ask()))
    b = loop(seed=123)
    meta, arrays = a.state()
    b.load_state(meta, {k: v.copy() for k, v in arrays.items()})
    assert (b.generation, b.evaluations, b.next_id) == (3, 13, 13)
    for _ in range(2):
        ga, gb = a.ask(), b.ask()
        np.testing.assert_array_equal(ga, gb)
        np.testing.assert_array_equal(a.seeds, b.seeds)
        ra, rb = a.tell(plane(ga)), b.tell(plane(gb))
        np.testing.assert_array_equal(ra.slot, rb.slot)
    for c in (a, b):
        m = c.container.members()
        assert m.id.tolist() == list(range(21)) and c.evaluations == 21
        assert (m.parent_id[:5] == -1).all() and ((m.parent_id[5:] >= 0) & (m.parent_id[5:] < m.id[5:])).all()
        np.testing.assert_array_equal(m.extras["double"], 2 * m.genome)


def test_tell_needs_its_ask():
    for algo in (loop(), loop()):
        with pytest.raises(RuntimeError, match=r"^tell\(\) without a matching ask\(\)$"):
            algo.tell(plane(np.zeros((5, 3))))
    algo = loop()
    genomes = algo.ask()
    with pytest.raises(ValueError, match=r"^tell\(\) got 3 results for 5 asked genomes$"):
        algo.tell(plane(genomes[:3]))
    algo.tell(plane(genomes))
    with pytest.raises(RuntimeError, match=r"^tell\(\) without a matching ask\(\)$"):
        algo.tell(plane(genomes))
    algo.ask()
    fresh = loop()
    fresh.load_state(*algo.state())
    with pytest.raises(RuntimeError, match=r"^tell\(\) without a matching ask\(\)$"):
        fresh.tell(plane(genomes))


def test_seeds_are_63_bit_per_individual():
    algo = loop()
    assert algo.seeds.dtype == np.uint64 and algo.seeds.shape == (0,)
    algo.ask()
    s = algo.seeds
    assert s.dtype == np.uint64 and s.shape == (5,) and len(set(s.tolist())) == 5
    assert int(s.max()) < 2 ** 63 and int(s.max()) > 2 ** 40  # 63-bit draws, not a small range


def test_initial_batches():
    """init_size 1: one uniform genome; init_genomes as integers: those, as floats; init_size 0:
    the emitters at once; ask(limit=0): an empty batch."""
    one = loop(init_size=1)
    assert one.initial()
    g = one.ask()
    assert g.shape == (1, 3) and (np.abs(g) <= 1).all()
    one.tell(plane(g))
    assert one.container.members().parent_id.tolist() == [-1] and not one.initial()
    seeded = loop()
    seeded.init_genomes = np.array([[1, 0, 0], [0, 1, 0]])
    g = seeded.ask()
    assert g.dtype == np.float64 and g.tolist() == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    none = loop(init_size=0)
    assert not none.initial() and none.ask().shape == (4, 3)
    empty = loop()
    empty.tell(plane(empty.ask()))
    g = empty.ask(limit=0)
    assert g.shape == (0, 3) and g.dtype == np.float64 and empty.seeds.shape == (0,)


def test_invalid_and_failed_individuals_are_never_added():
    """Evaluation.valid False (status left to the loop) or a FAILED status: NOT_ADDED, slot -1,
    value nan and batch_status NOT_ADDED in the soft archive's results, int8 / int64 types."""
    soft = Grid(shape=[4, 4], bounds=[(-1, 1), (-1, 1)], learning_rate=0.5, threshold_min=-10.0, genome_dim=3)
    rec = Recording()
    algo = loop(emitters=[rec], init_size=0, soft_archive=soft,
                container=Grid(shape=[4, 4], bounds=[(-1, 1), (-1, 1)], genome_dim=3))
    g = algo.ask()
    ev = plane(g)
    ev.valid = np.array([True, False, True, True])
    r = algo.tell(ev)
    assert r.status.dtype == np.int8 and r.slot.dtype == np.int64
    assert r.status[1] == NOT_ADDED and r.slot[1] == -1 and (r.status[[0, 2, 3]] != NOT_ADDED).any()
    told = rec.told[0][1]
    assert told.status.dtype == np.int8 and told.batch_status.dtype == np.int8
    assert told.status[1] == NOT_ADDED and told.batch_status[1] == NOT_ADDED and np.isnan(told.value[1])
    assert np.isfinite(told.value[[0, 2, 3]]).all()
    g = algo.ask()
    r = algo.tell(plane(g), status=np.array([Status.OK, Status.OK, Status.FAILED, Status.OK], dtype=np.int8))
    assert r.status[2] == NOT_ADDED and r.slot[2] == -1 and algo.generation == 2
    assert set(algo.container.members().id.tolist()) <= {0, 2, 3, 4, 5, 7}


def test_emitters_are_asked_their_share_and_told_the_soft_archives_results():
    """Counts (3, 0) then (1, 2): an emitter given none is not asked; each is told its own rows,
    as the soft archive (a twin fed the same individuals here) reports them; the scheduler is
    told how many of each one's the container (the result archive) took as new or improved, as
    the metrics count them (issue 34: the two differ, 3 and 2 of the first 3 here)."""
    import copy

    soft = Grid(shape=[3, 3], bounds=[(-1, 1), (-1, 1)], learning_rate=0.5, threshold_min=-1.5, genome_dim=3)
    container = Grid(shape=[3, 3], bounds=[(-1, 1), (-1, 1)], genome_dim=3)
    e0, e1 = Recording(), Recording()
    sched = Scripted([[3, 0], [1, 2]])
    algo = loop(emitters=[e0, e1], scheduler=sched, init_size=0, soft_archive=soft, container=container,
                emitter_names=["a", "b"])
    twin, twin_c = copy.deepcopy(soft), copy.deepcopy(container)
    for generation in range(2):
        g = algo.ask()
        ev = plane(g)
        ids = np.arange(algo.next_id, algo.next_id + len(g))
        from qdframe.individuals import Individuals

        batch = Individuals(g, ev.descriptors, ev.fitness, ids, np.full(len(g), -1))
        want, want_c = twin.add(batch), twin_c.add(batch)
        algo.tell(ev)
        counts = sched.script[generation]
        start = 0
        for emitter, name, c in zip((e0, e1), ("a", "b"), counts):
            rows = np.arange(start, start + c)
            start += c
            if c:
                told = emitter.told[-1][1]
                for field in ("status", "slot", "value", "batch_status"):
                    np.testing.assert_array_equal(getattr(told, field), getattr(want, field)[rows])
                np.testing.assert_array_equal(emitter.told[-1][0].id, ids[rows])
            assert algo.emitter_stats[f"{name}_evaluations"] == c
            assert algo.emitter_stats[f"{name}_new"] == int((want_c.status[rows] == NEW).sum())
            assert algo.emitter_stats[f"{name}_improved"] == int((want_c.status[rows] == IMPROVED).sum())
        parts = (np.arange(counts[0]), np.arange(counts[0], counts.sum()))
        assert sched.told[-1] == (counts.tolist(), [int((want_c.status[r] != NOT_ADDED).sum()) for r in parts])
        if generation == 0:  # the container took all 3 of e0's, the soft archive 2
            assert [int((w.status[parts[0]] != NOT_ADDED).sum()) for w in (want_c, want)] == [3, 2]
    assert e0.asks == [3, 1] and e1.asks == [2]
    assert len(e0.told) == 2 and len(e1.told) == 1


def test_emitters_share_the_batch_equally_without_a_scheduler():
    e0, e1 = Recording(), Recording()
    algo = loop(emitters=[e0, e1], init_size=0, batch_size=6)
    algo.tell(plane(algo.ask()))
    assert e0.asks == [3] and e1.asks == [3]
    assert algo.state()[0]["emitter_stats"] == algo.emitter_stats and algo.emitter_stats["e0_evaluations"] == 3
    fresh = loop(emitters=[Recording(), Recording()], init_size=0, batch_size=6)
    assert fresh.emitter_stats == {}
    other = loop(emitters=[Recording(), Recording()], init_size=0, batch_size=6)
    other.load_state(*fresh.state())
    assert other.emitter_stats == {}
    other.load_state(*algo.state())
    assert other.emitter_stats == algo.emitter_stats


@pytest.mark.parametrize("source", ["container", "population"])
def test_curiosity_credits_the_parent_where_it_was_chosen(source):
    """One cell, equal fitness everywhere: the initial individual (id 0) stays the elite and its 4
    offspring are all rejected (a tie does not replace), so id 0 loses 4 x 0.5 = 2 where its
    parent was drawn from (the container, or the population) and nothing elsewhere."""
    pop = Population(size=10, replacement="plus", k=1, genome_dim=3, descriptor_dim=1)
    algo = loop(container=Grid(shape=[1], bounds=[(-1, 1)], genome_dim=3), population=pop, init_size=1,
                selector=Uniform(source=source), scores={"curiosity": Curiosity()})
    algo.tell(Evaluation(fitness=[0.0], descriptors=algo.ask()[:, :1]))
    g = algo.ask()
    r = algo.tell(Evaluation(fitness=np.zeros(4), descriptors=g[:, :1]))
    assert r.status.tolist() == [NOT_ADDED] * 4
    credited, other = (algo.container, pop) if source == "container" else (pop, algo.container)
    slot = int(np.flatnonzero(credited.store.arrays["id"][credited.slots()] == 0)[0])
    assert credited.store.score("curiosity")[credited.slots()][slot] == -2.0
    assert (other.store.score("curiosity") == 0).all()


def test_a_restored_emitter_loop_goes_on_as_the_original():
    """CMA-MAE (two emitters, a soft archive) and a bandit over a selection emitter and CMA-ME,
    restored into freshly built loops after 4 generations: the same asks, emitter metrics, soft
    archive and population as the loops that went on."""
    from qdframe.recipes.build import build
    from qdframe.recipes.recipe import resolve

    base = {"seed": 2, "task": {"type": "sphere", "dim": 4}, "container": {"type": "grid", "shape": [6, 6]},
            "batch_size": 8, "budget": {"generations": 10}}
    setups = [
        {"soft_archive": {"type": "grid", "shape": [6, 6], "learning_rate": 0.1, "threshold_min": 0.0},
         "emitters": [{"type": "cma_mae", "batch": 4}, {"type": "cma_mae", "batch": 4}]},
        {"emitters": [{"type": "selection", "selector": {"type": "uniform"},
                       "variation": [{"type": "gaussian", "sigma": 0.1}]}, {"type": "cma_me", "sigma0": 0.3}],
         "scheduler": {"type": "bandit", "active": 1}},
        {"container": {"type": "archive", "threshold": 0.05, "k": 2},
         "population": {"type": "population", "size": 6, "replacement": "plus", "k": 2},
         "scores": {"novelty": {"k": 2}}, "selector": {"type": "from_population", "score": "novelty"},
         "variation": [{"type": "gaussian", "sigma": 0.1}]},
    ]
    for extra in setups:
        recipe = resolve({**base, **extra})
        first = build(recipe)
        algo, task = first.algorithm, first.task
        for _ in range(4):
            algo.tell(task.evaluate(algo.ask(), algo.seeds))
        fresh = build(recipe).algorithm
        meta, arrays = algo.state()
        fresh.load_state(meta, {k: v.copy() for k, v in arrays.items()})
        assert fresh.emitter_stats == algo.emitter_stats
        for _ in range(3):
            g = algo.ask()
            np.testing.assert_array_equal(fresh.ask(), g)
            ev = task.evaluate(g, algo.seeds)
            algo.tell(ev)
            fresh.tell(ev)
            assert fresh.emitter_stats == algo.emitter_stats
        for part in ("soft_archive", "population", "container"):
            a, b = getattr(algo, part), getattr(fresh, part)
            if a is not None:
                np.testing.assert_array_equal(a.members().id, b.members().id)
        if algo.soft_archive is not None:
            np.testing.assert_array_equal(algo.soft_archive.thresholds, fresh.soft_archive.thresholds)


def test_the_soft_archive_is_the_emitters_feedback():
    """With a soft archive the emitters learn from it: an improvement ranker, which needs a cell
    container's improvement values, fits a loop whose result archive is an unstructured archive
    only when a grid soft archive is there."""
    from qdframe.emitters.cma import CMAME

    def cma():
        return CMAME(ranker="imp", genome_dim=3, genome_low=[-1.0] * 3, genome_high=[1.0] * 3)

    soft = Grid(shape=[3, 3], bounds=[(-1, 1), (-1, 1)], learning_rate=0.5, threshold_min=0.0, genome_dim=3)
    algo = loop(emitters=[cma()], soft_archive=soft)
    assert algo.feedback is soft
    with pytest.raises(ValueError, match=r"^emitters\[0\]: ranker 'imp' needs improvement values"):
        loop(emitters=[cma()])


def test_a_checkpoint_without_emitter_stats_restores_with_none():
    """Checkpoints written before the per-emitter metrics were saved have no emitter_stats."""
    algo = loop(emitters=[Recording(), Recording()], init_size=0, batch_size=6)
    algo.tell(plane(algo.ask()))
    meta, arrays = algo.state()
    del meta["emitter_stats"]
    fresh = loop(emitters=[Recording(), Recording()], init_size=0, batch_size=6)
    fresh.load_state(meta, arrays)
    assert fresh.emitter_stats == {} and fresh.generation == 1
