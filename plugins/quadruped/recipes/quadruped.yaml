# The quadruped's layers 1 and 2, its single-layer baseline, and the planning plugin walking it to
# four goals, as one pipeline (a few minutes on 2 cores; the plan stage needs qdframe-planning):
#   qdframe run plugins/quadruped/recipes/quadruped.yaml --out runs/quadruped
#   qdframe compare runs/quadruped/layer2 runs/quadruped/single_layer
name: quadruped
stages:
  - name: layer1
    recipe: quadruped-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3], seed: [0, 1, 2, 3]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: quadruped-layer2.yaml
    inputs: {repertoires: layer1}
  - name: single_layer
    recipe: quadruped-single-layer.yaml
  - {name: goals, stage: plan, params: {plan: quadruped-goals.yaml}, inputs: {repertoire: layer2}}
