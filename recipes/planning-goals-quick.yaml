# Quick planning-goals.yaml: goals 1-1.4 m away, 300 iterations (about a minute).
arena: arenas/goals-quick.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
mcts: {iterations: 300, expansion: astar}
swing: max_swing
goals: arena
from_start: true
max_steps: 8
seed: 0
