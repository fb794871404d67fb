# The hierarchical-against-single-layer study (thesis 4.2.2) at full fidelity over seeds: one layer 1
# (the controlled factor: both arms are compared given the same primitives), then layer 2 and the
# single-layer baseline at the thesis's budgets (180,100 walks each) on MuJoCo at its faithful
# timestep (1/300 s, no fast mode, no re-check), 5 seeds per arm. About 50 minutes per run on two
# idle cores, so about 8.5 hours in all; an interrupted study resumes where it stopped (run the same
# command again). Compare the arms with their spread:
#   qdframe compare runs/dllm-study-mujoco/layer2 runs/dllm-study-mujoco/single_layer --out runs/study-compare
# Run from any folder (paths are relative to this file), e.g. from the repository root: qdframe run recipes/dllm-study-mujoco.yaml
name: dllm-study-mujoco
description: >
  Layer 2 against the single-layer baseline, 5 seeds each at the thesis's budgets on MuJoCo at
  1/300 s: about 8.5 hours on 2 cores; it resumes where it stopped when run again.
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
  # and the reproduction report with the group table beside the thesis's numbers.
  - name: compare
    stage: compare
    inputs: {hierarchical: layer2, single_layer: single_layer}
  - name: report
    stage: dllm_report
    inputs: {layer1: layer1, layer2: layer2, single_layer: single_layer}
