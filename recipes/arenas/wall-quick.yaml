# Quick variant of wall.yaml: 4 x 3 m, a 1.8 m wall between start and goal (2.8 m apart).
size: [4.0, 3.0]
origin: corner
walls:
  - {min: [1.9, 0.0], max: [2.1, 1.8], height: 0.5}
start: [0.6, 0.6, 0.0]
goals: [[3.4, 0.6]]
goal_radius: 0.25
