"""Every shipped recipe, and every recipe run of every shipped pipeline, keeps its run hash: the
hash decides whether a run folder can be resumed and whether a pipeline reuses a stage, so a change
to the code that moves one (a component's new parameter hashed at its default, a renamed section)
would make every user's finished runs look foreign. The hashes are pinned in recipe_hashes.json;
after a change that must move them (say why in the commit), write it again with

    .venv/bin/python tests/test_recipe_hashes.py --write

Inputs a pipeline stage gets from earlier stages stand as placeholders, as `qdframe validate` has
them, so the hashes do not depend on where the runs are."""

import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PINNED = Path(__file__).with_name("recipe_hashes.json")
SOURCES = ("recipes", "plugins/quadruped/recipes")


def shipped_hashes() -> dict[str, str]:
    """'FILE' (a recipe) or 'FILE: STAGE[i]' (a pipeline's recipe run i) -> its run hash."""
    from qdframe.runs.pipeline import _recipe_for, is_pipeline, load_pipeline, stage_inputs
    from qdframe.recipes.recipe import load_recipe, read_yaml, recipe_hash

    out = {}
    for folder in SOURCES:
        for path in sorted((REPO / folder).glob("*.yaml")):
            name = path.relative_to(REPO).as_posix()
            raw = read_yaml(path)
            if is_pipeline(raw):
                _, stages = load_pipeline(path)
                placeholders = {s.name: [f"<{s.name}/{f.name}>" for f in s.folders(Path("."))] for s in stages}
                for stage in stages:
                    if stage.recipe is None:
                        continue
                    inputs = stage_inputs(stages, stage, placeholders)
                    for i, item in enumerate(stage.items()):
                        recipe = _recipe_for(path, stage, inputs, item, check_inputs=False)
                        out[f"{name}: {stage.name}[{i}]"] = recipe_hash(recipe)
            elif "task" in raw:
                out[name] = recipe_hash(load_recipe(path, check_inputs=False))
    return out


def test_every_shipped_recipe_keeps_its_run_hash():
    pinned = json.loads(PINNED.read_text())
    now = shipped_hashes()
    moved = sorted(k for k in pinned if k in now and now[k] != pinned[k])
    assert not moved, f"{len(moved)} shipped recipe run(s) changed their hash, e.g. {moved[:3]}"
    assert set(now) == set(pinned), (f"new: {sorted(set(now) - set(pinned))[:5]}, gone: "
                                     f"{sorted(set(pinned) - set(now))[:5]}; write {PINNED.name} again (see the docstring)")


if __name__ == "__main__" and sys.argv[1:] == ["--write"]:
    PINNED.write_text(json.dumps(shipped_hashes(), indent=1, sort_keys=True) + "\n")
    print(f"wrote {PINNED}")
