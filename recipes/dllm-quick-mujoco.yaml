# The quick DLLM pipeline (dllm-quick.yaml) on MuJoCo: the same stages and budgets, layer 2 and the
# baseline evaluated by MuJoCo at its faithful timestep (1/300 s, within a grid cell of a 1 kHz
# run; docs/hexapod-physics.md) instead of pybullet at 120 Hz; the planning robot reads the engine
# from the layer-2 run. Report: runs/dllm-quick-mujoco/report/report.md.
# Run from any folder (paths are relative to this file), e.g. from the repository root: qdframe run recipes/dllm-quick-mujoco.yaml
name: dllm-quick-mujoco
stages:
  - name: layer1
    recipe: hexapod-layer1-quick.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2-quick.yaml
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335]
    inputs: {repertoires: layer1}
  - name: single_layer
    recipe: hexapod-single-layer-quick.yaml
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335]
  - {name: goals, stage: plan, params: {plan: planning-goals-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: wall, stage: plan, params: {plan: planning-wall-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: uneven, stage: plan, params: {plan: planning-uneven-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: changing, stage: plan, params: {plan: planning-changing-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: damage_goal, stage: plan, params: {plan: planning-damage-quick.yaml}, inputs: {repertoire: layer2}}
  - {name: damage_goals, stage: plan, params: {plan: planning-damage-goals-quick.yaml}, inputs: {repertoire: layer2}}
  - name: report
    stage: dllm_report
    inputs: {layer1: layer1, layer2: layer2, single_layer: single_layer, goals: goals, wall: wall,
             uneven: uneven, changing: changing,
             damage_goal: damage_goal, damage_goals: damage_goals}
