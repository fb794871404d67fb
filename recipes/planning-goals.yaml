# Thesis 4.3.1 / figure 4.6: eight goals around the start (corners and side midpoints), each from the
# centre, MCTS + A* (1,000 iterations), the walks' own swing (x = 0).
arena: arenas/goals.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
mcts: {iterations: 1000, expansion: astar}
swing: max_swing
goals: arena
from_start: true
max_steps: 25
seed: 0
