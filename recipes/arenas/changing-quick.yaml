# Quick variant of changing.yaml: wall-quick.yaml with a band of 7-9 cm boxes over the wall (39).
size: [4.0, 3.0]
origin: corner
walls:
  - {min: [1.9, 0.0], max: [2.1, 1.8], height: 0.5}
terrain:
  - {min: [1.2, 1.85], max: [2.8, 3.0], spacing: 0.15, size: [0.03, 0.07], height: [0.07, 0.09], fill: 0.6, seed: 1}
start: [0.6, 0.6, 0.0]
goals: [[3.4, 0.6]]
goal_radius: 0.25
