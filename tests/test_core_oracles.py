"""The core's small modules against independent oracles: the registry's lookups and its handling
of broken plugins (fake entry points), build's wiring (each component built from its recipe
entry), the task contract, the k-nearest neighbours (a brute force over all pairs), the benchmark
functions at points whose values are known by hand (sphere and Rastrigin optima and corners,
the planar arm's forward kinematics), YAML 1.2's exponent floats and the robot contract."""

from __future__ import annotations

import json
import math
import sys
import types
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml
from scipy import optimize

from qdframe import plugins, yamlfile
from qdframe.recipes.build import build, make, make_emitter, make_executor, qd_offset, task_context
from qdframe.errors import RecipeError, UserError
from qdframe.neighbours import build_tree, knn, knn_union, mean_knn_distance
from qdframe.plugins import KINDS, Broken, Registry, hookimpl, load_registry
from qdframe.recipes.recipe import load_recipe
from qdframe.task import Evaluation, Status, Task, TaskSpec
from qdframe.tasks.arm import PlanarArm
from qdframe.tasks.functions import Rastrigin, Sphere

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"


# -- the registry ------------------------------------------------------------------------------------
def test_add_get_names_and_entries():
    reg = Registry()
    for kind, name in (("task", "sphere"), ("task", "arm"), ("selector", "uniform"), ("container", "grid")):
        reg.add(kind, name, f"{kind}:{name}")
    assert reg.get("task", "arm") == "task:arm" and reg.names("task") == ["arm", "sphere"]
    assert [(e.kind, e.name, e.source) for e in reg.entries()] == [
        ("container", "grid", "?"), ("selector", "uniform", "?"), ("task", "arm", "?"), ("task", "sphere", "?")]
    assert reg.names("robot") == [] and reg.broken == []
    with pytest.raises(ValueError) as e:
        reg.add("robots", "x", object)
    assert str(e.value) == f"unknown component kind 'robots'; kinds are {', '.join(KINDS)}"
    assert KINDS == ("container", "score", "selector", "variation", "emitter", "scheduler", "task", "executor",
                     "robot", "planner", "adaptation", "stage", "command")
    with pytest.raises(ValueError) as e:
        reg.add("task", "arm", object)
    assert str(e.value) == "task 'arm' registered twice (by ? and ?)"
    reg.add("selector", "arm", "selector:arm")  # names are unique per kind only
    assert reg.get("selector", "arm") == "selector:arm"


def test_an_unknown_name_names_close_matches_what_is_known_and_broken_plugins():
    reg = Registry()
    for name in ("abcd1", "abcd2", "abcd3", "abcd4", "zz"):
        reg.add("task", name, name)
    with pytest.raises(RecipeError) as e:
        reg.get("task", "abcd", where="task.type")
    # difflib ratios: 2 * 4 / 9 for each abcdN, so the three largest names; zz shares nothing
    assert str(e.value) == ("task.type: unknown task 'abcd'; did you mean 'abcd4', 'abcd3', 'abcd2'? "
                            "(known: abcd1, abcd2, abcd3, abcd4, zz)")
    with pytest.raises(RecipeError) as e:
        reg.get("task", "qqq")
    assert str(e.value) == "unknown task 'qqq' (known: abcd1, abcd2, abcd3, abcd4, zz)"
    with pytest.raises(RecipeError) as e:
        reg.get("task", 5)  # a name that is not a string
    assert str(e.value) == "unknown task 5 (known: abcd1, abcd2, abcd3, abcd4, zz)"
    reg.add("selector", "ab", "ab")  # ratio 2 * 2 / 8 = 0.5: at the cutoff, proposed
    with pytest.raises(RecipeError) as e:
        reg.get("selector", "abcdef")
    assert str(e.value) == "unknown selector 'abcdef'; did you mean 'ab'? (known: ab)"
    reg.broken.extend([Broken("p1", "dist 1.0", "ImportError: no"), Broken("p2", "other 2", "ValueError: bad")])
    with pytest.raises(RecipeError) as e:
        reg.get("robot", "legs", where="robot")
    assert str(e.value) == ("robot: unknown robot 'legs' (known: none); the broken plugin 'p1' (distribution "
                            "dist 1.0) may provide it (ImportError: no); the broken plugin 'p2' (distribution "
                            "other 2) may provide it (ValueError: bad)")


def plugin_module(name: str, register=None, raises: Exception | None = None) -> types.ModuleType:
    """A plugin module whose hook calls register(registry), then raises ``raises`` if given."""
    module = types.ModuleType(name)

    @hookimpl
    def qdframe_register(registry):
        if register:
            register(registry)
        if raises is not None:
            raise raises

    module.qdframe_register = qdframe_register
    return module


class FakeEntryPoint:
    def __init__(self, name, module=None, error=None, dist=("fakedist", "1.2")):
        self.name, self.module, self.error = name, module, error
        self.dist = SimpleNamespace(name=dist[0], version=dist[1]) if dist else None

    def load(self):
        if self.error is not None:
            raise self.error
        return self.module


@pytest.fixture
def entry_points(monkeypatch):
    """Set the installed plugins' entry points; the registry cache and warnings start afresh."""
    monkeypatch.setattr(plugins, "_cache", {})
    monkeypatch.setattr(plugins, "_warned", set())
    found = []

    def fake(group):
        assert group == "qdframe.plugins"
        return list(found)

    monkeypatch.setattr(plugins.importlib.metadata, "entry_points", fake)
    return found


