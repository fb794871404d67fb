# The single-layer baseline (thesis 4.2.2): 18 periodic parameters (a1, a2, phi per leg), full
# cycles without the tripod constraint, the same descriptor, grid, fitness and budget as layer 2.
seed: 0
task: {type: hexapod_single_layer, timestep: 0.01}
init_size: 100
container: {type: grid, shape: [100, 100], bounds: [[-1.25, 1.25], [-0.8, 0.8]]}
selector: {type: uniform}
variation:
  - {type: polynomial, eta: 15, rate: 0.03}
batch_size: 90
budget: {generations: 2000}
executor: {type: process, chunk_size: 2}   # small jobs balance 2 workers (90 % -> ~100 %)
checkpoint: {every: 20}
outputs: {qd_offset: -3.141592653589793}
# fast mode: evolve at 100 Hz, then re-check every elite at the default 240 Hz
recheck: {task: {timestep: 0.004166666666666667}}
