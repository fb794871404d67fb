# Equivalent mutants of the executors (qdframe/executors/; benchmarks/mutation.py): key 'file | function |
# change', as mutation.py prints a survivor; value: why it cannot change behaviour.
qdframe/executors/base.py | Batch.__init__ | self.fitness = np.full(n, np.nan)  ->  self.fitness = np.full(n, None): 'the placeholder only reaches callers through result()''s Evaluation, whose __post_init__ converts fitness with np.asarray(dtype=float): None becomes nan, the floats written over it stay the same bits; no executor reads batch.fitness before (grep batch.fitness qdframe/executors)'
? qdframe/executors/base.py | Batch.__init__ | self.descriptors = np.full((n, descriptor_dim), np.nan)  ->  self.descriptors = np.full((n, descriptor_dim), None)
: 'as for fitness: Evaluation''s __post_init__ converts descriptors with np.asarray(dtype=float), None becomes nan, and only the shape (n, descriptor_dim) is read before (settle''s _malformed reads shape[1], the same for an object array)'
? qdframe/executors/base.py | Batch.__init__ | self.valid = np.zeros(n, dtype=bool)  ->  self.valid = np.zeros(n, dtype=None)
: 'a float array of 0.0 holding 1.0 / 0.0 where bools are written; result()''s Evaluation converts valid with np.asarray(dtype=bool): the same booleans; nothing reads batch.valid before'
qdframe/executors/base.py | Batch.__init__ | self.valid = np.zeros(n, dtype=bool)  ->  self.valid = np.zeros(n, ): 'a float array of 0.0 holding 1.0 / 0.0 where bools are written; result()''s Evaluation converts valid with np.asarray(dtype=bool): the same booleans; nothing reads batch.valid before'
? qdframe/executors/base.py | Batch.__init__ | self.attempts = np.zeros(n, dtype=int)  ->  self.attempts = np.zeros(n, dtype=None)
: 'attempts only counts up by 1 (_failed) and is compared with retries (an int): float counts 0.0, 1.0, ... compare the same; it is never returned'
qdframe/executors/base.py | Batch.__init__ | self.attempts = np.zeros(n, dtype=int)  ->  self.attempts = np.zeros(n, ): 'attempts only counts up by 1 (_failed) and is compared with retries (an int): float counts 0.0, 1.0, ... compare the same; it is never returned'
? qdframe/executors/base.py | Executor.evaluate | seeds = np.asarray(seeds).reshape(-1)  ->  seeds = np.asarray(seeds).reshape(-2)
: 'numpy reads any negative size in reshape as ''the rest'' (np.arange(3).reshape(-2) is [0 1 2] in numpy 2.4): the same flat array'
? 'qdframe/executors/base.py | Executor.evaluate | if seeds.size and (seeds.dtype.kind not in "ui" or negative):  ->  if seeds.size and (seeds.dtype.kind not in "XXuiXX" or negative):'
: 'a dtype kind is one character among b i u f c m M O S U V: ''in "XXuiXX"'' is true for the same kinds (u, i) as ''in "ui"'', no dtype has kind X'
? qdframe/executors/base.py | _filled | return np.full(shape, np.nan, dtype) if dtype.kind in "fc" else np.zeros(shape, dtype)  ->  return np.full(shape, np.nan, dtype) if dtype.kind in "XXfcXX" else np.zeros(shape, dtype)
: 'a dtype kind is one character among b i u f c m M O S U V: ''in "XXfcXX"'' is true for the same kinds (f, c) as ''in "fc"'', no dtype has kind X'
qdframe/executors/process.py | ProcessExecutor._wait | lost = False  ->  lost = None: lost is only read as the condition 'if lost or ...' in the same loop iteration, and set to True on a closed pipe; None and False are both false there
