"""Pipelines: stages that chain run folders, each stage consuming earlier stages' outputs.

A pipeline file has ``stages:``, a list run in order; each stage is either a QD recipe
(``recipe:``, optionally once per value of ``foreach``: KEY.PATH -> values, several keys zipped) or a plugin stage (``stage:``, a
component registered under kind ``stage`` with ``params``). ``inputs: {NAME: STAGE}`` hands an
earlier stage's folder(s) to the recipe's ``inputs.NAME`` (or the plugin stage's ``inputs``).

    OUT/STAGE/                 a recipe stage's run folder, or
    OUT/STAGE/KEYVALUE/        one per foreach value (e.g. layer1/leg0 ... layer1/leg5)
    OUT/pipeline.json          the stages and their folders, in order (for ``qdframe status``)

A stage whose recipe (or parameters) and inputs are unchanged is reused, not recomputed; an
interrupted run is resumed; a stage whose recipe or inputs changed is run again. A plugin stage
may name, with ``digest_files() -> list[Path]``, files whose contents decide its result (a plan
file, an arena): they count too, by their contents and their paths relative to the pipeline
file. A plugin stage listing ``base_dir`` in its ``context_params`` is given the pipeline
file's folder, to resolve the relative paths in its params against (as recipe stages'
``recipe:`` paths are). A plugin stage class with ``check_inputs(inputs, where)`` has its
inputs (name -> source stage) checked before any stage runs (RecipeError). Every stage folder's run.json records the ``stage_hash`` that
makes this decision. Every key's meaning is in PIPELINE_KEYS below (docs/recipes.md, Pipeline
keys, renders it with the inputs each plugin stage reads).

Length: the pipeline file's keys, its validation and the stage-reuse rule (what a stage's hash covers) are one contract, read together.
"""

from __future__ import annotations

import copy
import hashlib
import json
import multiprocessing as mp
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from qdframe.storage.checkpoint import atomic_write_text
from qdframe.errors import RecipeError, UserError
from qdframe.storage.names import check_folder_names
from qdframe.storage.outputs import MARKER, PIPELINE_FILE, OutputFolder
from qdframe.recipes.recipe import apply_override, parse_override, read_yaml, recipe_hash, resolve
from qdframe.storage.results import RunDir
from qdframe.recipes.schema import check, check_params

STAGE_KEYS = {"name", "recipe", "stage", "set", "foreach", "inputs", "params", "parallel"}
# What each key of a pipeline file means: level ("pipeline": the file's top-level keys, "stage":
# the keys of each entry of stages, STAGE_KEYS) -> key -> (type, default, meaning). The recipe
# reference (qdframe reference, docs/recipes.md) renders it; tests/test_reference_meanings.py
# checks it names exactly the keys load_pipeline accepts.
PIPELINE_KEYS: dict[str, dict[str, tuple[Any, str, str]]] = {
    "pipeline": {
        "name": (str, "the file's stem", "The pipeline's name. An existing output folder is "
                 "continued (its finished stages reused) only when its pipeline.json has this name."),
        "description": (Any, "none", "Free text printed when the pipeline starts (say how long "
                        "it takes); it changes nothing."),
        "stages": (list[dict], "required", "The stages, a non-empty list run in order (keys below)."),
    },
    "stage": {
        "name": (str, "required", "The stage's folder, OUT/NAME (a plain name, unique in the "
                 "pipeline), and how later stages' ``inputs`` name it."),
        "recipe": (str, "give it or ``stage``", "A QD recipe file, relative to the pipeline "
                   "file's folder: the stage is a run of it (or one per ``foreach`` value)."),
        "stage": (str, "give it or ``recipe``", "A registered stage component (the Stages section "
                  "above: compare, dllm_report, plan, ...) run with ``params`` and ``inputs``."),
        "params": (dict[str, Any], "`{}`", "A plugin stage's parameters, checked against its "
                   "schema (its table above); refused on a recipe stage."),
        "inputs": (dict[str, str], "`{}`", "NAME: STAGE, an earlier stage, whose folder (a "
                   "``foreach`` stage's: the list of its folders) this stage is given as NAME. A "
                   "recipe stage gets it as its recipe's ``inputs.NAME`` (``${inputs.NAME}`` in "
                   "task parameters or ``init_from``); a plugin stage reads the NAMEs listed "
                   "below. The stage's hash includes what those stages produced, so it runs "
                   "again when they change."),
        "set": (list[str], "`[]`", "KEY.PATH=VALUE overrides of the recipe (values are YAML), as "
                "``--set`` does, applied before ``foreach``'s values and the command line's "
                "``--set``; recipe stages only (refused on a plugin stage)."),
        "foreach": (dict[str, list[Any]], "none", "KEY.PATH: [values]: one run of the recipe per "
                    "position, several keys zipped (lists of one length, not empty), each run in "
                    "OUT/NAME/KEYVALUE, KEY the last part of the first key (``task.leg: [0, 1]``: "
                    "leg0, leg1); recipe stages only (refused on a plugin stage)."),
        "parallel": (int, "`1`", "How many of a ``foreach`` stage's runs go at a time, each in its "
                     "own process (progress is shown only at 1) (runs, >= 1); recipe stages only "
                     "(refused on a plugin stage)."),
    },
}


