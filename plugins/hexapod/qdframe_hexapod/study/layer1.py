"""Figure 4.2 of the thesis from a layer-1 run: the NS archive's size and coverage over the
generations, against the final NS population and a random collection of the same size.

Coverage is the share of cells of a regular grid over the descriptor cube [0, 1]^3 holding at
least one primitive, reported on several grids (the thesis does not state its grid). Two
figures test the thesis's reading of figure 4.1b: the share of primitives in the central cube
[0.25, 0.75]^3 (1/8 for uniform points; the thesis sees more near the centre) and the spread of
a vertical slice (the primitives starting in [0.45, 0.55)) over a 10 x 10 grid of end and height
(the coefficient of variation of the cell counts: about 1/sqrt(mean count) for uniform points).
Each member's generation is recovered from its id (ids count evaluations in order), so the
curves come from the final archive alone, on any grid.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from qdframe.cli.commands import add_overwrite
from qdframe.storage.outputs import OutputFolder
from qdframe.storage.results import RunDir, check_complete, load_archive

from qdframe_hexapod import primitives

GRIDS = (5, 10, 20)


def coverage(descriptors: np.ndarray, cells: int) -> float:
    """Share of the cells^3 grid over [0, 1]^3 holding a point of descriptors (n, 3)."""
    if len(descriptors) == 0:
        return 0.0
    idx = np.clip(np.floor(descriptors * cells).astype(np.int64), 0, cells - 1)
    flat = np.ravel_multi_index(idx.T, (cells,) * 3)
    return np.unique(flat).size / cells ** 3


def centre_share(descriptors: np.ndarray) -> float:
    """Share of the points of descriptors (n, 3) inside the central cube [0.25, 0.75]^3."""
    return float(np.all(np.abs(descriptors - 0.5) < 0.25, axis=1).mean())


def slice_spread(descriptors: np.ndarray, start=(0.45, 0.55), cells: int = 10) -> dict:
    """The vertical slice of descriptors (n, 3) whose start lies in [start): its size and the
    coefficient of variation of its counts over a cells x cells grid of (end, height)."""
    s = descriptors[(descriptors[:, 0] >= start[0]) & (descriptors[:, 0] < start[1])]
    counts, _, _ = np.histogram2d(s[:, 1], s[:, 2], bins=cells, range=[[0, 1], [0, 1]])
    return {"size": int(len(s)), "cv": float(counts.std() / counts.mean()) if len(s) else float("nan")}


def random_collection(size: int, seed: int) -> np.ndarray:
    """Descriptors (size, 3) of ``size`` uniform random valid genotypes."""
    rng = np.random.default_rng(seed)
    out = []
    while sum(len(o) for o in out) < size:
        g = rng.uniform(primitives.GENOME_LOW, primitives.GENOME_HIGH, size=(2 * size, 3))
        out.append(primitives.descriptors(g[primitives.is_valid(g)]))
    return np.concatenate(out)[:size]


def study(run_dir: str | Path, seed: int = 0) -> dict:
    """Sizes and coverages of the archive (over generations), the population and random."""
    recipe = RunDir(run_dir).read_recipe()
    archive = load_archive(run_dir)
    population = load_archive(run_dir, "population")["descriptor"]
    init, batch = recipe["init_size"], recipe["batch_size"]
    born = np.where(archive["id"] < init, 0, 1 + (archive["id"] - init) // batch)
    generations = int(recipe["budget"]["generations"] or born.max())
    marks = np.unique(np.linspace(0, generations, 41).astype(int))
    order = np.argsort(born, kind="stable")
    desc, born = archive["descriptor"][order], born[order]
    counts = np.searchsorted(born, marks, side="right")
    rand = random_collection(len(population), seed)
    return {
        "grids": list(GRIDS),
        "generations": marks.tolist(),
        "archive_size": counts.tolist(),
        "archive_coverage": {g: [coverage(desc[:c], g) for c in counts] for g in GRIDS},
        "final": {
            "archive": {"size": int(len(desc)), **{f"coverage_{g}": coverage(desc, g) for g in GRIDS},
                        "centre_share": centre_share(desc), "slice": slice_spread(desc)},
            "population": {"size": int(len(population)),
                           **{f"coverage_{g}": coverage(population, g) for g in GRIDS}},
            "random": {"size": int(len(rand)), **{f"coverage_{g}": coverage(rand, g) for g in GRIDS}},
        },
    }


def write_study(run_dir: str | Path, out: str | Path) -> list[Path]:
    """Write layer1_study.json and the figure 4.2 panels (PNG) into the folder out."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    s = study(run_dir)
    (out / "layer1_study.json").write_text(json.dumps(s, indent=1))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    colours = {5: "tab:cyan", 10: "tab:blue", 20: "navy"}
    for g in GRIDS:
        ax.plot(s["generations"], np.array(s["archive_coverage"][g]) * 100, color=colours[g],
                label=f"archive coverage ({g}$^3$ grid)")
    for name, style in (("population", "--"), ("random", ":")):
        ax.axhline(s["final"][name]["coverage_10"] * 100, ls=style, color="tab:green" if
                   name == "population" else "tab:orange",
                   label=f"final {name} ({s['final'][name]['size']}), 10$^3$ grid")
    ax.set_xlabel("generation")
    ax.set_ylabel("coverage (%)")
    ax.set_ylim(0, 100)
    ax2 = ax.twinx()
    ax2.plot(s["generations"], s["archive_size"], color="tab:red", label="archive size")
    ax2.set_ylabel("archive size (primitives)", color="tab:red")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=7, loc="lower right")
    ax.set_title("Layer 1: repertoire evolution (thesis figure 4.2b)")
    fig.tight_layout()
    paths = [out / "layer1_evolution.png"]
    fig.savefig(paths[0], dpi=120)
    plt.close(fig)
    return [out / "layer1_study.json", *paths]


class Layer1StudyCommand:
    name = "layer1-study"
    help = "thesis figure 4.2 from a layer-1 run: archive size and coverage vs population and random"

    def add_arguments(self, parser):
        parser.add_argument("run_dir")
        parser.add_argument("--out", help="output folder (default RUN_DIR/layer1-study)")
        add_overwrite(parser)

    def run(self, args) -> int:
        check_complete(Path(args.run_dir), "layer1-study")
        out = Path(args.out) if args.out else Path(args.run_dir) / "layer1-study"
        with OutputFolder(out, "layer1-study", overwrite=args.overwrite, inputs=[args.run_dir]):
            paths = write_study(args.run_dir, out)
        final = json.loads(paths[0].read_text())["final"]
        for name, row in final.items():
            cov = ", ".join(f"{g}^3 {row[f'coverage_{g}']:.1%}" for g in GRIDS)
            print(f"{name:>10}: {row['size']:>6} primitives, coverage {cov}")
        archive = final["archive"]
        cut = archive["slice"]
        uniform = f" (uniform about {(cut['size'] / 100) ** -0.5:.3f})" if cut["size"] else ""
        print(f"   archive: {archive['centre_share']:.1%} in the central cube (uniform 12.5%); slice of "
              f"{cut['size']} starting in [0.45, 0.55): cell counts' CV {cut['cv']:.3f}{uniform}")
        for p in paths:
            print(p)
        return 0
