# Thesis 4.4.2 (adaptation in a changing environment): as wall.yaml, but the only way round the wall
# crosses uneven terrain at the top (about 500 boxes; pybullet cost grows with the box count).
size: [8.0, 8.0]
origin: corner
walls:
  - {min: [3.8, 0.0], max: [4.2, 5.5], height: 0.5}
terrain:
  - {min: [0.0, 5.5], max: [8.0, 8.0], spacing: 0.15, size: [0.05, 0.12], height: [0.01, 0.07], fill: 0.6, seed: 1}
start: [1.0, 1.0, 0.0]
goals: [[7.0, 1.0]]
goal_radius: 0.25