def is_pipeline(raw: dict) -> bool:
    return "stages" in raw


@dataclass
class Stage:
    name: str
    recipe: Path | None  # a QD recipe file, or None for a plugin stage
    component: str | None
    overrides: list[str]
    foreach: dict[str, list] | None  # KEY.PATH -> values, zipped
    inputs: dict[str, str]
    params: dict
    parallel: int

    def folders(self, out: Path) -> list[Path]:
        if self.foreach is None:
            return [out / self.name]
        return [out / self.name / name for name in self.folder_names()]

    def folder_names(self) -> list[str]:
        """The foreach runs' folder names: the first key's last part and each of its values."""
        key, values = next(iter(self.foreach.items()))
        return [f"{key.split('.')[-1]}{v}" for v in values]

    def items(self) -> list[dict | None]:
        """The overrides of each run: one KEY.PATH -> value mapping per foreach position."""
        if self.foreach is None:
            return [None]
        n = len(next(iter(self.foreach.values())))
        return [{k: v[i] for k, v in self.foreach.items()} for i in range(n)]


def load_pipeline(path: str | Path) -> tuple[str, list[Stage]]:
    """(name, stages) of a pipeline file, checked (RecipeError names file and key)."""
    path = Path(path)
    raw = read_yaml(path)
    unknown = [k for k in raw if k not in ("name", "description", "stages")]
    if unknown:
        raise RecipeError(f"{path}: unknown key {unknown[0]!r} (keys: name, description, stages)")
    if not isinstance(raw["stages"], list) or not raw["stages"]:
        raise RecipeError(f"{path}: stages: expected a non-empty list of stages")
    stages: list[Stage] = []
    for i, st in enumerate(raw["stages"]):
        where = f"{path}: stages[{i}]"
        if not isinstance(st, dict):
            raise RecipeError(f"{where}: expected a mapping, got {st!r}")
        bad = [k for k in st if k not in STAGE_KEYS]
        if bad:
            raise RecipeError(f"{where}: unknown key {bad[0]!r} (keys: {', '.join(sorted(STAGE_KEYS))})")
        name = check(st.get("name"), str, f"{where}.name")
        if ("recipe" in st) == ("stage" in st):
            raise RecipeError(f"{where}: give exactly one of 'recipe' or 'stage'")
        # keys the other kind of stage reads, refused rather than ignored
        misplaced = [k for k in (("set", "foreach", "parallel") if "stage" in st else ("params",)) if k in st]
        if misplaced:
            plugin = "stage" in st
            raise RecipeError(f"{where}.{misplaced[0]}: a {'plugin' if plugin else 'recipe'} stage does not "
                              f"read it (only a {'recipe' if plugin else 'plugin'} stage does); give its "
                              f"values in {'params:' if plugin else 'set:'}")
        inputs = check(st.get("inputs", {}), dict[str, str], f"{where}.inputs")
        for k, source in inputs.items():
            if not any(s.name == source for s in stages):
                raise RecipeError(f"{where}.inputs.{k}: {source!r} is not an earlier stage")
        recipe = None
        if "recipe" in st:
            recipe = (path.parent / check(st["recipe"], str, f"{where}.recipe")).resolve()
            if not recipe.exists():
                raise RecipeError(f"{where}.recipe: {recipe} does not exist")
        foreach = None
        if "foreach" in st:
            foreach = check(st["foreach"], dict[str, list[Any]], f"{where}.foreach")
            lengths = {len(v) for v in foreach.values()}
            if not foreach or len(lengths) != 1 or 0 in lengths:
                raise RecipeError(f"{where}.foreach: expected KEY.PATH: [values] entries, "
                                  f"non-empty and of one length (they are zipped)")
        parallel = check(st.get("parallel", 1), int, f"{where}.parallel")
        if parallel < 1:
            raise RecipeError(f"{where}.parallel: must be >= 1 (runs at a time), got {parallel}")
        stage = Stage(
            name=name, recipe=recipe, component=st.get("stage"),
            overrides=check(st.get("set", []), list[str], f"{where}.set"), foreach=foreach,
            inputs=inputs, params=check(st.get("params", {}), dict[str, Any], f"{where}.params"),
            parallel=parallel)
        if foreach is not None:  # each run's folder: one plain name, each its own
            key = next(iter(foreach))
            check_folder_names((f"{where}.foreach.{key}[{j}] (folder {n!r})", n)
                               for j, n in enumerate(stage.folder_names()))
        stages.append(stage)
    # each stage's folder: one plain name inside the output, its own, beside the pipeline's files
    check_folder_names(((f"{path}: stages[{i}].name", s.name) for i, s in enumerate(stages)),
                       reserved=(PIPELINE_FILE, MARKER))
    return check(raw.get("name", path.stem), str, f"{path}: name"), stages


