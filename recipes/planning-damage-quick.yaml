# Quick planning-damage.yaml: the left-middle leg removed, the short wall's goal, 300 iterations,
# three seeds per planner (mcts: the repertoire as it is; rte: corrected from every move).
arena: arenas/wall-short.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}", damage: [{leg: 1, kind: removed}]}
swing: max_swing
max_steps: 40
seeds: [0, 1, 2]
variants:
  - {name: mcts, planner: {type: mcts, iterations: 300, expansion: astar}}
  - {name: rte, planner: {type: rte, iterations: 300, expansion: astar}}
