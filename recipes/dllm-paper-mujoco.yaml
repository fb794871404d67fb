# The DLLM pipeline at the thesis's budgets on MuJoCo, at full fidelity: layer 2 and the baseline
# (180,100 evaluations each) evolved by MuJoCo at its faithful timestep (1/300 s, within a grid cell
# of a 1 kHz run; docs/hexapod-physics.md), so there is no fast mode, no re-check and no refinement
# stage; planning uses layer 2 as evolved (the planning robot reads the engine from its run).
# An interrupted pipeline resumes where it stopped (run the same command again).
# Run from any folder (paths are relative to this file), e.g. from the repository root: qdframe run recipes/dllm-paper-mujoco.yaml
name: dllm-paper-mujoco
description: >
  The thesis's budgets on MuJoCo at full fidelity: layer 2 and the baseline take about 52 minutes
  each on 2 idle cores (layer 2 measured 52 min 06 s; 66 minutes with other work on the cores; see
  docs/hexapod-physics.md), layer 1 about 6 minutes, planning tens of minutes; it resumes where it
  stopped when run again.
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2.yaml
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null]
    inputs: {repertoires: layer1}
  - {name: goals, stage: plan, params: {plan: planning-goals.yaml}, inputs: {repertoire: layer2}}
  - {name: wall, stage: plan, params: {plan: planning-wall.yaml}, inputs: {repertoire: layer2}}
  - {name: uneven, stage: plan, params: {plan: planning-uneven.yaml}, inputs: {repertoire: layer2}}
  - {name: changing, stage: plan, params: {plan: planning-changing.yaml}, inputs: {repertoire: layer2}}
  - {name: damage_goal, stage: plan, params: {plan: planning-damage.yaml}, inputs: {repertoire: layer2}}
  - {name: damage_goals, stage: plan, params: {plan: planning-damage-goals.yaml}, inputs: {repertoire: layer2}}
  - name: single_layer
    recipe: hexapod-single-layer.yaml
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null]
  - name: report
    stage: dllm_report
    inputs: {layer1: layer1, layer2: layer2, single_layer: single_layer, goals: goals, wall: wall,
             uneven: uneven, changing: changing,
             damage_goal: damage_goal, damage_goals: damage_goals}
