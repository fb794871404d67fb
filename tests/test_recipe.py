from pathlib import Path

import pytest
import yaml

from qdframe.errors import RecipeError
from qdframe.recipes.recipe import load_recipe, recipe_hash
from qdframe.recipes.schema import check, describe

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
    from qdframe.recipes.build import build

    r = load_recipe(recipe(tmp_path, BASE.replace("[5, 5]", "[0, 5]")))
    with pytest.raises(RecipeError, match=r"container \(grid\): grid: every entry of shape"):
        build(r)


def test_selector_needing_an_unconfigured_score_is_refused(tmp_path):
    from qdframe.recipes.build import build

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
    from qdframe.recipes.build import build
    from qdframe.runs.pipeline import is_pipeline, validate_pipeline
    from qdframe.recipes.recipe import read_yaml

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


# --- every rule of recipes and overrides, in-process, with the exact messages -------------------
import sys  # noqa: E402

from qdframe.errors import UserError  # noqa: E402
from qdframe.recipes.recipe import TOP, apply_override, parse_override, read_yaml, resolve  # noqa: E402

RAW = {"task": {"type": "sphere", "dim": 4}, "container": {"type": "grid", "shape": [5, 5]},
       "selector": {"type": "uniform"}, "batch_size": 10, "budget": {"generations": 2}}


def raw(**changes):
    import copy

    out = copy.deepcopy(RAW)
    for k, v in changes.items():
        if v is None:
            out.pop(k, None)
        else:
            out[k] = v
    return out


def refused(message, **changes):
    with pytest.raises(RecipeError) as err:
        resolve(raw(**changes))
    assert str(err.value) == message, str(err.value)


def test_overrides_parse_once_at_the_first_equals_sign():
    assert parse_override("name=a=b") == (["name"], "a=b")
    assert parse_override(" container.shape =[5, 6]") == (["container", "shape"], [5, 6])
    for text in ("=3", "..=3"):
        with pytest.raises(RecipeError, match=rf"^--set {text!r}: empty key$"):
            parse_override(text)
    with pytest.raises(RecipeError, match=r"^--set 'seed=\[1': value is not valid YAML \(expected ',' or '\]', but got '<stream end>'\)$"):
        parse_override("seed=[1")
    with pytest.raises(RecipeError, match=r"^--set 'seed': expected KEY.PATH=VALUE$"):
        parse_override("seed")


def test_overrides_through_lists_and_past_them():
    r = raw(variation=[{"type": "polynomial", "rate": 0.1}])
    apply_override(r, ["variation", "0", "rate"], 0.3)
    apply_override(r, ["container", "shape", "1"], 9)
    assert r["variation"] == [{"type": "polynomial", "rate": 0.3}] and r["container"]["shape"] == [5, 9]
    apply_override(r, ["variation", "0"], {"type": "gaussian"})
    assert r["variation"] == [{"type": "gaussian"}]
    cases = [
        (["variation", "5", "rate"], "--set variation.5.rate: variation has 1 entries (indices 0 to 0), not 5"),
        (["variation", "1", "rate"], "--set variation.1.rate: variation has 1 entries (indices 0 to 0), not 1"),
        (["container", "shape", "2"], "--set container.shape.2: container.shape has 2 entries (indices 0 to 1), not 2"),
        (["variation", "first", "rate"], "--set variation.first.rate: variation is a list: 'first' must be an index"),
        (["batch_size", "x", "y"], "--set batch_size.x.y: batch_size is 10, not a mapping or a list"),
        (["batch_size", "x"], "--set batch_size.x: batch_size is 10, not a mapping"),
        (["budget", "generations", "x"], "--set budget.generations.x: budget.generations is 2, not a mapping"),
        (["budget", "generations", "x", "y"], "--set budget.generations.x.y: budget.generations is 2, not a mapping or a list"),
    ]
    for parts, message in cases:
        with pytest.raises(RecipeError) as err:
            apply_override(r, parts, 1)
        assert str(err.value) == message
    apply_override(r, ["new", "deep", "key"], 1)  # mappings are made on the way
    assert r["new"] == {"deep": {"key": 1}}


