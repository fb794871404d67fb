# Quick planning-changing.yaml: the 4 x 3 m room with a band of boxes over the wall, 300 iterations.
arena: arenas/changing-quick.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
mcts: {iterations: 300, expansion: astar}
swing: bo
max_steps: 40
seed: 0
bo_figures: [1, 3, 5, 7]
