"""The thesis's figures that runs of this plugin are compared with ("DLLM: Developing Legged
Locomotion", Imperial College, 2020, chapter 4), in one place: the DLLM report reads its
verdicts from here (``verdicts.py``), and docs/reproduction.md's verdict table is checked against
the same numbers (tests/test_docs.py).

Budgets are in walks (evaluations): the thesis's layer 2 and single layer each ran 2,000
generations of 90 after an initial 100 (180,100 walks); its layer 1, 2,000 generations of 2,000
per leg.
"""

from __future__ import annotations

from dataclasses import dataclass

LAYER2_WALKS = 180_100  # 100 + 2,000 x 90, each arm
LAYER2_GENERATIONS = 2_000
LAYER1_GENERATIONS = 2_000


@dataclass(frozen=True)
class Claim:
    """A quantitative claim: ``key`` (stable, used by the report and the docs), the thesis's
    section, the claim in words, and the thesis's value as it states it."""

    key: str
    section: str
    claim: str
    thesis: str


CLAIMS = {c.key: c for c in (
    Claim("layer1_size", "4.1.2", "layer 1's archive per leg at 2,000 generations", "about 70,000 primitives"),
    Claim("layer1_order", "4.1.2", "the archive covers the descriptor space better than the final population, "
          "which covers it better than as many random genotypes", "88 % > 55 % > 50 % (grid not stated)"),
    Claim("versatility", "4.1.3", "share of the height-0 and height-1 primitives that layer 2 uses", "33 %"),
    Claim("layer2_count", "4.2.2", "the hierarchy finds fewer walking controllers than the single layer",
          "5,347 against 5,762"),
    Claim("layer2_quality", "4.2.2", "the hierarchy's controllers are better: a smaller mean arrival-orientation "
          "error over the repertoire", "-0.13 against -0.26 rad"),
    Claim("layer2_gap", "4.2.2", "by how much: the difference of the two mean fitnesses", "0.13 rad"),
    Claim("goals", "4.3.1", "MCTS + A* with model predictive control reaches eight goals in turn", "8 of 8"),
    Claim("wall", "4.3.2", "and gets round a wall to the goal behind it", "reached"),
)}
THESIS_NUMBERS = {"layer1_size": 70_000, "layer2_size": 5_347, "single_size": 5_762, "layer2_fitness": -0.13,
                  "single_fitness": -0.26, "layer2_gap": 0.13, "versatility": 0.33, "layer1_coverage": 0.88,
                  "population_coverage": 0.55, "random_coverage": 0.50, "goals": 8}
# as the report's tables quote them beside ours
THESIS = {
    "layer1_size": "about 70,000", "layer1_coverage": "88 % (grid not stated)",
    "population_coverage": "55 %", "random_coverage": "50 %", "versatility": "33 %",
    "layer2_size": "5,347", "layer2_fitness": "-0.13", "single_size": "5,762",
    "single_fitness": "-0.26", "goals": "8 of 8", "wall_astar": "reached, close to the A* path",
    "wall_mcts": "reached (10,000 iterations), off the optimum, one wall contact",
    "swing": "adaptive about as fast as max height; energy about 0.78 per step",
}