def test_installed_plugins_register_and_broken_ones_are_skipped_with_one_warning(entry_points, capsys):
    good = plugin_module("good", lambda r: (r.add("task", "t1", 1), r.add("selector", "s1", 2)))
    half = plugin_module("half", lambda r: r.add("task", "t2", 3), raises=RuntimeError("hook fails\nsecond line"))
    entry_points += [FakeEntryPoint("good", good), FakeEntryPoint("nodist", plugin_module("nd", lambda r: r.add(
        "task", "t3", 4)), dist=None), FakeEntryPoint("half", half, dist=("halfdist", "0.1")),
        FakeEntryPoint("missing", error=ImportError("no module named x"), dist=("gone", "9")),
        FakeEntryPoint("again", good)]  # a module already registered: once
    reg = load_registry()
    assert reg.get("task", "t1") == 1 and reg.get("selector", "s1") == 2 and reg.get("task", "t3") == 4
    assert reg.names("task") == ["t1", "t3"]  # t2 of the failing hook: not registered at all
    assert [(e.name, e.source) for e in reg.entries()] == [
        ("s1", "good (fakedist 1.2)"), ("t1", "good (fakedist 1.2)"), ("t3", "nodist (?)")]
    assert reg.broken == [Broken("missing", "gone 9", "ImportError: no module named x"),
                          Broken("half", "halfdist 0.1", "RuntimeError: hook fails")]
    err = capsys.readouterr().err.splitlines()
    assert err == ["qdframe: warning: plugin 'missing' (distribution gone 9) is broken and was skipped: "
                   "ImportError: no module named x",
                   "qdframe: warning: plugin 'half' (distribution halfdist 0.1) is broken and was skipped: "
                   "RuntimeError: hook fails"]
    assert load_registry() is reg  # cached, no second warning
    again = load_registry(refresh=True)
    assert again is not reg and again.names("task") == ["t1", "t3"]
    assert capsys.readouterr().err == ""  # one warning per plugin and process


def test_two_plugins_with_one_name_the_second_is_broken(entry_points):
    a = plugin_module("a", lambda r: r.add("task", "same", "a"))
    b = plugin_module("b", lambda r: (r.add("task", "other", "b0"), r.add("task", "same", "b")))
    entry_points += [FakeEntryPoint("a", a, dist=("da", "1")), FakeEntryPoint("b", b, dist=("db", "2"))]
    reg = load_registry()
    assert reg.get("task", "same") == "a" and reg.names("task") == ["same"]
    assert reg.broken == [Broken("b", "db 2", "ValueError: task 'same' registered twice (by a (da 1) and b (db 2))")]


def test_a_recipes_plugin_module_must_load_and_register(entry_points, monkeypatch):
    base = plugin_module("base", lambda r: r.add("task", "t", 0))
    entry_points.append(FakeEntryPoint("base", base))
    monkeypatch.setitem(sys.modules, "qd_extra_ok", plugin_module("qd_extra_ok", lambda r: r.add("task", "x", 5)))
    monkeypatch.setitem(sys.modules, "qd_extra_bad", plugin_module("qd_extra_bad", raises=KeyError("k")))
    monkeypatch.setitem(sys.modules, "qd_extra_plain", types.ModuleType("qd_extra_plain"))  # no hook
    reg = load_registry(("qd_extra_ok", "qd_extra_plain"))
    assert reg.names("task") == ["t", "x"]
    assert [e.source for e in reg.entries()] == ["fakedist 1.2".join(["base (", ")"]), "qd_extra_ok"]
    assert load_registry(("qd_extra_ok", "qd_extra_plain")) is reg and load_registry().names("task") == ["t"]
    with pytest.raises(RecipeError) as e:
        load_registry(("qd_extra_bad",))
    assert str(e.value) == "plugins: plugin module 'qd_extra_bad' failed to register its components: KeyError: 'k'"
    with pytest.raises(RecipeError) as e:
        load_registry(("qd_no_such_module_here",))
    assert str(e.value) == ("plugins: cannot import plugin module 'qd_no_such_module_here': ModuleNotFoundError: "
                            "No module named 'qd_no_such_module_here'")


def test_the_builtin_registry_knows_the_shipped_components():
    reg = load_registry()
    assert {"sphere", "rastrigin", "arm"} <= set(reg.names("task"))
    assert reg.get("task", "sphere") is Sphere and reg.get("task", "arm") is PlanarArm
    assert reg.get("task", "rastrigin") is Rastrigin


# -- build ------------------------------------------------------------------------------------------------
class Spy:
    """A component that keeps what it was built with."""

    context_params = ("genome_dim", "missing")

    def __init__(self, **kw):
        if kw.get("bad"):
            raise ValueError("bad is not allowed")
        if kw.get("wrong"):
            raise TypeError("wrong type")
        self.kw = kw


def test_make_passes_the_parameters_and_the_context():
    reg = Registry()
    reg.add("selector", "spy", Spy)
    built = make(reg, "selector", {"type": "spy", "a": 1, "b": "<inputs.prev>", "c": "<x"}, "selector",
                 {"genome_dim": 3, "descriptor_dim": 2})
    assert built.kw == {"a": 1, "c": "<x", "genome_dim": 3}  # placeholders dropped, only its context
    assert make(reg, "selector", {"type": "spy"}, "selector").kw == {}
    for key, text in (("bad", "bad is not allowed"), ("wrong", "wrong type")):
        with pytest.raises(RecipeError) as e:
            make(reg, "selector", {"type": "spy", key: True}, "emitters[0].selector")
        assert str(e.value) == f"emitters[0].selector (spy): {text}"
    with pytest.raises(RecipeError) as e:
        make(reg, "selector", {"type": "sly"}, "selector")
    assert str(e.value) == "selector.type: unknown selector 'sly'; did you mean 'spy'? (known: spy)"


