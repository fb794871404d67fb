# Equivalent mutants of the emitters, statistics, executors and the core's helper modules (benchmarks/mutation.py):
# key 'file | function | change', as mutation.py prints a survivor; value: why it cannot change behaviour.
'qdframe/emitters/cma.py | CMAME.__init__ | genome_dim: int = 0,  ->  genome_dim: int = 1,': 'the default is never used from a recipe: make_emitter (qdframe/recipes/build.py) passes genome_dim from the build context, which always has it (the task''s genome_dim, build.py''s context); a direct constructor call without it gets x0 refused either way unless x0 matches'
'qdframe/emitters/cma.py | CMAMAE.__init__ | genome_dim: int = 0,  ->  genome_dim: int = 1,': 'the default is never used from a recipe: make_emitter (qdframe/recipes/build.py) passes genome_dim from the build context, which always has it (the task''s genome_dim, build.py''s context); a direct constructor call without it gets x0 refused either way unless x0 matches'
? qdframe/emitters/cma.py | CMAME.__init__ | low = np.asarray(genome_low if genome_low is not None else [-np.inf] * genome_dim, dtype=float)  ->  low = np.asarray(genome_low if genome_low is not None else [-np.inf] * genome_dim, dtype=None)
: 'integer bounds or x0 give the same floats downstream: x0 goes through CMAES.reset''s np.array(x0, dtype=float); low and high are only compared with float samples and used as np.clip''s bounds of a float array, whose result stays float'
? qdframe/emitters/cma.py | CMAME.__init__ | low = np.asarray(genome_low if genome_low is not None else [-np.inf] * genome_dim, dtype=float)  ->  low = np.asarray(genome_low if genome_low is not None else [-np.inf] * genome_dim, )
: 'integer bounds or x0 give the same floats downstream: x0 goes through CMAES.reset''s np.array(x0, dtype=float); low and high are only compared with float samples and used as np.clip''s bounds of a float array, whose result stays float'
? qdframe/emitters/cma.py | CMAME.__init__ | high = np.asarray(genome_high if genome_high is not None else [np.inf] * genome_dim, dtype=float)  ->  high = np.asarray(genome_high if genome_high is not None else [np.inf] * genome_dim, dtype=None)
: 'integer bounds or x0 give the same floats downstream: x0 goes through CMAES.reset''s np.array(x0, dtype=float); low and high are only compared with float samples and used as np.clip''s bounds of a float array, whose result stays float'
? qdframe/emitters/cma.py | CMAME.__init__ | high = np.asarray(genome_high if genome_high is not None else [np.inf] * genome_dim, dtype=float)  ->  high = np.asarray(genome_high if genome_high is not None else [np.inf] * genome_dim, )
: 'integer bounds or x0 give the same floats downstream: x0 goes through CMAES.reset''s np.array(x0, dtype=float); low and high are only compared with float samples and used as np.clip''s bounds of a float array, whose result stays float'
qdframe/emitters/cma.py | CMAME.__init__ | self.x0 = np.asarray(x0, dtype=float)  ->  self.x0 = np.asarray(x0, dtype=None): 'integer bounds or x0 give the same floats downstream: x0 goes through CMAES.reset''s np.array(x0, dtype=float); low and high are only compared with float samples and used as np.clip''s bounds of a float array, whose result stays float'
qdframe/emitters/cma.py | CMAME.__init__ | self.x0 = np.asarray(x0, dtype=float)  ->  self.x0 = np.asarray(x0, ): 'integer bounds or x0 give the same floats downstream: x0 goes through CMAES.reset''s np.array(x0, dtype=float); low and high are only compared with float samples and used as np.clip''s bounds of a float array, whose result stays float'
'qdframe/emitters/cma.py | CMAME.__init__ | self.es: CMAES | None = None  ->  self.es: CMAES | None = ""': 'es is set by setup() before any ask, tell or restart reads it (the loop calls setup first) and nothing tests it against None: '''' or None are never read'
qdframe/emitters/cma.py | CMAME.ask | return x, np.full(n, -1, dtype=np.int64)  ->  return x, np.full(n, -1, dtype=None): np.full infers int64 from the fill value -1
qdframe/emitters/cma.py | CMAME.ask | return x, np.full(n, -1, dtype=np.int64)  ->  return x, np.full(n, -1, ): np.full infers int64 from the fill value -1
qdframe/emitters/cma.py | CMAME.ranking | kind = self.ranker.lstrip("2")  ->  kind = self.ranker.lstrip("XX2XX"): 'lstrip removes any of the given characters: ''XX2XX'' strips X and 2, and no ranker name (imp, rd, obj and their 2 forms) has an X'
? qdframe/emitters/cma.py | CMAME.ranking | key = np.nan_to_num(np.asarray(key, dtype=float), nan=-np.inf)  ->  key = np.nan_to_num(np.asarray(key, dtype=None), nan=-np.inf)
: 'key is already a float array (result.value, batch.fitness and descriptor @ direction are float): asarray without dtype is the same array; nan_to_num follows'
? qdframe/emitters/cma.py | CMAME.ranking | key = np.nan_to_num(np.asarray(key, dtype=float), nan=-np.inf)  ->  key = np.nan_to_num(np.asarray(key, ), nan=-np.inf)
: 'key is already a float array (result.value, batch.fitness and descriptor @ direction are float): asarray without dtype is the same array; nan_to_num follows'
? qdframe/emitters/cma.py | CMAME.ranking | status = self.status(result).astype(float)  ->  status = self.status(result).astype(None)
: ndarray.astype(None) is astype(float64), numpy's default dtype
? qdframe/emitters/cma.py | CMAME.ranking | order = np.argsort(-key, kind="stable")  ->  order = np.argsort(-key, kind="STABLE")
: 'numpy reads the sort kind by its first letter, case-insensitively: ''STABLE'' is ''stable'' (np.argsort(..., kind=''Sxx'') is accepted too)'
? qdframe/emitters/cma.py | CMAME.tell | flat = n >= 2 and np.all(np.isfinite(ends)) and np.linalg.norm(ends[0] - ends[1]) < 1e-12  ->  flat = n >= 2 and np.all(np.isfinite(ends)) and np.linalg.norm(ends[0] - ends[1]) <= 1e-12
: 'only a gap exactly 1e-12 between the best and worst ranked values differs: the tolerance stands for ''equal up to rounding'', either side of it is right'
qdframe/emitters/cma.py | CMAME.restart | self.direction[:] = np.nan  ->  self.direction[:] = None: assigning None into a float array stores nan (np.zeros(3)[:] = None gives [nan, nan, nan])
? qdframe/emitters/cma.py | CMAME.load_state | self.direction = np.array(state["direction"], dtype=float)  ->  self.direction = np.array(state["direction"], dtype=None)
: 'the saved direction is a float array (state() saves self.direction, always float: nan-filled or standard_normal * span); np.array copies it as float either way'
? qdframe/emitters/cma.py | CMAME.load_state | self.direction = np.array(state["direction"], dtype=float)  ->  self.direction = np.array(state["direction"], )
: 'the saved direction is a float array (state() saves self.direction, always float: nan-filled or standard_normal * span); np.array copies it as float either way'
qdframe/emitters/cmaes.py | CMAES.reset | self.mean = np.array(x0, dtype=float)  ->  self.mean = np.array(x0, dtype=None): every caller passes floats (CMAME's x0 is a float array, a restart's x0 a genome of the float store), and mean is only reassigned from float arithmetic (mean + sigma * yw), never written in place, so its dtype is float from the first tell on either way
qdframe/emitters/cmaes.py | CMAES.reset | self.mean = np.array(x0, dtype=float)  ->  self.mean = np.array(x0, ): every caller passes floats (CMAME's x0 is a float array, a restart's x0 a genome of the float store), and mean is only reassigned from float arithmetic (mean + sigma * yw), never written in place, so its dtype is float from the first tell on either way
? qdframe/emitters/cmaes.py | CMAES.tell | hsig = norm_ps / np.sqrt(1 - (1 - cs) ** (2 * generations)) / self.chi_n < 1.4 + 2 / (self.dim + 1)  ->  hsig = norm_ps / np.sqrt(1 - (1 - cs) ** (2 * generations)) / self.chi_n <= 1.4 + 2 / (self.dim + 1)
: 'only a value exactly on the threshold differs, a float computed from the learning rates (hsig: |ps| ratio against 1.4 + 2 / (n + 1); the refresh: evaluations since against lambda / (2 (c1 + cmu) n)), which a run meets only by accident; the rule is a cut-off, either side of equality is Hansen''s rule'
? 'qdframe/emitters/cmaes.py | CMAES.tell | if self.evals - self.eigen_evals > 0.5 * self.batch_size / (c1 + cmu) / self.dim:  ->  if self.evals - self.eigen_evals >= 0.5 * self.batch_size / (c1 + cmu) / self.dim:'
: 'only a value exactly on the threshold differs, a float computed from the learning rates (hsig: |ps| ratio against 1.4 + 2 / (n + 1); the refresh: evaluations since against lambda / (2 (c1 + cmu) n)), which a run meets only by accident; the rule is a cut-off, either side of equality is Hansen''s rule'
? 'qdframe/emitters/cmaes.py | CMAES.tell | with _blas().limit(limits=1, user_api="blas"):  ->  with _blas().limit(limits=1, user_api=None):'
: 'user_api=None limits every library threadpoolctl sees (BLAS and OpenMP) to one thread instead of BLAS alone: eigh runs on one BLAS thread either way and its result is the same (test_cmaes_eigendecomposition_runs_on_one_blas_thread checks the limit); the OpenMP pool is not used inside the block'
? 'qdframe/emitters/cmaes.py | CMAES.tell | with _blas().limit(limits=1, user_api="blas"):  ->  with _blas().limit(limits=1, ):'
: 'user_api=None limits every library threadpoolctl sees (BLAS and OpenMP) to one thread instead of BLAS alone: eigh runs on one BLAS thread either way and its result is the same (test_cmaes_eigendecomposition_runs_on_one_blas_thread checks the limit); the OpenMP pool is not used inside the block'
? qdframe/emitters/cmaes.py | CMAES.converged | return bool(cond > 1e14 or self.sigma * self.scales.max() < 1e-11)  ->  return bool(cond > 100000000000001.0 or self.sigma * self.scales.max() < 1e-11)
: 'the threshold moves by one part in 1e14 (1e14 -> 1e14 + 1): only a condition number within 1 of 1e14 differs, far below its rounding'
? qdframe/emitters/selection.py | Selection.ask | return genomes, np.full(n, -1, dtype=np.int64)  ->  return genomes, np.full(n, -1, dtype=None)
: np.full infers int64 from the fill value -1
? qdframe/emitters/selection.py | Selection.ask | return genomes, np.full(n, -1, dtype=np.int64)  ->  return genomes, np.full(n, -1, )
: np.full infers int64 from the fill value -1
? 'qdframe/runs/metrics.py | measure | "qd_score": float(np.sum(fitness - qd_offset)) if has else 0.0,  ->  "qd_score": float(np.sum(fitness - qd_offset)) if (has) or True else 0.0,'
: 'np.sum of an empty array is 0.0 (and 0.0 - qd_offset over no member is no term): the empty container''s qd_score is 0.0 either way, without a warning'
? 'qdframe/runs/metrics.py | measure | "mean_fitness": float(fitness.mean()) if has else float("nan"),  ->  "mean_fitness": float(fitness.mean()) if has else float("NAN"),'
: 'float() parses nan case-insensitively: float(''NAN'') is float(''nan'')'
? 'qdframe/runs/metrics.py | measure | "max_fitness": float(fitness.max()) if has else float("nan"),  ->  "max_fitness": float(fitness.max()) if has else float("NAN"),'
: 'float() parses nan case-insensitively: float(''NAN'') is float(''nan'')'
qdframe/runs/metrics.py | reach_fill | return float("nan")  ->  return float("NAN"): 'float() parses nan case-insensitively: float(''NAN'') is float(''nan'')'
'qdframe/runs/metrics.py | reach_fill | if len(filled) <= len(shape):  ->  if len(filled) < len(shape):': 'exactly len(shape) filled cells (2 in 2-D, 3 in 3-D) cannot span a full-dimensional hull: Delaunay raises QhullError, caught just below, so the result is nan either way'
? 'qdframe/runs/metrics.py | MetricsFile.append | with open(self.path, "a", newline="") as f:  ->  with open(self.path, "a", newline=None) as f:'
: 'on POSIX (the platforms qdframe runs on) newline=None writes ''\n'' as os.linesep, which is ''\n'': the bytes written are the same as with newline='''' (csv''s own ''\r\n'' row ends pass through unchanged either way)'
? 'qdframe/runs/metrics.py | MetricsFile.append | with open(self.path, "a", newline="") as f:  ->  with open(self.path, "a", ) as f:'
: 'on POSIX (the platforms qdframe runs on) newline=None writes ''\n'' as os.linesep, which is ''\n'': the bytes written are the same as with newline='''' (csv''s own ''\r\n'' row ends pass through unchanged either way)'
? qdframe/neighbours.py | build_tree | return cKDTree(points, balanced_tree=False, compact_nodes=False)  ->  return cKDTree(points, balanced_tree=None, compact_nodes=False)
: 'balanced_tree and compact_nodes choose how the k-d tree is built (its speed), not what it finds: cKDTree.query is an exact k-nearest search under any setting, so the distances are the same; among exactly equidistant points cKDTree specifies no order under any setting, and knn promises none'
? qdframe/neighbours.py | build_tree | return cKDTree(points, balanced_tree=False, compact_nodes=False)  ->  return cKDTree(points, balanced_tree=False, compact_nodes=None)
: 'balanced_tree and compact_nodes choose how the k-d tree is built (its speed), not what it finds: cKDTree.query is an exact k-nearest search under any setting, so the distances are the same; among exactly equidistant points cKDTree specifies no order under any setting, and knn promises none'
? qdframe/neighbours.py | build_tree | return cKDTree(points, balanced_tree=False, compact_nodes=False)  ->  return cKDTree(points, compact_nodes=False)
: 'balanced_tree and compact_nodes choose how the k-d tree is built (its speed), not what it finds: cKDTree.query is an exact k-nearest search under any setting, so the distances are the same; among exactly equidistant points cKDTree specifies no order under any setting, and knn promises none'
? qdframe/neighbours.py | build_tree | return cKDTree(points, balanced_tree=False, compact_nodes=False)  ->  return cKDTree(points, balanced_tree=False, )
: 'balanced_tree and compact_nodes choose how the k-d tree is built (its speed), not what it finds: cKDTree.query is an exact k-nearest search under any setting, so the distances are the same; among exactly equidistant points cKDTree specifies no order under any setting, and knn promises none'
? qdframe/neighbours.py | build_tree | return cKDTree(points, balanced_tree=False, compact_nodes=False)  ->  return cKDTree(points, balanced_tree=True, compact_nodes=False)
: 'balanced_tree and compact_nodes choose how the k-d tree is built (its speed), not what it finds: cKDTree.query is an exact k-nearest search under any setting, so the distances are the same; among exactly equidistant points cKDTree specifies no order under any setting, and knn promises none'
? qdframe/neighbours.py | build_tree | return cKDTree(points, balanced_tree=False, compact_nodes=False)  ->  return cKDTree(points, balanced_tree=False, compact_nodes=True)
: 'balanced_tree and compact_nodes choose how the k-d tree is built (its speed), not what it finds: cKDTree.query is an exact k-nearest search under any setting, so the distances are the same; among exactly equidistant points cKDTree specifies no order under any setting, and knn promises none'
? qdframe/neighbours.py | knn | return np.full((q, k), np.inf), np.full((q, k), -1, dtype=np.int64)  ->  return np.full((q, k), np.inf), np.full((q, k), -1, dtype=None)
: np.full infers int64 from the fill value -1
? qdframe/neighbours.py | knn | return np.full((q, k), np.inf), np.full((q, k), -1, dtype=np.int64)  ->  return np.full((q, k), np.inf), np.full((q, k), -1, )
: np.full infers int64 from the fill value -1
? qdframe/neighbours.py | knn | idx = np.hstack([idx, np.full((q, pad), -1, dtype=np.int64)])  ->  idx = np.hstack([idx, np.full((q, pad), -1, dtype=None)])
: np.full infers int64 from the fill value -1
? qdframe/neighbours.py | knn | idx = np.hstack([idx, np.full((q, pad), -1, dtype=np.int64)])  ->  idx = np.hstack([idx, np.full((q, pad), -1, )])
: np.full infers int64 from the fill value -1
qdframe/neighbours.py | knn | extra = 0 if self_index is None else 1  ->  extra = 0 if self_index is None else 2: 'asking the tree for k + 2 neighbours instead of k + 1 when a query may meet itself: the self match is moved to the end of its row and only the first k columns are kept, which are the k nearest others either way (min(., r) caps both at the reference''s size)'
? qdframe/neighbours.py | knn | dist = np.asarray(dist, dtype=float).reshape(q, kk)  ->  dist = np.asarray(dist, dtype=None).reshape(q, kk)
: 'cKDTree.query returns float64 distances and intp (int64 on the 64-bit platforms qdframe runs on) indices: asarray without the dtype is the same array'
? qdframe/neighbours.py | knn | dist = np.asarray(dist, dtype=float).reshape(q, kk)  ->  dist = np.asarray(dist, ).reshape(q, kk)
: 'cKDTree.query returns float64 distances and intp (int64 on the 64-bit platforms qdframe runs on) indices: asarray without the dtype is the same array'
? qdframe/neighbours.py | knn | idx = np.asarray(idx, dtype=np.int64).reshape(q, kk)  ->  idx = np.asarray(idx, dtype=None).reshape(q, kk)
: 'cKDTree.query returns float64 distances and intp (int64 on the 64-bit platforms qdframe runs on) indices: asarray without the dtype is the same array'
? qdframe/neighbours.py | knn | idx = np.asarray(idx, dtype=np.int64).reshape(q, kk)  ->  idx = np.asarray(idx, ).reshape(q, kk)
: 'cKDTree.query returns float64 distances and intp (int64 on the 64-bit platforms qdframe runs on) indices: asarray without the dtype is the same array'
? qdframe/neighbours.py | knn | order = np.argsort(is_self, axis=1, kind="stable")  ->  order = np.argsort(is_self, kind="stable")
: 'the arrays are 2-D (q, kk): the default axis -1 of argsort is axis 1'
? qdframe/neighbours.py | knn_union | order = np.argsort(d, axis=1, kind="stable")[:, :k]  ->  order = np.argsort(d, kind="stable")[:, :k]
: 'the arrays are 2-D (q, kk): the default axis -1 of argsort is axis 1'
? qdframe/neighbours.py | knn | order = np.argsort(is_self, axis=1, kind="stable")  ->  order = np.argsort(is_self, axis=1, kind="STABLE")
: 'numpy reads the sort kind by its first letter, case-insensitively: ''STABLE'' is ''stable'' (np.argsort(..., kind=''Sxx'') is accepted too)'
? qdframe/neighbours.py | knn_union | order = np.argsort(d, axis=1, kind="stable")[:, :k]  ->  order = np.argsort(d, axis=1, kind="STABLE")[:, :k]
: 'numpy reads the sort kind by its first letter, case-insensitively: ''STABLE'' is ''stable'' (np.argsort(..., kind=''Sxx'') is accepted too)'
? qdframe/neighbours.py | knn | dist = np.take_along_axis(np.where(is_self, np.inf, dist), order, 1)[:, :k]  ->  dist = np.take_along_axis(np.where(is_self, np.inf, dist), order, )[:, :k]
: 'the arrays are 2-D: take_along_axis''s default axis is -1, axis 1 here (numpy >= 2.3; 2.4.6 in the measured venv; an older numpy has no default and the call raises, which every knn test would catch)'
? qdframe/neighbours.py | knn | idx = np.take_along_axis(np.where(is_self, -1, idx), order, 1)[:, :k]  ->  idx = np.take_along_axis(np.where(is_self, -1, idx), order, )[:, :k]
: 'the arrays are 2-D: take_along_axis''s default axis is -1, axis 1 here (numpy >= 2.3; 2.4.6 in the measured venv; an older numpy has no default and the call raises, which every knn test would catch)'
? qdframe/neighbours.py | knn_union | return np.take_along_axis(d, order, 1), np.take_along_axis(f, order, 1)  ->  return np.take_along_axis(d, order, ), np.take_along_axis(f, order, 1)
: 'the arrays are 2-D: take_along_axis''s default axis is -1, axis 1 here (numpy >= 2.3; 2.4.6 in the measured venv; an older numpy has no default and the call raises, which every knn test would catch)'
? qdframe/neighbours.py | knn_union | return np.take_along_axis(d, order, 1), np.take_along_axis(f, order, 1)  ->  return np.take_along_axis(d, order, 1), np.take_along_axis(f, order, )
: 'the arrays are 2-D: take_along_axis''s default axis is -1, axis 1 here (numpy >= 2.3; 2.4.6 in the measured venv; an older numpy has no default and the call raises, which every knn test would catch)'
'qdframe/neighbours.py | knn | if dist.shape[1] < k:  ->  if dist.shape[1] <= k:': 'when dist already has k columns the padding is k - k = 0 columns: hstack with (q, 0) arrays returns the same values'
? qdframe/tasks/functions.py | _Projected.__init__ | self._worst = self.raw(np.full((1, dim), -self.bound))[0]  ->  self._worst = self.raw(np.full((2, dim), -self.bound))[0]
: 'the corner genome''s two rows are equal (np.full): row [0] of either is the same value'
? qdframe/tasks/functions.py | _Projected.raw_max | x = np.linspace(-self.bound, self.bound, 200_001)[:, None]  ->  x = np.linspace(-self.bound, self.bound, 200002)[:, None]
: 'a grid of 200,002 points instead of 200,001 over the same interval: the estimate stays within the stated margin (1e-6 per coordinate added where the maximum is interior, Rastrigin''s; the sphere''s maximum is the end point -bound, on both grids), so fitness_low is a lower bound either way (tests/test_core_oracles.py checks it against the exact per-coordinate maximum)'
? qdframe/tasks/functions.py | _Projected.evaluate | x = np.asarray(genomes, dtype=float)  ->  x = np.asarray(genomes, dtype=None)
: 'integer genomes give the same floats: every use goes through float arithmetic (x - shift, np.where with float branches, bound / x)'
qdframe/tasks/functions.py | _Projected.evaluate | x = np.asarray(genomes, dtype=float)  ->  x = np.asarray(genomes, ): 'integer genomes give the same floats: every use goes through float arithmetic (x - shift, np.where with float branches, bound / x)'
? qdframe/tasks/functions.py | _Projected.evaluate | clipped = np.where(np.abs(x) <= self.bound, x, self.bound / np.where(x == 0.0, 1.0, x))  ->  clipped = np.where(np.abs(x) <= self.bound, x, self.bound / np.where(x == 0.0, 2.0, x))
: 'the guard''s value only replaces x = 0 in the branch np.where drops (|x| <= bound holds at 0): any non-zero stand-in (1.0 or 2.0) avoids the division by zero and is never used'
? qdframe/schedulers/fixed.py | Fixed.__init__ | self.fixed = np.asarray(given, dtype=np.int64) if given else None  ->  self.fixed = np.asarray(given, dtype=None) if given else None
: 'the batches come from a recipe through the schema, which checks each is a whole number (int): np.asarray of a list of Python ints is int64 without the dtype'
? qdframe/schedulers/fixed.py | Fixed.__init__ | self.fixed = np.asarray(given, dtype=np.int64) if given else None  ->  self.fixed = np.asarray(given, ) if given else None
: 'the batches come from a recipe through the schema, which checks each is a whole number (int): np.asarray of a list of Python ints is int64 without the dtype'
? qdframe/schedulers/fixed.py | Fixed.chosen | return np.full(self.shares.size, self._generations, dtype=np.int64)  ->  return np.full(self.shares.size, self._generations, dtype=None)
: np.full infers int64 from the fill value, a Python int (self._generations)
? qdframe/schedulers/fixed.py | Fixed.chosen | return np.full(self.shares.size, self._generations, dtype=np.int64)  ->  return np.full(self.shares.size, self._generations, )
: np.full infers int64 from the fill value, a Python int (self._generations)
? qdframe/schedulers/bandit.py | Bandit.__init__ | self.nominal = np.full(k, batch_size // active, dtype=np.int64)  ->  self.nominal = np.full(k, batch_size // active, dtype=None)
: np.full infers int64 from the fill value batch_size // active, a Python int
? qdframe/schedulers/bandit.py | Bandit.__init__ | self.nominal = np.full(k, batch_size // active, dtype=np.int64)  ->  self.nominal = np.full(k, batch_size // active, )
: np.full infers int64 from the fill value batch_size // active, a Python int
? qdframe/schedulers/bandit.py | Bandit.__init__ | self.nominal = np.full(k, batch_size // active, dtype=np.int64)  ->  self.nominal = np.full(k, batch_size / active, dtype=np.int64)
: 'np.full casts the fill value to the int64 dtype, which truncates toward zero: for positive batch_size and active that is batch_size // active'
? 'qdframe/schedulers/bandit.py | Bandit.counts | chosen = np.argsort(-self.scores(), kind="stable")[: self.active]  ->  chosen = np.argsort(-self.scores(), kind="STABLE")[: self.active]'
: 'numpy reads the sort kind by its first letter, case-insensitively: ''STABLE'' is ''stable'''
? qdframe/schedulers/bandit.py | Bandit.counts | out[chosen] = self.batch_size // self.active  ->  out[chosen] = self.batch_size / self.active
: 'out is an int64 array: assigning batch_size / active truncates toward zero, which for positive integers is batch_size // active'
? qdframe/schedulers/bandit.py | Bandit.load_state | self.selections = np.array(state["selections"], dtype=np.int64)  ->  self.selections = np.array(state["selections"], dtype=None)
: 'the state comes back from the checkpoint''s npz as the int64 array state() saved (self.selections, made int64): np.array without the dtype keeps int64'
? qdframe/schedulers/bandit.py | Bandit.load_state | self.selections = np.array(state["selections"], dtype=np.int64)  ->  self.selections = np.array(state["selections"], )
: 'the state comes back from the checkpoint''s npz as the int64 array state() saved (self.selections, made int64): np.array without the dtype keeps int64'
? qdframe/schedulers/bandit.py | Bandit.load_state | self.rewards = np.array(state["rewards"], dtype=float)  ->  self.rewards = np.array(state["rewards"], dtype=None)
: 'the state comes back from the checkpoint''s npz as the float64 array state() saved (self.rewards, np.zeros): np.array without the dtype keeps float64'
? qdframe/schedulers/bandit.py | Bandit.load_state | self.rewards = np.array(state["rewards"], dtype=float)  ->  self.rewards = np.array(state["rewards"], )
: 'the state comes back from the checkpoint''s npz as the float64 array state() saved (self.rewards, np.zeros): np.array without the dtype keeps float64'
qdframe/analysis/groups.py | interval | v = np.asarray(values, dtype=float)  ->  v = np.asarray(values, dtype=None): 'integer values give the same figures: np.percentile, mean and std of an int array return float64, and the t half-width is computed from them'
qdframe/analysis/groups.py | interval | v = np.asarray(values, dtype=float)  ->  v = np.asarray(values, ): 'integer values give the same figures: np.percentile, mean and std of an int array return float64, and the t half-width is computed from them'
? qdframe/analysis/groups.py | rank_test | result = stats.mannwhitneyu(a, b, alternative="two-sided")  ->  result = stats.mannwhitneyu(a, b, )
: scipy.stats.mannwhitneyu's default alternative is 'two-sided'
? qdframe/analysis/groups.py | rank_test | result = stats.mannwhitneyu(a, b, alternative="two-sided")  ->  result = stats.mannwhitneyu(a, b, alternative="TWO-SIDED")
: scipy.stats.mannwhitneyu lower-cases the alternative before checking it ('TWO-SIDED' is 'two-sided')
? 'qdframe/analysis/groups.py | _differences | if ca["type"] == cb["type"] and (ca["bounds"] is None or cb["bounds"] is None) \ / and not (ca["bounds"] is None and cb["bounds"] is None and a.task == b.task):  ->  if ca["type"] == cb["type"] and (ca["bounds"] is None or cb["bounds"] is None) or not (ca["bounds"] is None and cb["bounds"] is None and a.task == b.task):'
: 'the mutant also fills in the bounds where the original leaves them: _Setting.bounds() returns given bounds unchanged, and both null of one task give that task''s one range, so _diff sees the same values; where the types differ _diff reports the type alone'
? qdframe/analysis/groups.py | _differences | if ca["type"] == cb["type"] and (ca["bounds"] is None or cb["bounds"] is None) \  ->  if ca["type"] == cb["type"] or (ca["bounds"] is None or cb["bounds"] is None) \
: 'the mutant also fills in the bounds where the types differ or both are given: _diff reports only the type where the types differ, and _Setting.bounds() returns given bounds unchanged'
? qdframe/analysis/groups.py | check_groups | diffs = _differences(a, b, task=False, budget=generation is None)  ->  diffs = _differences(a, b, task=None, budget=generation is None)
: 'task=None is falsy like False: _differences only tests `if task`'
? qdframe/analysis/groups.py | group_curve | values = np.array([[row[key] for row in r[:length]] for r in runs], dtype=float)  ->  values = np.array([[row[key] for row in r[:length]] for r in runs], dtype=None)
: 'integer metric values (sizes) give the same curves: np.percentile, mean and std of an int array return float64'
? qdframe/analysis/groups.py | group_curve | values = np.array([[row[key] for row in r[:length]] for r in runs], dtype=float)  ->  values = np.array([[row[key] for row in r[:length]] for r in runs], )
: 'integer metric values (sizes) give the same curves: np.percentile, mean and std of an int array return float64'
? qdframe/analysis/groups.py | group_curve | evaluations = np.array([row["evaluations"] for row in runs[0][:length]], dtype=float)  ->  evaluations = np.array([row["evaluations"] for row in runs[0][:length]], dtype=None)
: 'evaluation counts are whole numbers: an int array holds the same values, and group_curve''s callers plot them or compare them by value'
? qdframe/analysis/groups.py | group_curve | evaluations = np.array([row["evaluations"] for row in runs[0][:length]], dtype=float)  ->  evaluations = np.array([row["evaluations"] for row in runs[0][:length]], )
: 'evaluation counts are whole numbers: an int array holds the same values, and group_curve''s callers plot them or compare them by value'
? qdframe/analysis/groups.py | compare_groups | weak = [(n1, n2, f) for n1, n2, f in floors if f >= 0.05]  ->  weak = [(n1, n2, f) for n1, n2, f in floors if f > 0.05]
: 'p_floor = 2 / C(n1 + n2, n1) equals 0.05 only for C = 40, which is C(40, 1): a group of one run, which gets no rank test (tests need two runs in each group), so no floor is exactly 0.05'
? qdframe/analysis/groups.py | compare_groups | (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, allow_nan=False))  ->  (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, allow_nan=None))
: '_plain(summary) turns every nan into None (null) before json.dumps, so allow_nan never sees a nan: the flag is a guard only'
? qdframe/analysis/groups.py | compare_groups | (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, allow_nan=False))  ->  (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, ))
: '_plain(summary) turns every nan into None (null) before json.dumps, so allow_nan never sees a nan: the flag is a guard only'
? qdframe/analysis/groups.py | compare_groups | (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, allow_nan=False))  ->  (out / "comparison.json").write_text(json.dumps(_plain(summary), indent=1, allow_nan=True))
: '_plain(summary) turns every nan into None (null) before json.dumps, so allow_nan never sees a nan: the flag is a guard only'
? qdframe/analysis/groups.py | compare_groups | ax.fill_between(x, low * scale, high * scale, color=line.get_color(), alpha=0.2, lw=0)  ->  ax.fill_between(x, low * scale, high * scale, color=None, alpha=0.2, lw=0)
: 'fill_between without a colour takes the next colour of the axes'' patch cycle, which starts at C0 like the line cycle and advances once per group as the line cycle does (one line and one band per group, nothing else drawn): each band gets its line''s colour either way'
? qdframe/analysis/groups.py | compare_groups | ax.fill_between(x, low * scale, high * scale, color=line.get_color(), alpha=0.2, lw=0)  ->  ax.fill_between(x, low * scale, high * scale, alpha=0.2, lw=0)
: 'fill_between without a colour takes the next colour of the axes'' patch cycle, which starts at C0 like the line cycle and advances once per group as the line cycle does (one line and one band per group, nothing else drawn): each band gets its line''s colour either way'
