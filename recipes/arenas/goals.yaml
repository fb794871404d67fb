# Thesis 4.3.1 / figure 4.6: eight goals around the start at the centre (corners and side midpoints),
# no walls. 6 x 6 m: the goals are 2.5 m (sides) and 3.5 m (corners) from the start.
size: [6.0, 6.0]
origin: centre
start: [0.0, 0.0, 0.0]
goals: [[2.5, 0.0], [2.5, 2.5], [0.0, 2.5], [-2.5, 2.5], [-2.5, 0.0], [-2.5, -2.5], [0.0, -2.5], [2.5, -2.5]]
goal_radius: 0.25
