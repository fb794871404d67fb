"""A pipeline's stage hashes against their formula written out here, where a bad value is said to
come from, and which runs print progress (qdframe/runs/pipeline.py)."""

from __future__ import annotations

import hashlib
import json

import pytest
import yaml

from qdframe.errors import RecipeError
from qdframe.runs import pipeline as pipeline_module
from qdframe.runs.pipeline import run_pipeline, validate_pipeline
from qdframe.runs.run import start_run
from qdframe.recipes.recipe import load_recipe

from test_pipeline_oracles import RECIPE as FOUR_GENERATIONS  # noqa: E402

RECIPE = FOUR_GENERATIONS.replace("generations: 4", "generations: 1")


def sha(payload: dict) -> str:
    """The stage hash as the pipeline documents it: sha256 of the payload's canonical JSON."""
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def write(tmp_path, stages: str, recipe: str = RECIPE):
    (tmp_path / "r.yaml").write_text(recipe)
    path = tmp_path / "p.yaml"
    path.write_text("name: p\nstages:\n" + stages)
    return path


def test_stage_hashes_are_the_canonical_json_of_what_the_stage_reads(tmp_path):
    """A recipe run's: its recipe hash, its budget and its inputs' results; a plugin stage's: its
    type, every parameter (defaults included), its inputs' results and the files it reads. Written
    in sorted-key JSON, so a pipeline saved by one version is reused by the next."""
    path = write(tmp_path, "  - name: runs\n    recipe: r.yaml\n    foreach: {seed: [1, 2]}\n"
                           "  - name: arms\n    stage: compare\n    params: {statistic: mean}\n    inputs: {all: runs}\n")
    out = tmp_path / "out"
    run_pipeline(path, out, progress=False, log=lambda s: None)
    results = []
    for seed in (1, 2):
        folder = out / "runs" / f"seed{seed}"
        status = json.loads((folder / "run.json").read_text())
        budget = yaml.safe_load((folder / "recipe.yaml").read_text())["budget"]
        assert status["stage_hash"] == sha({"recipe": status["recipe_hash"], "budget": budget, "inputs": {}})
        results.append(json.loads((folder / "container.json").read_text())["npz_sha256"])
    arms = json.loads((out / "arms" / "run.json").read_text())
    params = {"statistic": "mean", "generation": None, "allow_mismatch": False}  # Compare's signature
    assert arms["stage_hash"] == sha({"stage": "compare", "params": params, "inputs": {"all": results}, "files": {}})


def test_a_bad_value_of_set_is_traced_to_set_also_when_validating_with_inputs_not_made_yet(tmp_path):
    """validate resolves the later stages' inputs as placeholders: the file alone is tried with
    the same placeholders, so the message still says the bad value comes from set:."""
    path = write(tmp_path, "  - name: first\n    recipe: r.yaml\n"
                           "  - name: second\n    recipe: r2.yaml\n    inputs: {prior: first}\n"
                           "    set: [budget.generations=-1]\n")
    (tmp_path / "r2.yaml").write_text(RECIPE + "init_from: ${inputs.prior}\n")
    with pytest.raises(RecipeError) as e:
        validate_pipeline(path)
    assert f"{path}: stage second: {tmp_path / 'r2.yaml'} (a value of the stage's set: or foreach, or of --set): " \
           "budget.generations: must be >= 0, got -1" in str(e.value), str(e.value)


def test_a_bad_value_of_set_is_traced_to_set_when_the_recipe_has_inputs_of_its_own(tmp_path):
    """The file alone is tried with its own inputs (here the one it reads) as well as the stage's."""
    (tmp_path / "seedrun.yaml").write_text(RECIPE)
    seedrun = start_run(load_recipe(tmp_path / "seedrun.yaml"), tmp_path / "seedrun", progress=False).path
    path = write(tmp_path, "  - name: first\n    recipe: r.yaml\n"
                           "  - name: second\n    recipe: r2.yaml\n    inputs: {prior: first}\n"
                           "    set: [budget.generations=-1]\n")
    (tmp_path / "r2.yaml").write_text(RECIPE + f"inputs: {{seedrun: {seedrun}}}\ninit_from: ${{inputs.seedrun}}\n")
    with pytest.raises(RecipeError) as e:
        run_pipeline(path, tmp_path / "out", progress=False, log=lambda s: None)
    assert "(a value of the stage's set: or foreach, or of --set): budget.generations" in str(e.value), str(e.value)


def test_only_runs_made_one_at_a_time_print_progress(tmp_path, monkeypatch):
    """With progress on, a stage's runs made in turn print it; runs handed to a pool do not
    (their lines would interleave)."""
    flags = []
    real = pipeline_module._run_one

    def spy(job):
        flags.append(job[4])
        return real((*job[:4], False))

    class Pool:
        def __init__(self, n):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def map(self, fn, jobs):
            return [fn(job) for job in jobs]

    monkeypatch.setattr(pipeline_module, "_run_one", spy)
    monkeypatch.setattr(pipeline_module.mp, "get_context", lambda method: type("C", (), {"Pool": staticmethod(Pool)}))
    for parallel in (1, 2):
        path = write(tmp_path, f"  - {{name: d, recipe: r.yaml, foreach: {{seed: [1, 2]}}, parallel: {parallel}}}\n")
        run_pipeline(path, tmp_path / f"o{parallel}", progress=True, log=lambda s: None)
    assert flags == [True, True, False, False]


def test_a_pipeline_shows_its_runs_progress_by_default(tmp_path, capfd):
    """Without progress=False a stage's run prints its progress lines (here one a generation:
    outputs.progress_every is 0 s), as a run started alone does."""
    path = write(tmp_path, "  - name: a\n    recipe: r.yaml\n", RECIPE.replace("generations: 1", "generations: 3"))
    capfd.readouterr()
    run_pipeline(path, tmp_path / "out", log=lambda s: None)
    printed = capfd.readouterr()
    lines = [l for l in (printed.out + printed.err).splitlines() if "generation" in l]
    assert len(lines) >= 3, printed


@pytest.mark.parametrize("params", ["{generation: -2}", "{stat: median}", "{statistic: 3}"])
def test_a_plugin_stages_bad_parameter_is_refused_at_run_time_naming_the_stage(tmp_path, params):
    """run (not only validate) refuses a value out of range, a key the stage does not have and a
    value of the wrong type, naming the file and the stage."""
    path = write(tmp_path, "  - name: runs\n    recipe: r.yaml\n"
                           f"  - name: arms\n    stage: compare\n    params: {params}\n    inputs: {{a: runs}}\n")
    with pytest.raises((RecipeError, ValueError)) as e:
        run_pipeline(path, tmp_path / "out", progress=False, log=lambda s: None)
    assert str(e.value).startswith(f"{path}: arms.params"), str(e.value)


def test_a_missing_input_of_the_recipe_itself_is_not_blamed_on_set(tmp_path):
    """The recipe's own input folder is gone: the file alone fails as well, so the message does
    not say the value came from the stage's set:."""
    path = write(tmp_path, "  - name: runs\n    recipe: r2.yaml\n    set: [budget.generations=2]\n")
    (tmp_path / "r2.yaml").write_text(RECIPE + f"inputs: {{gone: {tmp_path / 'nowhere'}}}\ninit_from: ${{inputs.gone}}\n")
    with pytest.raises(Exception) as e:
        run_pipeline(path, tmp_path / "out", progress=False, log=lambda s: None)
    assert "nowhere" in str(e.value) and "a value of the stage's set" not in str(e.value), str(e.value)
