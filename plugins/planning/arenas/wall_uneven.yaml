# Thesis 4.4.2 (adaptation in a changing environment): as wall.yaml, but the only way round the wall
# crosses a strip of uneven terrain at the top.
size: [4.0, 4.0]
origin: corner
walls:
  - {min: [1.8, 0.0], max: [2.2, 2.6], height: 0.5}
terrain:
  - {min: [0.0, 2.6], max: [4.0, 4.0], spacing: 0.1, size: [0.04, 0.08], height: [0.01, 0.06], fill: 0.8, seed: 1}
start: [0.6, 0.6, 0.0]
goals: [[3.4, 0.6]]
goal_radius: 0.25
