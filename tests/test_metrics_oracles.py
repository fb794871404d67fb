"""metrics.py's edges that tests/test_statistics_oracles.py leaves open, against values written
here: a container of one member, an empty one read without a warning, a JSON-lines file cut to
several rows read back line by line."""

from __future__ import annotations

import json
import warnings

import numpy as np

from qdframe.containers import Grid
from qdframe.individuals import Individuals
from qdframe.runs.metrics import MetricsFile, measure


def test_one_member_has_its_own_figures():
    grid = Grid(shape=[4, 5], bounds=[[0, 1], [0, 1]], genome_dim=1)
    grid.add(Individuals(np.zeros((1, 1)), np.array([[0.3, 0.3]]), np.array([1.25]), np.arange(1),
                         -np.ones(1, dtype=np.int64)))
    # 1.25 - (-3) = 4.25; one filled cell of 20
    assert measure(grid, qd_offset=-3.0) == {"size": 1, "coverage": 0.05, "qd_score": 4.25,
                                              "mean_fitness": 1.25, "max_fitness": 1.25}


def test_an_empty_container_is_measured_without_a_warning():
    grid = Grid(shape=[4, 5], bounds=[[0, 1], [0, 1]], genome_dim=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's "Mean of empty slice" would be one
        m = measure(grid, qd_offset=0.0)
    assert m["size"] == 0 and m["qd_score"] == 0.0 and np.isnan(m["mean_fitness"])


def test_jsonl_truncated_to_several_rows_is_those_rows(tmp_path):
    path = tmp_path / "metrics.jsonl"
    f = MetricsFile(path, "jsonl")
    for g in range(5):
        f.append({"generation": g, "size": g})
    before = path.read_text().splitlines(keepends=True)
    f.truncate(2)
    assert path.read_text() == "".join(before[:3])
    assert [json.loads(x)["generation"] for x in path.read_text().splitlines()] == [0, 1, 2]
