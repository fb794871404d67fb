# Layers 1 and 2 of DLLM and the single-layer baseline, quick budgets, as one pipeline.
name: hexapod-quick
stages:
  - name: layer1
    recipe: hexapod-layer1-quick.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2-quick.yaml
    inputs: {repertoires: layer1}
  - name: single_layer
    recipe: hexapod-single-layer-quick.yaml
