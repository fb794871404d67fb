# Thesis 4.3.2 / figure 4.7: the deceptive wall, MCTS alone (10,000 iterations, uniform expansion)
# against MCTS + A* (1,000 iterations, A*-guided expansion); both with rollouts.
arena: arenas/wall.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
swing: max_swing
max_steps: 80
seed: 0
variants:
  - {name: mcts, mcts: {iterations: 10000, expansion: uniform}}
  - {name: mcts_astar, mcts: {iterations: 1000, expansion: astar}}
