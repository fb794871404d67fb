# Plain MAP-Elites on the planar arm, evaluated on a local process pool.
seed: 0
task: {type: arm, dof: 10}
container: {type: grid, shape: [50, 50]}
selector: {type: uniform}
variation:
  - {type: polynomial, eta: 15, rate: 0.1}
batch_size: 200
budget: {generations: 100}
executor: {type: process}
checkpoint: {every: 20}
