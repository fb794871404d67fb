# CMA-ME on the 100-D sphere, pyribs's sphere benchmark (examples/sphere.py, "cma_me_imp"):
# 100x100 grid, 15 improvement emitters (two-stage improvement ranking, filter selection,
# restart when a generation adds nothing) of 36 genomes each from x0 = 0, sigma0 0.5, no
# random initial batch.
seed: 0
task: {type: sphere, dim: 100}
container: {type: grid, shape: [100, 100]}
emitters:
  - &cma {type: cma_me, ranker: 2imp, sigma0: 0.5, x0: null, selection: filter, restart_after: 1, bounds: ignore}
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
  - *cma
batch_size: 540
init_size: 0
budget: {generations: 10000}
outputs: {qd_offset: 0.0}
