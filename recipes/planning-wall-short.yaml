# The wall experiment on a short wall (arenas/wall-short.yaml): MCTS alone (10,000 iterations,
# uniform expansion) against MCTS + A* (1,000, A*-guided), as planning-wall.yaml. Random rollouts
# get round a short wall, so MCTS alone reaches the goal here; round wall.yaml's they do not.
arena: arenas/wall-short.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
swing: max_swing
max_steps: 80
seed: 0
variants:
  - {name: mcts, mcts: {iterations: 10000, expansion: uniform}}
  - {name: mcts_astar, mcts: {iterations: 1000, expansion: astar}}
