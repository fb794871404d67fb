# Thesis 4.4.2 / figure 4.9: around the wall over a band of uneven terrain (flat -> obstacles -> flat),
# BO adaptation; trajectories.png colours the controllers by swing height, bo-NNN.png the GP model
# and acquisition before controllers 1 (flat), 23 (first trips), 24, 30, 38 (leaving).
arena: arenas/changing.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
mcts: {iterations: 1000, expansion: astar}
swing: bo
max_steps: 80
seed: 0
bo_figures: [1, 23, 24, 30, 38]
