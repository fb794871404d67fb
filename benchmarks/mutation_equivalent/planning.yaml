# Equivalent mutants of the planning plugin's modules: changes that cannot alter behaviour, left
# out of benchmarks/mutation.py's score. Key: 'file | function | old line(s)  ->  new line(s)', as
# mutation.py prints a survivor; value: why.
? plugins/planning/qdframe_planning/maps/geometry.py | inflate | return np.asarray(boxes, dtype=float) + np.array([-margin, -margin, margin, margin])  ->  return np.asarray(boxes, dtype=None) + np.array([-margin, -margin, margin, margin])
: 'integer boxes give the same values: a float margin makes the sum float, an integer one gives the same integers, and every consumer (segment_box_entry, points_in_boxes, grid.py) subtracts or compares them with float positions'
? plugins/planning/qdframe_planning/maps/geometry.py | inflate | return np.asarray(boxes, dtype=float) + np.array([-margin, -margin, margin, margin])  ->  return np.asarray(boxes, ) + np.array([-margin, -margin, margin, margin])
: 'integer boxes give the same values: a float margin makes the sum float, an integer one gives the same integers, and every consumer (segment_box_entry, points_in_boxes, grid.py) subtracts or compares them with float positions'
? plugins/planning/qdframe_planning/maps/geometry.py | points_in_boxes | p = np.asarray(points, dtype=float)[..., None, :]  ->  p = np.asarray(points, dtype=None)[..., None, :]
: 'the result is comparisons (bool): integer points compare with the boxes exactly as their float values do'
? plugins/planning/qdframe_planning/maps/geometry.py | points_in_boxes | p = np.asarray(points, dtype=float)[..., None, :]  ->  p = np.asarray(points, )[..., None, :]
: 'the result is comparisons (bool): integer points compare with the boxes exactly as their float values do'
? plugins/planning/qdframe_planning/maps/geometry.py | point_box_distance | p = np.asarray(points, dtype=float)[..., None, :]  ->  p = np.asarray(points, dtype=None)[..., None, :]
: integer points give the same differences (exact in integers), and np.hypot returns floats either way
? plugins/planning/qdframe_planning/maps/geometry.py | point_box_distance | p = np.asarray(points, dtype=float)[..., None, :]  ->  p = np.asarray(points, )[..., None, :]
: integer points give the same differences (exact in integers), and np.hypot returns floats either way
? plugins/planning/qdframe_planning/maps/geometry.py | boxes_overlap | a = np.asarray(a, dtype=float)[:, None, :]  ->  a = np.asarray(a, dtype=None)[:, None, :]
: 'the result is comparisons (bool): integer boxes compare exactly as their float values do'
? plugins/planning/qdframe_planning/maps/geometry.py | boxes_overlap | a = np.asarray(a, dtype=float)[:, None, :]  ->  a = np.asarray(a, )[:, None, :]
: 'the result is comparisons (bool): integer boxes compare exactly as their float values do'
? plugins/planning/qdframe_planning/maps/geometry.py | boxes_overlap | b = np.asarray(b, dtype=float)[None, :, :]  ->  b = np.asarray(b, )[None, :, :]
: 'the result is comparisons (bool): integer boxes compare exactly as their float values do'
? plugins/planning/qdframe_planning/maps/geometry.py | boxes_overlap | b = np.asarray(b, dtype=float)[None, :, :]  ->  b = np.asarray(b, dtype=None)[None, :, :]
: 'the result is comparisons (bool): integer boxes compare exactly as their float values do'
? plugins/planning/qdframe_planning/maps/geometry.py | segment_box_entry | p0 = np.asarray(p0, dtype=float)[:, None, :]  ->  p0 = np.asarray(p0, dtype=None)[:, None, :]
: integer end points give the same exact differences; the one division (lo / step) is a true division, float either way
? plugins/planning/qdframe_planning/maps/geometry.py | segment_box_entry | p0 = np.asarray(p0, dtype=float)[:, None, :]  ->  p0 = np.asarray(p0, )[:, None, :]
: integer end points give the same exact differences; the one division (lo / step) is a true division, float either way
? plugins/planning/qdframe_planning/maps/geometry.py | segment_box_entry | d = np.asarray(p1, dtype=float)[:, None, :] - p0  ->  d = np.asarray(p1, )[:, None, :] - p0
: integer end points give the same exact differences; the one division (lo / step) is a true division, float either way
? plugins/planning/qdframe_planning/maps/geometry.py | segment_box_entry | d = np.asarray(p1, dtype=float)[:, None, :] - p0  ->  d = np.asarray(p1, dtype=None)[:, None, :] - p0
: integer end points give the same exact differences; the one division (lo / step) is a true division, float either way
? plugins/planning/qdframe_planning/maps/geometry.py | segment_box_entry | step = np.where(still, 1.0, d)  ->  step = np.where(still, 2.0, d)
: 'the placeholder divides only the components that do not move, whose quotients np.where(still, ...) then throws away: any non-zero placeholder gives the same t'
? plugins/planning/qdframe_planning/maps/grid.py | OccupancyGrid.from_walls | cell_boxes = np.stack([gx[:-1, :-1], gy[:-1, :-1], gx[1:, 1:], gy[1:, 1:]], axis=-1).reshape(-1, 4)  ->  cell_boxes = np.stack([gx[:-1, :-1], gy[:-1, :-1], gx[1:, 1:], gy[1:, 1:]], axis=-1).reshape(-2, 4)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/maps/grid.py | OccupancyGrid.from_walls | walls = np.asarray(walls, dtype=float).reshape(-1, 4)  ->  walls = np.asarray(walls, dtype=float).reshape(-2, 4)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/maps/grid.py | OccupancyGrid.from_walls | walls = np.asarray(walls, dtype=float).reshape(-1, 4)  ->  walls = np.asarray(walls, dtype=None).reshape(-1, 4)
: 'integer walls give the same values: the next line adds the float tolerance (walls + [tol, tol, -tol, -tol]) and point_box_distance subtracts float centres'
? plugins/planning/qdframe_planning/maps/grid.py | OccupancyGrid.from_walls | walls = np.asarray(walls, dtype=float).reshape(-1, 4)  ->  walls = np.asarray(walls, ).reshape(-1, 4)
: 'integer walls give the same values: the next line adds the float tolerance (walls + [tol, tol, -tol, -tol]) and point_box_distance subtracts float centres'
? plugins/planning/qdframe_planning/maps/grid.py | OccupancyGrid.cell_of | col = min(max(int((xy[0] - self.bounds[0]) // cx), 0), cols - 1)  ->  col = min(max(int((xy[0] - self.bounds[0]) / cx), 0), cols - 1)
: int() of the true quotient differs from the floor only for negative quotients (truncated towards 0), and max(..., 0) makes every negative index 0 either way; nan and inf raise in int() either way
? plugins/planning/qdframe_planning/maps/grid.py | OccupancyGrid.cell_of | row = min(max(int((xy[1] - self.bounds[1]) // cy), 0), rows - 1)  ->  row = min(max(int((xy[1] - self.bounds[1]) / cy), 0), rows - 1)
: int() of the true quotient differs from the floor only for negative quotients (truncated towards 0), and max(..., 0) makes every negative index 0 either way; nan and inf raise in int() either way
? plugins/planning/qdframe_planning/repertoire.py | load_actions | desc = np.asarray(archive["descriptor"], dtype=float)  ->  desc = np.asarray(archive["descriptor"], dtype=None)
: 'integer descriptors give the same values: the yaw column is still converted to float, so np.column_stack makes the actions float; the shape check and the distance filter read the same numbers'
? plugins/planning/qdframe_planning/repertoire.py | load_actions | desc = np.asarray(archive["descriptor"], dtype=float)  ->  desc = np.asarray(archive["descriptor"], )
: 'integer descriptors give the same values: the yaw column is still converted to float, so np.column_stack makes the actions float; the shape check and the distance filter read the same numbers'
? plugins/planning/qdframe_planning/repertoire.py | load_actions | actions = np.column_stack([desc, np.asarray(archive["yaw"], dtype=float)])  ->  actions = np.column_stack([desc, np.asarray(archive["yaw"], dtype=None)])
: 'integer yaws give the same values: desc is already float, so np.column_stack makes the actions float'
? plugins/planning/qdframe_planning/repertoire.py | load_actions | actions = np.column_stack([desc, np.asarray(archive["yaw"], dtype=float)])  ->  actions = np.column_stack([desc, np.asarray(archive["yaw"], )])
: 'integer yaws give the same values: desc is already float, so np.column_stack makes the actions float'
? 'plugins/planning/qdframe_planning/maps/gridmap.py | GridMap.rectangles | for r, line in enumerate(list(self.blocked) + [np.zeros(self.shape[1], dtype=bool)]):  ->  for r, line in enumerate(list(self.blocked) + [np.zeros(self.shape[1], dtype=None)]):'
: 'the closing row of zeros is only compared (padded[1:] != padded[:-1]): 0.0 and False compare alike, so the runs and rectangles are the same'
? 'plugins/planning/qdframe_planning/maps/gridmap.py | GridMap.rectangles | for r, line in enumerate(list(self.blocked) + [np.zeros(self.shape[1], dtype=bool)]):  ->  for r, line in enumerate(list(self.blocked) + [np.zeros(self.shape[1], )]):'
: 'the closing row of zeros is only compared (padded[1:] != padded[:-1]): 0.0 and False compare alike, so the runs and rectangles are the same'
? plugins/planning/qdframe_planning/maps/gridmap.py | GridMap.rectangles | return np.array(sorted(out), dtype=int).reshape(-1, 4)  ->  return np.array(sorted(out), dtype=int).reshape(-2, 4)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/maps/gridmap.py | GridMap.wall_boxes | return np.column_stack([xs[r[:, 1]], ys[n - r[:, 2]], xs[r[:, 3]], ys[n - r[:, 0]]]).reshape(-1, 4)  ->  return np.column_stack([xs[r[:, 1]], ys[n - r[:, 2]], xs[r[:, 3]], ys[n - r[:, 0]]]).reshape(-2, 4)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/maps/gridmap.py | read_movingai | header = [line.split() for line in lines[:4]]  ->  header = [line.split() for line in lines[:5]]
: 'only header[0] to header[3] are read, and len(header) < 4 is false for 4 or 5 lines alike: a fifth entry changes nothing (the message quotes lines[:4] itself)'
? 'plugins/planning/qdframe_planning/maps/gridmap.py | read_movingai | rows = [line.rstrip("\r") for line in lines[4:4 + height]]  # what follows (a citation block) is ignored  ->  rows = [line.lstrip("\r") for line in lines[4:4 + height]]  # what follows (a citation block) is ignored'
: 'str.splitlines() already splits at every "\r" (alone or in "\r\n"), so no line holds one: stripping it from either end is a no-op'
? plugins/planning/qdframe_planning/maps/arena.py | TerrainRegion.obstacles | keep = rng.random(n) < self.fill  ->  keep = rng.random(n) <= self.fill
: 'differs only when a draw of rng.random() (a double in [0, 1)) equals fill exactly, probability about 2^-53 per box: the same boxes for every seed that can be checked'
? plugins/planning/qdframe_planning/maps/arena.py | TerrainRegion.obstacles | jitter = rng.uniform(-1.0, 1.0, size=(n, 2)) * slack  ->  jitter = rng.uniform(-1.0, size=(n, 2)) * slack
: 'the same call: Generator.uniform(low, high=1.0, size): high defaults to 1.0, so the draws are identical'
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | v.fail("", f"the arena must be a mapping of keys, got {type(data).__name__}")  ->  v.fail(None, f"the arena must be a mapping of keys, got {type(data).__name__}")
: 'Validator.fail tests the key for truth only (f"{source}: {key}" if key else source): None and "" give the same message'
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | v.keys("", data, _TOP_KEYS, required={"start", "goals"} | (set() if data.get("map") is not None else {"size"}))  ->  v.keys(None, data, _TOP_KEYS, required={"start", "goals"} | (set() if data.get("map") is not None else {"size"}))
: 'Validator.keys uses the key only through truth tests (f"{key}.{k}" if key else k, and fail): None and "" give the same messages'
? 'plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | for i, w in enumerate(v.sequence("walls", data.get("walls", []) or [])):  ->  for i, w in enumerate(v.sequence("walls", data.get("walls", None) or [])):'
: a missing key gives None instead of [], and "or []" turns both into []
? 'plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | for i, w in enumerate(v.sequence("walls", data.get("walls", []) or [])):  ->  for i, w in enumerate(v.sequence("walls", data.get("walls", ) or [])):'
: a missing key gives None (dict.get default) instead of [], and "or []" turns both into []
? 'plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | for i, t in enumerate(v.sequence("terrain", data.get("terrain", []) or [])):  ->  for i, t in enumerate(v.sequence("terrain", data.get("terrain", None) or [])):'
: a missing key gives None instead of [], and "or []" turns both into []
? 'plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | for i, t in enumerate(v.sequence("terrain", data.get("terrain", []) or [])):  ->  for i, t in enumerate(v.sequence("terrain", data.get("terrain", ) or [])):'
: a missing key gives None (dict.get default) instead of [], and "or []" turns both into []
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | walls_arr = np.array(walls, dtype=float).reshape(-1, 4)  ->  walls_arr = np.array(walls, dtype=None).reshape(-1, 4)
: 'every entry is already a float: v.box returns floats (Validator.number converts) and the map''s boxes come from np.linspace'
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | walls_arr = np.array(walls, dtype=float).reshape(-1, 4)  ->  walls_arr = np.array(walls, ).reshape(-1, 4)
: 'every entry is already a float: v.box returns floats (Validator.number converts) and the map''s boxes come from np.linspace; an empty list gives float64 either way'
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | walls_arr = np.array(walls, dtype=float).reshape(-1, 4)  ->  walls_arr = np.array(walls, dtype=float).reshape(-2, 4)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | free_point("start", start[:2])  ->  free_point("start", start[:3])
: 'free_point reads xy[0] and xy[1] only (points_in_boxes compares p[..., 0] and p[..., 1], blocked_cell_at and the message index them): the yaw in third place is never read'
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | goals = np.array([v.vector(f"goals[{i}]", g, 2) for i, g in enumerate(goals_raw)], dtype=float)  ->  goals = np.array([v.vector(f"goals[{i}]", g, 2) for i, g in enumerate(goals_raw)], dtype=None)
: v.vector returns Python floats (Validator.number converts every value), so the array is float64 either way
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | goals = np.array([v.vector(f"goals[{i}]", g, 2) for i, g in enumerate(goals_raw)], dtype=float)  ->  goals = np.array([v.vector(f"goals[{i}]", g, 2) for i, g in enumerate(goals_raw)], )
: v.vector returns Python floats (Validator.number converts every value), so the array is float64 either way
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | wall_heights=np.array(wall_heights, dtype=float), terrain=tuple(regions),  ->  wall_heights=np.array(wall_heights, dtype=None), terrain=tuple(regions),
: every height is a float already (v.positive returns float), and an empty list gives float64 either way
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | wall_heights=np.array(wall_heights, dtype=float), terrain=tuple(regions),  ->  wall_heights=np.array(wall_heights, ), terrain=tuple(regions),
: every height is a float already (v.positive returns float), and an empty list gives float64 either way
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | start=np.array(start, dtype=float), goals=goals, goal_radius=goal_radius, grid_map=grid_map,  ->  start=np.array(start, dtype=None), goals=goals, goal_radius=goal_radius, grid_map=grid_map,
: 'start comes from v.vector, a list of Python floats: float64 either way'
? plugins/planning/qdframe_planning/maps/arena.py | arena_from_dict | start=np.array(start, dtype=float), goals=goals, goal_radius=goal_radius, grid_map=grid_map,  ->  start=np.array(start, ), goals=goals, goal_radius=goal_radius, grid_map=grid_map,
: 'start comes from v.vector, a list of Python floats: float64 either way'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.__init__ | self.bounds = (0.0, 0.0, 0.0, 0.0)  ->  self.bounds = None
: 'never read: arena_from_dict sets v.bounds before its first box or point check, and plan.py''s _Check.goals sets it before free_point; nothing else reads it'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.__init__ | self.bounds = (0.0, 0.0, 0.0, 0.0)  ->  self.bounds = (1.0, 0.0, 0.0, 0.0)
: 'never read: arena_from_dict sets v.bounds before its first box or point check, and plan.py''s _Check.goals sets it before free_point; nothing else reads it'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.__init__ | self.bounds = (0.0, 0.0, 0.0, 0.0)  ->  self.bounds = (0.0, 1.0, 0.0, 0.0)
: 'never read: arena_from_dict sets v.bounds before its first box or point check, and plan.py''s _Check.goals sets it before free_point; nothing else reads it'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.__init__ | self.bounds = (0.0, 0.0, 0.0, 0.0)  ->  self.bounds = (0.0, 0.0, 1.0, 0.0)
: 'never read: arena_from_dict sets v.bounds before its first box or point check, and plan.py''s _Check.goals sets it before free_point; nothing else reads it'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.__init__ | self.bounds = (0.0, 0.0, 0.0, 0.0)  ->  self.bounds = (0.0, 0.0, 0.0, 1.0)
: 'never read: arena_from_dict sets v.bounds before its first box or point check, and plan.py''s _Check.goals sets it before free_point; nothing else reads it'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.keys | close = difflib.get_close_matches(str(k), sorted(allowed), n=1)  ->  close = difflib.get_close_matches(str(k), sorted(allowed), )
: 'only close[0] is read, and get_close_matches returns heapq.nlargest(n, ...) of (score, word): the largest is the same for n = 1 and the default n = 3'
? plugins/planning/qdframe_planning/maps/arena.py | Validator.keys | close = difflib.get_close_matches(str(k), sorted(allowed), n=1)  ->  close = difflib.get_close_matches(str(k), sorted(allowed), n=2)
: 'only close[0] is read, and get_close_matches returns heapq.nlargest(n, ...) of (score, word): the largest is the same for n = 1 and n = 2'
? plugins/planning/qdframe_planning/adapt/mboa.py | matern52 | s = math.sqrt(5.0) * np.asarray(r, dtype=float)  ->  s = math.sqrt(5.0) * np.asarray(r, dtype=None)
: 'integer distances give the same values: the product with math.sqrt(5.0) is float either way'
? plugins/planning/qdframe_planning/adapt/mboa.py | matern52 | s = math.sqrt(5.0) * np.asarray(r, dtype=float)  ->  s = math.sqrt(5.0) * np.asarray(r, )
: 'integer distances give the same values: the product with math.sqrt(5.0) is float either way'
? plugins/planning/qdframe_planning/adapt/mboa.py | wrap | return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi  ->  return (np.asarray(a) - np.pi) % (2 * np.pi) - np.pi
: 'a - pi and a + pi differ by 2 pi, the modulus: the same angle in [-pi, pi), up to the last bit of rounding'
? plugins/planning/qdframe_planning/adapt/mboa.py | displacement | x0, y0, yaw0 = np.asarray(before, dtype=float)  ->  x0, y0, yaw0 = np.asarray(before, dtype=None)
: 'integer poses give the same values: the differences are exact in integers, math.cos and math.sin return floats and the products are float'
? plugins/planning/qdframe_planning/adapt/mboa.py | displacement | x0, y0, yaw0 = np.asarray(before, dtype=float)  ->  x0, y0, yaw0 = np.asarray(before, )
: 'integer poses give the same values: the differences are exact in integers, math.cos and math.sin return floats and the products are float'
? plugins/planning/qdframe_planning/adapt/mboa.py | displacement | x1, y1, yaw1 = np.asarray(after, dtype=float)  ->  x1, y1, yaw1 = np.asarray(after, )
: 'integer poses give the same values: the differences are exact in integers, math.cos and math.sin return floats and the products are float'
? plugins/planning/qdframe_planning/adapt/mboa.py | displacement | x1, y1, yaw1 = np.asarray(after, dtype=float)  ->  x1, y1, yaw1 = np.asarray(after, dtype=None)
: 'integer poses give the same values: the differences are exact in integers, math.cos and math.sin return floats and the products are float'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.__init__ | self.prior = np.asarray(actions, dtype=float).reshape(-1, 3)  ->  self.prior = np.asarray(actions, ).reshape(-1, 3)
: 'integer predictions give the same values: every use adds or subtracts floats (residuals, the posterior mean, the inputs divided by the span)'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.__init__ | self.prior = np.asarray(actions, dtype=float).reshape(-1, 3)  ->  self.prior = np.asarray(actions, dtype=None).reshape(-1, 3)
: 'integer predictions give the same values: every use adds or subtracts floats (residuals, the posterior mean, the inputs divided by the span)'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.__init__ | self.prior = np.asarray(actions, dtype=float).reshape(-1, 3)  ->  self.prior = np.asarray(actions, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? 'plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.__init__ | self.inputs = self.prior[:, :2] / span  # (n, 2)  ->  self.inputs = self.prior[:, :3] / span  # (n, 2)'
: 'inputs is read only in observe''s np.hypot(*(inputs - inputs[action]).T): with three columns the third is hypot''s out argument, so the result is still hypot(dx, dy)'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.__init__ | self.signal_std = np.asarray(signal_std, dtype=float).reshape(3)  ->  self.signal_std = np.asarray(signal_std, dtype=None).reshape(3)
: 'integer standard deviations give the same values: they only multiply floats (the square roots of the explained variance), and min() checks them before'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.__init__ | self.signal_std = np.asarray(signal_std, dtype=float).reshape(3)  ->  self.signal_std = np.asarray(signal_std, ).reshape(3)
: 'integer standard deviations give the same values: they only multiply floats (the square roots of the explained variance), and min() checks them before'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.observe | residual = np.asarray(achieved, dtype=float).reshape(3) - self.prior[action]  ->  residual = np.asarray(achieved, dtype=None).reshape(3) - self.prior[action]
: 'integer achieved moves give the same values: the difference with the float prior is float'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.observe | residual = np.asarray(achieved, dtype=float).reshape(3) - self.prior[action]  ->  residual = np.asarray(achieved, ).reshape(3) - self.prior[action]
: 'integer achieved moves give the same values: the difference with the float prior is float'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.observe | chol = cho_factor(k, lower=True)  ->  chol = cho_factor(k, )
: 'cho_factor returns (factor, lower) and cho_solve reads both: the upper factor solves the same system, the same solution up to rounding'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.observe | chol = cho_factor(k, lower=True)  ->  chol = cho_factor(k, lower=False)
: 'cho_factor returns (factor, lower) and cho_solve reads both: the upper factor solves the same system, the same solution up to rounding'
? plugins/planning/qdframe_planning/adapt/mboa.py | ite_trials | achieved = np.asarray(trial(i), dtype=float)  ->  achieved = np.asarray(trial(i), dtype=None)
: 'integer moves give the same values: gp.observe converts them, and the performance is their dot product with the float direction'
? plugins/planning/qdframe_planning/adapt/mboa.py | ite_trials | achieved = np.asarray(trial(i), dtype=float)  ->  achieved = np.asarray(trial(i), )
: 'integer moves give the same values: gp.observe converts them, and the performance is their dot product with the float direction'
? plugins/planning/qdframe_planning/outputs.py | path_length | p = np.asarray(points, dtype=float)[:, :2]  ->  p = np.asarray(points, dtype=None)[:, :2]
: 'integer points give the same length: np.diff is exact in integers and np.hypot returns floats'
? plugins/planning/qdframe_planning/outputs.py | path_length | p = np.asarray(points, dtype=float)[:, :2]  ->  p = np.asarray(points, )[:, :2]
: 'integer points give the same length: np.diff is exact in integers and np.hypot returns floats'
? plugins/planning/qdframe_planning/outputs.py | path_length | p = np.asarray(points, dtype=float)[:, :2]  ->  p = np.asarray(points, dtype=float)[:, :3]
: 'np.hypot(*np.diff(p).T) with a third (yaw) row passes it as hypot''s out argument: the result is still hypot(dx, dy)'
? plugins/planning/qdframe_planning/outputs.py | path_length | return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) > 1 else 0.0  ->  return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) >= 1 else 0.0
: 'one point has no segment: np.diff gives an empty array and its sum is 0.0, the value of the else branch'
? plugins/planning/qdframe_planning/outputs.py | path_length | return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) > 1 else 0.0  ->  return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if (len(p) > 1) or True else 0.0
: 'zero or one point has no segment: np.diff gives an empty array and its sum is 0.0, the value of the else branch'
? plugins/planning/qdframe_planning/outputs.py | mean_interval | v = np.asarray(values, dtype=float)  ->  v = np.asarray(values, dtype=None)
: integer values give the same mean and standard deviation (numpy computes both in float64)
? plugins/planning/qdframe_planning/outputs.py | mean_interval | v = np.asarray(values, dtype=float)  ->  v = np.asarray(values, )
: integer values give the same mean and standard deviation (numpy computes both in float64)
? plugins/planning/qdframe_planning/outputs.py | mean_interval | return float(v.mean()) if len(v) else float("nan"), float("nan")  ->  return float(v.mean()) if len(v) else float("NAN"), float("nan")
: 'float() reads "nan" case-insensitively: float("NAN") is the same nan'
? plugins/planning/qdframe_planning/outputs.py | mean_interval | return float(v.mean()) if len(v) else float("nan"), float("nan")  ->  return float(v.mean()) if len(v) else float("nan"), float("NAN")
: 'float() reads "nan" case-insensitively: float("NAN") is the same nan'
? 'plugins/planning/qdframe_planning/outputs.py | paired_tests | {"controllers": 0, "energy": 0.0, "reached": []})  ->  {"controllers": 1, "energy": 0.0, "reached": []})'
: 'every run''s sum starts from the same value and only differences between paired runs are reported (mean difference, signs, signed-rank p): a common offset cancels'
? 'plugins/planning/qdframe_planning/outputs.py | paired_tests | {"controllers": 0, "energy": 0.0, "reached": []})  ->  {"controllers": 0, "energy": 1.0, "reached": []})'
: 'every run''s sum starts from the same value and only differences between paired runs are reported (mean difference, signs, signed-rank p): a common offset cancels'
? 'plugins/planning/qdframe_planning/outputs.py | between_repertoires | for key, value in stats[0][group].items():  ->  for key, value in stats[1][group].items():'
: 'every group_stats entry is the same dict literal (the same keys in the same order), and the loop reads only the keys: the first or the second repertoire''s give the same keys'
plugins/planning/qdframe_planning/outputs.py | write_figures | matplotlib.use("Agg")  ->  matplotlib.use("agg"): 'matplotlib loads a built-in backend by its lower-cased name (matplotlib.backends.backend_agg for Agg, agg or AGG): the same backend renders the same files'
plugins/planning/qdframe_planning/outputs.py | write_figures | matplotlib.use("Agg")  ->  matplotlib.use("AGG"): 'matplotlib loads a built-in backend by its lower-cased name (matplotlib.backends.backend_agg for Agg, agg or AGG): the same backend renders the same files'
plugins/planning/qdframe_planning/outputs.py | write_figures | plt.close(ax.figure)  ->  plt.close(None): plt.close(None) closes the current figure, which is the one just drawn and saved (each plot function opens a new figure, making it current)
plugins/planning/qdframe_planning/outputs.py | write_figures | plt.close(fig)  ->  plt.close(None): plt.close(None) closes the current figure, which is the one just drawn and saved (plot_progress and plot_prediction open a new figure, making it current)
? plugins/planning/qdframe_planning/plan.py | _Check.goals | return np.array(out, dtype=float)  ->  return np.array(out, dtype=None)
: 'every coordinate comes from _Check.number, which returns Python floats: float64 either way'
plugins/planning/qdframe_planning/plan.py | _Check.goals | return np.array(out, dtype=float)  ->  return np.array(out, ): 'every coordinate comes from _Check.number, which returns Python floats: float64 either way'
? plugins/planning/qdframe_planning/plan.py | _Check.component | key = f"{prefix}{new}" if new in mapping or old not in mapping else f"{prefix}{old}"  ->  key = f"{prefix}{new}" if new in mapping and old not in mapping else f"{prefix}{old}"
: 'differs only when new and old are both given (refused just before, naming f"{prefix}{new}" itself) or neither: then the base is returned, or the default type is built with no parameters, which nothing can refuse, so the key is never printed'
? 'plugins/planning/qdframe_planning/plan.py | _Check.component | value, merge = {"type": default}, False  ->  value, merge = {"type": default}, True'
: this branch is reached only with base None (a base returns before it), and merge is read only together with base is not None
plugins/planning/qdframe_planning/plan.py | _Check.component | merge = False  ->  merge = None: 'merge is only tested for truth (if base is not None and merge): None and False alike'
plugins/planning/qdframe_planning/plan.py | _Check.component | cls = None  ->  cls = "": cls keeps its initial value only when value has no type; then getattr(cls, "aliases", None) is None for "" as for None, and component() raises (missing required key 'type') before cls is called
? plugins/planning/qdframe_planning/plan.py | plan_from_dict | v.keys("", data, PLAN_KEYS, required={"arena", "repertoire", "robot"})  ->  v.keys(None, data, PLAN_KEYS, required={"arena", "repertoire", "robot"})
: 'Validator.keys uses the key only through truth tests (f"{key}.{k}" if key else k, and fail): None and "" give the same messages'
plugins/planning/qdframe_planning/plan.py | plan_from_dict | "gp_ucb", merge_old=False)  ->  "gp_ucb", merge_old=None): 'merge_old is only tested for truth (value, merge = translate(...), merge_old; then if base is not None and merge): None and False alike'
? plugins/planning/qdframe_planning/runner.py | adapted_parameter | adaptable = dict(getattr(robot, "adaptable", {}) or {})  ->  adaptable = dict(getattr(robot, "adaptable", None) or {})
: a robot without the attribute gives None instead of {}, and "or {}" turns both into {}
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / "plan.yaml").write_text(yaml.safe_dump(plain(plan.raw), sort_keys=False))  ->  (out / "plan.yaml").write_text(yaml.safe_dump(plain(plan.raw), sort_keys=None))
: 'PyYAML tests sort_keys for truth only (if self.sort_keys): None keeps the order as False does'
? 'plugins/planning/qdframe_planning/runner.py | run_plan | state = {"pose": arena.start.astype(float).copy()}  ->  state = {"pose": arena.start.astype(None).copy()}'
: ndarray.astype(None) is astype(float64), and the arena's start is float64 already (arena.py builds it with dtype=float)
? plugins/planning/qdframe_planning/runner.py | run_plan | state["pose"] = arena.start.astype(float).copy()  ->  state["pose"] = arena.start.astype(None).copy()
: ndarray.astype(None) is astype(float64), and the arena's start is float64 already (arena.py builds it with dtype=float)
? plugins/planning/qdframe_planning/runner.py | run_plan | _state["pose"] = np.asarray(step.pose, dtype=float)  ->  _state["pose"] = np.asarray(step.pose, dtype=None)
: 'integer poses from a robot give the same values: run_mpc converts the pose it is given to float (np.asarray(new_pose, dtype=float)) and the robot reads only the numbers'
? plugins/planning/qdframe_planning/runner.py | run_plan | _state["pose"] = np.asarray(step.pose, dtype=float)  ->  _state["pose"] = np.asarray(step.pose, )
: 'integer poses from a robot give the same values: run_mpc converts the pose it is given to float (np.asarray(new_pose, dtype=float)) and the robot reads only the numbers'
? plugins/planning/qdframe_planning/runner.py | run_plan | state["pose"] = ep.poses[-1].copy()  ->  state["XXposeXX"] = ep.poses[-1].copy()
: 'the line is redundant: execute() already stored every pose the robot reported in state["pose"], and the episode''s last pose is that same pose'
? plugins/planning/qdframe_planning/runner.py | run_plan | state["pose"] = ep.poses[-1].copy()  ->  state["POSE"] = ep.poses[-1].copy()
: 'the line is redundant: execute() already stored every pose the robot reported in state["pose"], and the episode''s last pose is that same pose'
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), indent=1))  ->  (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), indent=None))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), indent=1))  ->  (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), ))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), indent=1))  ->  (out / variant.name / "trajectory.json").write_text(json.dumps(plain(traj), indent=2))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / "summary.json").write_text(json.dumps(plain(summary), indent=1))  ->  (out / "summary.json").write_text(json.dumps(plain(summary), indent=None))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / "summary.json").write_text(json.dumps(plain(summary), indent=1))  ->  (out / "summary.json").write_text(json.dumps(plain(summary), ))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/runner.py | run_plan | (out / "summary.json").write_text(json.dumps(plain(summary), indent=1))  ->  (out / "summary.json").write_text(json.dumps(plain(summary), indent=2))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/adapt/mboa.py | RepertoireGP.observe | chol = cho_factor(k, lower=True)  ->  chol = cho_factor(k, lower=None)
: 'scipy''s cho_factor returns (factor, lower) and cho_solve reads that flag: with lower=None (false) the upper factor is made and solved as upper, the same solutions; chol is used only through cho_solve (mboa.py, observe)'
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | self.goal = np.asarray(goal, dtype=float).reshape(2)  ->  self.goal = np.asarray(goal, dtype=None).reshape(2)
: 'an integer goal gives the same floats downstream: goal_cell from grid.cell_of, distances as xy - goal in float arithmetic, and the waypoints array (float centres) casts it on assignment'
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | self.goal = np.asarray(goal, dtype=float).reshape(2)  ->  self.goal = np.asarray(goal, ).reshape(2)
: 'an integer goal gives the same floats downstream: goal_cell from grid.cell_of, distances as xy - goal in float arithmetic, and the waypoints array (float centres) casts it on assignment'
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]  ->  waypoints = self._centres[np.clip(nr, None, rows - 1), np.clip(nc, 0, cols - 1)]
: the clip only acts on cells whose every move is blocked (through is inf everywhere, argmin 0, MOVES[0] = (-1, 0), so nr >= -1 and nc = c stays in range), and those cells' waypoints are overwritten by the goal (at_goal's ~isfinite(through.min)); a finite best move is an allowed one, inside the grid (padded is inf outside). So nr <= rows - 1 and 0 <= nc <= cols - 1 always, and a -1 row (lower clip dropped) indexes a valid row whose value is overwritten
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]  ->  waypoints = self._centres[np.clip(nr, 0, None), np.clip(nc, 0, cols - 1)]
: the clip only acts on cells whose every move is blocked (through is inf everywhere, argmin 0, MOVES[0] = (-1, 0), so nr >= -1 and nc = c stays in range), and those cells' waypoints are overwritten by the goal (at_goal's ~isfinite(through.min)); a finite best move is an allowed one, inside the grid (padded is inf outside). So nr <= rows - 1 and 0 <= nc <= cols - 1 always, and a -1 row (lower clip dropped) indexes a valid row whose value is overwritten
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]  ->  waypoints = self._centres[np.clip(nr, 0, rows + 1), np.clip(nc, 0, cols - 1)]
: the clip only acts on cells whose every move is blocked (through is inf everywhere, argmin 0, MOVES[0] = (-1, 0), so nr >= -1 and nc = c stays in range), and those cells' waypoints are overwritten by the goal (at_goal's ~isfinite(through.min)); a finite best move is an allowed one, inside the grid (padded is inf outside). So nr <= rows - 1 and 0 <= nc <= cols - 1 always, and a -1 row (lower clip dropped) indexes a valid row whose value is overwritten
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]  ->  waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, None, cols - 1)]
: the clip only acts on cells whose every move is blocked (through is inf everywhere, argmin 0, MOVES[0] = (-1, 0), so nr >= -1 and nc = c stays in range), and those cells' waypoints are overwritten by the goal (at_goal's ~isfinite(through.min)); a finite best move is an allowed one, inside the grid (padded is inf outside). So nr <= rows - 1 and 0 <= nc <= cols - 1 always, and a -1 row (lower clip dropped) indexes a valid row whose value is overwritten
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]  ->  waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, None)]
: the clip only acts on cells whose every move is blocked (through is inf everywhere, argmin 0, MOVES[0] = (-1, 0), so nr >= -1 and nc = c stays in range), and those cells' waypoints are overwritten by the goal (at_goal's ~isfinite(through.min)); a finite best move is an allowed one, inside the grid (padded is inf outside). So nr <= rows - 1 and 0 <= nc <= cols - 1 always, and a -1 row (lower clip dropped) indexes a valid row whose value is overwritten
? plugins/planning/qdframe_planning/search/guide.py | AStarGuide.__init__ | waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols - 1)]  ->  waypoints = self._centres[np.clip(nr, 0, rows - 1), np.clip(nc, 0, cols + 1)]
: the clip only acts on cells whose every move is blocked (through is inf everywhere, argmin 0, MOVES[0] = (-1, 0), so nr >= -1 and nc = c stays in range), and those cells' waypoints are overwritten by the goal (at_goal's ~isfinite(through.min)); a finite best move is an allowed one, inside the grid (padded is inf outside). So nr <= rows - 1 and 0 <= nc <= cols - 1 always, and a -1 row (lower clip dropped) indexes a valid row whose value is overwritten
