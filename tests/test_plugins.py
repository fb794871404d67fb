"""An outside plugin, installed as a distribution with an entry point, runs from a recipe."""

import os
import subprocess
import sys

from qdframe.plugins import load_registry

PLUGIN = '''
import numpy as np
from qdframe.plugins import hookimpl
from qdframe.selectors import Selector
from qdframe.task import Evaluation, Task


class Ring(Task):
    """A toy task: genome angle and radius -> point on a ring."""

    def __init__(self, *, radius: float = 1.0):
        self.radius = radius
        self.genome_dim, self.descriptor_dim = 2, 2
        self.genome_low, self.genome_high = np.array([0.0, 0.0]), np.array([6.3, 1.0])
        self.descriptor_low, self.descriptor_high = np.full(2, -1.0), np.full(2, 1.0)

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
