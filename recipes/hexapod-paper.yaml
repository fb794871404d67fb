# Layers 1 and 2 of DLLM and the single-layer baseline at the thesis's budgets (tables 4.1, 4.2).
# Takes hours on 2 cores: layer 1 about 5 minutes (6 legs, 2 at a time), layer 2 and the
# baseline about 2.5 hours each (100 Hz fast mode, elites re-checked at 240 Hz). Progress is
# shown per stage; an interrupted pipeline resumes where it stopped (qdframe run again), and
# budgets live in the stage recipes. For a cluster:
# --set 'executor={type: dask, address: "tcp://HOST:8786"}' (applied to every recipe stage).
name: hexapod-paper
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2.yaml
    inputs: {repertoires: layer1}
  - name: single_layer
    recipe: hexapod-single-layer.yaml
