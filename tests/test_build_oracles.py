"""The one factory (qdframe/recipes/build.py) as a recipe's user meets it: a constructor's refusal is one
line naming the recipe key of the component and its type (written out here for each kind), a
recipe's plugin modules are loaded, the evaluation cache is on for a deterministic task, and the
QD score's offset is the task's lowest fitness when the recipe gives none."""

from pathlib import Path

import pytest
from inprocess import cli  # tests/support

from qdframe.recipes.build import build, qd_offset
from qdframe.recipes.recipe import load_recipe

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"
MAE = REPO / "recipes" / "cma-mae-sphere.yaml"


@pytest.mark.parametrize("recipe, override, message", [
    (QUICK, "task.dim=0", "task (sphere): dim must be >= 2, got 0"),
    (QUICK, "selector={type: tournament, size: 0}", "selector (tournament): tournament: size must be >= 1, got 0"),
    (QUICK, "variation.0.sigma=-1", "variation[0] (gaussian): gaussian: need sigma >= 0 and 0 <= rate <= 1, "
                                    "got -1.0, 1.0"),
    (QUICK, "executor={type: process, workers: 0}", "executor (process): workers must be >= 1, got 0"),
    (QUICK, "scores={novelty: {type: novelty, k: 0}}", "scores.novelty (novelty): novelty: k must be >= 1, got 0"),
    (MAE, "scheduler={type: bandit, zeta: -1}", "scheduler (bandit): bandit: zeta must be >= 0, got -1.0"),
    (MAE, "emitters.0.sigma0=-1", "emitters[0] (cma_mae): sigma0 must be > 0, got -1.0"),
    (MAE, "soft_archive={type: grid, shape: [0, 4]}", "soft_archive (grid): grid: every entry of shape must be >= 1, "
                                                      "got [0, 4]"),
])
def test_a_constructors_refusal_names_the_recipe_key_and_type(recipe, override, message):
    r = cli("validate", recipe, "--set", override)
    assert r.returncode == 2 and r.stderr == f"qdframe: error: {recipe}: {message}\n", r.stderr


def test_a_recipes_plugin_modules_are_loaded_for_its_task(tmp_path):
    """qdtest_tasks (tests/support) is no installed plugin: only the recipe's plugins list loads it."""
    path = tmp_path / "r.yaml"
    path.write_text("plugins: [qdtest_tasks]\ntask: {type: cube}\n"
                    "container: {type: grid, shape: [4, 4, 4]}\nselector: {type: uniform}\n"
                    "variation: [{type: gaussian, sigma: 0.1}]\nbatch_size: 4\nbudget: {generations: 1}\n"
                    "outputs: {qd_offset: -10}\n")
    built = build(load_recipe(path))
    assert type(built.task).__name__ == "Cube"


def test_the_cache_is_on_for_a_deterministic_task_and_the_offset_is_its_lowest_fitness():
    """Rastrigin's lowest fitness is below 0 (qdframe/tasks/functions.py): with no qd_offset in
    the recipe, the QD score counts from it."""
    recipe = load_recipe(QUICK, ["task={type: rastrigin, dim: 4}", "container.bounds=null"])
    built = build(recipe)
    assert built.task.deterministic and built.algorithm.cache is not None
    assert recipe["outputs"]["qd_offset"] is None
    low = built.task.fitness_low
    assert low < 0 and qd_offset(recipe, built.task) == low
    assert qd_offset(recipe, built.task, check=False) == low  # as a resumed run reads it
