# Quick planning-uneven.yaml: a 2.5 x 1.2 m strip, goal 1.8 m ahead, 300 iterations.
arena: arenas/uneven-quick.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
mcts: {iterations: 300, expansion: astar}
max_steps: 20
seed: 0
variants:
  - {name: min_swing, swing: min_swing}
  - {name: max_swing, swing: max_swing}
  - {name: bo, swing: bo}
