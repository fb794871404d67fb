# A grid-map arena (plugins/planning/arenas/rooms.yaml: 4 x 3 m of 0.25 m cells, a wall between
# start and goal, a pillar beside the goal): MCTS + A* at 300 iterations on the map's 16 x 12 cells.
arena: ../plugins/planning/arenas/rooms.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
planner: {type: mcts, iterations: 300, expansion: astar}
adaptation: max_swing
max_steps: 40
seed: 0
