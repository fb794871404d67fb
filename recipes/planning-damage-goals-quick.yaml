# Quick planning-damage-goals.yaml: the eight goals 1-1.4 m from the centre (arenas/goals-quick.yaml)
# with the left-middle leg removed, 300 iterations, three seeds per planner.
arena: arenas/goals-quick.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}", damage: [{leg: 1, kind: removed}]}
swing: max_swing
goals: arena
from_start: true
max_steps: 15
seeds: [0, 1, 2]
variants:
  - {name: mcts, planner: {type: mcts, iterations: 300, expansion: astar}}
  - {name: rte, planner: {type: rte, iterations: 300, expansion: astar}}
