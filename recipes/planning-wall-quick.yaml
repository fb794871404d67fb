# Quick planning-wall.yaml: a 4 x 3 m room, MCTS alone 3,000 iterations vs MCTS + A* 300.
arena: arenas/wall-quick.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
swing: max_swing
max_steps: 40
seed: 0
variants:
  - {name: mcts, mcts: {iterations: 3000, expansion: uniform}}
  - {name: mcts_astar, mcts: {iterations: 300, expansion: astar}}