@pytest.fixture
def late_plugin(tmp_path, monkeypatch):
    """A plugin module of a recipe's own (``plugins:``) with a task whose parameter ``extra`` was
    added after runs were saved (hashed only when set off its default)."""
    (tmp_path / "qdtest_late.py").write_text(
        "import numpy as np\n"
        "from qdframe.plugins import hookimpl\n"
        "from qdframe.tasks import Sphere\n"
        "class Late(Sphere):\n"
        "    hashed_when_set = ('extra',)\n"
        "    def __init__(self, *, extra: float = 1.0):\n"
        "        super().__init__(dim=3)\n"
        "        self.extra = extra\n"
        "class Bare:  # an emitter not derived from qdframe's Emitter (no component_params)\n"
        "    def __init__(self, *, n: int = 1):\n"
        "        self.n = n\n"
        "@hookimpl\n"
        "def qdframe_register(registry):\n"
        "    registry.add('task', 'late_sphere', Late)\n"
        "    registry.add('emitter', 'bare', Bare)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "qdtest_late"
    sys.modules.pop("qdtest_late", None)


def test_a_new_type_keeps_only_the_keys_it_takes(late_plugin):
    """--set COMPONENT.type=OTHER (top-level or a variation entry) drops the keys OTHER does not
    accept; any other key, the same type, an unknown type or a non-string leaves the mapping."""
    r = raw(variation=[{"type": "polynomial", "eta": 15, "rate": 0.1}])
    apply_override(r, ["container", "type"], "cvt")
    assert r["container"] == {"type": "cvt"}  # cvt takes no shape
    apply_override(r, ["variation", "0", "type"], "gaussian")
    assert r["variation"] == [{"type": "gaussian", "rate": 0.1}]  # gaussian takes no eta
    r = raw()
    apply_override(r, ["container", "bounds"], "cvt")  # a value that names a type, on another key
    assert r["container"] == {"type": "grid", "shape": [5, 5], "bounds": "cvt"}
    for new in ("grid", "no_such_container", 7):
        r = raw()
        apply_override(r, ["container", "type"], new)
        assert r["container"] == {"type": new, "shape": [5, 5]}
    r = raw(budget={"type": "x", "generations": 2})  # not a component section
    apply_override(r, ["budget", "type"], "grid")
    assert r["budget"] == {"type": "grid", "generations": 2}
    r = raw(plugins=[late_plugin])
    apply_override(r, ["task", "type"], "late_sphere")  # a type of the recipe's own plugin module
    assert r["task"] == {"type": "late_sphere"}
    r = raw(zz={"type": "a", "k": 1})  # not a section: left to the recipe check
    apply_override(r, ["zz", "type"], "b")
    assert r["zz"] == {"type": "b", "k": 1}
    r = raw(selector=None, emitters=[{"type": "selection", "selector": {"type": "uniform"}}])
    apply_override(r, ["emitters", "0", "type"], "gaussian")  # an emitter entry is not a variation entry
    assert r["emitters"] == [{"type": "gaussian", "selector": {"type": "uniform"}}]


def test_late_parameters_of_a_recipe_plugin_are_hashed_only_when_set(late_plugin):
    base = raw(plugins=[late_plugin], task={"type": "late_sphere"})
    at_default = resolve(base)
    assert at_default["task"] == {"type": "late_sphere", "extra": 1.0}
    without = {**at_default, "task": {"type": "late_sphere"}}
    assert recipe_hash(at_default) == recipe_hash(without)
    assert recipe_hash(resolve({**base, "task": {"type": "late_sphere", "extra": 2.0}})) != recipe_hash(at_default)
    bare = resolve(raw(plugins=[late_plugin], selector=None, emitters=[{"type": "bare"}]))["emitters"]
    assert bare == [{"type": "bare", "n": 1, "share": 1.0, "batch": None}]


def test_files_that_are_not_recipes(tmp_path):
    import yaml as pyyaml

    cases = {"binary.yaml": b"seed: 1\n\xff\xfe", "empty.yaml": b"", "list.yaml": b"- a\n",
             "scalar.yaml": b"3\n", "broken.yaml": b"task: [1, 2\n", "control.yaml": b"seed: 1\x07\n"}
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)

    def message(name):
        with pytest.raises((RecipeError, UserError)) as err:
            read_yaml(tmp_path / name)
        return str(err.value)

    p = tmp_path
    assert message("binary.yaml") == f"{p / 'binary.yaml'}: not a text file (a recipe is UTF-8 YAML; byte 0xff at offset 8 is not text)"
    assert message("empty.yaml") == f"{p / 'empty.yaml'}: the file is empty (a recipe is a mapping of sections)"
    assert message("list.yaml") == f"{p / 'list.yaml'}: a recipe must be a mapping of sections, got list"
    assert message("scalar.yaml") == f"{p / 'scalar.yaml'}: a recipe must be a mapping of sections, got int"
    with pytest.raises(pyyaml.YAMLError) as scanner:
        pyyaml.safe_load("task: [1, 2\n")
    mark = scanner.value.problem_mark
    assert message("broken.yaml") == (f"{p / 'broken.yaml'}: not valid YAML at line {mark.line + 1}, column "
                                      f"{mark.column + 1}: {scanner.value.problem}")
    with pytest.raises(pyyaml.YAMLError) as reader:  # a reader error has no mark and no problem
        pyyaml.safe_load("seed: 1\x07\n")
    assert not hasattr(reader.value, "problem_mark")
    assert message("control.yaml") == f"{p / 'control.yaml'}: not valid YAML: {reader.value}"
    (tmp_path / "folder.yaml").mkdir()
    assert message("folder.yaml") == f"{p / 'folder.yaml'}: cannot read (Is a directory)"
    assert message("missing.yaml") == f"{p / 'missing.yaml'}: no such recipe file"
    (tmp_path / "utf8.yaml").write_text("name: café\n" + "".join(f"{k}: {v}\n" for k, v in RAW.items()),
                                        encoding="utf-8")
    assert read_yaml(tmp_path / "utf8.yaml")["name"] == "café"


