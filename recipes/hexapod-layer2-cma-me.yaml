# Layer 2 (hexapod-layer2.yaml's task and grid) evolved by CMA-ME (Fontaine et al., GECCO 2020)
# instead of MAP-Elites's uniform selection and polynomial mutation: 5 improvement emitters
# (two-stage improvement ranking, filter selection, restart when a generation adds nothing) of
# 18 walks each share the batch of 90; sigma0 0.05 of the genes' [0, 1] range, started at random
# elites of the 100 random initial walks. For the emitters comparison, recipes/hexapod-emitters.yaml.
seed: 0
task: {type: hexapod_walk, repertoires: "${inputs.repertoires}", timestep: 0.01}
init_size: 100
container: {type: grid, shape: [100, 100], bounds: [[-1.25, 1.25], [-0.8, 0.8]]}
emitters:
  - &cma {type: cma_me, ranker: 2imp, sigma0: 0.05, selection: filter, restart_after: 1, bounds: resample}
  - *cma
  - *cma
  - *cma
  - *cma
batch_size: 90
budget: {generations: 2000}
executor: {type: process, chunk_size: 2}
checkpoint: {every: 20}
