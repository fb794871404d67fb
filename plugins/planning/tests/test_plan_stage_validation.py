"""`qdframe validate` on a pipeline with a plan stage reads the files the stage names (its
``digest_files``): a plan file that is not there is refused before any stage runs."""

import pytest

from qdframe.errors import UserError
from qdframe.runs.pipeline import validate_pipeline


def test_a_plan_stage_naming_a_missing_plan_file_does_not_validate(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("name: v\nstages:\n  - name: goals\n    stage: plan\n    params: {plan: missing-plan.yaml}\n")
    with pytest.raises(UserError) as e:
        validate_pipeline(path)
    assert str(e.value) == f"{tmp_path / 'missing-plan.yaml'}: no such plan file"
