# The repertoire the planning recipes use by default (runs/planning-repertoire/layer2): layer 1 quick
# (6 legs) and layer 2 at the quick recipe's settings with 100 generations (5,100 walks at 120 Hz,
# about 12 min on 2 busy cores). `qdframe run recipes/planning-repertoire.yaml`.
name: planning-repertoire
stages:
  - name: layer1
    recipe: hexapod-layer1-quick.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2-quick.yaml
    set: ["budget.generations=100"]
    inputs: {repertoires: layer1}