def test_task_context_of_a_sphere():
    ctx = task_context(Sphere(dim=4, bound=2.0))
    assert ctx == {"genome_dim": 4, "descriptor_dim": 2, "genome_low": [-2.0] * 4, "genome_high": [2.0] * 4,
                   "descriptor_low": [-4.0, -4.0], "descriptor_high": [4.0, 4.0]}
    assert all(type(v) is int for v in (ctx["genome_dim"], ctx["descriptor_dim"]))
    assert all(type(x) is float for k in ("genome_low", "descriptor_high") for x in ctx[k])


def test_build_wires_each_component_from_its_recipe_entry():
    recipe = load_recipe(REPO / "recipes" / "ns-arm.yaml", ["task.dof=6", "batch_size=30", "init_size=40", "seed=7",
                                                            "population.size=50", "scores.novelty.k=4"])
    b = build(recipe)
    a = b.algorithm
    assert b.spec == TaskSpec("arm", {"dof": 6}, ()) and isinstance(b.task, PlanarArm) and b.task.genome_dim == 6
    assert b.qd_offset == -math.pi ** 2 and b.registry is load_registry(())
    assert type(a.container).__name__ == "Archive" and a.container.threshold == 0.03 and a.container.k == 15
    assert type(a.population).__name__ == "Population" and a.population.size == 50
    assert set(a.scores) == {"fitness", "novelty"} and a.scores["novelty"].k == 4
    assert type(a.selector).__name__ == "FromPopulation" and a.selector.score == "novelty" and a.selector.size == 2
    assert [type(v).__name__ for v in a.variation] == ["PolynomialMutation"] and a.variation[0].eta == 15
    assert a.soft_archive is None and (a.batch_size, a.init_size) == (30, 40)
    np.testing.assert_array_equal(a.low, np.full(6, -np.pi))
    np.testing.assert_array_equal(a.high, np.full(6, np.pi))
    same = build(recipe).algorithm  # the seed is the recipe's: same first genomes
    np.testing.assert_array_equal(a.ask(), same.ask())


def test_build_of_emitters_and_a_soft_archive():
    recipe = load_recipe(REPO / "recipes" / "cma-mae-sphere.yaml", ["task.dim=4", "batch_size=36"])
    recipe["emitters"] = recipe["emitters"][:2]
    recipe["emitters"][1] = {**recipe["emitters"][1], "type": "cma_mae", "sigma0": 0.25}
    a = build(recipe).algorithm
    assert a.emitter_names == ["e0_cma_mae", "e1_cma_mae"] and a.selector is None
    assert [e.sigma0 for e in a.emitters] == [0.5, 0.25]
    np.testing.assert_array_equal(a.emitters[0].low, np.full(4, -5.12))
    assert type(a.scheduler).__name__ == "Fixed" and a.scheduler.batch_size == 36 and list(a.scheduler.shares) == [1.0, 1.0]
    assert a.soft_archive.learning_rate == 0.01 and a.soft_archive.shape == (100, 100)
    assert a.container.learning_rate == 1.0
    np.testing.assert_array_equal(a.container.low, [-10.24, -10.24])  # null bounds: the task's range


def test_build_refusals_name_the_key():
    def refused(*sets, recipe=QUICK):
        with pytest.raises(RecipeError) as e:
            build(load_recipe(recipe, list(sets)))
        return str(e.value)

    assert refused("container.shape=[2, 2, 2]", "container.bounds=[[0, 1], [0, 1], [0, 1]]") == (
        "container (grid): is 3-dimensional but task sphere has 2-dimensional descriptors")
    assert refused("container.shape=[5, 5, 5]").endswith(" (task sphere, descriptor dimension 2)")
    assert refused("container.shape=[5, 5, 5]").startswith("container (grid): ")
    assert refused("container.shape=[100000, 100000]") == (
        "container (grid): too large to hold in this machine's memory (shape: [100000, 100000], bounds: None, "
        "out_of_bounds: clip, learning_rate: 1.0, threshold_min: None)")
    assert refused("outputs.qd_offset=1").startswith(
        "outputs.qd_offset: 1.0 is above task sphere's lowest fitness 0.0: QD scores could fall")


def test_build_refusals_of_the_loop_and_the_executor():
    """The loop's own refusals name the selector, or the emitter (already in the message); an
    executor's parameters are checked when the recipe is built, before any run."""
    def refused(recipe):
        with pytest.raises(RecipeError) as e:
            build(recipe)
        return str(e.value)

    ns = load_recipe(REPO / "recipes" / "ns-arm.yaml")
    assert refused({**ns, "scores": {}}) == "selector: selector needs score(s) ['novelty'] that are not configured"
    assert refused({**ns, "population": None}) == "selector: selector draws from the population, but none is configured"
    me = load_recipe(REPO / "recipes" / "me-map-elites-arm.yaml")
    me["emitters"][0]["selector"] = {"type": "from_population", "score": "fitness", "size": 2}
    assert refused(me) == "emitters[0]: selector draws from the population, but none is configured"
    quick = load_recipe(QUICK)
    assert refused({**quick, "executor": {"type": "serial", "bogus": 1}}) == (
        "executor (serial): SerialExecutor.__init__() got an unexpected keyword argument 'bogus'")
    high = load_recipe(QUICK, ["outputs.qd_offset=1"])
    assert build(high, check_offset=False).qd_offset == 1.0  # a resumed run keeps the offset it saved


