"""benchmarks/layer1_mutation.py at a tiny budget: its table against the kept runs, read here
(cells counted with numpy, distinct genomes as a set of tuples, the random collection redrawn)."""

import importlib.util
import re
from pathlib import Path

import numpy as np

from qdframe.storage.results import RunDir, load_archive
from qdframe_hexapod import primitives

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "layer1_mutation.py"


def cells(desc: np.ndarray, n: int) -> float:
    idx = np.minimum((desc * n).astype(int), n - 1)
    return len({tuple(i) for i in idx}) / n ** 3


def test_the_table_against_the_runs(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("layer1_mutation", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.main(["--generations", "3", "--seeds", "0", "1", "2", "--only", "eta 15, rate 1.0",
                        "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    names = ["polynomial eta 15, rate 1.0", "plus replacement, polynomial eta 15, rate 1.0"]
    for name in names:
        folders = [tmp_path / script.slug(name) / f"seed{s}" for s in range(3)]
        recipe = RunDir(folders[0]).read_recipe()
        assert recipe["variation"][0] == {"type": "polynomial", "eta": 15, "rate": 1.0}
        assert recipe["population"]["replacement"] == ("plus" if "plus" in name else "generational")
        pop = [load_archive(f, "population") for f in folders]
        coverage = np.array([cells(p["descriptor"], 10) for p in pop])
        distinct = np.array([len({tuple(g) for g in p["genome"]}) / len(p["genome"]) for p in pop])
        # the random collection: uniform genotypes, the invalid ones dropped, as many as the population
        rand = []
        for seed, p in enumerate(pop):
            rng, size, valid = np.random.default_rng(seed), len(p["genome"]), np.zeros((0, 3))
            while len(valid) < size:  # draws of 2 x size genotypes until enough are valid
                g = rng.uniform(-1, 1, (2 * size, 3))
                valid = np.vstack([valid, g[primitives.is_valid(g)]])
            rand.append(cells(primitives.descriptors(valid[:size]), 10))
        row = next(line for line in text.splitlines() if line.startswith(f"| {name} |"))
        q1, med, q3 = 100 * np.percentile(coverage, [25, 50, 75])
        diff = 100 * (coverage - np.array(rand))
        assert f"| {med:.1f} [{q1:.1f}, {q3:.1f}] |" in row
        assert f"| {np.median(diff):+.1f} [" in row
        assert f"| {100 * np.median(distinct):.0f} [" in row
        assert row.endswith(f"| {int((diff > 0).sum())} of 3 seeds |")
    assert re.search(r"\| polynomial eta 15, rate 1.0 \| 0% \| ", text)
    assert (tmp_path / "layer1_mutation.json").exists()
    before = (tmp_path / script.slug(names[0]) / "seed0" / "container.npz").stat().st_mtime_ns
    script.main(["--generations", "3", "--seeds", "0", "--only", names[0], "--out", str(tmp_path)])
    assert (tmp_path / script.slug(names[0]) / "seed0" / "container.npz").stat().st_mtime_ns == before  # reused
