# Quick variant of uneven.yaml: a 2.5 x 1.2 m strip (75 boxes), goal 1.8 m ahead.
size: [2.5, 1.2]
origin: corner
terrain:
  - {min: [0.0, 0.0], max: [2.5, 1.2], spacing: 0.15, size: [0.03, 0.07], height: [0.07, 0.09], fill: 0.6, seed: 1}
start: [0.35, 0.6, 0.0]
goals: [[2.15, 0.6]]
goal_radius: 0.3
