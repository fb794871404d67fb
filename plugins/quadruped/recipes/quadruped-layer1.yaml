# Quadruped layer 1: Novelty Search fills one leg's repertoire of swing and stance primitives,
# the hexapod's layer-1 algorithm (recipes/hexapod-layer1-quick.yaml) on quadruped_primitive.
# Run once per leg: --set task.leg=N (0..3), or through quadruped.yaml.
seed: 0
task: {type: quadruped_primitive, leg: 0}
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
