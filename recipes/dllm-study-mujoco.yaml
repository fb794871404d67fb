# The hierarchical-against-single-layer study (thesis 4.2.2) at full fidelity over seeds: one layer 1
# (the controlled factor: both arms are compared given the same primitives), then layer 2 and the
# single-layer baseline at the thesis's budgets (180,100 walks each) on MuJoCo at its faithful
# timestep (1/300 s, no fast mode, no re-check), 5 seeds per arm. About 52 minutes per run on two
# idle cores, so about 9 hours to the main comparison (11.8 hours as the study ran, sharing the cores) (stages compare and report; between them
# the four planning scenarios on the 5 hierarchical repertoires, about 15 minutes); an
# interrupted study resumes where it stopped (run the same command again).
# Then the ablations that could explain where we differ from the thesis (the size of the quality
# gap, -0.26 against -0.13 rad there; the counts, 5,762 and 5,347 there): each changes one thing
# of both arms (or of the baseline), 3 seeds at 1,000 generations (90,100 walks a run; the thesis
# compares its curves there too), and its compare stage reads the main arms at generation 1,000
# (a run's first 1,000 generations do not depend on its budget), so the reference is not run twice:
#   fitted grids       each arm's 100 x 100 grid fitted to its own reach instead of the shared
#                      x +-1.25, y +-0.8 m (the reaches of the MuJoCo runs at 2,000 generations:
#                      layer 2 x -0.99..0.87, y -0.50..0.52 m over seeds 0-4, so x -1.05..0.95,
#                      y +-0.55 m; the single layer x -1.09..1.08, y -0.77..0.74 m over seeds 0-4, so
#                      x -1.15..1.15, y -0.8..0.75 m), which also tests whether the bounds
#                      explain the thesis's 5,347 (compare_fitted holds the main arms, on the shared
#                      grid at generation 1,000, beside them);
#   servo range        the baseline's yaw unclipped (task.yaw_limit = 3 pi/8, the range a1 and phi
#                      reach, within the servo's +-pi/2; self-collision on, as neighbouring feet
#                      would otherwise pass through each other) against pi/8, layer 1's range;
#   fitness readings   the arrival-orientation error read three other ways the thesis's
#                      "-|beta - lambda|" allows (qdframe_hexapod/fitness.py): unwrapped (the
#                      formula literally, in [-2 pi, 0]), axis (the tangent as a line, facing
#                      backwards along the arc as good as forwards), and no near-start rule
#                      (task.min_distance = 0: every walk scored against its arc's tangent).
# They run in that order (the fitted grids first: they bear on the counts and on the sides).
# 27 ablation runs of about 25 minutes each on 2 idle cores (60 walks/s; more with self-collision):
# about 12 hours more.
# Last, the tie-back to pybullet: one seed per arm evolved in pybullet at 1/240 s (no fast mode)
# for 250 generations, compared with the MuJoCo arms at generation 250 (stage compare_engines):
# 2 runs of 45 to 80 minutes (22,600 walks at 5 to 8.7 walks/s; measured 58 and 78 minutes on
# 2026-12-23; both fit one sitting of a 2-core machine, where 500 generations would not).
# On a Dask cluster: --set 'executor={type: dask, address: ...}' (docs/tutorials/dask.md).
# Compare the arms by hand, at any generation:
#   qdframe compare runs/dllm-study-mujoco/layer2 runs/dllm-study-mujoco/single_layer --generation 1000 --out runs/study-1000
# Run from any folder (paths are relative to this file), e.g. from the repository root: qdframe run recipes/dllm-study-mujoco.yaml
# (add --until report for the main comparison, its planning and its report only; the same command
# without it goes on from there).
name: dllm-study-mujoco
description: >
  Layer 2 against the single-layer baseline, 5 seeds each at the thesis's budgets on MuJoCo at
  1/300 s (about 9 hours on 2 idle cores) and the planning scenarios on each repertoire, then 27 ablation runs at 1,000 generations (about 12
  hours more), then one seed per arm in pybullet at 1/240 s for 250 generations (1.5 to 2.5 hours more); it resumes
  where it stopped when run again.
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2, 3, 4]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null]
    inputs: {repertoires: layer1}
  - name: single_layer
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2, 3, 4]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null]
  # Appended after the runs above (a new stage leaves the earlier stages' hashes, and so their
  # runs, as they are): the two arms compared over their seeds (median and inter-quartile curves,
  # the final figures with intervals, Mann-Whitney U; runs/dllm-study-mujoco/compare/comparison.md),
  # the planning scenarios over the repertoires, and the reproduction report with the group
  # tables beside the thesis's numbers.
  - name: compare
    stage: compare
    inputs: {hierarchical: layer2, single_layer: single_layer}
  # The four planning scenarios on each of the 5 hierarchical repertoires, planner seeds 0-4 (25
  # runs a scenario, pooled in its summary; the wall with MCTS + A* only, as MCTS alone does not get
  # round it): about 15 minutes in all.
  - name: goals
    stage: plan
    params: {plan: planning-goals.yaml, set: [seed=null, "seeds=[0, 1, 2, 3, 4]"]}
    inputs: {repertoire: layer2}
  - name: wall
    stage: plan
    params: {plan: planning-wall.yaml, set: [seed=null, "seeds=[0, 1, 2, 3, 4]",
             "variants=[{name: mcts_astar, mcts: {iterations: 1000, expansion: astar}}]"]}
    inputs: {repertoire: layer2}
  - name: uneven
    stage: plan
    params: {plan: planning-uneven.yaml, set: [seed=null, "seeds=[0, 1, 2, 3, 4]"]}
    inputs: {repertoire: layer2}
  - name: changing
    stage: plan
    params: {plan: planning-changing.yaml, set: [seed=null, "seeds=[0, 1, 2, 3, 4]"]}
    inputs: {repertoire: layer2}
  - name: report
    stage: dllm_report
    inputs: {layer1: layer1, layer2: layer2, single_layer: single_layer, goals: goals, wall: wall,
             uneven: uneven, changing: changing}
  # The ablations, appended after the main comparison (new stages leave the earlier ones' hashes).
  - name: compare_1000
    stage: compare
    params: {generation: 1000}
    inputs: {hierarchical: layer2, single_layer: single_layer}
  # grids fitted to each arm's reach
  - name: layer2_fitted
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
          "container.bounds=[[-1.05, 0.95], [-0.55, 0.55]]"]
    inputs: {repertoires: layer1}
  - name: single_fitted
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
          "container.bounds=[[-1.15, 1.15], [-0.8, 0.75]]"]
  - name: compare_fitted  # beside the main arms on the shared grid, read at generation 1,000
    stage: compare
    params: {allow_mismatch: true, generation: 1000}  # the fitted grids differ from the shared one, by design
    inputs: {hierarchical: layer2_fitted, single_layer: single_fitted, hierarchical_shared_grid: layer2,
             single_layer_shared_grid: single_layer}
  # the baseline's bounds
  - name: single_servo
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0, 1, 2]}
    set: [task.engine=mujoco, task.timestep=0.0033333333333333335, recheck=null, budget.generations=1000,
          task.yaw_limit=1.1780972450961724, task.self_collision=true]
  - name: compare_bounds
    stage: compare
    params: {generation: 1000}
    inputs: {hierarchical: layer2, single_layer: single_layer, single_layer_servo_range: single_servo}
  # the fitness readings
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
  # The tie-back to pybullet: one seed per arm evolved for 250 generations in pybullet at
  # 1/240 s (no fast mode, no re-check; its time is in the header), compared with the
  # MuJoCo arms at generation 250, so the study ties back to the pybullet runs of dllm-paper.yaml
  # (their metrics.csv holds generation 250 too).
  - name: layer2_pybullet
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0]}
    set: [task.engine=pybullet, task.timestep=0.004166666666666667, recheck=null, budget.generations=250]
    inputs: {repertoires: layer1}
  - name: single_pybullet
    recipe: hexapod-single-layer.yaml
    foreach: {seed: [0]}
    set: [task.engine=pybullet, task.timestep=0.004166666666666667, recheck=null, budget.generations=250]
  - name: compare_engines
    stage: compare
    params: {generation: 250}
    inputs: {hierarchical_mujoco: layer2, single_layer_mujoco: single_layer,
             hierarchical_pybullet: layer2_pybullet, single_layer_pybullet: single_pybullet}
