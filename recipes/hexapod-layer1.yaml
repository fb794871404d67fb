# Layer 1 of DLLM (thesis table 4.1): Novelty Search fills one leg's repertoire of swing and
# stance primitives. Paper scale: initial 100, population 2000, 2000 generations, polynomial
# mutation 3 % per gene, no crossover. Run once per leg: --set task.leg=N (0..5).
seed: 0
task: {type: hexapod_primitive, leg: 0}
init_size: 100
container:
  type: archive
  threshold: 0.035           # novelty (mean distance to the 15 nearest) needed to enter
  k: 15
  coverage_shape: [10, 10, 10]
population: {type: population, size: 2000, replacement: generational}
scores:
  novelty: {k: 15, against: all}
selector: {type: from_population, score: novelty, size: 2}
variation:
  - {type: polynomial, eta: 15, rate: 0.03}
batch_size: 2000
budget: {generations: 2000}
checkpoint: {every: 100}
