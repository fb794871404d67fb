# Equivalent mutants of the planning plugin's modules (the second pass: mpc, arena, runner, plan, ...):
# changes that cannot alter behaviour, left out of benchmarks/mutation.py's score. Key: 'file | function |
# old line(s)  ->  new line(s)', as mutation.py prints a survivor; value: why.
? plugins/planning/qdframe_planning/mpc.py | run_mpc | start_cell = grid.nearest_free(grid.cell_of(start[:2]))  ->  start_cell = grid.nearest_free(grid.cell_of(start[:3]))
: 'OccupancyGrid.cell_of reads xy[0] and xy[1] only: the yaw in third place is never read'
? 'plugins/planning/qdframe_planning/mpc.py | run_mpc | if not guide.reachable(pose[:2]):  ->  if not guide.reachable(pose[:3]):'
: 'AStarGuide.reachable passes xy only to OccupancyGrid.cell_of, which reads xy[0] and xy[1]: the yaw in third place is never read'
? plugins/planning/qdframe_planning/mpc.py | run_goals | pose = np.asarray(start, dtype=float).reshape(3)  ->  pose = np.asarray(start, dtype=float).reshape(None)
: 'this pose is only passed to run_mpc as its start, and run_mpc converts it again (np.asarray(start, dtype=float).reshape(3)): any start of 3 numbers gives the same (3,) floats, any other fails there with the same reshape error'
? plugins/planning/qdframe_planning/mpc.py | run_goals | pose = np.asarray(start, dtype=float).reshape(3)  ->  pose = np.asarray(start, dtype=None).reshape(3)
: 'this pose is only passed to run_mpc as its start, and run_mpc converts it to float itself (np.asarray(start, dtype=float).reshape(3)): the same (3,) floats'
? plugins/planning/qdframe_planning/mpc.py | run_goals | pose = np.asarray(start, dtype=float).reshape(3)  ->  pose = np.asarray(start, ).reshape(3)
: 'this pose is only passed to run_mpc as its start, and run_mpc converts it to float itself (np.asarray(start, dtype=float).reshape(3)): the same (3,) floats'
? 'plugins/planning/qdframe_planning/mpc.py | run_goals | for goal in np.asarray(goals, dtype=float).reshape(-1, 2):  ->  for goal in np.asarray(goals, dtype=None).reshape(-1, 2):'
: 'each goal row is only passed to run_mpc, which converts it to float itself (np.asarray(goal, dtype=float).reshape(2)): the same (2,) floats (numpy converts numeric strings to float alike in both places)'
? 'plugins/planning/qdframe_planning/mpc.py | run_goals | for goal in np.asarray(goals, dtype=float).reshape(-1, 2):  ->  for goal in np.asarray(goals, ).reshape(-1, 2):'
: 'each goal row is only passed to run_mpc, which converts it to float itself (np.asarray(goal, dtype=float).reshape(2)): the same (2,) floats (numpy converts numeric strings to float alike in both places)'
? 'plugins/planning/qdframe_planning/mpc.py | run_goals | for goal in np.asarray(goals, dtype=float).reshape(-1, 2):  ->  for goal in np.asarray(goals, dtype=float).reshape(-2, 2):'
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
'plugins/planning/qdframe_planning/synthetic.py | arc_repertoire | while len(out) < n:  ->  while len(out) <= n:': 'only out[:n] is returned and np.vstack appends each new batch after the rows already kept: an extra batch when exactly n are kept changes rows beyond the n-th only (the generator is local to the call)'
? plugins/planning/qdframe_planning/synthetic.py | arc_repertoire | p = rng.uniform(-1.0, 1.0, size=(2 * n, 2)) * np.asarray(reach)  ->  p = rng.uniform(-1.0, size=(2 * n, 2)) * np.asarray(reach)
: 'the same call: Generator.uniform(low, high=1.0, size): high defaults to 1.0, so the draws are identical'
? plugins/planning/qdframe_planning/synthetic.py | arc_repertoire | p = rng.uniform(-1.0, 1.0, size=(2 * n, 2)) * np.asarray(reach)  ->  p = rng.uniform(-1.0, 1.0, size=(3 * n, 2)) * np.asarray(reach)
: Generator.uniform fills the array from one stream in order, so batches of 3n pairs are the same pairs in the same order as batches of 2n (the loop draws the next batch from where the last ended); the kept pairs are the stream's accepted pairs in order and the first n are returned either way (test_synthetic_oracles.py checks them against pairs drawn one by one)
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | self.actions = np.asarray(actions, dtype=float)  ->  self.actions = np.asarray(actions, )
: 'integer actions give the same values: dx and dy only multiply the float cos and sin of the yaw, and dyaw is added to a float normal draw'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | self.actions = np.asarray(actions, dtype=float)  ->  self.actions = np.asarray(actions, dtype=None)
: 'integer actions give the same values: dx and dy only multiply the float cos and sin of the yaw, and dyaw is added to a float normal draw'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | raw = np.asarray(walls, dtype=float).reshape(-1, 4)  ->  raw = np.asarray(walls, dtype=None).reshape(-1, 4)
: 'integer walls give the same values: inflate converts them to float, border_boxes are float, and segment_box_entry only subtracts them from the float positions (boxes - p0)'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | raw = np.asarray(walls, dtype=float).reshape(-1, 4)  ->  raw = np.asarray(walls, ).reshape(-1, 4)
: 'integer walls give the same values: inflate converts them to float, border_boxes are float, and segment_box_entry only subtracts them from the float positions (boxes - p0)'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | raw = np.asarray(walls, dtype=float).reshape(-1, 4)  ->  raw = np.asarray(walls, dtype=float).reshape(-2, 4)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | self.pose = np.asarray(pose, dtype=float).copy()  ->  self.pose = np.asarray(pose, dtype=None).copy()
: 'an integer start pose gives the same values: __call__ computes the move in float (math.cos, math.sin, normal draws) and builds the new pose as a float array from end[0], end[1] and a float yaw, also when blocked (end = start); .copy() keeps the caller''s array unmoved either way'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | self.pose = np.asarray(pose, dtype=float).copy()  ->  self.pose = np.asarray(pose, ).copy()
: 'an integer start pose gives the same values: __call__ computes the move in float (math.cos, math.sin, normal draws) and builds the new pose as a float array from end[0], end[1] and a float yaw, also when blocked (end = start); .copy() keeps the caller''s array unmoved either way'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((0, 3)))  ->  centres, half = terrain if terrain is not None else (np.zeros((1, 3)), np.zeros((0, 3)))
: 'without terrain the boxes are centres[:, :2] -/+ half[:, :2]: a (1, 2) and a (0, 2) array broadcast to (0, 2), so terrain_boxes is (0, 4) either way and _terrain_hits returns 0 on len(terrain_boxes) == 0 before reading anything else'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((0, 3)))  ->  centres, half = terrain if terrain is not None else (np.zeros((0, 4)), np.zeros((0, 3)))
: 'without terrain only centres[:, :2] is read: (0, 2) from a (0, 3) or a (0, 4) array, so terrain_boxes is (0, 4) either way and _terrain_hits returns 0 on len(terrain_boxes) == 0'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((0, 3)))  ->  centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((1, 3)))
: 'without terrain the boxes are centres[:, :2] -/+ half[:, :2]: a (0, 2) and a (1, 2) array broadcast to (0, 2), so terrain_boxes is (0, 4) either way and _terrain_hits returns 0 on len(terrain_boxes) == 0 before reading the heights (then (1,) instead of (0,))'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__init__ | centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((0, 3)))  ->  centres, half = terrain if terrain is not None else (np.zeros((0, 3)), np.zeros((0, 4)))
: 'without terrain only half[:, :2] and half[:, 2] are read: (0, 2) and (0,) from a (0, 3) or a (0, 4) array, so the boxes and heights are the same empty arrays'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__call__ | hit = ((t > 0) & (t <= 1)).any() or (segment_box_entry(start[None], end[None], self.raw_boxes) <= 1).any()  ->  hit = ((t > 0) & (t <= 2)).any() or (segment_box_entry(start[None], end[None], self.raw_boxes) <= 1).any()
: 'segment_box_entry returns t in [0, 1] or inf (enter is clipped to leave <= 1, else inf): t <= 2 and t <= 1 select the same entries'
? plugins/planning/qdframe_planning/synthetic.py | KinematicExecutor.__call__ | hit = ((t > 0) & (t <= 1)).any() or (segment_box_entry(start[None], end[None], self.raw_boxes) <= 1).any()  ->  hit = ((t > 0) & (t <= 1)).any() or (segment_box_entry(start[None], end[None], self.raw_boxes) <= 2).any()
: 'segment_box_entry returns t in [0, 1] or inf (enter is clipped to leave <= 1, else inf): t <= 2 and t <= 1 select the same entries'
? plugins/planning/qdframe_planning/outputs.py | group_table | f"| {_ci(g['controllers'], '{:.1f}')} | {_ci(g['sim_seconds'], '{:.0f}')} "  ->  f"| {_ci(g['controllers'], '{:.1F}')} | {_ci(g['sim_seconds'], '{:.0f}')} "
: the f and F formats differ only for inf and nan (inf / INF); controllers are sums of whole step counts (trajectory_doc's len(episode.steps)), and group_stats keeps groups of 2 runs or more, so the mean and the t half width are always finite
? plugins/planning/qdframe_planning/outputs.py | _between_table | f"{_ci(g['controllers'], '{:.1f}')} | {_ci(g['path_ratio'])} | {_ci(g['energy'], '{:.1f}')} "  ->  f"{_ci(g['controllers'], '{:.1F}')} | {_ci(g['path_ratio'])} | {_ci(g['energy'], '{:.1f}')} "
: 'the f and F formats differ only for inf and nan (inf / INF); this cell is the mean and t half width over 2 or more repertoires (between_repertoires) of group_stats'' controllers means, themselves means of sums of whole step counts: always finite'
? plugins/planning/qdframe_planning/commands.py | PlanStage.run | (out / "summary.json").write_text(json.dumps(plain(pooled), indent=1))  ->  (out / "summary.json").write_text(json.dumps(plain(pooled), indent=None))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/commands.py | PlanStage.run | (out / "summary.json").write_text(json.dumps(plain(pooled), indent=1))  ->  (out / "summary.json").write_text(json.dumps(plain(pooled), ))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/commands.py | PlanStage.run | (out / "summary.json").write_text(json.dumps(plain(pooled), indent=1))  ->  (out / "summary.json").write_text(json.dumps(plain(pooled), indent=2))
: 'only the JSON''s layout (indent): every variant parses to the same document'
? plugins/planning/qdframe_planning/commands.py | _is_arena | return ({"start", "goals"} <= set(raw) and bool(set(raw) & {"size", "map"})  ->  return ({"start", "goals"} < set(raw) and bool(set(raw) & {"size", "map"})
: a subset and a proper subset differ only when the keys are exactly start and goals, and then the next condition (size or map among the keys) is false either way