def result_hash(folder: Path) -> str:
    """A hash of what a finished stage folder produced (its final container, or its stage hash)."""
    final = folder / "container.json"
    if final.exists():
        return json.loads(final.read_text())["npz_sha256"]
    return RunDir(folder).read_status()["stage_hash"]


def _stage_hash(payload: dict) -> str:
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()


def _recipe_for(pipeline: Path, stage: Stage, inputs: dict[str, Any], item: dict | None,
                check_inputs: bool = True, overrides: list[str] = ()) -> dict:
    """The resolved recipe of one of stage's runs (item: its foreach values); an error names the
    pipeline, the stage and the recipe file, and says when the stage's or the command line's
    settings, not the file, hold the bad value."""
    where = f"{pipeline}: stage {stage.name}"
    base = read_yaml(stage.recipe)
    raw = copy.deepcopy(base)
    for text in stage.overrides:
        try:
            apply_override(raw, *parse_override(text))
        except RecipeError as exc:
            raise RecipeError(f"{where}: set: {text}: {exc}") from None
    for k, v in (item or {}).items():
        apply_override(raw, *parse_override(f"{k}={json.dumps(v)}"))
    for text in overrides:
        try:
            apply_override(raw, *parse_override(text))
        except RecipeError as exc:
            raise RecipeError(f"--set {text}: {exc}") from None
    raw["inputs"] = {**(raw.get("inputs") or {}), **inputs}
    try:
        recipe = resolve(raw, check_inputs=check_inputs)
    except UserError as exc:
        base["inputs"] = {**(base.get("inputs") or {}), **inputs}
        try:
            resolve(base, check_inputs=check_inputs)  # the file alone, with the same inputs
            source = " (a value of the stage's set: or foreach, or of --set)"
        except UserError:
            source = ""
        raise type(exc)(f"{where}: {stage.recipe}{source}: {exc}") from None
    if recipe["name"] is None:
        recipe["name"] = stage.name if item is None else f"{stage.name}-{next(iter(item.values()))}"
    return recipe


def _run_one(args: tuple) -> str:
    """Run (or reuse, or resume, or extend) one recipe run; returns 'reused', 'resumed',
    'extended from generation 20 to 40' or 'ran' (with why, when it could not be extended).
    ``stored_digest``: the stage hash with the budget in the folder's recipe.yaml (None if
    there is none): equal to the stage hash the folder records, only the budget changed."""
    recipe, folder, digest, stored_digest, progress = args
    from qdframe.runs.run import NotContinued, continue_run, resume_run, start_run

    run = RunDir(folder)
    why = ""
    if run.status.exists():
        status = run.read_status()
        if status.get("stage_hash") == digest:
            if status.get("status") == "complete":
                return "reused"
            resume_run(folder, progress=progress, budget=recipe["budget"])
            return "resumed"
        if stored_digest is not None and status.get("stage_hash") == stored_digest:
            try:  # a complete run is extended from its final state, an interrupted one resumed
                return continue_run(folder, recipe["budget"], {"stage_hash": digest}, progress=progress)
            except NotContinued as exc:
                why = f" (not extended: {exc})"
    start_run(recipe, folder, overwrite=True, progress=progress, extra_status={"stage_hash": digest})
    return "ran" + why


