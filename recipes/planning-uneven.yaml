# Thesis 4.4.1 / figure 4.8: homogeneous uneven terrain (7-9 cm boxes), no walls; the lowest swing
# (min_swing, x = 0.4), the highest (max_swing, x = 0) and BO adaptation. Compare controllers to the
# goal and total energy (summary.md, progress.png). Terrain and penalty: docs/planning.md.
arena: arenas/uneven.yaml
repertoire: runs/planning-repertoire/layer2   # or --set repertoire=RUN (a complete layer-2 run folder)
robot: {type: hexapod, walks: "${repertoire}"}   # repertoires, timestep, coupling from its recipe.yaml
mcts: {iterations: 1000, expansion: astar}
max_steps: 30
seed: 0
variants:
  - {name: min_swing, swing: min_swing}
  - {name: max_swing, swing: max_swing}
  - {name: bo, swing: bo}
