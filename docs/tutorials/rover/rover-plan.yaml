# The planning plugin drives the rover round the wall with its repertoire.
plugins: [rover_plugin]
arena: arena.yaml
repertoire: runs/rover
robot: {type: rover, walks: "${repertoire}"}
swing: {policy: fixed, value: 0.0}
mcts: {iterations: 300}
max_steps: 30
