# The planning plugin drives the rover round the wall with its repertoire.
plugins: [rover_plugin]
arena: arena.yaml
repertoire: runs/rover
robot: {type: rover, walks: "${repertoire}"}
planner: {type: mcts, iterations: 300}
adaptation: {type: fixed, value: 0.0}   # the rover has no swing height to adapt
max_steps: 30