def test_emitter_batches_reach_the_scheduler():
    recipe = load_recipe(REPO / "recipes" / "cma-mae-sphere.yaml", ["task.dim=4", "batch_size=36"])
    recipe["emitters"] = [{**recipe["emitters"][0], "batch": 12, "share": 1.0},
                          {**recipe["emitters"][1], "batch": 24, "share": 3.0}]
    scheduler = build(recipe).algorithm.scheduler
    assert scheduler.fixed.tolist() == [12, 24] and scheduler.shares.tolist() == [1.0, 3.0]


def test_a_container_that_declares_no_dimension_is_taken_as_the_tasks():
    from qdframe.recipes.build import _container

    class Loose:
        def __init__(self, **kw):
            self.kw = kw

    reg = Registry()
    reg.add("container", "loose", Loose)
    task = Sphere(dim=4)
    recipe = {"container": {"type": "loose", "size": 3}, "task": {"type": "sphere"}}
    assert _container(reg, recipe, "container", task, {}).kw == {"size": 3}


def test_qd_offset_rules():
    arm = PlanarArm(dof=3)
    recipe = {"outputs": {"qd_offset": None}, "task": {"type": "arm"}}
    assert qd_offset(recipe, arm) == -math.pi ** 2
    recipe["outputs"]["qd_offset"] = -20.0
    assert qd_offset(recipe, arm) == -20.0 and qd_offset(recipe, arm, check=False) == -20.0
    recipe["outputs"]["qd_offset"] = -math.pi ** 2  # equal to the lowest fitness: fine
    assert qd_offset(recipe, arm) == -math.pi ** 2
    recipe["outputs"]["qd_offset"] = 0.5
    with pytest.raises(RecipeError) as e:
        qd_offset(recipe, arm)
    assert str(e.value) == (f"outputs.qd_offset: 0.5 is above task arm's lowest fitness {-math.pi ** 2}: QD scores "
                            "could fall as elites are added; leave it out (default) or lower it")
    assert qd_offset(recipe, arm, check=False) == 0.5  # a resumed run keeps what it saved
    bare = Task()
    recipe = {"outputs": {"qd_offset": None}, "task": {"type": "bare"}}
    with pytest.raises(RecipeError) as e:
        qd_offset(recipe, bare)
    assert str(e.value) == ("outputs.qd_offset: task bare declares no lowest fitness (fitness_low); set "
                            "outputs.qd_offset to a value no fitness goes below")
    assert qd_offset(recipe, bare, check=False) == 0.0 and type(qd_offset(recipe, bare, check=False)) is float
    recipe["outputs"]["qd_offset"] = 3
    assert qd_offset(recipe, bare) == 3.0 and type(qd_offset(recipe, bare)) is float


def test_make_emitter_and_executor():
    reg = load_registry()
    ctx = task_context(Sphere(dim=4, bound=1.0))
    entry = {"type": "selection", "selector": {"type": "uniform"}, "variation": [{"type": "gaussian", "sigma": 0.3}],
             "share": 1.0, "batch": None}
    try:
        emitter = make_emitter(reg, entry, "emitters[0]", ctx)
    except RecipeError as exc:  # the selection emitter's parameter names, whatever they are
        pytest.fail(str(exc))
    assert type(emitter).__name__ == "SelectionEmitter" or hasattr(emitter, "variation")
    with pytest.raises(RecipeError) as e:
        make_emitter(reg, {**entry, "type": "selektion"}, "emitters[2]", ctx)
    assert str(e.value).startswith("emitters[2].type: unknown emitter 'selektion'; did you mean 'selection'?")
    with pytest.raises(RecipeError) as e:
        make_emitter(reg, {**entry, "variation": [{"type": "gaussian", "sigma": 0.3}, {"type": "gausian"}]},
                     "emitters[0]", ctx)
    assert str(e.value).startswith("emitters[0].variation[1].type: unknown variation 'gausian'")
    recipe = load_recipe(QUICK, ["executor.type=serial", "executor.retries=4"])
    ex = make_executor(recipe)
    assert type(ex).__name__ == "SerialExecutor" or ex.retries == 4


# -- the task contract -------------------------------------------------------------------------------
def test_evaluation_shapes_defaults_and_concatenation():
    ev = Evaluation([[1.0], [2.0], [3.0]], [1, 2, 3, 4, 5, 6], extras={"yaw": [0.1, 0.2, 0.3]})
    assert ev.fitness.shape == (3,) and ev.descriptors.tolist() == [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]
    assert ev.descriptors.dtype == float and ev.valid.tolist() == [True] * 3 and len(ev) == 3
    assert ev.extras["yaw"].tolist() == [0.1, 0.2, 0.3]
    other = Evaluation([4.0], [[7.0, 8.0]], valid=[0], extras={"yaw": [0.4]})
    both = Evaluation.concatenate([ev, other])
    assert both.fitness.tolist() == [1.0, 2.0, 3.0, 4.0] and both.valid.tolist() == [True, True, True, False]
    assert both.descriptors.tolist()[-1] == [7.0, 8.0] and both.extras["yaw"].tolist() == [0.1, 0.2, 0.3, 0.4]
    with pytest.raises(ValueError) as e:
        Evaluation([1.0, 2.0], [[0.0], [1.0]], extras={"pose": np.zeros((3, 2))})
    assert str(e.value) == "extra 'pose' has shape (3, 2), expected (2, ...)"
    assert [int(s) for s in Status] == [0, 1, 2] and [s.name for s in Status] == ["OK", "INVALID", "FAILED"]


