# Layers 1 and 2 of DLLM and the single-layer baseline: layer 1 at the thesis's budget, layer 2
# and the baseline cut to 100 generations (about 25 minutes in all on 2 cores instead of hours): the
# medium comparison of docs/beyond-the-thesis.md. Then:
#   qdframe compare runs/hexapod-medium/layer2 runs/hexapod-medium/single_layer
name: hexapod-medium
description: >
  Layer 1 at the thesis's budget (about 6 minutes), layer 2 and the baseline at 100 generations
  (about 12 and 8 minutes on 2 cores, 100 Hz fast mode with the elites re-checked at 240 Hz).
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2.yaml
    inputs: {repertoires: layer1}
    set: [budget.generations=100]
  - name: single_layer
    recipe: hexapod-single-layer.yaml
    set: [budget.generations=100]
