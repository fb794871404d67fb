"""outputs.py's rule that runs and stages are resumed, never replaced as stale (its is_finished
docstring), even where a marker says unfinished; the other kinds' unfinished folders are."""

from __future__ import annotations

import json

import pytest

from qdframe.errors import UserError
from qdframe.storage.outputs import MARKER, OutputFolder


def marked(path, kind, complete):
    path.mkdir()
    (path / MARKER).write_text(json.dumps({"kind": kind, "complete": complete}))
    (path / "data.txt").write_text("kept")
    return path


@pytest.mark.parametrize("kind, says", [("run", "a qdframe run"), ("stage", "a pipeline stage's output")])
def test_an_unfinished_run_or_stage_is_refused_not_replaced(tmp_path, kind, says):
    path = marked(tmp_path / "out", kind, False)
    with pytest.raises(UserError) as e:
        with OutputFolder(path, kind, marker=False):
            pass
    assert str(e.value) == (f"{path}: exists and holds {says}; use --overwrite to replace it, or "
                            f"choose another output folder")
    assert (path / "data.txt").read_text() == "kept"


def test_an_unfinished_report_is_replaced(tmp_path):
    path = marked(tmp_path / "out", "report", False)
    with OutputFolder(path, "report"):
        assert not (path / "data.txt").exists()
    assert json.loads((path / MARKER).read_text()) == {"kind": "report", "complete": True}