def test_task_defaults_and_spec():
    t = Task()
    assert t.setup() is None and t.close() is None and t.fitness_low is None and t.fitness_name == "fitness"
    with pytest.raises(NotImplementedError):
        t.evaluate(np.zeros((1, 1)), np.zeros(1, dtype=np.uint64))
    task = TaskSpec("sphere", {"dim": 6, "bound": 2.0}).build()
    assert isinstance(task, Sphere) and task.genome_dim == 6 and task.bound == 2.0
    with pytest.raises(RecipeError, match="unknown task 'sphre'"):
        TaskSpec("sphre", {}).build()
    cube = TaskSpec("cube", {"sources": ["a"]}, ("qdtest_tasks",)).build()  # a recipe's plugin module
    assert type(cube).__name__ == "Cube" and cube.sources == ["a"]


# -- neighbours ---------------------------------------------------------------------------------------
def brute_knn(queries, reference, k, self_index=None):
    """All pairwise distances, the query's own entry left out, sorted by (distance, index)."""
    out_d, out_i = [], []
    for q, point in enumerate(queries):
        pairs = sorted((float(np.linalg.norm(point - r)), j) for j, r in enumerate(reference)
                       if self_index is None or j != self_index[q])
        pairs = pairs[:k] + [(np.inf, -1)] * (k - len(pairs[:k]))
        out_d.append([d for d, _ in pairs])
        out_i.append([j for _, j in pairs])
    return np.array(out_d), np.array(out_i)


@pytest.mark.parametrize("k", [1, 3, 7, 12])
def test_knn_against_all_pairwise_distances(k):
    rng = np.random.default_rng(k)
    reference = rng.uniform(0, 1, (9, 2))
    queries = rng.uniform(0, 1, (5, 2))
    d, i = knn(queries, reference, k)
    bd, bi = brute_knn(queries, reference, k)
    assert d.shape == i.shape == (5, k) and i.dtype == np.int64
    np.testing.assert_allclose(d, bd, rtol=1e-12)
    np.testing.assert_array_equal(i, bi)
    d2, i2 = knn(queries, build_tree(reference), k)  # a tree given instead of the points
    np.testing.assert_array_equal(i2, bi)
    np.testing.assert_allclose(d2, bd, rtol=1e-12)


@pytest.mark.parametrize("k", [1, 2, 4, 6])
def test_knn_leaves_out_each_query_itself_but_not_its_duplicate(k):
    """Members 0 and 2 are one point: member 0's nearest is member 2 at 0, never itself; a query
    that is no member (self index -1) keeps every member as a neighbour, however few."""
    reference = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [3.0, 4.0], [1.0, 1.0]])
    self_index = np.array([0, 3, -1, 4])
    queries = reference[[0, 3, 2, 4]] + [[0, 0], [0, 0], [0.1, 0], [0, 0]]
    d, i = knn(queries, reference, k, self_index)
    bd, _ = brute_knn(queries, reference, k, self_index)
    assert d.shape == i.shape == (4, k)
    np.testing.assert_allclose(d, bd, rtol=1e-12)  # distances in order, inf where none is left
    for q in range(4):  # each index is a different member at its distance, never the query's own
        found = i[q][np.isfinite(d[q])]
        assert len(set(found.tolist())) == len(found) and self_index[q] not in found
        np.testing.assert_allclose(np.linalg.norm(reference[found] - queries[q], axis=1), d[q][np.isfinite(d[q])])
        assert (i[q][~np.isfinite(d[q])] == -1).all()
    assert d[0, 0] == 0.0 and i[0, 0] == 2
    assert np.isfinite(d[2]).sum() == min(k, 5) and np.isfinite(d[0]).sum() == min(k, 4)


def test_many_neighbours_stay_sorted_when_a_query_leaves_itself_out():
    rng = np.random.default_rng(11)
    points = rng.uniform(0, 1, (60, 3))
    self_index = np.arange(0, 60, 3)
    d, i = knn(points[self_index], points, 40, self_index)
    bd, _ = brute_knn(points[self_index], points, 40, self_index)
    np.testing.assert_allclose(d, bd, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(points[i] - points[self_index][:, None], axis=2), d, rtol=1e-12)


def test_a_query_that_is_no_member_keeps_all_of_few_neighbours():
    """Two members, k = 5: the outside query's novelty is the mean of both distances (1 and 3),
    a member's is the distance to the other one."""
    reference = np.array([[1.0, 0.0], [3.0, 0.0]])
    d, i = knn(np.array([[0.0, 0.0], [1.0, 0.0]]), reference, 5, np.array([-1, 0]))
    assert d.tolist() == [[1.0, 3.0] + [np.inf] * 3, [2.0] + [np.inf] * 4]
    assert i.tolist() == [[0, 1, -1, -1, -1], [1, -1, -1, -1, -1]]
    assert mean_knn_distance(d).tolist() == [2.0, 2.0]


def test_knn_of_nothing_and_with_too_few_points():
    d, i = knn(np.zeros((2, 2)), np.zeros((0, 2)), 3)
    assert d.tolist() == [[np.inf] * 3] * 2 and i.tolist() == [[-1] * 3] * 2 and i.dtype == np.int64
    d, i = knn(np.zeros((0, 2)), np.ones((4, 2)), 2)
    assert d.shape == (0, 2) and i.shape == (0, 2)
    d, i = knn(np.zeros((1, 2)), np.ones((4, 2)), 0)
    assert d.shape == (1, 0)
    d, i = knn(np.array([[0.0, 0.0]]), np.array([[0.0, 0.0], [3.0, 4.0]]), 3, np.array([0]))
    assert d.tolist() == [[5.0, np.inf, np.inf]] and i.tolist() == [[1, -1, -1]]


