# Four goals 0.8 m from the start, ahead, to the sides and behind, on flat ground (3 x 3 m).
size: [3.0, 3.0]
origin: centre
start: [0.0, 0.0, 0.0]
goals: [[0.8, 0.0], [0.0, 0.8], [-0.8, 0.0], [0.0, -0.8]]
goal_radius: 0.2
