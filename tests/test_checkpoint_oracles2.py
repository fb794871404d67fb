"""checkpoint's atomic writes: fsync when durable (the default) and not otherwise, the temporary
file cleaned up on any failure, and the metadata JSON written with sorted keys (counts and values
written here)."""

import json

import numpy as np
import pytest

from qdframe.storage import checkpoint


@pytest.fixture
def fsyncs(monkeypatch):
    calls = []
    real = checkpoint.os.fsync
    monkeypatch.setattr(checkpoint.os, "fsync", lambda fd: (calls.append(fd), real(fd))[1])
    return calls


def test_a_durable_write_syncs_the_file_and_its_folder_and_is_the_default(tmp_path, fsyncs):
    checkpoint.atomic_write_bytes(tmp_path / "a.bin", b"xy")
    assert len(fsyncs) == 2
    checkpoint.atomic_write_text(tmp_path / "a.txt", "xy")
    assert len(fsyncs) == 4
    checkpoint.atomic_write_text(tmp_path / "b.txt", "xy", durable=True)
    assert len(fsyncs) == 6
    checkpoint.atomic_write_bytes(tmp_path / "b.bin", b"xy", durable=False)
    checkpoint.atomic_write_text(tmp_path / "c.txt", "xy", durable=False)
    assert len(fsyncs) == 6  # a status file: no fsync
    assert (tmp_path / "c.txt").read_text() == "xy" and (tmp_path / "b.bin").read_bytes() == b"xy"


def test_a_failure_before_the_temporary_file_exists_raises_itself(tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt  # a Ctrl-C before the temporary file is made
    monkeypatch.setattr(checkpoint, "open", interrupted, raising=False)
    with pytest.raises(KeyboardInterrupt):
        checkpoint.atomic_write_bytes(tmp_path / "a.bin", b"xy")
    assert list(tmp_path.iterdir()) == []


def test_the_metadata_json_has_sorted_keys_one_space_indent(tmp_path):
    checkpoint.save(tmp_path / "ck", {"zeta": 1, "alpha": {"b": 2, "a": 1}}, {"x": np.arange(3)})
    text = (tmp_path / "ck.json").read_text()
    doc = json.loads(text)
    assert text == json.dumps(doc, indent=1, sort_keys=True)
    keys = list(json.loads(text, object_pairs_hook=lambda pairs: dict(pairs)))
    assert keys == sorted(keys) and keys[0] == "alpha"
