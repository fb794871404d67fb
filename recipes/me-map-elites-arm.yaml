# Multi-Emitter MAP-Elites (Cully, GECCO 2021) on the planar arm: a UCB1 bandit picks, each
# generation, the 2 emitters (of 5) that have added most per evaluation, with exploration;
# they share the batch of 200.
seed: 0
task: {type: arm, dof: 10}
container: {type: grid, shape: [50, 50]}
emitters:
  - {type: selection, selector: {type: uniform}, variation: [{type: polynomial, eta: 15, rate: 0.1}]}
  - {type: selection, selector: {type: uniform}, variation: [{type: iso_line, iso_sigma: 0.01, line_sigma: 0.2}]}
  - {type: cma_me, ranker: 2imp, sigma0: 0.1}
  - {type: cma_me, ranker: 2rd, sigma0: 0.1}
  - {type: cma_me, ranker: 2obj, sigma0: 0.1}
scheduler: {type: bandit, active: 2, zeta: 1.0}
batch_size: 200
budget: {generations: 100}
checkpoint: {every: 20}
