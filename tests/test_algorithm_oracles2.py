"""The loop's cache counters and per-individual seeds against values written here (fast, in-process).

QDAlgorithm's ``reused`` count (evaluations that took a cached result), its ``simulated``
property, their round trip through ``state`` / ``load_state`` (and a checkpoint from before the
cache, which has no ``reused``), the cache's own entries in that round trip, and ``seeds``: drawn
from the loop's generator in [0, 2**63) after the genomes of the batch.
"""

import numpy as np

from qdframe.algorithm import QDAlgorithm
from qdframe.executors.cache import EvaluationCache
from qdframe.containers import Grid
from qdframe.operators.selectors import Uniform
from qdframe.task import Evaluation, Status
from qdframe.operators.variation import GaussianMutation


def loop(seed=3, init_size=5):
    return QDAlgorithm(container=Grid(shape=[4, 4], bounds=[(0.0, 1.0), (0.0, 1.0)], genome_dim=2),
                       selector=Uniform(), variation=[GaussianMutation(sigma=0.1)],
                       genome_low=np.zeros(2), genome_high=np.ones(2),
                       batch_size=4, init_size=init_size, seed=seed)


def evaluation(genomes):
    g = np.asarray(genomes, dtype=float)
    return Evaluation(-np.sum(g ** 2, axis=1), g.copy(), np.ones(len(g), dtype=bool), {"x": g[:, 0].copy()})


class Stub:
    """An executor: the formula above, every individual OK."""

    last_failures: dict = {}

    def evaluate(self, genomes, seeds):
        return evaluation(genomes), np.full(len(genomes), Status.OK, dtype=np.int8)


def test_a_new_loop_has_reused_nothing_and_simulated_what_it_evaluated():
    algo = loop()
    assert algo.reused == 0 and algo.simulated == 0
    genomes = algo.ask()
    algo.tell(evaluation(genomes))
    assert algo.evaluations == 5 and algo.reused == 0 and algo.simulated == 5
    algo.reused = 2  # as run.py counts the cache's hits
    assert algo.simulated == 3


def test_seeds_are_the_generators_next_draws_in_0_to_2_pow_63_after_the_genomes():
    algo = loop(seed=11, init_size=6)
    genomes = algo.ask()
    rng = np.random.default_rng(11)
    expected_genomes = rng.uniform(np.zeros(2), np.ones(2), size=(6, 2))
    expected_seeds = rng.integers(0, 2**63, size=6, dtype=np.uint64)
    assert np.array_equal(genomes, expected_genomes)
    assert algo.seeds.dtype == np.uint64 and algo.seeds.tolist() == expected_seeds.tolist()


def test_reused_is_saved_and_restored_and_an_old_checkpoint_has_reused_none():
    algo = loop()
    algo.tell(evaluation(algo.ask()))
    algo.reused = 4
    meta, arrays = algo.state()
    assert meta["reused"] == 4
    again = loop()
    again.load_state(meta, arrays)
    assert again.reused == 4 and again.simulated == 1
    old = {k: v for k, v in meta.items() if k != "reused"}  # a checkpoint from before the cache
    again.reused = 9
    again.load_state(old, arrays)
    assert again.reused == 0 and type(again.reused) is int


def test_the_cache_entries_go_through_state_and_load_state():
    algo = loop()
    algo.cache = EvaluationCache(10)
    genomes = algo.ask()
    ev, status, reused = algo.cache.evaluate(Stub(), genomes, algo.seeds)
    algo.tell(ev, status)
    meta, arrays = algo.state()
    assert sorted(k for k in arrays if k.startswith("cache/")) == [
        "cache/descriptors", "cache/extras/x", "cache/fitness", "cache/genome", "cache/valid"]
    again = loop()
    again.cache = EvaluationCache(10)
    again.load_state(meta, arrays)
    assert len(again.cache) == 5
    assert again.cache.state()["genome"].tolist() == genomes.tolist()
    assert np.array_equal(again.cache.state()["fitness"], -np.sum(genomes ** 2, axis=1))
    # the restored cache takes those genomes from memory
    _, _, reused = again.cache.evaluate(Stub(), genomes[[2, 0]], np.zeros(2, dtype=np.uint64))
    assert reused.tolist() == [True, True]
