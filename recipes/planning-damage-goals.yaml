# Damage recovery, the eight goals (thesis figure 4.6's arena, each goal from the centre) with the
# left-middle leg (1) removed: mcts against rte (planning-damage.yaml says what they are). rte keeps
# what it learnt from one goal to the next. Three seeds per planner, up to 50 controllers per goal.
arena: arenas/goals.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}", damage: [{leg: 1, kind: removed}]}
swing: max_swing
goals: arena
from_start: true
max_steps: 50
seeds: [0, 1, 2]
variants:
  - {name: mcts, planner: {type: mcts, iterations: 1000, expansion: astar}}
  - {name: rte, planner: {type: rte, iterations: 1000, expansion: astar}}
