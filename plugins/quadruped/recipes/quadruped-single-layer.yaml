# Quadruped single-layer baseline: 12 periodic parameters (a1, a2, phi per leg), full cycles with
# no gait imposed; the descriptor, grid, fitness and budget of quadruped-layer2.yaml.
seed: 0
task: {type: quadruped_single_layer, timestep: 0.008333333333333333}
init_size: 100
container: {type: grid, shape: [100, 100], bounds: [[-0.6, 0.6], [-0.6, 0.6]]}
selector: {type: uniform}
variation:
  - {type: polynomial, eta: 15, rate: 0.03}
batch_size: 50
budget: {generations: 20}
executor: {type: process, chunk_size: 2}
checkpoint: {every: 10}
outputs: {qd_offset: -3.141592653589793}
