"""The pipeline's validation messages and its quiet re-runs (qdframe/runs/pipeline.py), each against
what the command promises: ``validate`` names the pipeline file and the stage key that is wrong,
checks every foreach item and the command line's --set, and a pipeline run with progress off
prints nothing, also where it resumes an interrupted stage or extends a finished one."""

from __future__ import annotations

import json

import pytest

from qdframe.errors import RecipeError, UserError
from qdframe.runs.pipeline import run_pipeline, validate_pipeline
from qdframe.runs.run import Runner

RECIPE = """\
seed: 4
task: {type: sphere, dim: 4}
container: {type: grid, shape: [6, 6]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 8
budget: {generations: 4}
outputs: {progress_every: 0}
"""


def pipeline(tmp_path, stages: str):
    (tmp_path / "r.yaml").write_text(RECIPE)
    path = tmp_path / "p.yaml"
    path.write_text("name: p\nstages:\n" + stages)
    return path


def test_an_unknown_stage_type_is_named_with_the_file_and_stage(tmp_path):
    path = pipeline(tmp_path, "  - name: odd\n    stage: nonsuch\n")
    with pytest.raises(UserError) as e:
        validate_pipeline(path)
    assert str(e.value).startswith(f"{path}: odd.stage: unknown stage 'nonsuch'")


@pytest.mark.parametrize("params", ["{generation: -2}", "{statistic: 3}", "{stat: median}"])
def test_a_bad_stage_parameter_is_named_with_the_file_and_stage(tmp_path, params):
    """A value out of range, of the wrong type, or a key the stage does not have."""
    path = pipeline(tmp_path, "  - name: runs\n    recipe: r.yaml\n"
                              f"  - name: arms\n    stage: compare\n    params: {params}\n"
                              "    inputs: {a: runs}\n")
    with pytest.raises((UserError, ValueError)) as e:
        validate_pipeline(path)
    assert str(e.value).startswith(f"{path}: arms.params"), str(e.value)


def test_every_foreach_item_and_the_command_lines_set_are_checked(tmp_path):
    path = pipeline(tmp_path, "  - name: runs\n    recipe: r.yaml\n    foreach: {budget.generations: [2, -1]}\n")
    with pytest.raises(RecipeError, match=r"budget\.generations: must be >= 0, got -1"):
        validate_pipeline(path)
    fine = pipeline(tmp_path, "  - name: runs\n    recipe: r.yaml\n    foreach: {seed: [1, 2]}\n")
    assert validate_pipeline(fine) == ["runs: ok"]
    with pytest.raises(RecipeError, match=r"^--set batch_size=0|batch_size"):
        validate_pipeline(fine, overrides=["batch_size=0"])


def run_quietly(path, out, capfd) -> list[str]:
    """The pipeline's log lines; nothing printed (the recipe asks for a progress line every
    generation, which progress=False must silence)."""
    log = []
    run_pipeline(path, out, progress=False, log=log.append)
    printed = capfd.readouterr()
    assert printed.out == "" and printed.err == "", printed
    return log


def test_a_quiet_pipeline_stays_quiet_when_it_extends_a_finished_stage(tmp_path, capfd):
    out = tmp_path / "out"
    path = pipeline(tmp_path, "  - name: runs\n    recipe: r.yaml\n    set: [budget.generations=2]\n")
    assert run_quietly(path, out, capfd) == ["p: stage runs: runs ran"]
    path.write_text(path.read_text().replace("budget.generations=2", "budget.generations=5"))
    assert run_quietly(path, out, capfd) == ["p: stage runs: runs extended from generation 2 to 5"]
    status = json.loads((out / "runs" / "run.json").read_text())
    assert status["status"] == "complete"
    # the extension records the new stage hash: the next run reuses the folder
    assert run_quietly(path, out, capfd) == ["p: stage runs: runs reused"]


def test_a_quiet_pipeline_stays_quiet_when_it_resumes_an_interrupted_stage(tmp_path, capfd, monkeypatch):
    out = tmp_path / "out"
    # a first stage that finishes: the pipeline folder then holds work and is kept when
    # the second stage is interrupted (a first stage interrupted leaves no folder behind)
    path = pipeline(tmp_path, "  - name: first\n    recipe: r.yaml\n    set: [budget.generations=1]\n"
                              "  - name: runs\n    recipe: r.yaml\n")
    (tmp_path / "r.yaml").write_text(RECIPE + "checkpoint: {every: 1, min_seconds: 0}\n")
    original = Runner.metrics_row
    calls = []

    def interrupt(self, *args):
        calls.append(1)
        if len(calls) == 2 + 3:  # the first stage's two rows, then three of the second's
            raise KeyboardInterrupt
        return original(self, *args)

    monkeypatch.setattr(Runner, "metrics_row", interrupt)
    with pytest.raises(KeyboardInterrupt):
        run_pipeline(path, out, progress=False, log=lambda s: None)
    capfd.readouterr()
    monkeypatch.setattr(Runner, "metrics_row", original)
    assert json.loads((out / "runs" / "run.json").read_text())["status"] != "complete"
    assert run_quietly(path, out, capfd) == ["p: stage first: first reused", "p: stage runs: runs resumed"]
    assert json.loads((out / "runs" / "run.json").read_text())["status"] == "complete"
    assert run_quietly(path, out, capfd)[1] == "p: stage runs: runs reused"


