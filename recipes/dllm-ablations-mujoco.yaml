# Ablations of the hierarchical-against-single-layer comparison (issue 14): what could explain
# why our baseline's controllers are as good as the hierarchy's, where the thesis finds them worse
# (-0.26 against -0.13 rad). Each ablation changes one thing of both arms (or of the baseline),
# 3 seeds each at 1,000 generations (90,100 walks a run; the thesis compares its curves there
# too), on MuJoCo at 1/300 s like recipes/dllm-study-mujoco.yaml, from one layer 1:
#   reference          today's recipes: hierarchical (layer2) and single layer (single);
#   servo range        the baseline's yaw unclipped (task.yaw_limit = 3 pi/8, the range a1 and phi
#                      reach, within the servo's +-pi/2; self-collision on, as neighbouring feet
#                      would otherwise pass through each other) against pi/8, layer 1's range;
#   fitness readings   the arrival-orientation error read three other ways the thesis's
#                      "-|beta - lambda|" allows (qdframe_hexapod/fitness.py): unwrapped (the
#                      formula literally, in [-2 pi, 0]), axis (the tangent as a line, facing
#                      backwards along the arc as good as forwards), and no near-start rule
#                      (task.min_distance = 0: every walk scored against its arc's tangent);
#   fitted grids       each arm's 100 x 100 grid fitted to its own reach instead of the shared
#                      x +-1.25, y +-0.8 m: hierarchical x -0.9..0.85, y +-0.5 m (MuJoCo layer 2 at
#                      1,240 generations reached x -0.84..0.71, y -0.38..0.48 m), single layer
#                      x -0.9..0.85, y +-0.7 m (the pybullet baseline reached y -0.65..0.60 m).
# Each compare_* stage writes the arms' group table (median [IQR], mean (95 % interval),
# Mann-Whitney U, p, A12) and curves. 33 runs of about 37 minutes each on 2 idle cores (40
# walks/s): about 21 hours, plus 5 minutes of layer 1; an interrupted run resumes when run again.
# On a Dask cluster: --set executor.type=dask (docs/tutorials/dask.md).
# Run from any folder (paths are relative to this file), e.g. from the repository root:
#   qdframe run recipes/dllm-ablations-mujoco.yaml
name: dllm-ablations-mujoco
description: >
  Ablations of layer 2 against the single-layer baseline: 33 runs of 90,100 MuJoCo walks (3 seeds
  per arm and variant, 1,000 generations): about 21 hours on 2 cores; it resumes where it stopped.
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  # reference
  - name: layer2
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: &mujoco [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000]
    inputs: {repertoires: layer1}
  - name: single
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: *mujoco
  # the baseline's bounds
  - name: single_servo
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
          task.yaw_limit=1.1780972450961724, task.self_collision=true]
  - name: compare_bounds
    stage: compare
    inputs: {hierarchical: layer2, single_layer: single, single_layer_servo_range: single_servo}
  # the fitness readings
  - name: compare_direction
    stage: compare
    inputs: {hierarchical: layer2, single_layer: single}
  - name: layer2_unwrapped
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: &unwrapped [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null,
                     budget.generations=1000, task.orientation=unwrapped, outputs.qd_offset=-6.283185307179586]
    inputs: {repertoires: layer1}
  - name: single_unwrapped
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: *unwrapped
  - name: compare_unwrapped
    stage: compare
    inputs: {hierarchical: layer2_unwrapped, single_layer: single_unwrapped}
  - name: layer2_axis
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: &axis [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
                task.orientation=axis]
    inputs: {repertoires: layer1}
  - name: single_axis
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: *axis
  - name: compare_axis
    stage: compare
    inputs: {hierarchical: layer2_axis, single_layer: single_axis}
  - name: layer2_no_near_start
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: &no_near_start [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null,
                         budget.generations=1000, task.min_distance=0.0]
    inputs: {repertoires: layer1}
  - name: single_no_near_start
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: *no_near_start
  - name: compare_no_near_start
    stage: compare
    inputs: {hierarchical: layer2_no_near_start, single_layer: single_no_near_start}
  # grids fitted to each arm's reach
  - name: layer2_fitted
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
          "container.bounds=[[-0.9, 0.85], [-0.5, 0.5]]"]
    inputs: {repertoires: layer1}
  - name: single_fitted
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
          "container.bounds=[[-0.9, 0.85], [-0.7, 0.7]]"]
  - name: compare_fitted
    stage: compare
    inputs: {hierarchical: layer2_fitted, single_layer: single_fitted}
