# The third use in about ten minutes: hierarchical against single-layer evolution (thesis 4.2.2),
# 3 seeds per arm on MuJoCo at its faithful 1/300 s, as recipes/dllm-study-mujoco.yaml runs it at
# the thesis's budget, here at 100 generations of 90 (9,100 walks a run, 5 % of the thesis's
# 180,100). One layer 1 at the quick budget feeds the three hierarchical seeds; the compare stage
# tests the arms over their seeds (3 against 3: no p below 0.1 is possible), and the report
# opens with what was run and its verdicts beside the thesis's figures.
#   qdframe run recipes/study-quick.yaml            -> runs/study-quick/report/report.html
name: study-quick
description: >
  Hierarchical against single-layer evolution, 3 seeds per arm at 100 generations on MuJoCo at
  1/300 s (about 10 minutes on 2 cores), compared over the seeds, with its report.
stages:
  - name: layer1
    recipe: hexapod-layer1-quick.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=100]
    inputs: {repertoires: layer1}
  - name: single_layer
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=100]
  - name: compare
    stage: compare
    inputs: {hierarchical: layer2, single_layer: single_layer}
  - name: report
    stage: dllm_report
    params: {title: "Hierarchical against single-layer evolution: a quick study"}
    inputs: {layer1: layer1, layer2: layer2, single_layer: single_layer}
