import re
"""Checkpoint files: the pair NAME.npz + NAME.json, checked against what the module docstring
promises (numpy's own reader, hashlib and json as the oracles), and every refusal's message."""

import hashlib
import io
import json

import numpy as np
import pytest

from qdframe.storage import checkpoint
from qdframe.errors import CheckpointError


def saved(tmp_path, **arrays):
    arrays = arrays or {"x": np.arange(4), "f": np.array([[0.5, -1.0]]), "b": np.array([True, False])}
    checkpoint.save(tmp_path / "c", {"generation": 3, "note": "é"}, arrays)
    return tmp_path / "c", arrays


def test_the_pair_on_disk_is_plain_npz_and_json(tmp_path):
    stem, arrays = saved(tmp_path)
    doc = json.loads((tmp_path / "c.json").read_text())
    data = (tmp_path / "c.npz").read_bytes()
    body = {"format": "qdframe-checkpoint", "version": 1, "npz_sha256": hashlib.sha256(data).hexdigest(),
            "generation": 3, "note": "é"}
    # the metadata's own digest: sha256 of the rest as sorted-key JSON
    assert doc == {**body, "meta_sha256": hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()}
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        assert sorted(z.files) == ["b", "f", "x"]
        for k, v in arrays.items():
            assert z[k].dtype == v.dtype and np.array_equal(z[k], v)
    meta, back = checkpoint.load(stem)
    assert meta == doc and back.keys() == arrays.keys()
    assert all(np.array_equal(back[k], v) and back[k].dtype == v.dtype for k, v in arrays.items())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.json", "c.npz"]  # no temporary file left


def test_atomic_writes_replace_the_whole_file(tmp_path):
    path = tmp_path / "t.txt"
    checkpoint.atomic_write_text(path, "a much longer first version")
    checkpoint.atomic_write_text(path, "short")
    assert path.read_text() == "short"
    checkpoint.atomic_write_bytes(path, b"\x00\x01")
    assert path.read_bytes() == b"\x00\x01" and [p.name for p in tmp_path.iterdir()] == ["t.txt"]


def signed(doc: dict) -> str:
    """doc as a checkpoint's JSON with its own digest made again (as a checkpoint writer would)."""
    body = {k: v for k, v in doc.items() if k != "meta_sha256"}
    return json.dumps({**body, "meta_sha256": hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()})


def test_every_damaged_or_foreign_pair_is_refused(tmp_path):
    stem, _ = saved(tmp_path)
    jpath, npath = tmp_path / "c.json", tmp_path / "c.npz"
    good_json, good_npz = jpath.read_text(), npath.read_bytes()

    def refused(pattern):
        with pytest.raises(CheckpointError, match=pattern):
            checkpoint.load(stem)

    jpath.unlink()
    refused(f"^{jpath}: missing$")
    jpath.write_text("{not json")
    refused(rf"^{jpath}: unreadable or corrupt \(")
    jpath.write_text(json.dumps([1, 2]))
    refused(f"^{jpath}: not a qdframe checkpoint$")
    jpath.write_text(json.dumps({**json.loads(good_json), "format": "other"}))
    refused(f"^{jpath}: not a qdframe checkpoint$")
    jpath.write_text(json.dumps({**json.loads(good_json), "version": 2}))
    refused(f"^{jpath}: format version 2, this qdframe reads version 1$")
    jpath.write_text(good_json)
    npath.unlink()
    refused(rf"^{npath}: missing \(its metadata c.json exists\)$")
    npath.write_bytes(good_npz[:-1] + bytes([good_npz[-1] ^ 1]))
    refused(rf"^{npath}: corrupt \(checksum does not match c.json\)$")
    junk = b"not an npz at all"
    npath.write_bytes(junk)
    jpath.write_text(signed({**json.loads(good_json), "npz_sha256": hashlib.sha256(junk).hexdigest()}))
    refused(rf"^{npath}: unreadable \(")


def test_a_pickled_array_is_refused_even_with_a_valid_checksum(tmp_path):
    """No pickle: an object array (stored pickled by numpy) is not read, whatever its checksum."""
    stem, _ = saved(tmp_path)
    buf = io.BytesIO()
    np.savez(buf, x=np.array([{"a": 1}], dtype=object))
    data = buf.getvalue()
    (tmp_path / "c.npz").write_bytes(data)
    doc = json.loads((tmp_path / "c.json").read_text())
    (tmp_path / "c.json").write_text(signed({**doc, "npz_sha256": hashlib.sha256(data).hexdigest()}))
    with pytest.raises(CheckpointError, match=r"c.npz: unreadable \(.*pickle"):
        checkpoint.load(stem)


def test_edited_metadata_is_refused_and_older_checkpoints_without_a_digest_still_load(tmp_path):
    stem, _ = saved(tmp_path)
    jpath = stem.with_suffix(".json")
    doc = json.loads(jpath.read_text())
    for key, value in (("generation", 4), ("generation", 2), ("note", "e")):
        jpath.write_text(json.dumps({**doc, key: value}))
        with pytest.raises(CheckpointError, match=f"^{re.escape(str(jpath))}: edited after it was written"):
            checkpoint.load(stem)
    older = {k: v for k, v in doc.items() if k != "meta_sha256"}  # written before the digest existed
    jpath.write_text(json.dumps(older))
    assert checkpoint.load(stem)[0] == older
