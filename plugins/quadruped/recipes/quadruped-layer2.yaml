# Quadruped layer 2: MAP-Elites over the final (x, y) after 5 trot cycles on a 100 x 100 grid of
# the quadruped's reach (1.2 m square, benchmarks/reach.py); the 8 genes pick each leg's swing and
# stance from its layer-1 repertoire (inputs.repertoires: the 4 layer-1 run folders, leg order
# 0..3). Fitness -|arrival orientation error|. 120 Hz physics, a small budget (minutes).
seed: 0
task: {type: quadruped_walk, repertoires: "${inputs.repertoires}", timestep: 0.008333333333333333}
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
