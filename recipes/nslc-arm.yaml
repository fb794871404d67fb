# Novelty Search with Local Competition in Cully & Demiris's framework: the unstructured
# archive in replace mode, Pareto selection over novelty and local competition.
seed: 0
task: {type: arm, dof: 10}
container: {type: archive, threshold: 0.02, k: 15, mode: replace, coverage_shape: [50, 50]}
scores:
  novelty: {k: 15, against: members}
  local_competition: {k: 15, against: members}
selector: {type: pareto, scores: [novelty, local_competition]}
variation:
  - {type: polynomial, eta: 15, rate: 0.1}
batch_size: 200
budget: {generations: 100}