def test_non_finite_numbers_are_named_where_they_are():
    refused("container.bounds[1][1]: expected a finite number, got inf",
            container={"type": "grid", "shape": [5, 5], "bounds": [[0, 1], [0, float("inf")]]})
    refused("outputs.qd_offset: expected a finite number, got nan", outputs={"qd_offset": float("nan")})


def test_components_and_sections_are_checked_with_their_key():
    from qdframe.plugins import load_registry

    r = resolve(raw(executor="serial"))  # a bare type name stands for {type: NAME}
    assert r["executor"]["type"] == "serial" and r["executor"] == resolve(raw())["executor"]
    refused("executor: expected a mapping with 'type', got 5", executor=5)
    names = ", ".join(load_registry().names("executor"))
    refused(f"executor: missing required key 'type' (the executor to use: {names})", executor={"workers": 2})
    refused("budget: expected a mapping, got 5", budget=5)
    refused("budget: unknown key 'gens' (keys: generations, evaluations)", budget={"generations": 2, "gens": 1, "x": 2})
    refused("budget.generations: expected an integer or null, got 'x'", budget={"generations": "x"})
    refused("plugins: expected a list of strings, got 'x'", plugins="x")
    refused("inputs: expected a mapping of names to a string or a list of strings, got 5", inputs=5)
    r = resolve(raw(checkpoint={"every": 0, "keep": 1, "min_seconds": 0}, outputs={"progress_every": 0},
                    budget={"generations": 0}, batch_size=1, init_size=0, seed=0, name="Xa.b-c_1"))
    assert (r["checkpoint"], r["outputs"]["progress_every"], r["budget"]) == (
        {"every": 0, "keep": 1, "min_seconds": 0.0}, 0.0, {"generations": 0, "evaluations": None})
    two = resolve(raw()), resolve(raw())
    two[0]["checkpoint"]["keep"] = 99  # defaults are copies, not shared
    assert resolve(raw())["checkpoint"]["keep"] == 2


