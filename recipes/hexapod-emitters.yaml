# Do stateful emitters help a 12-gene walking controller? Layer 2 by MAP-Elites
# (hexapod-layer2.yaml), by CMA-ME (hexapod-layer2-cma-me.yaml) and by Multi-Emitter MAP-Elites
# (hexapod-layer2-me-map-elites.yaml) at equal evaluations (the medium budget: 100 random walks
# and 9,000 more), three seeds each, on MuJoCo at 1/240 s (not its faithful 1/300 s), from one set of layer-1
# repertoires (the thesis's budget). Then, from the repository root:
#   qdframe compare runs/hexapod-emitters/map_elites runs/hexapod-emitters/cma_me runs/hexapod-emitters/me_map_elites
name: hexapod-emitters
description: >
  Layer 1 at the thesis's budget (about 6 minutes on 2 cores), then 9 layer-2 runs of 9,100
  MuJoCo walks each (about 4 minutes each on 2 cores).
stages:
  - name: layer1
    recipe: hexapod-layer1.yaml
    foreach: {task.leg: [0, 1, 2, 3, 4, 5], seed: [0, 1, 2, 3, 4, 5]}  # a seed per leg
    parallel: 2
  - name: map_elites
    recipe: hexapod-layer2.yaml
    foreach: {seed: [0, 1, 2]}
    set: &mujoco [task.engine=mujoco, task.timestep=0.004166666666666667, recheck=null,
                  budget.generations=null, budget.evaluations=9100]
    inputs: {repertoires: layer1}
  - name: cma_me
    recipe: hexapod-layer2-cma-me.yaml
    foreach: {seed: [0, 1, 2]}
    set: *mujoco
    inputs: {repertoires: layer1}
  - name: me_map_elites
    recipe: hexapod-layer2-me-map-elites.yaml
    foreach: {seed: [0, 1, 2]}
    set: *mujoco
    inputs: {repertoires: layer1}
