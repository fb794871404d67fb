# MAP-Elites with curiosity-driven selection (Cully & Demiris 2017): parents whose offspring
# keep getting added are chosen more often.
seed: 0
task: {type: arm, dof: 10}
container: {type: grid, shape: [50, 50]}
scores:
  curiosity: {reward: 1.0, penalty: 0.5}
selector: {type: tournament, score: curiosity, size: 2}
variation:
  - {type: sbx, eta: 15, rate: 0.5}
  - {type: polynomial, eta: 15, rate: 0.1}
batch_size: 200
budget: {generations: 100}
