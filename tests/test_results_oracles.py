"""A run folder read back (qdframe.storage.results) against files written by hand in the test:
a corrupt recipe's message, a live process left alone, and every member field of an archive."""

import json
import socket
import subprocess
import sys

import numpy as np
import pytest

from qdframe.errors import CheckpointError
from qdframe.storage import checkpoint
from qdframe.storage.results import RunDir, load_archive, process_alive, read_metrics


def test_a_corrupt_recipe_names_its_line_column_and_what_yaml_found(tmp_path):
    (tmp_path / "recipe.yaml").write_text("name: x\nseed: [1, 2\nbudget: 3\n")
    with pytest.raises(CheckpointError) as err:
        RunDir(tmp_path).read_recipe()
    message = str(err.value)
    # PyYAML's own parse of the same text gives the oracle: where it stopped and why
    import yaml
    try:
        yaml.safe_load((tmp_path / "recipe.yaml").read_text())
    except yaml.YAMLError as exc:
        where = f"at line {exc.problem_mark.line + 1}, column {exc.problem_mark.column + 1}"
        problem = exc.problem
    assert message == f"{tmp_path / 'recipe.yaml'}: corrupt, not valid YAML {where}: {problem}"
    assert "line 3" in where and problem  # the unclosed flow sequence, found on the next line


def test_a_recipe_yaml_cannot_even_read_is_corrupt_with_yamls_own_words(tmp_path):
    """A character YAML refuses to read (a reader error: no line and column, no problem text)."""
    import yaml

    (tmp_path / "recipe.yaml").write_text("name: x\x07\n")
    with pytest.raises(yaml.YAMLError) as oracle:
        yaml.safe_load((tmp_path / "recipe.yaml").read_text())
    assert not hasattr(oracle.value, "problem_mark")
    with pytest.raises(CheckpointError) as err:
        RunDir(tmp_path).read_recipe()
    assert str(err.value) == f"{tmp_path / 'recipe.yaml'}: corrupt, not valid YAML: {oracle.value}"


def test_a_live_run_process_is_seen_alive_and_left_running():
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        status = {"status": "running", "pid": child.pid, "host": socket.gethostname()}
        assert process_alive(status) is True
        with pytest.raises(subprocess.TimeoutExpired):  # asked with signal 0: nothing was sent to it
            child.wait(timeout=0.5)
    finally:
        child.kill()
        child.wait()
    assert process_alive(status) is False  # gone now


def _complete_run(folder, arrays):
    folder.mkdir()
    (folder / "run.json").write_text(json.dumps({"status": "complete"}))
    checkpoint.save(RunDir(folder).final, {}, arrays)


def test_every_member_field_is_read_whatever_order_the_container_wrote_its_arrays(tmp_path):
    # a private array and the CVT centroids stored before the members' own fields: both skipped,
    # and nothing after them lost
    occupied = np.array([0, 1, 0, 1, 1], dtype=np.uint8)
    genome = np.arange(10.0).reshape(5, 2)
    arrays = {"container/occupied": occupied, "container/_threshold": np.zeros(5),
              "container/centroids": np.ones((5, 2)), "container/genome": genome,
              "container/fitness": np.array([9.0, 1.0, 9.0, 2.0, 3.0]),
              "container/extra/energy": np.array([0.0, 10.0, 0.0, 20.0, 30.0]),
              "population/occupied": np.ones(2, dtype=bool)}
    _complete_run(tmp_path / "run", arrays)
    out = load_archive(tmp_path / "run")
    assert sorted(out) == ["energy", "fitness", "genome", "slot"]
    assert out["slot"].tolist() == [1, 3, 4]
    assert out["genome"].tolist() == [[2.0, 3.0], [6.0, 7.0], [8.0, 9.0]]
    assert out["fitness"].tolist() == [1.0, 2.0, 3.0]
    assert out["energy"].tolist() == [10.0, 20.0, 30.0]


def test_metrics_rows_are_numbers(tmp_path):
    (tmp_path / "metrics.csv").write_text("generation,qd_score\n0,1.5\n1,2.5\n")
    assert read_metrics(tmp_path) == [{"generation": 0.0, "qd_score": 1.5}, {"generation": 1.0, "qd_score": 2.5}]