def _stored_budget(folder: Path) -> dict | None:
    """The budget in a run folder's recipe.yaml, None if there is no readable one."""
    try:
        stored = RunDir(folder).read_recipe() if (folder / "recipe.yaml").exists() else None
    except UserError:
        return None
    return stored.get("budget") if isinstance(stored, dict) else None


def run_pipeline(path: str | Path, out: str | Path, *, overrides: list[str] = (), progress: bool = True,
                 overwrite: bool = False, until: str | None = None, log=print) -> Path:
    """Run every stage of the pipeline at path into out; returns out. overrides (KEY.PATH=YAML)
    apply to every recipe stage after its own ``set:`` (e.g. an executor for all of them).
    ``until`` names the last stage to run (the later ones are left for the next run, which
    reuses these). An existing out is continued only if it is this pipeline's (same name);
    ``overwrite`` replaces any other qdframe output there."""
    name, stages = load_pipeline(path)
    check_stage_inputs(path, stages)
    names = [s.name for s in stages]
    if until is not None and until not in names:
        raise RecipeError(f"{path}: --until {until}: no such stage (the stages: {', '.join(names)})")
    run = stages if until is None else stages[:names.index(until) + 1]
    description = read_yaml(Path(path)).get("description")
    out = Path(out)
    with OutputFolder(out, "pipeline", overwrite=overwrite, reuse=_pipeline_name(out) == name,
                      marker=False) as claim:
        if description:  # said up front: a paper-scale pipeline warns that it takes hours
            log(f"{name}: {' '.join(str(description).split())}")
        atomic_write_text(out / PIPELINE_FILE, json.dumps({"name": name, "stages": [
            {"name": s.name, "folders": [str(f.relative_to(out)) for f in s.folders(out)]} for s in stages]},
            indent=1), durable=False)
        _run_stages(path, name, run, out, overrides, progress, log, claim)
    return out


def _pipeline_name(out: Path) -> str | None:
    """The name in out's pipeline.json, None if there is none."""
    try:
        return json.loads((out / PIPELINE_FILE).read_text())["name"]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _run_stages(path, name: str, stages: list[Stage], out: Path, overrides, progress: bool, log,
                claim: OutputFolder) -> None:
    from qdframe.plugins import load_registry

    outputs: dict[str, list[Path]] = {}
    for stage in stages:
        folders = stage.folders(out)
        inputs = stage_inputs(stages, stage, {k: [str(p.resolve()) for p in v]
                                              for k, v in outputs.items()})
        input_hashes = {k: [result_hash(p) for p in outputs[src]] for k, src in stage.inputs.items()}
        if stage.recipe is not None:
            jobs = []
            for folder, item in zip(folders, stage.items()):
                recipe = _recipe_for(Path(path), stage, inputs, item, overrides=overrides)
                digest = _stage_hash({"recipe": recipe_hash(recipe), "budget": recipe["budget"],
                                      "inputs": input_hashes})
                stored = _stored_budget(folder)  # the stage hash were only the budget different
                stored_digest = None if stored is None else _stage_hash(
                    {"recipe": recipe_hash(recipe), "budget": stored, "inputs": input_hashes})
                jobs.append((recipe, folder, digest, stored_digest, progress and stage.parallel == 1))
            if stage.parallel > 1 and len(jobs) > 1:
                with mp.get_context("spawn").Pool(min(stage.parallel, len(jobs))) as pool:
                    results = pool.map(_run_one, jobs)
            else:
                results = [_run_one(job) for job in jobs]
        else:
            registry = load_registry()
            cls = registry.get("stage", stage.component, where=f"{path}: {stage.name}.stage")
            params = check_params(cls, stage.params, f"{path}: {stage.name}.params")
            component = make_stage(cls, params, path, stage.name)
            files = [Path(f) for f in getattr(component, "digest_files", lambda: [])()]
            contents = {_relative_name(f, Path(path)): hashlib.sha256(f.read_bytes()).hexdigest()
                        for f in files}
            digest = _stage_hash({"stage": stage.component, "params": params, "inputs": input_hashes,
                                  "files": contents})
            folder = folders[0]
            status = RunDir(folder).read_status() if RunDir(folder).status.exists() else {}
            if status.get("stage_hash") == digest and status.get("status") == "complete":
                results = ["reused"]
            else:
                folder.mkdir(parents=True, exist_ok=True)
                component.run(inputs, folder, progress=progress)
                atomic_write_text(RunDir(folder).status, json.dumps(
                    {"status": "complete", "stage": stage.component, "stage_hash": digest}, indent=1))
                results = ["ran"]
        outputs[stage.name] = folders
        claim.produced()  # a finished stage is kept whatever happens later
        log(f"{name}: stage {stage.name}: " + ", ".join(
            f"{f.relative_to(out)} {r}" for f, r in zip(folders, results)))


