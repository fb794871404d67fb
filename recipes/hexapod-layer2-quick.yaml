# Layer 2, quick: the hexapod-layer2.yaml algorithm on a small budget (a few minutes on 2 cores).
seed: 0
task: {type: hexapod_walk, repertoires: "${inputs.repertoires}", timestep: 0.008333333333333333}
init_size: 100
container: {type: grid, shape: [100, 100], bounds: [[-1.25, 1.25], [-0.8, 0.8]]}
selector: {type: uniform}
variation:
  - {type: polynomial, eta: 15, rate: 0.03}
batch_size: 50
budget: {generations: 20}
executor: {type: process, chunk_size: 2}
checkpoint: {every: 10}
outputs: {qd_offset: -3.141592653589793}