def test_mean_knn_distance_is_the_mean_of_the_finite_ones():
    dist = np.array([[1.0, 2.0, 6.0], [4.0, np.inf, np.inf], [np.inf, np.inf, np.inf]])
    assert mean_knn_distance(dist).tolist() == [3.0, 4.0, 0.0]
    assert mean_knn_distance(dist, empty=-1.5).tolist() == [3.0, 4.0, -1.5]


def test_knn_union_of_two_containers_against_a_brute_force():
    from qdframe.containers import Population
    from qdframe.individuals import Individuals

    def population(points, fitness, ids):
        p = Population(size=len(points), genome_dim=1, descriptor_dim=2)
        p.add(Individuals(np.zeros((len(points), 1)), np.asarray(points, float), np.asarray(fitness, float),
                          np.asarray(ids), -np.ones(len(points), dtype=np.int64)))
        return p

    a = population([[0, 0], [1, 0], [5, 5]], [1.0, 2.0, 3.0], [0, 1, 2])
    b = population([[0, 0.5], [2, 0], [0, 0]], [10.0, 20.0, 30.0], [7, 8, 0])  # id 0 again: the query itself
    queries, ids = np.array([[0.0, 0.0], [4.0, 4.0]]), np.array([0, 99])
    members = [([0, 0], 1.0, 0), ([1, 0], 2.0, 1), ([5, 5], 3.0, 2), ([0, 0.5], 10.0, 7), ([2, 0], 20.0, 8),
               ([0, 0], 30.0, 0)]
    for k in (1, 2, 4):
        d, f = knn_union(queries, ids, [a, b], k)
        for q in range(2):
            pairs = sorted((float(np.hypot(*(np.array(p) - queries[q]))), fit) for p, fit, i in members if i != ids[q])
            assert d[q].tolist() == pytest.approx([p[0] for p in pairs[:k]])
            assert sorted(f[q].tolist()) == sorted(p[1] for p in pairs[:k])
    # equidistant members of two containers: in the containers' order, whatever the sort
    ring = [[r, 0.0] for r in range(1, 11)]
    first, second = population(ring, np.arange(10.0), np.arange(100, 110)), \
        population(ring, np.arange(10.0) + 0.5, np.arange(200, 210))
    d, f = knn_union(np.zeros((1, 2)), np.array([-5]), [first, second], 10)
    assert d[0].tolist() == [1, 1, 2, 2, 3, 3, 4, 4, 5, 5] and f[0].tolist() == [0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5]
    d, f = knn_union(queries, ids, [a], 3)
    assert d[0].tolist() == [1.0, math.hypot(5, 5), np.inf] and f[0].tolist()[:2] == [2.0, 3.0] and np.isnan(f[0, 2])


# -- the benchmark functions ----------------------------------------------------------------------------
@pytest.mark.parametrize("cls", [Sphere, Rastrigin])
def test_the_optimum_scores_100_and_the_sphere_corner_0(cls):
    task = cls(dim=6, bound=5.12)
    best = np.full((1, 6), 0.4 * 5.12)
    ev = task.evaluate(best, np.zeros(1, dtype=np.uint64))
    assert ev.fitness[0] == pytest.approx(100.0, abs=1e-12)
    np.testing.assert_allclose(ev.descriptors, [[3 * 2.048, 3 * 2.048]], rtol=1e-12)
    assert task.genome_dim == 6 and task.descriptor_dim == 2 and task.shift == pytest.approx(2.048)
    np.testing.assert_array_equal(task.genome_low, np.full(6, -5.12))
    np.testing.assert_array_equal(task.genome_high, np.full(6, 5.12))
    np.testing.assert_allclose(task.descriptor_low, [-15.36, -15.36])
    np.testing.assert_allclose(task.descriptor_high, [15.36, 15.36])


def test_sphere_values_by_hand():
    """dim 4, bound 1, shift 0.4: f(x) = sum (x - 0.4)^2, 100 at the shift, 0 at the corner -1
    (f = 4 * 1.96 = 7.84); the origin: f = 0.64, fitness 100 * (7.84 - 0.64) / 7.84."""
    task = Sphere(dim=4, bound=1.0)
    x = np.array([[0.0] * 4, [-1.0] * 4, [1.0, -1.0, 0.4, 0.4]])
    ev = task.evaluate(x, np.zeros(3, dtype=np.uint64))
    np.testing.assert_allclose(ev.fitness, [100 * 7.2 / 7.84, 0.0, 100 * (7.84 - 0.36 - 1.96) / 7.84], atol=1e-12)
    assert task.fitness_low == 0.0 and task.raw_max() == pytest.approx(7.84, rel=1e-12)
    np.testing.assert_allclose(ev.descriptors, [[0.0, 0.0], [-2.0, -2.0], [0.0, 0.8]], atol=1e-12)


def test_defaults_as_docs_recipes_md_gives_them():
    """docs/recipes.md: 100 values in [-5.12, 5.12], descriptors in [-256, 256], lowest fitness 0
    (sphere) and -10.6513 (Rastrigin); the sphere's is 0 exactly wherever rounding would put the
    computed value a hair above it (dim 12)."""
    for cls, low in ((Sphere, 0.0), (Rastrigin, -10.6513)):
        task = cls()
        assert task.genome_dim == 100 and task.bound == 5.12 and task.genome_low.tolist() == [-5.12] * 100
        assert task.descriptor_low.tolist() == [-256.0, -256.0] and task.descriptor_high.tolist() == [256.0, 256.0]
        assert round(task.fitness_low, 4) == low
        assert task.descriptor_names == ("sum of the clipped first half of x", "sum of the clipped second half")
        assert task.fitness_name == "fitness (0-100, 100 at the optimum)"
    assert Sphere(dim=12, bound=1.0).fitness_low == 0.0 and Sphere(dim=15, bound=0.3).fitness_low == 0.0


