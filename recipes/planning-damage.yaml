# Damage recovery, one goal: the hexapod with its left-middle leg (1) removed walks to the goal of
# the short wall (arenas/wall-short.yaml, 3 m away round a 1.5 m wall) with the intact robot's
# controllers. mcts plans with the repertoire's predictions as they are; rte (Reset-free Trial and
# Error) corrects them from every controller the damaged robot executes (M-BOA's GP), reset-free.
# Five seeds per planner; summary.md pools them (mean and 95 % interval). The damaged robot walks
# about half as far per controller as the intact one, hence the cap of 100 controllers. Other damage:
# --set "robot.damage=[{leg: 1, kind: stuck}]" or "[{leg: 0, kind: shortened, factor: 0.5}]".
arena: arenas/wall-short.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}", damage: [{leg: 1, kind: removed}]}
swing: max_swing
max_steps: 100
seeds: [0, 1, 2, 3, 4]
variants:
  - {name: mcts, planner: {type: mcts, iterations: 1000, expansion: astar}}
  - {name: rte, planner: {type: rte, iterations: 1000, expansion: astar}}
