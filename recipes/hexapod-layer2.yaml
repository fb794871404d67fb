# Layer 2 of DLLM (thesis table 4.2): MAP-Elites over the final (x, y) after 5 tripod-gait
# cycles, 100x100 grid; the 12 genes pick each leg's swing and stance from its layer-1
# repertoire (inputs.repertoires: the 6 layer-1 run folders, leg order 0..5; a pipeline fills
# them, or --set 'inputs.repertoires=[DIR0, ..., DIR5]'). Fitness -|arrival orientation error|.
# Paper scale: initial 100 + 2000 generations of 90 (the thesis gives no batch size; 90 keeps
# the run under 3 hours on 2 cores: 2 h 59 min measured with other work running, about 2.5 h
# alone, see docs/hexapod-physics.md);
# polynomial mutation 3 % per gene, no crossover.
seed: 0
task: {type: hexapod_walk, repertoires: "${inputs.repertoires}", timestep: 0.01}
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
