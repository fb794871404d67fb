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
"plugins/hexapod/qdframe_hexapod/layer1_study.py | random_collection | while sum(len(o) for o in out) < size:  ->  while sum(len(o) for o in out) <= size:": >-
  with exactly size valid genotypes in hand the loop draws one more batch, appended after them; the
  result is the first size rows of the concatenation, the same rows.
"plugins/hexapod/qdframe_hexapod/layer1_study.py | random_collection | g = rng.uniform(primitives.GENOME_LOW, primitives.GENOME_HIGH, size=(2 * size, 3))  ->  g = rng.uniform(primitives.GENOME_LOW, size=(2 * size, 3))": >-
  Generator.uniform's default high is 1.0, and GENOME_HIGH is (1, 1, 1): the same draws.
"plugins/hexapod/qdframe_hexapod/layer1_study.py | study | order = np.argsort(born, kind=\"stable\")  ->  order = np.argsort(born, kind=None)": >-
  the order only changes members within one generation; every prefix used (counts at the marks, by
  searchsorted side right) holds whole generations, and coverage is a count of distinct cells, so
  every curve and the final figures are the same.
"plugins/hexapod/qdframe_hexapod/layer1_study.py | study | order = np.argsort(born, kind=\"stable\")  ->  order = np.argsort(born, )": >-
  as kind=None: prefixes at the marks hold whole generations, and coverage counts distinct cells.
"plugins/hexapod/qdframe_hexapod/layer1_study.py | study | order = np.argsort(born, kind=\"stable\")  ->  order = np.argsort(born, kind=\"STABLE\")": >-
  as kind=None (numpy reads the kind case-insensitively): prefixes at the marks hold whole generations.
"plugins/hexapod/qdframe_hexapod/layer1_study.py | write_study | matplotlib.use(\"Agg\")  ->  matplotlib.use(\"agg\")": >-
  matplotlib's backend names are case-insensitive: the same Agg backend.
"plugins/hexapod/qdframe_hexapod/layer1_study.py | write_study | matplotlib.use(\"Agg\")  ->  matplotlib.use(\"AGG\")": >-
  matplotlib's backend names are case-insensitive: the same Agg backend.