def test_descriptors_clip_each_coordinate_beyond_the_bound():
    """A coordinate beyond the bound counts as bound / x (pyribs's clipping), inside it as x."""
    task = Sphere(dim=4, bound=2.0)
    x = np.array([[4.0, -8.0, 2.0, -2.0], [1.0, 0.5, 3.0, -0.25]])
    ev = task.evaluate(x, np.zeros(2, dtype=np.uint64))
    np.testing.assert_allclose(ev.descriptors, [[2 / 4 + 2 / -8, 2.0 - 2.0], [1.5, 2 / 3 - 0.25]], rtol=1e-12)


def test_odd_dimensions_range_each_descriptor_over_its_own_coordinates():
    """dim 5, bound 1: the first descriptor sums 2 coordinates (range [-2, 2]), the second 3
    ([-3, 3]); the corners (1, ..., 1) and (-1, ..., -1) are the ends of both ranges."""
    task = Sphere(dim=5, bound=1.0)
    assert task.descriptor_low.tolist() == [-2.0, -3.0] and task.descriptor_high.tolist() == [2.0, 3.0]
    ev = task.evaluate(np.array([[1.0] * 5, [-1.0] * 5]), np.zeros(2, dtype=np.uint64))
    assert ev.descriptors.tolist() == [[2.0, 3.0], [-2.0, -3.0]]
    assert Rastrigin(dim=7, bound=2.0).descriptor_high.tolist() == [6.0, 8.0]


def test_rastrigin_values_and_its_lowest_fitness():
    """f(x) = 10 d + sum(z^2 - 10 cos(2 pi z)), z = x - shift; its largest value over the box is
    d times the 1-D function's largest over [-bound - shift, bound - shift], found here with scipy
    from every local maximum; the lowest fitness is 100 (f_corner - f_max) / f_corner."""
    task = Rastrigin(dim=4, bound=5.12)
    g = lambda z: 10 + z * z - 10 * np.cos(2 * np.pi * z)  # noqa: E731
    z = np.array([[0.0, 0.5, -1.0, 2.0]]) - 2.048 + 2.048  # x - shift with x = shift + z
    ev = task.evaluate(z + 2.048, np.zeros(1, dtype=np.uint64))
    corner = 4 * g(-5.12 - 2.048)
    f = sum(g(v) for v in (0.0, 0.5, -1.0, 2.0))
    assert ev.fitness[0] == pytest.approx(100 * (corner - f) / corner, rel=1e-12)
    lo, hi = -5.12 - 2.048, 5.12 - 2.048
    peaks = [optimize.minimize_scalar(lambda v: -g(v), bounds=(max(lo, c - 0.5), min(hi, c + 0.5)), method="bounded",
                                      options={"xatol": 1e-12}) for c in np.arange(-7.5, 3.6, 1.0)]
    top = max([-p.fun for p in peaks] + [g(lo), g(hi)])
    exact = 100 * (corner - 4 * top) / corner
    assert exact < 0 and task.fitness_low == pytest.approx(exact, abs=1e-4) and task.fitness_low <= exact
    assert task.raw_max() >= 4 * top


def test_dim_below_two_is_refused():
    for cls in (Sphere, Rastrigin):
        with pytest.raises(ValueError) as e:
            cls(dim=1)
        assert str(e.value) == "dim must be >= 2, got 1"
    assert Sphere(dim=2).genome_dim == 2


