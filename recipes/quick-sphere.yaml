# MAP-Elites on the 10-D sphere: a quick built-in run (seconds).
seed: 1
task: {type: sphere, dim: 10}
container: {type: grid, shape: [20, 20]}
selector: {type: uniform}
variation:
  - {type: gaussian, sigma: 0.05}
batch_size: 100
budget: {generations: 50}
