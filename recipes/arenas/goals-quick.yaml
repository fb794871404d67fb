# Quick variant of goals.yaml: 3 x 3 m, the eight goals 1 m (sides) and 1.4 m (corners) from the start.
size: [3.0, 3.0]
origin: centre
start: [0.0, 0.0, 0.0]
goals: [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [-1.0, 1.0], [-1.0, 0.0], [-1.0, -1.0], [0.0, -1.0], [1.0, -1.0]]
goal_radius: 0.25