def _relative_name(file: Path, pipeline_file: Path) -> str:
    """A digest file's name relative to the pipeline file's folder (as a POSIX path), so a
    pipeline and its files moved together (a fresh clone elsewhere) keep their stage hashes."""
    return Path(os.path.relpath(file.resolve(), pipeline_file.resolve().parent)).as_posix()


def check_stage_inputs(path, stages: list[Stage]) -> None:
    """Each plugin stage's input names checked by its class's ``check_inputs``, if it has one."""
    from qdframe.plugins import load_registry

    registry = None
    for stage in stages:
        if stage.recipe is None:
            registry = registry or load_registry()
            cls = registry.get("stage", stage.component, where=f"{path}: {stage.name}.stage")
            if hasattr(cls, "check_inputs"):
                cls.check_inputs(dict(stage.inputs), f"{path}: {stage.name}.inputs")


def make_stage(cls: type, params: dict, pipeline_file: Path, name: str):
    """A plugin stage built from its checked params; a value it refuses is a RecipeError naming
    the stage's params."""
    try:
        return cls(**params, **stage_context(cls, pipeline_file))
    except (ValueError, TypeError) as exc:
        raise RecipeError(f"{pipeline_file}: {name}.params: {exc}") from None


def stage_context(cls: type, pipeline_file: Path) -> dict:
    """The context params a plugin stage class asks for: ``base_dir``, the pipeline file's folder."""
    wanted = getattr(cls, "context_params", ())
    return {"base_dir": Path(pipeline_file).resolve().parent} if "base_dir" in wanted else {}


def stage_inputs(stages: list[Stage], stage: Stage, outputs: dict[str, list[str]]) -> dict:
    """stage's inputs: NAME -> the source stage's folder, or its list of folders (foreach)."""
    by_name = {s.name: s for s in stages}
    return {k: outputs[src] if by_name[src].foreach is not None else outputs[src][0]
            for k, src in stage.inputs.items()}


def validate_pipeline(path: str | Path, overrides: list[str] = ()) -> list[str]:
    """Check a pipeline and every recipe in it (inputs of later stages are not yet there, so
    their existence is not checked); returns one line per stage."""
    from qdframe.recipes.build import build

    _, stages = load_pipeline(path)
    check_stage_inputs(path, stages)
    placeholders = {s.name: [f"<{s.name}/{f.name}>" for f in s.folders(Path("."))] for s in stages}
    lines = []
    for stage in stages:
        inputs = stage_inputs(stages, stage, placeholders)
        if stage.recipe is None:
            from qdframe.plugins import load_registry

            cls = load_registry().get("stage", stage.component, where=f"{path}: {stage.name}.stage")
            params = check_params(cls, stage.params, f"{path}: {stage.name}.params")
            component = make_stage(cls, params, path, stage.name)
            if hasattr(component, "digest_files"):
                component.digest_files()  # the files it names exist and can be read
        else:
            for item in stage.items():
                build(_recipe_for(Path(path), stage, inputs, item, check_inputs=False, overrides=overrides))
        lines.append(f"{stage.name}: ok")
    return lines
