"""recipe_hash and the evaluation section, and read_yaml's encoding, against values written here.

The evaluation section is not hashed (the cache gives the same archive), except where a budget of
evaluations ends: ``budget_counts: simulated`` adds ``budget_counts`` beside the hashed sections,
and the default, ``offspring``, adds nothing, so the runs made before the section existed keep their
hashes (a resolved recipe with no evaluation section at all, as an old run's recipe.yaml, hashes as
the default). The pinned hashes are of quick-sphere with a budget of 1,000 evaluations: a run's hash
must never move (runs are resumed and reused by it).
"""

import os
import subprocess
import sys
from pathlib import Path

import yaml

from qdframe.recipes.recipe import recipe_hash, resolve

REPO = Path(__file__).resolve().parents[1]
PINNED_HASHES = {"offspring": "463117c602fa2731ee5ac9ce17376c0c052ee0a0ca3c72515efed5c98ab20601",
                 "simulated": "7abb90cfc933f33a822d42bd3123a666676c5f428dbeb39d2507b16a7507eee4"}


def by_evaluations(**evaluation):
    raw = yaml.safe_load((REPO / "recipes" / "quick-sphere.yaml").read_text())
    return resolve({**raw, "budget": {"evaluations": 1000}, **({"evaluation": evaluation} if evaluation else {})})


def test_an_offspring_count_adds_nothing_to_the_hash():
    default = by_evaluations()
    assert default["evaluation"]["budget_counts"] == "offspring"
    old = {k: v for k, v in default.items() if k != "evaluation"}  # a recipe from before the section
    assert recipe_hash(old) == recipe_hash(default) == recipe_hash(by_evaluations(budget_counts="offspring"))
    no_count = {**default, "evaluation": {"cache": True, "cache_size": 20_000}}
    assert recipe_hash(no_count) == recipe_hash(default)
    assert recipe_hash({**default, "evaluation": None}) == recipe_hash(default)


def test_a_simulated_count_is_hashed_as_budget_counts_beside_the_hashed_sections():
    simulated = by_evaluations(budget_counts="simulated")
    default = by_evaluations()
    # the same hash as the default recipe with a top-level budget_counts: simulated (what is hashed)
    assert recipe_hash(simulated) == recipe_hash({**default, "budget_counts": "simulated"}) != recipe_hash(default)


def test_the_hashes_do_not_move():
    assert recipe_hash(by_evaluations()) == PINNED_HASHES["offspring"]
    assert recipe_hash(by_evaluations(budget_counts="simulated")) == PINNED_HASHES["simulated"]



def test_a_recipe_is_read_as_utf_8_whatever_the_locale(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text((REPO / "recipes" / "quick-sphere.yaml").read_text() + "# café, 5 µm\n", encoding="utf-8")
    code = ("import sys; from pathlib import Path; from qdframe.recipes.recipe import read_yaml; "
            "print(sorted(read_yaml(Path(sys.argv[1]))))")
    env = {**os.environ, "LC_ALL": "C", "LANG": "C", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0",
           "PYTHONPATH": os.pathsep.join([str(REPO)] + sys.path)}
    out = subprocess.run([sys.executable, "-c", code, str(path)], env=env, capture_output=True, text=True,
                         encoding="utf-8")
    assert out.returncode == 0, out.stderr
    assert "'task'" in out.stdout


def quick(**changes):
    raw = yaml.safe_load((REPO / "recipes" / "quick-sphere.yaml").read_text())
    return resolve({**raw, **changes})


def test_the_smallest_budget_and_cache_are_one_and_zero_is_refused_with_its_value():
    import pytest

    from qdframe.errors import RecipeError

    assert quick(budget={"evaluations": 1})["budget"]["evaluations"] == 1
    with pytest.raises(RecipeError) as e:
        quick(budget={"evaluations": 0})
    assert str(e.value) == "budget.evaluations: must be >= 1, got 0"
    assert quick(evaluation={"cache_size": 1})["evaluation"]["cache_size"] == 1
    with pytest.raises(RecipeError) as e:
        quick(evaluation={"cache_size": 0})
    assert str(e.value) == "evaluation.cache_size: must be >= 1, got 0"
    with pytest.raises(RecipeError) as e:
        quick(evaluation={"budget_counts": "simulated"})  # quick-sphere's budget is in generations
    assert str(e.value) == ("evaluation.budget_counts: 'simulated' counts toward budget.evaluations; "
                            "this budget is in generations (leave it out, or give budget.evaluations)")
