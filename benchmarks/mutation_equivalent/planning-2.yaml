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
