# A short wall: how far the detour reaches decides whether MCTS alone finds it (docs/planning.md).
# 4 x 4 m, start bottom left, goal bottom right, the wall covering 1.5 m (37 %) of the height; on
# the 8 x 8 m wall.yaml (and on a 4 x 4 m copy of it) the wall covers 69 %.
size: [4.0, 4.0]
origin: corner
walls:
  - {min: [1.9, 0.0], max: [2.1, 1.5], height: 0.5}
start: [0.5, 0.5, 0.0]
goals: [[3.5, 0.5]]
goal_radius: 0.25