def test_section_rules_and_their_messages():
    unknown = f"unknown key 'zzzzqq' (sections: {', '.join(TOP)})"
    with pytest.raises(RecipeError) as err:
        resolve({**raw(), "zzzzqq": 1})
    assert str(err.value) == unknown
    with pytest.raises(RecipeError) as err:
        resolve({**raw(), "seeds": 1})
    assert str(err.value) == f"unknown key 'seeds'; did you mean 'seed'? (sections: {', '.join(TOP)})"
    refused("missing required section 'batch_size'", batch_size=None)
    refused("give either 'selector' (and 'variation') or 'emitters'", selector=None)
    refused("give either 'selector' (and 'variation') or 'emitters'", emitters=[{"type": "cma_me"}])
    refused("variation: give the variation of a selection emitter inside its entry of 'emitters'",
            selector=None, emitters=[{"type": "cma_me"}], variation=[{"type": "gaussian"}])
    refused("emitters: give at least one emitter", selector=None, emitters=[])
    refused("scheduler: only with 'emitters' (the emitters read it)", scheduler={"type": "fixed"})
    refused("soft_archive: only with 'emitters' (the emitters read it)", soft_archive={"type": "grid", "shape": [2, 2]})
    refused("budget: give exactly one of 'generations' or 'evaluations'", budget={})
    refused("budget.generations: must be >= 0, got -1", budget={"generations": -1})
    refused("budget.evaluations: must be >= 1, got -5", budget={"evaluations": -5})
    refused("budget.evaluations: must be >= 1, got 0", budget={"evaluations": 0})
    refused("batch_size: must be >= 1, got 0", batch_size=0)
    refused("init_size: must be >= 0, got -1", init_size=-1)
    for key, value, low in (("seed", -1, 0), ("checkpoint.every", -1, 0), ("checkpoint.keep", 0, 1),
                            ("checkpoint.min_seconds", -1, 0), ("outputs.progress_every", -1, 0)):
        section, _, field = key.rpartition(".")
        change = {section: {field: value}} if section else {key: value}
        shown = float(value) if key in ("checkpoint.min_seconds", "outputs.progress_every") else value
        refused(f"{key}: must be >= {low}, got {shown}", **change)
    for name, why in (("", "must not be empty"), ("  ", "must not be empty"), (".", "must not be '.' or '..'"),
                      ("..", "must not be '.' or '..'"), ("a/b", "must not contain '/' or '\\'"),
                      ("a\\b", "must not contain '/' or '\\'"), (".hidden", "must not start with '.'"),
                      ("a\0b", "must not contain control characters (found '\\x00')"),
                      ("a\nb", "must not contain control characters (found '\\n')"), ("x" * 256, "must be at most 255 bytes long")):
        refused(f"name: {name!r} cannot name a folder: it {why}", name=name)
    refused("scheduler.type: unknown scheduler 'bandt'; did you mean 'bandit'? (known: bandit, fixed)",
            selector=None, emitters=[{"type": "cma_me"}], scheduler={"type": "bandt"})


def test_emitter_entries():
    def entries(*es, **kw):
        return resolve(raw(selector=None, emitters=list(es), **kw))["emitters"]

    plain_entry, weighted = entries({"type": "cma_me"}, {"type": "cma_me", "share": 2})
    assert (plain_entry["share"], plain_entry["batch"]) == (1.0, None)
    assert isinstance(weighted["share"], float) and weighted["share"] == 2.0
    small, one = entries({"type": "cma_me", "share": 0.001, "batch": 9}, {"type": "cma_me", "batch": 1}, batch_size=10)
    assert (small["share"], small["batch"], one["batch"]) == (0.001, 9, 1)
    sel, = entries({"type": "selection", "selector": {"type": "uniform"}, "variation": [{"type": "gaussian"}]})
    assert sel["selector"]["type"] == "uniform" and sel["variation"][0]["type"] == "gaussian"
    assert "sigma" in sel["variation"][0] and "share" not in sel["selector"]

    def bad(message, *es):
        with pytest.raises(RecipeError) as err:
            entries(*es)
        assert str(err.value) == message, str(err.value)

    bad("emitters[1]: expected a mapping with 'type', got 'cma_me'", {"type": "cma_me"}, "cma_me")
    bad("emitters[0].share: expected a number, got 'x'", {"type": "cma_me", "share": "x"})
    bad("emitters[0].batch: expected an integer or null, got 'x'", {"type": "cma_me", "batch": "x"})
    for extra, message in (({"share": 0}, "share: must be > 0 (a weight of the batch), got 0"),
                           ({"share": -1}, "share: must be > 0 (a weight of the batch), got -1"),
                           ({"share": 0, "batch": 3}, "share: must be > 0 (a weight of the batch), got 0"),
                           ({"batch": 0}, "batch: must be >= 1 (genomes per generation), got 0"),
                           ({"share": 2, "batch": -2}, "batch: must be >= 1 (genomes per generation), got -2")):
        bad(f"emitters[0].{message}", {"type": "cma_me", **extra})
    bad("emitters[0].variation[0].rate: expected a number, got 'high'",
        {"type": "selection", "selector": {"type": "uniform"}, "variation": [{"type": "polynomial", "rate": "high"}]})
    with pytest.raises(RecipeError, match=r"^emitters\[0\]\.selector\.type: unknown selector 'unifrom'; did you mean"):
        entries({"type": "selection", "selector": {"type": "unifrom"}})
    bad("emitters[0]: unknown key 'colour' (keys: sigma0, x0, ranker, selection, restart_after, statuses, bounds)",
        {"type": "cma_me", "colour": 1})


