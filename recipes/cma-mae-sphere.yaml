# CMA-MAE on the 100-D sphere, pyribs's sphere benchmark (examples/sphere.py, "cma_mae"):
# a soft archive (100x100 grid, archive learning rate 0.01, threshold_min 0) whose per-cell
# thresholds the 15 emitters (improvement ranking, mu selection, restart on convergence) of
# 36 genomes climb; the result archive (container, a plain 100x100 grid) is what is reported.
seed: 0
task: {type: sphere, dim: 100}
container: {type: grid, shape: [100, 100]}
soft_archive: {type: grid, shape: [100, 100], learning_rate: 0.01, threshold_min: 0.0}
emitters:
  - &cma {type: cma_mae, ranker: imp, sigma0: 0.5, selection: mu, restart_after: null, bounds: ignore}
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
