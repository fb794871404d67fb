# The quick planning scenarios as one pipeline: a small repertoire (layer 1 quick, layer 2 quick:
# 1,100 walks), then the four quick plan recipes with it (plan stage; plan paths are relative to
# this file). `qdframe run recipes/planning-quick.yaml`.
name: planning-quick
stages:
  - name: layer1
    recipe: hexapod-layer1-quick.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2-quick.yaml
    inputs: {repertoires: layer1}
  - {name: goals, stage: plan, params: {plan: planning-goals-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: wall, stage: plan, params: {plan: planning-wall-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: uneven, stage: plan, params: {plan: planning-uneven-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: changing, stage: plan, params: {plan: planning-changing-quick.yaml}, inputs: {repertoire: layer2}}
