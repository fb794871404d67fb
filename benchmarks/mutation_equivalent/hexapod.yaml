# Mutants of the hexapod plugin's modules (and the quadruped's tasks) that cannot change behaviour,
# keyed as benchmarks/mutation.py prints them: 'file | function | old  ->  new'.
"plugins/hexapod/qdframe_hexapod/baseline.py | baseline_trajectories | g = np.asarray(genomes, dtype=float)  ->  g = np.asarray(genomes, dtype=None)": >-
  g is only reshaped and handed to primitives.joint_angles, which converts it with dtype=float itself;
  an integer array gives the same angles.
"plugins/hexapod/qdframe_hexapod/baseline.py | baseline_trajectories | g = np.asarray(genomes, dtype=float)  ->  g = np.asarray(genomes, )": >-
  as dtype=None: primitives.joint_angles converts the genotypes with dtype=float.
"plugins/hexapod/qdframe_hexapod/baseline.py | baseline_trajectories | g = g.reshape(-1, g.shape[-1])  ->  g = g.reshape(-2, g.shape[-1])": >-
  numpy (the installed 2.x) takes any negative size as the one unknown dimension: reshape(-2, k) is reshape(-1, k).
"plugins/hexapod/qdframe_hexapod/baseline.py | baseline_trajectories | angles = primitives.joint_angles(g.reshape(-1, 3), t)  # (n L, steps, 3)  ->  angles = primitives.joint_angles(g.reshape(-2, 3), t)  # (n L, steps, 3)": >-
  numpy takes any negative size as the unknown dimension: reshape(-2, 3) is reshape(-1, 3).
