"""An outside plugin, installed as a distribution with an entry point, runs from a recipe."""

import os
import subprocess
import sys

from qdframe.plugins import load_registry

PLUGIN = '''
import numpy as np
from qdframe.plugins import hookimpl
from qdframe.operators.selectors import Selector
from qdframe.task import Evaluation, Task


class Ring(Task):
    """A toy task: genome angle and radius -> point on a ring."""

    def __init__(self, *, radius: float = 1.0):
        self.radius = radius
        self.genome_dim, self.descriptor_dim = 2, 2
        self.genome_low, self.genome_high = np.array([0.0, 0.0]), np.array([6.3, 1.0])
        self.descriptor_low, self.descriptor_high = np.full(2, -1.0), np.full(2, 1.0)
        self.fitness_low = -max(0.5, abs(self.radius - 0.5))  # -|r - 0.5|, r in [0, radius]

    def evaluate(self, genomes, seeds):
        a, r = genomes[:, 0], genomes[:, 1] * self.radius
        return Evaluation(-abs(r - 0.5), np.column_stack([r * np.cos(a), r * np.sin(a)]))


class LastHalf(Selector):
    """Picks parents among the second half of the members."""

    def __init__(self):
        pass

    def select(self, n, scores, m, rng):
        return rng.integers(m // 2, m, size=n)


@hookimpl
def qdframe_register(registry):
    registry.add("task", "ring", Ring)
    registry.add("selector", "last_half", LastHalf)
'''

RECIPE = """
task: {type: ring, radius: 0.9}
container: {type: grid, shape: [8, 8]}
selector: {type: last_half}
variation: [{type: gaussian, sigma: 0.05}]
batch_size: 16
budget: {generations: 5}
"""


def install_plugin(root):
    (root / "ringplugin.py").write_text(PLUGIN)
    dist = root / "ringplugin-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: ringplugin\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[qdframe.plugins]\nring = ringplugin\n")


def test_outside_plugin_runs_from_a_recipe(tmp_path):
    install_plugin(tmp_path)
    (tmp_path / "ring.yaml").write_text(RECIPE)
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    listing = subprocess.run([sys.executable, "-m", "qdframe.cli", "plugins"], env=env,
                             capture_output=True, text=True, check=True).stdout
    assert "ring" in listing and "ringplugin 0.1" in listing and "last_half" in listing
    run = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", "ring.yaml", "--out", "out",
                          "--quiet"], env=env, cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "out" / "container.npz").exists()


def test_builtin_parts_register_through_entry_points():
    reg = load_registry()
    sources = {e.source.split()[0] for e in reg.entries()}
    assert {"builtin", "benchmarks"} <= sources
    for kind, name in [("container", "grid"), ("container", "cvt"), ("container", "archive"),
                       ("container", "population"), ("score", "curiosity"),
                       ("selector", "pareto"), ("selector", "from_population"),
                       ("variation", "sbx"), ("executor", "dask"), ("task", "arm"),
                       ("command", "report")]:
        assert reg.get(kind, name) is not None


def _broken_distribution(root):
    """An installed distribution with three plugins: one that fails to import, one whose hook
    raises after registering a component, and one that works."""
    import textwrap

    (root / "qdbroken_import.py").write_text("import no_such_module_anywhere\n")
    (root / "qdbroken_hook.py").write_text(textwrap.dedent("""
        from qdframe.plugins import hookimpl
        from qdframe.tasks.functions import Sphere

        @hookimpl
        def qdframe_register(registry):
            registry.add("task", "half_registered", Sphere)
            raise ValueError("the hook fails")
    """))
    info = root / "qdbroken-1.2.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: qdbroken\nVersion: 1.2\n")
    (info / "entry_points.txt").write_text(
        "[qdframe.plugins]\nbad_import = qdbroken_import\nbad_hook = qdbroken_hook\n")


def test_a_broken_plugin_is_a_warning_not_an_outage(tmp_path):
    import os
    import subprocess
    import sys
    from pathlib import Path

    _broken_distribution(tmp_path)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])}
    quick = Path(__file__).resolve().parents[1] / "recipes" / "quick-sphere.yaml"

    def qdframe(*args):
        return subprocess.run([sys.executable, "-m", "qdframe.cli", *map(str, args)], capture_output=True,
                              text=True, env=env)

    def warnings(r):
        return [line for line in r.stderr.splitlines() if line.startswith("qdframe: warning:")]

    version = qdframe("--version")
    assert version.returncode == 0 and version.stdout.startswith("qdframe ")
    assert "Traceback" not in version.stderr and len(warnings(version)) == 2
    assert any("'bad_import' (distribution qdbroken 1.2)" in w and "ModuleNotFoundError" in w
               for w in warnings(version))
    assert any("'bad_hook' (distribution qdbroken 1.2)" in w and "ValueError: the hook fails" in w
               for w in warnings(version))
    listing = qdframe("plugins")
    assert listing.returncode == 0 and "broken plugins (skipped):" in listing.stdout
    assert "half_registered" not in listing.stdout  # a failing hook registers nothing
    assert qdframe("run", quick, "--out", tmp_path / "run", "--quiet").returncode == 0
    needs = qdframe("run", quick, "--set", "task.type=half_registered", "--out", tmp_path / "x")
    errors = [line for line in needs.stderr.splitlines() if line.startswith("qdframe: error:")]
    assert needs.returncode == 2 and len(errors) == 1 and "Traceback" not in needs.stderr
    assert "unknown task 'half_registered'" in errors[0] and "broken plugin 'bad_hook'" in errors[0]


def test_a_recipe_plugin_module_that_raises_is_one_error(tmp_path):
    import os
    import subprocess
    import sys
    from pathlib import Path

    (tmp_path / "qdraising.py").write_text("raise RuntimeError('not today')\n")
    recipe = tmp_path / "r.yaml"
    quick = Path(__file__).resolve().parents[1] / "recipes" / "quick-sphere.yaml"
    recipe.write_text(quick.read_text() + "\nplugins: [qdraising]\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])}
    for command in ("validate", "run"):
        r = subprocess.run([sys.executable, "-m", "qdframe.cli", command, str(recipe)], capture_output=True,
                           text=True, env=env, cwd=tmp_path)
        assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
        assert r.stderr.strip().splitlines() == [
            f"qdframe: error: {recipe}: plugins: cannot import plugin module 'qdraising': RuntimeError: not today"]
    assert not (tmp_path / "runs").exists()
