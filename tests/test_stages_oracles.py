"""The compare stage's own defaults and refusals (qdframe/analysis/compare.py), called directly on run
folders written here (tests/test_statistics_oracles.py's ``fake_run``), each against what its
docstring promises: the median by default, mismatched groups refused unless asked, generation 0
(the initial batch) allowed and negative ones refused, and its errors named as the stage's."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from test_statistics_oracles import fake_run, final_rows  # noqa: E402

from qdframe.errors import RecipeError, UserError  # noqa: E402
from qdframe.analysis.compare import Compare  # noqa: E402


def folder(path: Path) -> Path:
    """The stage's folder, made by the pipeline before the stage runs."""
    path.mkdir()
    return path


def two_groups(tmp_path: Path, b_budget=None) -> dict[str, list[str]]:
    a = [fake_run(tmp_path / f"a{i}", final_rows(3, 3 / 16, 10.0 + i, 1.0), slots=[0, 1, 2]) for i in range(3)]
    b = [fake_run(tmp_path / f"b{i}", final_rows(2, 2 / 16, 1.0 + i, 0.5), slots=[0, 1],
                  budget=b_budget) for i in range(3)]
    return {"first": [str(p) for p in a], "second": [str(p) for p in b]}


def test_the_defaults_compare_by_the_median_at_each_runs_end(tmp_path):
    out = folder(tmp_path / "cmp")
    Compare().run(two_groups(tmp_path), out, progress=False)
    summary = json.loads((out / "comparison.json").read_text())
    qd = summary["groups"]["first"]["summary"]["qd_score"]
    # the three runs' final QD scores are 10, 11 and 12: numpy's median and percentiles
    assert qd["median"] == pytest.approx(np.median([10.0, 11.0, 12.0]))
    assert (qd["q1"], qd["q3"]) == pytest.approx(tuple(np.percentile([10.0, 11.0, 12.0], [25, 75])))
    text = (out / "comparison.md").read_text()
    assert text.startswith("Final figures per group")
    assert summary["mismatch"] == []


def test_groups_of_two_budgets_are_refused_by_default_and_compared_when_allowed(tmp_path):
    groups = two_groups(tmp_path, b_budget={"generations": 7})
    with pytest.raises(UserError, match="differ in budget.generations"):
        Compare().run(groups, folder(tmp_path / "refused"), progress=False)
    assert not (tmp_path / "refused" / "comparison.md").exists()
    Compare(allow_mismatch=True).run(groups, folder(tmp_path / "allowed"), progress=False)
    summary = json.loads((tmp_path / "allowed" / "comparison.json").read_text())
    assert len(summary["mismatch"]) == 1 and "budget.generations (2 against 7)" in summary["mismatch"][0]


def test_generation_zero_is_the_initial_batch_and_a_negative_one_is_refused(tmp_path):
    out = folder(tmp_path / "g0")
    Compare(generation=0).run(two_groups(tmp_path), out, progress=False)
    assert (out / "comparison.md").read_text().startswith("Figures at generation 0 per group")
    for bad in (-1, -5):
        with pytest.raises(ValueError, match=f"generation must be >= 0, got {bad}"):
            Compare(generation=bad)


def test_the_stages_input_errors_name_the_compare_stage(tmp_path):
    with pytest.raises(RecipeError) as e:
        Compare().run({}, tmp_path / "none", progress=False)
    assert str(e.value) == "compare stage: a compare stage needs inputs, LABEL: STAGE (one group each)"
    run = str(fake_run(tmp_path / "r", final_rows(1, 1 / 16, 1.0, 1.0), slots=[0]))
    with pytest.raises(RecipeError) as e:
        Compare().run({"x": run, "y": run}, tmp_path / "twice", progress=False)
    assert str(e.value) == f"compare stage: x and y both name {run!r}; a run counts once over all groups"
