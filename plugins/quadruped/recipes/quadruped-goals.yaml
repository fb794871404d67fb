# The planning plugin driving the quadruped: MCTS + A* over its layer-2 repertoire, re-planning
# after every controller (MPC), to four goals 0.8 m away. The repertoire is a quadruped layer-2
# run folder: the pipeline quadruped.yaml hands its layer2 stage in, or --set repertoire=RUN.
arena: arenas/goals.yaml
repertoire: runs/quadruped/layer2
robot: {type: quadruped, walks: "${repertoire}"}   # repertoires and timestep from its recipe.yaml
mcts: {iterations: 300, expansion: astar}
swing: max_swing
goals: arena
from_start: true
max_steps: 10
seed: 0
