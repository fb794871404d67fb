# Thesis 4.3.2 / figure 4.7 (deceptive wall): start bottom left, goal bottom right, a wall in between
# that forces a detour over its top. Same as plugins/planning/arenas/wall.yaml (8 x 8 m).
size: [8.0, 8.0]
origin: corner
walls:
  - {min: [3.8, 0.0], max: [4.2, 5.5], height: 0.5}
start: [1.0, 1.0, 0.0]
goals: [[7.0, 1.0]]
goal_radius: 0.25
