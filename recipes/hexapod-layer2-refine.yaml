# Layer 2 refined at the default 240 Hz. The fast mode's re-check (hexapod-layer2.yaml) keeps
# only the elites that stay alone in their cell at 240 Hz and loses about a third of the cells;
# this run starts from that re-checked repertoire (init_from, re-evaluated at 240 Hz: the same
# cells) and evolves on at 240 Hz, refilling the holes beside its members (docs/hexapod-physics.md).
# inputs: repertoires (the 6 layer-1 run folders) and init (the layer-2 run); a pipeline fills
# them, or --set 'inputs={repertoires: [DIR0, ..., DIR5], init: LAYER2_DIR}'.
seed: 0
task: {type: hexapod_walk, repertoires: "${inputs.repertoires}"}   # default timestep 1/240 s
init_from: "${inputs.init}"
container: {type: grid, shape: [100, 100], bounds: [[-1.25, 1.25], [-0.8, 0.8]]}
selector: {type: uniform}
variation:
  - {type: polynomial, eta: 15, rate: 0.03}
batch_size: 90
budget: {generations: 100}
executor: {type: process, chunk_size: 2}
checkpoint: {every: 10}
outputs: {qd_offset: -3.141592653589793}
