"""The one loop composes MAP-Elites, CVT-MAP-Elites, NS, NSLC and curiosity from recipes."""

from pathlib import Path
import numpy as np
import pytest

from qdframe.algorithm import QDAlgorithm
from qdframe.containers import Grid
from qdframe.recipe import load_recipe
from qdframe.results import load_archive, read_metrics
from qdframe.run import start_run
from qdframe.selectors import Random, Uniform
from qdframe.tasks import PlanarArm, Sphere
from qdframe.variation import GaussianMutation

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
    from qdframe import checkpoint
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
