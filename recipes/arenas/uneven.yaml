# Thesis 4.4.1 / figure 4.8: homogeneous uneven terrain, no walls: a 5 x 2 m strip covered with boxes
# 7-9 cm tall on a 0.15 m grid (60 % filled, 264 boxes). Heights measured with HexapodRobot
# (docs/planning.md): per controller the lowest swing (x = 0.4) trips about 5.8 times, x = 0.2 2.7,
# the highest (x = 0) 1.7.
size: [5.0, 2.0]
origin: corner
terrain:
  - {min: [0.0, 0.0], max: [5.0, 2.0], spacing: 0.15, size: [0.03, 0.07], height: [0.07, 0.09], fill: 0.6, seed: 1}
start: [0.5, 1.0, 0.0]
goals: [[4.5, 1.0]]
goal_radius: 0.3
