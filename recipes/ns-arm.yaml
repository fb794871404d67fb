# Classic Novelty Search (Lehman & Stanley): parents come from the population by novelty
# tournament; the unstructured archive keeps whatever exceeds the novelty threshold.
seed: 0
task: {type: arm, dof: 10}
container: {type: archive, threshold: 0.03, k: 15, coverage_shape: [50, 50]}
population: {type: population, size: 200, replacement: generational}
scores:
  novelty: {k: 15, against: all}
selector: {type: from_population, score: novelty, size: 2}
variation:
  - {type: polynomial, eta: 15, rate: 0.1}
batch_size: 200
budget: {generations: 100}