def test_recheck_checks_the_changed_task_parameters():
    r = resolve(raw(recheck={"task": {"dim": 6}}))
    assert r["recheck"] == {"task": {"dim": 6}}
    refused("recheck.task.dim: expected an integer, got 'x'", recheck={"task": {"dim": "x"}})
    refused("recheck: unknown key 'tsk' (keys: task)", recheck={"tsk": {}})


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    from qdframe.runs.run import start_run

    out = tmp_path_factory.mktemp("inputs") / "done"
    start_run(resolve(raw(budget={"generations": 0}, batch_size=2, name="done")), out, progress=False)
    return out


def test_inputs_are_checked_and_substituted(finished_run, tmp_path, monkeypatch):
    monkeypatch.chdir(finished_run.parent)
    task = {"type": "cube", "sources": ["${inputs.prev}"]}  # any task parameter may name an input
    r = resolve(raw(inputs={"prev": "done"}, init_from="${inputs.prev}"))
    assert r["inputs"] == {"prev": str(finished_run.resolve())} and r["init_from"] == str(finished_run.resolve())
    assert resolve(raw(init_from="done"))["init_from"] == str(finished_run.resolve())  # made absolute
    lists = resolve(raw(inputs={"prev": ["done", "done"]}), check_inputs=True)["inputs"]
    assert lists == {"prev": [str(finished_run.resolve())] * 2}
    with pytest.raises(UserError) as err:
        resolve(raw(inputs={"prev": "nowhere"}))  # checked unless told otherwise
    assert str(err.value) == "inputs.prev: nowhere does not exist"
    (tmp_path / "run.json").write_text('{"status": "running"}')
    with pytest.raises(UserError) as err:
        resolve(raw(init_from=str(tmp_path)))
    assert str(err.value).startswith(f"init_from: {tmp_path} is not a complete run (status: running)")
    r = resolve(raw(inputs={"prev": "done"}, task=task, plugins=["qdtest_tasks"]))
    assert r["task"]["sources"] == [str(finished_run.resolve())]
    unchecked = resolve(raw(inputs={"prev": "nowhere"}, init_from="${inputs.other}", plugins=["qdtest_tasks"],
                            task={"type": "cube", "sources": ["${inputs.prev}", "${inputs.gone}", "plain"]}),
                        check_inputs=False)
    assert unchecked["inputs"] == {"prev": "nowhere"} and unchecked["init_from"] == "<inputs.other>"
    assert unchecked["task"]["sources"] == ["nowhere", "<inputs.gone>", "plain"]
    for given, inputs, where in (({"task": {**task, "sources": ["${inputs.x}"]}}, {}, "task"),
                                 ({"task": {"type": "cube", "sources": "${inputs.x}"}}, {"prev": "done", "b": "done"}, "task"),
                                 ({"init_from": "${inputs.x}"}, {"prev": "done"}, "init_from")):
        with pytest.raises(RecipeError) as err:
            resolve(raw(inputs=inputs, plugins=["qdtest_tasks"], **given))
        listed = ", ".join(inputs) or "none"
        assert str(err.value) == (f"{where}: ${{inputs.x}} names no entry of 'inputs' (inputs: {listed}); give it "
                                  f"with --set 'inputs.x=...' or run the recipe as a pipeline stage")


# --- the schema: how annotations read and check --------------------------------------------------
import typing  # noqa: E402
from typing import Any, Literal  # noqa: E402

from qdframe.recipes.schema import Param, check_params, non_finite, params_of  # noqa: E402


