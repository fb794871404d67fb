# The DLLM pipeline at the thesis's budgets. TAKES HOURS on 2 cores: layer 1 about 6 minutes
# (6 legs, 2 at a time), layer 2 and the baseline about 3 hours each (100 Hz fast mode with
# every elite re-checked at 240 Hz; measured 3 h 05 min and 3 h 36 min with other work running), layer 2 refined at 240 Hz about 20 minutes (100 more
# generations from the re-checked repertoire), the four planning scenarios tens of minutes, then the report
# (runs/dllm-paper/report/report.html). Every stage shows its progress on a terminal; an
# interrupted pipeline resumes where it stopped (run the same command again). To evaluate on a
# Dask cluster: qdframe run recipes/dllm-paper.yaml --set 'executor={type: dask, address: "tcp://HOST:8786"}'
# (applied to every recipe stage; docs/tutorials/dask.md).
# Run from any folder (paths are relative to this file), e.g. from the repository root: qdframe run recipes/dllm-paper.yaml
name: dllm-paper
description: >
  The thesis's budgets: this takes about 7 hours on 2 cores (layer 1 about 6 minutes, layer 2 and the
  baseline about 3 hours each, layer 2's refinement at 240 Hz about 20 minutes, planning tens of
  minutes); it resumes where it stopped when run again.
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: layer2
    recipe: hexapod-layer2.yaml
    inputs: {repertoires: layer1}
  - name: refined   # layer 2 evolved on at 240 Hz, refilling the cells its re-check lost
    recipe: hexapod-layer2-refine.yaml
    inputs: {repertoires: layer1, init: layer2}
  - {name: goals, stage: plan, params: {plan: planning-goals.yaml}, inputs: {repertoire: refined}}
  - {name: wall, stage: plan, params: {plan: planning-wall.yaml}, inputs: {repertoire: refined}}
  - {name: uneven, stage: plan, params: {plan: planning-uneven.yaml}, inputs: {repertoire: refined}}
  - {name: changing, stage: plan, params: {plan: planning-changing.yaml}, inputs: {repertoire: refined}}
  - {name: damage_goal, stage: plan, params: {plan: planning-damage.yaml}, inputs: {repertoire: refined}}
  - {name: damage_goals, stage: plan, params: {plan: planning-damage-goals.yaml}, inputs: {repertoire: refined}}
  # the baseline needs nothing above and takes hours: last, so planning on layer 2 is ready first
  - name: single_layer
    recipe: hexapod-single-layer.yaml
  - name: report
    stage: dllm_report
    inputs: {layer1: layer1, layer2: layer2, refined: refined, single_layer: single_layer, goals: goals,
             wall: wall, uneven: uneven, changing: changing,
             damage_goal: damage_goal, damage_goals: damage_goals}