"plugins/hexapod/qdframe_hexapod/baseline.py | baseline_trajectories | angles = primitives.joint_angles(g.reshape(-1, 3), t)  # (n L, steps, 3)  ->  angles = primitives.joint_angles(g.reshape(-1, ), t)  # (n L, steps, 3)": >-
  primitives.joint_angles reshapes its genotypes to (-1, 3) first, so a flat array gives the same rows.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | random_collection | while sum(len(o) for o in out) < size:  ->  while sum(len(o) for o in out) <= size:": >-
  with exactly size valid genotypes in hand the loop draws one more batch, appended after them; the
  result is the first size rows of the concatenation, the same rows.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | random_collection | g = rng.uniform(primitives.GENOME_LOW, primitives.GENOME_HIGH, size=(2 * size, 3))  ->  g = rng.uniform(primitives.GENOME_LOW, size=(2 * size, 3))": >-
  Generator.uniform's default high is 1.0, and GENOME_HIGH is (1, 1, 1): the same draws.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | study | order = np.argsort(born, kind=\"stable\")  ->  order = np.argsort(born, kind=None)": >-
  the order only changes members within one generation; every prefix used (counts at the marks, by
  searchsorted side right) holds whole generations, and coverage is a count of distinct cells, so
  every curve and the final figures are the same.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | study | order = np.argsort(born, kind=\"stable\")  ->  order = np.argsort(born, )": >-
  as kind=None: prefixes at the marks hold whole generations, and coverage counts distinct cells.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | study | order = np.argsort(born, kind=\"stable\")  ->  order = np.argsort(born, kind=\"STABLE\")": >-
  as kind=None (numpy reads the kind case-insensitively): prefixes at the marks hold whole generations.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | write_study | matplotlib.use(\"Agg\")  ->  matplotlib.use(\"agg\")": >-
  matplotlib's backend names are case-insensitive: the same Agg backend.
"plugins/hexapod/qdframe_hexapod/study/layer1.py | write_study | matplotlib.use(\"Agg\")  ->  matplotlib.use(\"AGG\")": >-
  matplotlib's backend names are case-insensitive: the same Agg backend.
"plugins/hexapod/qdframe_hexapod/world.py | damaged_spec | f\"(keys: leg, kind{''.join(', ' + k for k in sorted(DAMAGE_KINDS[kind]))})\")  ->  f\"(keys: leg, kind{'XXXX'.join(', ' + k for k in sorted(DAMAGE_KINDS[kind]))})\")": >-
  each damage kind has at most one optional key (DAMAGE_KINDS: none, angles, factor), so the join
  sees at most one item and its separator never appears.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.__init__ | self._last_pose: np.ndarray | None = None  # the world pose the last valid controller ended at  ->  self._last_pose: np.ndarray | None = \"\"  # the world pose the last valid controller ended at": >-
  _last_pose is read only in execute's goes_on: with "" instead of None the 'is not None' test
  passes but np.array_equal(the (3,) pose, "") is False (shapes differ), so goes_on is False as
  with None.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.build | self._last_pose = None  ->  self._last_pose = \"\"": >-
  as in __init__: np.array_equal(the (3,) pose, "") is False, so the next controller is placed and
  settled as with None.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.trajectory | traj = gait.walk_trajectories(np.asarray(genome, dtype=float).reshape(1, 2 * self.spec.n_legs),  ->  traj = gait.walk_trajectories(np.asarray(genome, dtype=float).reshape(2 * self.spec.n_legs),": >-
  gait.primitive_queries reshapes the genomes to (-1, n_genes) itself: a flat genome is the same
  single row.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.trajectory | traj = gait.walk_trajectories(np.asarray(genome, dtype=float).reshape(1, 2 * self.spec.n_legs),  ->  traj = gait.walk_trajectories(np.asarray(genome, dtype=None).reshape(1, 2 * self.spec.n_legs),": >-
  gait.primitive_queries converts the genomes with dtype=float itself.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.trajectory | traj = gait.walk_trajectories(np.asarray(genome, dtype=float).reshape(1, 2 * self.spec.n_legs),  ->  traj = gait.walk_trajectories(np.asarray(genome, ).reshape(1, 2 * self.spec.n_legs),": >-
  gait.primitive_queries converts the genomes with dtype=float itself.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.execute | np.asarray(pose, dtype=float), self._last_pose)  ->  np.asarray(pose, dtype=None), self._last_pose)": >-
  the array only goes to np.array_equal against the last float pose, which compares values: int or
  float poses give the same answer.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.execute | np.asarray(pose, dtype=float), self._last_pose)  ->  np.asarray(pose, ), self._last_pose)": >-
  the array only goes to np.array_equal against the last float pose, which compares values: int or
  float poses give the same answer.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.execute | state = {\"obst\": set(), \"trips\": 0, \"other\": 0}  ->  state = {\"XXobstXX\": set(), \"trips\": 0, \"other\": 0}": >-
  state['obst'] is read only at k > 0 and written at the end of every on_step call, the first of
  which both engines make with k = 0 (their loops start there): the initial entry is never read.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.execute | state = {\"obst\": set(), \"trips\": 0, \"other\": 0}  ->  state = {\"OBST\": set(), \"trips\": 0, \"other\": 0}": >-
  state['obst'] is read only at k > 0 and written at the end of every on_step call, the first of
  which both engines make with k = 0: the initial entry is never read.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.execute | pose_after = np.asarray(result.world_pose, dtype=float)  ->  pose_after = np.asarray(result.world_pose, dtype=None)": >-
  result.world_pose is simulator.planar_pose's float64 array in both engines: asarray without a
  dtype returns the same array.
"plugins/hexapod/qdframe_hexapod/world.py | WalkingRobot.execute | pose_after = np.asarray(result.world_pose, dtype=float)  ->  pose_after = np.asarray(result.world_pose, )": >-
  result.world_pose is simulator.planar_pose's float64 array in both engines: asarray without a
  dtype returns the same array.
"plugins/hexapod/qdframe_hexapod/tasks.py | load_leg_repertoire | genome, descriptor = (np.asarray(source.get(k, np.zeros((0, 0)))) for k in (\"genome\", \"descriptor\"))  ->  genome, descriptor = (np.asarray(source.get(k, np.zeros((1, 0)))) for k in (\"genome\", \"descriptor\"))": >-
  a missing array becomes zeros((1, 0)) instead of zeros((0, 0)): both are 2-D with 0 columns, so
  the same refusal with the same message ('its genomes have 0 values').
"plugins/hexapod/qdframe_hexapod/tasks.py | load_leg_repertoire | if genome.ndim != 2 or descriptor.ndim != 2 or genome.shape[1:] != (3,) or descriptor.shape[1:] != (3,):  ->  if genome.ndim != 2 and descriptor.ndim != 2 or genome.shape[1:] != (3,) or descriptor.shape[1:] != (3,):": >-
  shape[1:] == (3,) holds only for a 2-D array, so the shape tests alone refuse every array the
  ndim tests refuse; the message's ndim test is unchanged.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | g = np.asarray(genomes, dtype=float).reshape(-1, self.genome_dim)  ->  g = np.asarray(genomes, dtype=float).reshape(-2, self.genome_dim)": >-
  numpy (the installed 2.x) takes any negative size as the one unknown dimension: reshape(-2, k)
  is reshape(-1, k).
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | g = np.asarray(genomes, dtype=float).reshape(-1, self.genome_dim)  ->  g = np.asarray(genomes, dtype=None).reshape(-1, self.genome_dim)": >-
  the next line clips g against the float64 genome bounds, which returns float64 whatever g's
  dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | g = np.asarray(genomes, dtype=float).reshape(-1, self.genome_dim)  ->  g = np.asarray(genomes, ).reshape(-1, self.genome_dim)": >-
  the next line clips g against the float64 genome bounds, which returns float64 whatever g's
  dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | pose = np.array([r.pose for r in results]).reshape(-1, 3)  ->  pose = np.array([r.pose for r in results]).reshape(-2, 3)": >-
  numpy takes any negative size as the unknown dimension: reshape(-2, 3) is reshape(-1, 3).
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | valid = np.array([r.valid for r in results], dtype=bool)  ->  valid = np.array([r.valid for r in results], dtype=None)": >-
  RunResult.valid is a Python bool (not (flipped or launched)): an array of them is bool without
  the dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | valid = np.array([r.valid for r in results], dtype=bool)  ->  valid = np.array([r.valid for r in results], )": >-
  RunResult.valid is a Python bool (not (flipped or launched)): an array of them is bool without
  the dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | \"flipped\": np.array([r.flipped for r in results], dtype=bool),  ->  \"flipped\": np.array([r.flipped for r in results], dtype=None),": >-
  both engines set flipped to the Python bools False / True: an array of them is bool without the
  dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | \"flipped\": np.array([r.flipped for r in results], dtype=bool),  ->  \"flipped\": np.array([r.flipped for r in results], ),": >-
  both engines set flipped to the Python bools False / True: an array of them is bool without the
  dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | \"launched\": np.array([r.launched for r in results], dtype=bool),  ->  \"launched\": np.array([r.launched for r in results], dtype=None),": >-
  both engines set launched to the Python bools False / True: an array of them is bool without the
  dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | _PhysicsTask.evaluate | \"launched\": np.array([r.launched for r in results], dtype=bool),  ->  \"launched\": np.array([r.launched for r in results], ),": >-
  both engines set launched to the Python bools False / True: an array of them is bool without the
  dtype.
"plugins/hexapod/qdframe_hexapod/tasks.py | PrimitiveTask.evaluate | g = np.asarray(genomes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genomes, dtype=float).reshape(-2, 3)": >-
  numpy takes any negative size as the unknown dimension: reshape(-2, 3) is reshape(-1, 3).
"plugins/hexapod/qdframe_hexapod/tasks.py | PrimitiveTask.evaluate | g = np.asarray(genomes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genomes, dtype=None).reshape(-1, 3)": >-
  g only goes to primitives.descriptors and primitives.is_valid, which convert it with dtype=float
  themselves.
"plugins/hexapod/qdframe_hexapod/tasks.py | PrimitiveTask.evaluate | g = np.asarray(genomes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genomes, ).reshape(-1, 3)": >-
  g only goes to primitives.descriptors and primitives.is_valid, which convert it with dtype=float
  themselves.
"plugins/hexapod/qdframe_hexapod/tasks.py | WalkTask.__init__ | gait.primitive_queries(np.zeros((1, 2 * n_legs)), swing_height, coupling)  # validates both  ->  gait.primitive_queries(np.zeros((2, 2 * n_legs)), swing_height, coupling)  # validates both": >-
  the call only validates swing_height and coupling (its result is discarded); how many zero
  genomes it is given does not matter.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | _import_pybullet_quietly | if \"pybullet\" in sys.modules:  ->  if \"XXpybulletXX\" in sys.modules:": >-
  only a later call differs (pybullet already imported): it redirects fd 2 and runs 'import
  pybullet' again, which returns sys.modules['pybullet'] without running the extension's init
  (nothing printed): the same module.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | _import_pybullet_quietly | if \"pybullet\" in sys.modules:  ->  if \"PYBULLET\" in sys.modules:": >-
  only a later call differs (pybullet already imported): it redirects fd 2 and runs 'import
  pybullet' again, which returns sys.modules['pybullet'] without running the extension's init
  (nothing printed): the same module.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.__init__ | p.setPhysicsEngineParameter(fixedTimeStep=self.timestep, deterministicOverlappingPairs=1)  ->  p.setPhysicsEngineParameter(fixedTimeStep=self.timestep, deterministicOverlappingPairs=2)": >-
  pybullet reads deterministicOverlappingPairs as a switch (nonzero: on); measured: the same
  poses, bit for bit, for walks among boxes and walls (where leaving it out changes them).
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.__init__ | str(urdf_path(spec)), [0, 0, self.spawn_height], flags=flags if self_collision else 0  ->  str(urdf_path(spec)), [0, 0, self.spawn_height], flags=flags if self_collision else 1": >-
  pybullet defines no loadURDF flag of value 1 (URDF_USE_INERTIA_FROM_FILE is 2, the self-
  collision flags 8, 16, 32); measured: the same poses, bit for bit, for walks among boxes and
  walls.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.__init__ | p.changeDynamics(self.robot, j, lateralFriction=spec.foot_friction, frictionAnchor=1)  ->  p.changeDynamics(self.robot, j, lateralFriction=spec.foot_friction, frictionAnchor=2)": >-
  pybullet turns the friction anchor on for any frictionAnchor > 0 (off for 0): 2 is 1; measured:
  the same poses, bit for bit, for walks among boxes and walls (reset and reset-free).
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.__init__ | p.setJointMotorControl2(self.robot, j, pybullet.VELOCITY_CONTROL, force=0)  ->  p.setJointMotorControl2(self.robot, j, pybullet.VELOCITY_CONTROL, )": >-
  every stepSimulation is preceded by setJointMotorControlArray(POSITION_CONTROL) on all joints
  (in _reset before settling, in run before each step), which replaces the joint motor's mode,
  gains and force; measured: the same poses, bit for bit.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.__init__ | p.setJointMotorControl2(self.robot, j, pybullet.VELOCITY_CONTROL, force=0)  ->  p.setJointMotorControl2(self.robot, j, pybullet.VELOCITY_CONTROL, force=1)": >-
  every stepSimulation is preceded by setJointMotorControlArray(POSITION_CONTROL) on all joints
  (in _reset before settling, in run before each step), which replaces the joint motor's mode,
  gains and force; measured: the same poses, bit for bit.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.__init__ | velocityGains=[1.0] * spec.n_joints,  ->  ": >-
  pybullet's default velocity gain of setJointMotorControlArray is 1.0, the value given; measured:
  the same poses, bit for bit.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator._reset | p.resetJointState(self.robot, j, float(q), 0.0)  ->  p.resetJointState(self.robot, j, float(q), )": >-
  resetJointState's targetVelocity defaults to 0.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.run | traj = np.asarray(trajectory, dtype=float)  ->  traj = np.asarray(trajectory, dtype=None)": >-
  the targets reach pybullet as Python numbers (traj.tolist(), float(q) in _reset), which it reads
  as doubles: int and float targets set the same motors.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.run | traj = np.asarray(trajectory, dtype=float)  ->  traj = np.asarray(trajectory, )": >-
  the targets reach pybullet as Python numbers (traj.tolist(), float(q) in _reset), which it reads
  as doubles: int and float targets set the same motors.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.run | min_up, max_z, collisions, wall_contacts = 1.0, pos[2], 0, 0  ->  min_up, max_z, collisions, wall_contacts = 2.0, pos[2], 0, 0": >-
  min_up is min'ed with up (<= 1) at every step before it is read, and with no step tilt() clips
  its argument to [-1, 1]: tilt(2.0) = tilt(1.0) = 0.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.render | Image.fromarray(np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]).save(path)  ->  Image.fromarray(np.asarray(rgba, dtype=None).reshape(height, width, 4)[:, :, :3]).save(path)": >-
  the installed pybullet is built with numpy (isNumpyEnabled): getCameraImage returns the pixels
  as a uint8 array already.
"plugins/hexapod/qdframe_hexapod/engines/pybullet_engine.py | PybulletSimulator.render | Image.fromarray(np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]).save(path)  ->  Image.fromarray(np.asarray(rgba, ).reshape(height, width, 4)[:, :, :3]).save(path)": >-
  the installed pybullet is built with numpy (isNumpyEnabled): getCameraImage returns the pixels
  as a uint8 array already.
"plugins/hexapod/qdframe_hexapod/robot.py | _num | return f\"{v:.15f}\".rstrip(\"0\").rstrip(\".\") or \"0\"  ->  return f\"{v:.15f}\".rstrip(\"XX0XX\").rstrip(\".\") or \"0\"": >-
  str.rstrip takes a set of characters: 'XX0XX' is {X, 0}, and a formatted number has no X: the
  same as rstrip('0').
"plugins/hexapod/qdframe_hexapod/robot.py | _num | return f\"{v:.15f}\".rstrip(\"0\").rstrip(\".\") or \"0\"  ->  return f\"{v:.15f}\".rstrip(\"0\").rstrip(\"XX.XX\") or \"0\"": >-
  str.rstrip takes a set of characters: 'XX.XX' is {X, .}, and a formatted number has no X: the
  same as rstrip('.').
"plugins/hexapod/qdframe_hexapod/robot.py | _num | return f\"{v:.15f}\".rstrip(\"0\").rstrip(\".\") or \"0\"  ->  return f\"{v:.15f}\".rstrip(\"0\").rstrip(\".\") or \"XX0XX\"": >-
  f'{v:.15f}' always has digits before its point: rstrip('0') stops at the point and rstrip('.')
  removes only the point, so the result is never empty and the 'or' fallback is never taken.
"plugins/hexapod/qdframe_hexapod/robot.py | _link | collides: bool = True) -> str:  ->  collides: bool = False) -> str:": >-
  every call of _link (coxa, femur and tibia in urdf_text) passes collides; the default is never
  used.
"plugins/hexapod/qdframe_hexapod/robot.py | urdf_text | _link(tibia, m * spec.tibia_mass, \"z\", spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),  ->  _link(tibia, m * spec.tibia_mass, None, spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),": >-
  _link tests axis == "x" only; any other value (None, 'XXzXX', 'Z') takes the same -z branch as
  'z'.
"plugins/hexapod/qdframe_hexapod/robot.py | urdf_text | _link(tibia, m * spec.tibia_mass, \"z\", spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),  ->  _link(tibia, m * spec.tibia_mass, \"XXzXX\", spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),": >-
  _link tests axis == "x" only; any other value (None, 'XXzXX', 'Z') takes the same -z branch as
  'z'.
"plugins/hexapod/qdframe_hexapod/robot.py | urdf_text | _link(tibia, m * spec.tibia_mass, \"z\", spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),  ->  _link(tibia, m * spec.tibia_mass, \"Z\", spec.tibia(leg), r, foot=spec.foot_radius, collides=kept),": >-
  _link tests axis == "x" only; any other value (None, 'XXzXX', 'Z') takes the same -z branch as
  'z'.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | s.compiler.fusestatic = False  ->  s.compiler.fusestatic = None": >-
  the model has no static body to fuse (every link has a joint, the body the free joint added
  before compiling); measured: the same bodies, geoms, masses, inertias and positions with
  fusestatic on.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | s.compiler.fusestatic = False  ->  s.compiler.fusestatic = True": >-
  the model has no static body to fuse (every link has a joint, the body the free joint added
  before compiling); measured: the same bodies, geoms, masses, inertias and positions with
  fusestatic on.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | all_legs = (1 << (spec.n_legs + 1)) - 2  # bits 1..n_legs; bit 0 is the body  ->  all_legs = (1 >> (spec.n_legs + 1)) - 2  # bits 1..n_legs; bit 0 is the body": >-
  all_legs becomes -2 (every bit but bit 0): robot geoms' contype bits are 0..n_legs, so the
  world's conaffinity (-1) and a leg's (-2 & ~its bit) meet the same robot geoms as bits 0..n_legs
  and 1..n_legs minus its own do.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | all_legs = (1 << (spec.n_legs + 1)) - 2  # bits 1..n_legs; bit 0 is the body  ->  all_legs = (1 << (spec.n_legs + 2)) - 2  # bits 1..n_legs; bit 0 is the body": >-
  all_legs gains bit n_legs + 1, which is no robot geom's contype (bits 0..n_legs): the same pairs
  collide.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | leg = int(name[3:name.index(\"_\")]) if name.startswith(\"leg\") else -1  ->  leg = int(name[3:name.rindex(\"_\")]) if name.startswith(\"leg\") else -1": >-
  the geoms' parent names are 'leg{i}_{segment}' with one underscore: index and rindex find the
  same one.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | g.friction = [spec.foot_friction, 0.0, 0.0]  ->  g.friction = [spec.foot_friction, 0.0, 1.0]": >-
  every geom has MuJoCo's default condim 3: only the sliding coefficient (index 0) enters a
  contact; the torsional and rolling ones (1, 2) are read with condim 4 and 6 only.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | priority=1, friction=[friction, 0.0, 0.0], rgba=rgba)  ->  priority=2, friction=[friction, 0.0, 0.0], rgba=rgba)": >-
  the world geoms' priority only has to exceed the robot geoms' 0 for their friction to be the
  contact's: 2 does as 1.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | priority=1, friction=[friction, 0.0, 0.0], rgba=rgba)  ->  priority=1, friction=[friction, 1.0, 0.0], rgba=rgba)": >-
  every geom has MuJoCo's default condim 3: only the sliding coefficient (index 0) enters a
  contact; the torsional and rolling ones (1, 2) are read with condim 4 and 6 only.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | priority=1, friction=[friction, 0.0, 0.0], rgba=rgba)  ->  priority=1, friction=[friction, 0.0, 1.0], rgba=rgba)": >-
  every geom has MuJoCo's default condim 3: only the sliding coefficient (index 0) enters a
  contact; the torsional and rolling ones (1, 2) are read with condim 4 and 6 only.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | static([0, 0, 0.05], [0, 0, 0], [1, 0, 0, 0], spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)  ->  static([0, 0, 0.05], None, [1, 0, 0, 0], spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)": >-
  add_geom(pos=None) leaves MjSpec's default position, the origin: the compiled floor's geom_pos
  is (0, 0, 0) (test_mujoco_oracles reads it).
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | static([0, 0, 0.05], [0, 0, 0], [1, 0, 0, 0], spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)  ->  static([0, 0, 0.05], [0, 0, 0], None, spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)": >-
  add_geom(quat=None) leaves MjSpec's default orientation, the identity: the compiled floor's
  geom_quat is (1, 0, 0, 0) (test_mujoco_oracles reads it).
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | static([0, 0, 0.05], [0, 0, 0], [1, 0, 0, 0], spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)  ->  static([0, 0, 0.05], [0, 0, 0], [2, 0, 0, 0], spec.foot_friction, _FLOOR_RGBA, mujoco.mjtGeom.mjGEOM_PLANE)": >-
  MuJoCo normalises quaternions when compiling: (2, 0, 0, 0) is (1, 0, 0, 0).
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator.__init__ | gui: bool = False,  ->  gui: bool = True,": >-
  MujocoSimulator never reads gui (taken for the contract; play() opens the viewer whatever it
  is).
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator.__init__ | self._box = np.full(m.ngeom, -1)  ->  self._box = np.full(m.ngeom, -2)": >-
  the non-box entries of _box are only ever compared with >= 0 (on_box, second), which -1 and -2
  both fail, and are never returned (which is taken where on_box).
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator._update_contacts | on_box = (box[:, 0] >= 0) | (box[:, 1] >= 0)  ->  on_box = (box[:, 0] >= 0) | (box[:, 1] > 0)": >-
  box geom ids are >= 1: geom 0 is the floor, the world body's first geom (build_model adds it
  before the boxes), and _box is -1 for every other geom.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator._update_contacts | on_box = (box[:, 0] >= 0) | (box[:, 1] >= 0)  ->  on_box = (box[:, 0] >= 0) | (box[:, 1] >= 1)": >-
  box geom ids are >= 1: geom 0 is the floor, the world body's first geom (build_model adds it
  before the boxes), and _box is -1 for every other geom.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator._update_contacts | on_box = (box[:, 0] >= 0) | (box[:, 1] >= 0)  ->  on_box = (box[:, 0] > 0) | (box[:, 1] >= 0)": >-
  box geom ids are >= 1: geom 0 is the floor, the world body's first geom (build_model adds it
  before the boxes), and _box is -1 for every other geom.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator._update_contacts | on_box = (box[:, 0] >= 0) | (box[:, 1] >= 0)  ->  on_box = (box[:, 0] >= 1) | (box[:, 1] >= 0)": >-
  box geom ids are >= 1: geom 0 is the floor, the world body's first geom (build_model adds it
  before the boxes), and _box is -1 for every other geom.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator._update_contacts | second = box[:, 1] >= 0  # the box is geom 2, the robot link geom 1  ->  second = box[:, 1] > 0  # the box is geom 2, the robot link geom 1": >-
  box geom ids are >= 1: geom 0 is the floor, the world body's first geom (build_model adds it
  before the boxes), and _box is -1 for every other geom.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | MujocoSimulator._update_contacts | second = box[:, 1] >= 0  # the box is geom 2, the robot link geom 1  ->  second = box[:, 1] >= 1  # the box is geom 2, the robot link geom 1": >-
  box geom ids are >= 1: geom 0 is the floor, the world body's first geom (build_model adds it
  before the boxes), and _box is -1 for every other geom.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | all_legs = (1 << (spec.n_legs + 1)) - 2  # bits 1..n_legs; bit 0 is the body  ->  all_legs = (2 << (spec.n_legs + 1)) - 2  # bits 1..n_legs; bit 0 is the body": >-
  all_legs gains bit n_legs + 1, which is no robot geom's contype (bits 0..n_legs): the same pairs
  collide.
"plugins/hexapod/qdframe_hexapod/engines/mujoco_engine.py | build_model | g.friction = [spec.foot_friction, 0.0, 0.0]  ->  g.friction = [spec.foot_friction, 1.0, 0.0]": >-
  every geom has MuJoCo's default condim 3: only the sliding coefficient (index 0) enters a
  contact; the torsional and rolling ones (1, 2) are read with condim 4 and 6 only.
