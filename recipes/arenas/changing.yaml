# Thesis 4.4.2 / figure 4.9 (changing terrain): wall.yaml, but the way over the wall crosses a band of
# uneven terrain (boxes 7-9 cm, as uneven.yaml): flat -> obstacles -> flat. The band covers the detour
# (x 2.5-5.5 m, above the wall), 194 boxes.
size: [8.0, 8.0]
origin: corner
walls:
  - {min: [3.8, 0.0], max: [4.2, 5.5], height: 0.5}
terrain:
  - {min: [2.5, 5.55], max: [5.5, 8.0], spacing: 0.15, size: [0.03, 0.07], height: [0.07, 0.09], fill: 0.6, seed: 1}
start: [1.0, 1.0, 0.0]
goals: [[7.0, 1.0]]
goal_radius: 0.25