# -- the planar arm ---------------------------------------------------------------------------------
def test_arm_forward_kinematics_by_hand():
    """Links of 1 / dof: two joints at (pi/2, -pi/2) reach (0.5, 0.5) (up, then right); three at
    (0, pi/2, pi/2): (1/3, 0) + (0, 1/3) + (-1/3, 0) = (0, 1/3); straight: (1, 0)."""
    two = PlanarArm(dof=2).evaluate(np.array([[np.pi / 2, -np.pi / 2], [0.0, 0.0]]), np.zeros(2))
    np.testing.assert_allclose(two.descriptors, [[0.5, 0.5], [1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(two.fitness, [-(np.pi / 2) ** 2, 0.0], rtol=1e-12)
    three = PlanarArm(dof=3).evaluate(np.array([[0.0, np.pi / 2, np.pi / 2], [np.pi, 0.0, 0.0]]), np.zeros(2))
    np.testing.assert_allclose(three.descriptors, [[0.0, 1 / 3], [-1.0, 0.0]], atol=1e-15)
    q = np.array([0.0, np.pi / 2, np.pi / 2])
    assert three.fitness[0] == pytest.approx(-np.mean((q - q.mean()) ** 2), rel=1e-12)
    assert three.fitness[1] == pytest.approx(-(np.pi ** 2) * 2 / 9, rel=1e-12)


def test_arm_ranges_and_refusal():
    arm = PlanarArm(dof=5)
    assert arm.genome_dim == 5 and arm.descriptor_dim == 2 and arm.fitness_low == -np.pi ** 2
    np.testing.assert_array_equal(arm.genome_low, np.full(5, -np.pi))
    np.testing.assert_array_equal(arm.genome_high, np.full(5, np.pi))
    assert arm.descriptor_low.tolist() == [-1.0, -1.0] and arm.descriptor_high.tolist() == [1.0, 1.0]
    assert arm.descriptor_names == ("end-effector x (m)", "end-effector y (m)")
    assert arm.fitness_name == "-variance of the joint angles (rad^2)"
    # half the joints at -pi, half at pi: the largest variance, pi^2
    assert PlanarArm(dof=4).evaluate(np.array([[-np.pi, np.pi, -np.pi, np.pi]]), np.zeros(1)).fitness[0] == \
        pytest.approx(-np.pi ** 2, rel=1e-12)
    np.testing.assert_allclose(PlanarArm(dof=1).evaluate(np.array([[np.pi / 2]]), np.zeros(1)).descriptors,
                               [[0.0, 1.0]], atol=1e-15)
    with pytest.raises(ValueError) as e:
        PlanarArm(dof=0)
    assert str(e.value) == "dof must be >= 1, got 0"


# -- YAML 1.2 floats --------------------------------------------------------------------------------
@pytest.mark.parametrize("text, value", [
    ("1e3", 1000.0), ("1E3", 1000.0), ("1e-3", 0.001), ("5E+6", 5e6), ("-1e+2", -100.0), ("+2e2", 200.0),
    ("0e0", 0.0), ("6.02e23", 6.02e23), ("1.e3", 1000.0), (".5e3", 500.0), ("-.5e-1", -0.05), ("+.25E2", 25.0),
    ("2e10", 2e10), ("3e-05", 3e-05), ("4e1", 40.0), ("7e0", 7.0), ("8e2", 800.0), ("9e1", 90.0),
    ("1_000e-3", 1.0)])
def test_exponent_floats_are_numbers(text, value):
    """YAML 1.2 core schema floats with an exponent and no dot (1e3), which YAML 1.1 reads as
    strings; every first character a number may start with."""
    got = yamlfile.load(f"v: {text}")["v"]
    assert type(got) is float and got == pytest.approx(value, rel=1e-15)
    assert yamlfile.load(f"[{text}]") == [got] and yamlfile.load(text) == got


@pytest.mark.parametrize("text", ["e3", "1e", "1e+", "1e3x", "x1e3", "1e3.5", "1ee3", "--1e3", "1e 3", "e-3",
                                  "0x1e3", "'1e3'", "1e+-3", "one"])
def test_what_is_not_an_exponent_float_is_left_as_yaml_1_1_reads_it(text):
    assert yamlfile.load(f"v: {text}")["v"] == yaml.safe_load(f"v: {text}")["v"]
    assert not isinstance(yamlfile.load(f"v: {text}")["v"], float) or "." in text


def test_other_scalars_and_plain_pyyaml_are_unchanged():
    doc = "a: 1\nb: 1.5\nc: true\nd: null\ne: 2024-01-01\nf: [1e3, '1e3', 0o17]\ng: .inf\nh: 1000\n"
    got = yamlfile.load(doc)
    assert got == {**yaml.safe_load(doc), "f": [1000.0, "1e3", yaml.safe_load("0o17")]}
    assert type(got["a"]) is int and type(got["h"]) is int
    assert yaml.safe_load("v: 1e-3") == {"v": "1e-3"}  # PyYAML's own loader is not changed
    assert yaml.load("v: 1e-3", Loader=yaml.SafeLoader) == {"v": "1e-3"}
    with pytest.raises(yaml.YAMLError):
        yamlfile.load("!!python/object:os.system x")  # still a safe loader


# -- the robot contract -------------------------------------------------------------------------------
def test_robot_contract_defaults_and_step():
    from qdframe.robot import Robot, Step

    step = Step(pose=np.zeros(3), collisions=1, wall_contacts=2, valid=True)
    assert step.energy is None and step.seconds is None and (step.collisions, step.wall_contacts) == (1, 2)
    with pytest.raises(AttributeError):
        step.valid = False  # frozen
    robot = Robot()
    assert Robot.adaptable == {} and robot.close() is None
    with pytest.raises(NotImplementedError):
        robot.build([], [])
    with pytest.raises(NotImplementedError):
        robot.execute(np.zeros(2), (0.0, 0.0, 0.0))


def test_run_task_reads_the_task_of_a_complete_run(tmp_path):
    from qdframe.storage import checkpoint
    from qdframe.storage.results import RunDir
    from qdframe.robot import run_task

    def run(name, recipe, status="complete"):
        r = RunDir(tmp_path / name)
        r.path.mkdir()
        r.recipe.write_text(yaml.safe_dump(recipe))
        r.status.write_text(json.dumps({"status": status}))
        checkpoint.save(r.final, {}, {"container/occupied": np.zeros(1, bool)})
        return r.path

    arm = run("arm", {"task": {"type": "arm", "dof": 4}})
    assert run_task(arm) == {"type": "arm", "dof": 4}
    assert run_task(arm, ["sphere", "arm"]) == {"type": "arm", "dof": 4}
    with pytest.raises(UserError) as e:
        run_task(arm, ["hexapod", "quadruped"])
    assert str(e.value) == f"{arm}: a run of task arm; this robot executes hexapod or quadruped controllers"
    for name, recipe in (("none", {"container": {}}), ("typeless", {"task": {"dof": 4}}), ("list", ["task"]),
                         ("flat", {"task": "arm"})):
        folder = run(name, recipe)
        with pytest.raises(UserError) as e:
            run_task(folder)
        assert str(e.value) == f"{folder}: recipe.yaml has no task section"
    with pytest.raises(UserError) as e:
        run_task(tmp_path / "absent")
    assert str(e.value) == f"walks: {tmp_path / 'absent'} does not exist"
    running = run("running", {"task": {"type": "arm"}}, status="running")
    with pytest.raises(UserError, match=r"^walks: .* is not a complete run \(status: running\)"):
        run_task(running)
