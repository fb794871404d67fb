# A 4 x 4 m room with a wall across half of it; the rover starts bottom left.
size: [4.0, 4.0]
origin: corner
walls:
  - {min: [1.8, 0.0], max: [2.2, 2.6]}
start: [0.6, 0.6, 0.0]
goals: [[3.3, 0.7]]
goal_radius: 0.3
