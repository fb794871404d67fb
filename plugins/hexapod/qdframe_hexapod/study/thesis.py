"""The thesis's figures that runs of this plugin are compared with ("DLLM: Developing Legged
Locomotion", Imperial College, 2020, chapter 4), in one place: the DLLM report reads its
verdicts from here (``verdicts.py``), and docs/reproduction.md's verdict table has one row per claim
of ``CLAIMS``, with its key, section and thesis value as written here (tests/test_reproduction_doc.py
checks it). ``CLAIMS`` holds every quantitative claim of chapter 4 and of the abstract and
conclusion that the doc's table covers; ``thesis`` is the value as the thesis states it (its words
where it gives no number).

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
    # 4.1 Primitive behaviour repertoire (layer 1)
    Claim("layer1_settings", "4.1", "layer 1's Novelty Search settings (table 4.1)",
          "initial size 100, population 2000, 2000 generations, genotype 3, polynomial mutation, "
          "mutation rate 3%, crossover disabled, descriptor 3"),
    Claim("layer1_centre", "4.1.1", "more primitives near the centre of the descriptor cube than at its boundaries",
          "more controllers located near the center of the behavior space"),
    Claim("layer1_slice", "4.1.1", "a vertical slice of the archive (one start position) is uniformly filled",
          "the controllers within the vertical slice are uniformly-distributed"),
    Claim("layer1_size", "4.1.2", "layer 1's archive per leg at 2,000 generations", "about 70,000 primitives"),
    Claim("layer1_coverage", "4.1.2", "the final archive's coverage of the descriptor space", "88%"),
    Claim("layer1_coverage_200", "4.1.2", "the archive's coverage after 200 generations, then levelling off",
          "81% after the first 200 generations and then level off"),
    Claim("layer1_plateau", "4.1.2", "no significant gain in coverage after generation 1,000",
          "after 1000 generations, there is no significant increase in the coverage percentage"),
    Claim("layer1_growth", "4.1.2", "the archive grows steadily, slowing only late",
          "a steady growth that only starts to slow down after 1800 generations"),
    Claim("layer1_population", "4.1.2", "the final NS population's coverage", "2000 controllers, 55%"),
    Claim("layer1_ratio", "4.1.2", "the final archive's size over the population's", "35 times"),
    Claim("layer1_random", "4.1.2", "the coverage of as many random genotypes as the population holds", "50%"),
    Claim("layer1_order", "4.1.2", "the archive covers the descriptor space better than the final population, "
          "which covers it better than as many random genotypes", "88 % > 55 % > 50 % (grid not stated)"),
    Claim("versatility", "4.1.3", "share of the height-0 and height-1 primitives that layer 2 uses", "33 %"),
    Claim("versatility_middle", "4.1.3", "the middle legs' repertoires are the least used",
          "leg 2 and leg 5 only 28% and 26%"),
    Claim("versatility_spread", "4.1.3", "the primitives layer 2 uses are spread over the whole descriptor cube",
          "the selected controllers are uniformly-distributed in the behavior space"),
    # 4.2 Locomotion behaviour repertoire (layer 2) and the single-layer baseline
    Claim("layer2_settings", "4.2", "layer 2's MAP-Elites settings (table 4.2)",
          "initial size 100, 2000 generations, genotype 12, polynomial mutation, mutation rate 3%, "
          "crossover disabled, descriptor 2, grid 100×100"),
    Claim("single_settings", "4.2.2", "the single-layer baseline's genotype",
          "the 18 parameters, 3 for each leg"),
    Claim("layer2_sides", "4.2.1", "the repertoire reaches fewer places at the sides than ahead and behind",
          "a large number of locations moving forward and backward, but less on the lateral sides"),
    Claim("layer2_side_quality", "4.2.1", "controllers further to the side have lower quality",
          "a lateral distance further away from the starting position have lower quality"),
    Claim("layer2_count", "4.2.2", "the hierarchy finds fewer walking controllers than the single layer",
          "5,347 against 5,762"),
    Claim("layer2_count_ratio", "4.2.2", "by how much: the single layer finds slightly more",
          "slightly more controllers"),
    Claim("layer2_size", "4.2.2", "the hierarchy's count at 2,000 generations", "5347"),
    Claim("single_size", "4.2.2", "the single layer's count at 2,000 generations", "5762"),
    Claim("layer2_quality", "4.2.2", "the hierarchy's controllers are better: a smaller mean arrival-orientation "
          "error over the repertoire", "-0.13 against -0.26 rad"),
    Claim("layer2_gap", "4.2.2", "by how much: the difference of the two mean fitnesses", "0.13 rad"),
    Claim("single_reach", "4.2.2", "the single layer reaches further to the sides",
          "can reach further positions at the sides"),
    Claim("layer2_same_rate", "4.2.2", "both arms' counts grow at the same rate for 1,000 generations",
          "increased at the same rate for the first 1000 generations"),
    Claim("layer2_slows", "4.2.2", "the hierarchy's count slows because it has explored all it can reach",
          "only slows down because it has finished exploring all the reachable space"),
    Claim("hierarchy_quality", "5", "the hierarchy improves the quality of the evolved controllers",
          "can significantly improve the quality of the evolved controllers"),
    # 4.3 Path planning
    Claim("goals", "4.3.1", "MCTS + A* with model predictive control reaches eight goals in turn", "8 of 8"),
    Claim("goals_path", "4.3.1", "it walks to each goal along the shortest (straight) path",
          "the dots form a straight line from the center to the goals"),
    Claim("goals_direction", "4.3.1", "the planner walks forwards to the goals ahead and backwards to those behind",
          "forward-moving controllers for the goals in front, backward-moving for those behind"),
    Claim("wall", "4.3.2", "and gets round a wall to the goal behind it", "reached"),
    Claim("wall_astar_path", "4.3.2", "with A* guidance the path is close to the optimum",
          "closer to the optimal path"),
    Claim("wall_mcts_alone", "4.3.2", "MCTS alone (10,000 iterations) also gets round the wall",
          "MCTS alone is sufficient to solve the deceptive problem"),
    Claim("wall_mcts_path", "4.3.2", "MCTS alone's path is off the optimum and touches the wall",
          "slightly off from the optimal solution; it collided with the wall"),
    Claim("wall_controllers", "4.3.2", "controllers used round the wall, MCTS alone against MCTS + A*",
          "eight against thirteen"),
    Claim("astar_speed", "4.3.2", "A* guidance speeds planning up: 1,000 MCTS iterations instead of 10,000",
          "reduced the number of iterations of the MCTS from 10000 to 1000"),
    # 4.4 Adaptation
    Claim("energy_model", "4.4.1", "energy per controller is 1 - x for swing height x",
          "x = 0 consumes 1 unit, x = 0.4 uses 0.6 units"),
    Claim("uneven_min_time", "4.4.1", "on uneven terrain the lowest swing takes twice the highest swing's time",
          "twice as much time"),
    Claim("uneven_min_energy", "4.4.1", "the lowest swing spends as much energy in all as the highest",
          "as much energy as the one using maximum swing height"),
    Claim("adaptive_speed", "4.4.1", "the adaptive swing is as fast as the highest",
          "similar speed as using maximum swing height"),
    Claim("adaptive_collisions", "4.4.1", "the adaptive swing trips about as often as the highest",
          "a similar collision rate as using the maximum swing height"),
    Claim("adaptive_energy", "4.4.1", "the adaptive swing spends the least energy in all",
          "the lowest total energy"),
    Claim("adaptive_energy_step", "4.4.1", "the adaptive swing's energy per controller", "0.78 units"),
    Claim("swing_keeps_walk", "4.4.2", "changing the swing height leaves where a controller goes unchanged",
          "altering the swing height does not change the behavior of the walking controllers"),
    Claim("changing_path", "4.4.2", "on changing terrain the robot follows the A* path to the goal",
          "the trajectory resembles the optimal path computed by the A* search algorithm"),
    Claim("changing_swing", "4.4.2", "low swing on the flat, high on the obstacles",
          "the minimum swing height on flatland and maximum swing height in the uneven terrain"),
    Claim("changing_timing", "4.4.2", "the swing changes as soon as the ground does, and rises step by step",
          "changed its swing height instantly; gradually increased the swing height"),
    Claim("gp_window", "4.4.2", "the Gaussian process keeps the most recent observations only",
          "the five most recent data points"),
    Claim("abstract_uneven", "abstract", "the whole controller walks the hexapod over uneven terrain to its goals",
          "successfully drives the hexapod on uneven terrains to reach different goals"),
)}
# the forms a verdict of docs/reproduction.md's table takes (its first words); "differs, explained" and
# "not measured" are followed by the experiment that explains the difference or will settle it
VERDICT_FORMS = ("agrees", "differs, explained", "differs, unexplained", "not measured")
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