def stage_recipe(out, stage: str) -> dict:
    import yaml

    return yaml.safe_load((out / stage / "recipe.yaml").read_text())


def test_a_recipes_own_inputs_are_kept_beside_the_stages(tmp_path, capfd):
    """The recipe file names an earlier run of its own (init_from), the stage gives another:
    the run's recipe has both, as absolute folders."""
    from qdframe.recipes.recipe import load_recipe
    from qdframe.runs.run import start_run

    (tmp_path / "seedrun.yaml").write_text(RECIPE.replace("generations: 4", "generations: 1"))
    seedrun = start_run(load_recipe(tmp_path / "seedrun.yaml"), tmp_path / "seedrun", progress=False).path
    path = pipeline(tmp_path, "  - name: first\n    recipe: r.yaml\n    set: [budget.generations=1]\n"
                              "  - name: second\n    recipe: r2.yaml\n    inputs: {prior: first}\n")
    (tmp_path / "r2.yaml").write_text(RECIPE + f"inputs: {{seedrun: {seedrun}}}\ninit_from: ${{inputs.seedrun}}\n")
    out = tmp_path / "out"
    run_quietly(path, out, capfd)
    inputs = stage_recipe(out, "second")["inputs"]
    assert inputs == {"seedrun": str(seedrun), "prior": str(out / "first")}


def test_a_missing_input_folder_of_a_recipe_stage_is_refused(tmp_path):
    path = pipeline(tmp_path, "  - name: runs\n    recipe: r2.yaml\n")
    (tmp_path / "r2.yaml").write_text(RECIPE + f"inputs: {{gone: {tmp_path / 'nowhere'}}}\n")
    with pytest.raises(UserError, match="nowhere"):
        run_pipeline(path, tmp_path / "out", progress=False, log=lambda s: None)


def test_a_bad_value_from_the_stages_set_is_said_to_come_from_it(tmp_path, capfd):
    """The file alone (with the stage's inputs, which it reads) is fine; the stage's set: makes
    the budget negative: the message says the value comes from set:, foreach or --set."""
    path = pipeline(tmp_path, "  - name: first\n    recipe: r.yaml\n    set: [budget.generations=1]\n"
                              "  - name: second\n    recipe: r2.yaml\n    inputs: {prior: first}\n"
                              "    set: [budget.generations=-1]\n")
    (tmp_path / "r2.yaml").write_text(RECIPE + "init_from: ${inputs.prior}\n")
    with pytest.raises(RecipeError) as e:
        run_pipeline(path, tmp_path / "out", progress=False, log=lambda s: None)
    assert (f"{path}: stage second: {tmp_path / 'r2.yaml'} (a value of the stage's set: or foreach, or of --set): "
            "budget.generations: must be >= 0, got -1") in str(e.value), str(e.value)


def test_each_foreach_run_gets_its_own_value(tmp_path, capfd):
    path = pipeline(tmp_path, "  - name: runs\n    recipe: r.yaml\n    set: [budget.generations=1]\n"
                              "    foreach: {seed: [3, 8]}\n")
    out = tmp_path / "out"
    run_quietly(path, out, capfd)
    assert [stage_recipe(out, f"runs/seed{s}")["seed"] for s in (3, 8)] == [3, 8]


def test_a_compare_stage_is_reused_and_run_again_exactly_when_its_params_or_inputs_change(tmp_path, capfd):
    """Reused when nothing changed, also with its params written in another order; run again
    when a param changes or when an input stage's result changes."""
    out = tmp_path / "out"
    stages = ("  - name: runs\n    recipe: r.yaml\n    set: [budget.generations=2]\n    foreach: {seed: [1, 2]}\n"
              "  - name: arms\n    stage: compare\n    params: {statistic: mean, allow_mismatch: false}\n"
              "    inputs: {all: runs}\n")
    path = pipeline(tmp_path, stages)
    assert run_quietly(path, out, capfd)[1] == "p: stage arms: arms ran"
    assert run_quietly(path, out, capfd)[1] == "p: stage arms: arms reused"
    path.write_text(path.read_text().replace("{statistic: mean, allow_mismatch: false}",
                                             "{allow_mismatch: false, statistic: mean}"))
    assert run_quietly(path, out, capfd)[1] == "p: stage arms: arms reused"
    path.write_text(path.read_text().replace("statistic: mean", "statistic: median"))
    assert run_quietly(path, out, capfd)[1] == "p: stage arms: arms ran"
    path.write_text(path.read_text().replace("budget.generations=2", "budget.generations=3"))
    log = run_quietly(path, out, capfd)
    assert log == ["p: stage runs: runs/seed1 extended from generation 2 to 3, runs/seed2 extended from generation 2 to 3",
                   "p: stage arms: arms ran"]
    assert json.loads((out / "arms" / "run.json").read_text())["status"] == "complete"
