# CVT-MAP-Elites on the 20-D Rastrigin function, 1,000 Voronoi cells.
seed: 0
task: {type: rastrigin, dim: 20}
container: {type: cvt, cells: 1000, samples: 20000}
selector: {type: uniform}
variation:
  - {type: gaussian, sigma: 0.05}
batch_size: 200
budget: {evaluations: 100000}
