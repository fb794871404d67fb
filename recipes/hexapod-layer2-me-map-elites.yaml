# Layer 2 (hexapod-layer2.yaml's task and grid) evolved by Multi-Emitter MAP-Elites (Cully,
# GECCO 2021): each generation a UCB1 bandit gives the batch of 90 to the 2 of 5 emitters that
# have added most per walk (with exploration): MAP-Elites's polynomial mutation, iso+line, and
# CMA-ME with improvement, random-direction and optimizing rankers. For the emitters comparison,
# recipes/hexapod-emitters.yaml.
seed: 0
task: {type: hexapod_walk, repertoires: "${inputs.repertoires}", timestep: 0.01}
init_size: 100
container: {type: grid, shape: [100, 100], bounds: [[-1.25, 1.25], [-0.8, 0.8]]}
emitters:
  - {type: selection, selector: {type: uniform}, variation: [{type: polynomial, eta: 15, rate: 0.03}]}
  - {type: selection, selector: {type: uniform}, variation: [{type: iso_line, iso_sigma: 0.01, line_sigma: 0.2, bounds: clip}]}
  - {type: cma_me, ranker: 2imp, sigma0: 0.05}
  - {type: cma_me, ranker: 2rd, sigma0: 0.05}
  - {type: cma_me, ranker: 2obj, sigma0: 0.05}
scheduler: {type: bandit, active: 2, zeta: 1.0}
batch_size: 90
budget: {generations: 2000}
executor: {type: process, chunk_size: 2}
checkpoint: {every: 20}
