# Layer 1, quick: a small Novelty Search per leg (seconds). Same algorithm as
# hexapod-layer1.yaml with a smaller population and budget.
seed: 0
task: {type: hexapod_primitive, leg: 0}
init_size: 100
container: {type: archive, threshold: 0.06, k: 15, coverage_shape: [10, 10, 10]}
population: {type: population, size: 500, replacement: generational}
scores:
  novelty: {k: 15, against: all}
selector: {type: from_population, score: novelty, size: 2}
variation:
  - {type: polynomial, eta: 15, rate: 0.03}
batch_size: 500
budget: {generations: 100}
checkpoint: {every: 50}