def test_describe_reads_every_annotation():
    from pathlib import PurePath

    cases = [(Any, "any value"), (bool, "true or false"), (int, "an integer"), (float, "a number"),
             (str, "a string"), (type(None), "null"), (Literal["a", "b"], "one of 'a', 'b'"),
             (int | None, "an integer or null"), (typing.List, "a list"), (list[int], "a list of integers"),
             (list[float], "a list of numbers"), (list[str], "a list of strings"), (list[bool], "a list of booleans"),
             (list[list[int]], "a list of a list of integers"), (tuple[int, ...], "a list of integers"),
             (tuple[float, float], "a list of 2 (a number, a number)"), (tuple[int, str], "a list of 2 (an integer, a string)"),
             (tuple[int, str, float], "a list of 3 (an integer, a string, a number)"), (typing.Dict, "a mapping"),
             (dict[str, int], "a mapping of names to integers"), (dict[str, list[str]], "a mapping of names to a list of strings"),
             (PurePath, "PurePath"), ("Forward", "Forward")]
    for ann, words in cases:
        assert describe(ann) == words, ann
    assert Param("x", list[int], None, True).describe() == "a list of integers"


def test_params_of_reads_the_constructor():
    class Plain:
        context_params = ("genome_dim",)

        def __init__(self, *args, a, b=2, c: "NoSuchName" = 3, genome_dim: int = 0, **kw):  # noqa: F821
            pass

    class Typed:
        def __init__(self, *, n: int = 1, rate: float | None = None):
            pass

    class Bare:
        pass

    # unresolvable annotations: every parameter takes any value; required ones have no default
    assert params_of(Plain) == [Param("a", Any, None, True), Param("b", Any, 2, False), Param("c", Any, 3, False)]
    assert params_of(Typed) == [Param("n", int, 1, False), Param("rate", float | None, None, False)]
    assert params_of(Bare) == []
    with pytest.raises(RecipeError) as err:
        check_params(Bare, {"x": 1}, "w")
    assert str(err.value) == "w: unknown key 'x' (keys: none)"
    with pytest.raises(RecipeError) as err:
        check_params(Typed, {"rat": 1}, "w")
    assert str(err.value) == "w: unknown key 'rat'; did you mean 'rate'? (keys: n, rate)"
    with pytest.raises(RecipeError) as err:
        check_params(Plain, {}, "w")
    assert str(err.value) == "w: missing required key 'a' (any value)"
    assert check_params(Typed, {"n": "<inputs.x>"}, "w") == {"n": "<inputs.x>", "rate": None}  # a placeholder


def test_check_normalises_and_names_the_entry():
    def bad(value, ann, message):
        with pytest.raises(RecipeError) as err:
            check(value, ann, "w")
        assert str(err.value) == message

    bad(float("inf"), float, "w: expected a finite number, got inf")
    bad("x", int | None, "w: expected an integer or null, got 'x'")
    bad(float("inf"), float | None, "w: expected a number or null, got inf")
    assert check((1, 2), typing.List, "w") == [1, 2]  # a bare List (typing's, which has an origin)
    assert check([1], list[float], "w") == [1.0] and isinstance(check([1], list[float], "w")[0], float)
    bad([1, "a"], list[int], "w[1]: expected an integer, got 'a'")
    got = check([1, 2], tuple[float, ...], "w")
    assert got == (1.0, 2.0) and all(isinstance(v, float) for v in got)
    bad([1, 2, "x"], tuple[int, ...], "w[2]: expected an integer, got 'x'")
    assert check([1, "a"], tuple[int, str], "w") == (1, "a")
    bad([1, 2], tuple[int, str], "w[1]: expected a string, got 2")
    bad([1], tuple[float, float], "w: expected a list of 2 (a number, a number), got [1]")
    assert check({"a": 1}, dict[str, float], "w") == {"a": 1.0} and isinstance(check({"a": 1}, dict[str, float], "w")["a"], float)
    bad({"a": "x"}, dict[str, float], "w.a: expected a number, got 'x'")
    bad({1: 2}, dict[str, int], "w: expected a string, got 1")
    assert check({"a": [1]}, typing.Dict, "w") == {"a": [1]}
    bad(5, typing.Dict, "w: expected a mapping, got 5")
    assert non_finite(float("nan")) == "value" and non_finite({"a": [1.0, float("-inf")]}) == "a[1]"
