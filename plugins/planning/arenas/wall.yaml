# Thesis 4.3.2 (obstacle avoidance): start bottom left, goal bottom right, a wall in between.
size: [4.0, 4.0]
origin: corner
walls:
  - {min: [1.8, 0.0], max: [2.2, 2.6], height: 0.5}
start: [0.6, 0.6, 0.0]
goals: [[3.4, 0.6]]
goal_radius: 0.25
