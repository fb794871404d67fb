from pathlib import Path

import pytest
import yaml

from qdframe.errors import RecipeError
from qdframe.recipe import load_recipe, recipe_hash
from qdframe.schema import check, describe

REPO = Path(__file__).resolve().parents[1]

BASE = """
task: {type: sphere, dim: 4}
container: {type: grid, shape: [5, 5]}
selector: {type: uniform}
batch_size: 10
budget: {generations: 2}
"""


def recipe(tmp_path, text):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("text, message", [
    (BASE + "colour: red\n", "bad.yaml: unknown key 'colour'"),
    (BASE + "seeed: 3\n", "did you mean 'seed'"),
    (BASE.replace("shape: [5, 5]", "shape: five"), "container.shape: expected a list of integers"),
    (BASE.replace("shape: [5, 5]", "shape: [5, 5], colour: 1"), "container: unknown key 'colour'"),
    (BASE.replace("container: {type: grid, shape: [5, 5]}", "container: {type: grid}"),
     "container: missing required key 'shape'"),
    (BASE.replace("type: grdi", "type: grid").replace("type: grid", "type: gird"),
     "container.type: unknown container 'gird'; did you mean 'grid'"),
    (BASE.replace("batch_size: 10\n", ""), "missing required section 'batch_size'"),
    (BASE.replace("batch_size: 10", "batch_size: 1.5"), "batch_size: expected an integer"),
    (BASE.replace("{generations: 2}", "{generations: 2, evaluations: 5}"), "exactly one"),
    (BASE + "variation: [{type: polynomial, rate: high}]\n", "variation[0].rate: expected a number"),
    (BASE + "scores: {novelty: {k: 3, kk: 1}}\n", "scores.novelty: unknown key 'kk'"),
    (BASE + "executor: {type: proces}\n", "did you mean 'process'"),
    ("task: [1, 2\n", "not valid YAML at line"),
    ("- a\n- b\n", "a recipe must be a mapping"),
])
def test_bad_recipes_are_refused_with_the_key_path(tmp_path, text, message):
    with pytest.raises(RecipeError) as err:
        load_recipe(recipe(tmp_path, text))
    assert message in str(err.value)
    assert "bad.yaml" in str(err.value)


def test_constructor_errors_name_the_section(tmp_path):
    from qdframe.build import build

    r = load_recipe(recipe(tmp_path, BASE.replace("[5, 5]", "[0, 5]")))
    with pytest.raises(RecipeError, match=r"container \(grid\): grid: every entry of shape"):
        build(r)


def test_selector_needing_an_unconfigured_score_is_refused(tmp_path):
    from qdframe.build import build

    r = load_recipe(recipe(tmp_path, BASE.replace("{type: uniform}", "{type: tournament, score: novelty}")))
    with pytest.raises(RecipeError, match="novelty"):
        build(r)


def test_missing_file(tmp_path):
    with pytest.raises(Exception, match="no such recipe file"):
        load_recipe(tmp_path / "nope.yaml")


def test_defaults_filled_and_overrides_applied(tmp_path):
    r = load_recipe(recipe(tmp_path, BASE), ["container.shape=[7,8]", "seed=5",
                                              "executor.type=process"])
    assert r["container"] == {"type": "grid", "shape": [7, 8], "bounds": None, "out_of_bounds": "clip",
                              "learning_rate": 1.0, "threshold_min": None}
    assert r["seed"] == 5 and r["init_size"] == 10 and r["name"] == "bad"
    assert r["executor"]["type"] == "process" and "workers" in r["executor"]
    with pytest.raises(RecipeError, match="--set"):
        load_recipe(recipe(tmp_path, BASE), ["container.shape"])


def test_hash_ignores_executor_and_budget_but_not_seed(tmp_path):
    p = recipe(tmp_path, BASE)
    h = recipe_hash(load_recipe(p))
    assert recipe_hash(load_recipe(p, ["executor.type=process", "budget.generations=9"])) == h
    assert recipe_hash(load_recipe(p, ["seed=1"])) != h


def test_saved_runs_keep_their_hash():
    """The hash of a shipped recipe, pinned: a change to it (a new key or parameter default in
    the hash) makes every saved run refuse to resume and every pipeline stage rerun. New keys
    go in HASHED_WHEN_SET; change the pin only for a change of results, and say so. Changed
    once: Gaussian mutation's default bounds became reflect (was clip); with bounds: clip the
    recipe keeps the hash its runs were saved with."""
    path = REPO / "recipes" / "quick-sphere.yaml"
    assert recipe_hash(load_recipe(path)) == "1bbccfae5243ece11d4dd80fb11b9261b4fcdd4824fe5563b8773a27cf5160cb"
    assert recipe_hash(load_recipe(path, ["variation.0.bounds=clip"])) == \
        "2ab48935cf2db76e7adf8167ce96461232909ee72668d92b20a96884abcff9dc"


def test_schema_check_and_describe():
    assert check(3, float, "x") == 3.0
    assert check([1, 2], tuple[float, float], "x") == (1.0, 2.0)
    with pytest.raises(RecipeError, match="x: expected true or false"):
        check(1, bool, "x")
    assert describe(list[int]) == "a list of integers"


# the recipes and pipelines in recipes/ (the plan files there are checked by tests/test_docs.py
# against a repertoire it builds)
SHIPPED = sorted(p for p in (REPO / "recipes").glob("*.yaml") if "arena" not in yaml.safe_load(p.read_text()))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_recipe_validates(path):
    from qdframe.build import build
    from qdframe.pipeline import is_pipeline, validate_pipeline
    from qdframe.recipe import read_yaml

    raw = read_yaml(path)
    if is_pipeline(raw):
        assert all(line.endswith(": ok") for line in validate_pipeline(path))
    else:
        build(load_recipe(path, check_inputs=False))


def test_recipe_fed_by_a_pipeline_names_its_missing_input(tmp_path):
    p = recipe(tmp_path, BASE.replace("task: {type: sphere, dim: 4}",
                                      "plugins: [qdtest_tasks]\ntask: {type: cube, sources: \"${inputs.runs}\"}"))
    with pytest.raises(RecipeError, match="--set 'inputs.runs=...'"):
        load_recipe(p)
    assert load_recipe(p, check_inputs=False)["task"]["sources"] == "<inputs.runs>"
