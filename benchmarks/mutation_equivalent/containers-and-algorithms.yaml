# Equivalent mutants: changes that cannot alter behaviour, left out of benchmarks/mutation.py's score.
# Key: 'file | function | old line(s)  ->  new line(s)', as mutation.py prints a survivor; value: why.
? plugins/hexapod/qdframe_hexapod/primitives.py | descriptors | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, ).reshape(-1, 3)
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | descriptors | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, dtype=None).reshape(-1, 3)
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | descriptors | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/primitives.py | genotypes_from_descriptors | d = np.asarray(desc, dtype=float).reshape(-1, 3)  ->  d = np.asarray(desc, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/primitives.py | is_valid | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, ).reshape(-1, 3)
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | is_valid | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, dtype=None).reshape(-1, 3)
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | is_valid | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/primitives.py | is_valid | return inside & (p_e >= -_EPS) & (p_e <= 1.0 + _EPS)  ->  return inside & (p_e > -_EPS) & (p_e <= 1.0 + _EPS)
: 'only a value exactly on the rounding tolerance (1e-9, 1e-12) differs: the tolerance exists to absorb rounding, either side of it is right'
? plugins/hexapod/qdframe_hexapod/primitives.py | is_valid | return inside & (p_e >= -_EPS) & (p_e <= 1.0 + _EPS)  ->  return inside & (p_e >= -_EPS) & (p_e < 1.0 + _EPS)
: 'only a value exactly on the rounding tolerance (1e-9, 1e-12) differs: the tolerance exists to absorb rounding, either side of it is right'
? plugins/hexapod/qdframe_hexapod/primitives.py | joint_angles | a1, a2, phi = g[:, 0:1], g[:, 1:2], g[:, 2:3]  ->  a1, a2, phi = g[:, 0:1], g[:, 1:2], g[:, 2:4]
: 'g has 3 columns: the slice 2:4 is column 2 alone, as 2:3'
? plugins/hexapod/qdframe_hexapod/primitives.py | joint_angles | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, ).reshape(-1, 3)
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | joint_angles | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, dtype=None).reshape(-1, 3)
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | joint_angles | g = np.asarray(genotypes, dtype=float).reshape(-1, 3)  ->  g = np.asarray(genotypes, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/primitives.py | joint_angles | w = 2 * math.pi * np.asarray(t, dtype=float)[None, :]  ->  w = 2 * math.pi * np.asarray(t, )[None, :]
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? plugins/hexapod/qdframe_hexapod/primitives.py | joint_angles | w = 2 * math.pi * np.asarray(t, dtype=float)[None, :]  ->  w = 2 * math.pi * np.asarray(t, dtype=None)[None, :]
: 'integer input gives the same floats: every use goes through float arithmetic (1.0 - g, pi / 8 * ..., cos)'
? 'plugins/hexapod/qdframe_hexapod/primitives.py | steps_per | if n < 1 or abs(n * timestep - duration) > 1e-9:  ->  if n < 1 or abs(n * timestep - duration) >= 1e-9:'
: 'only a value exactly on the rounding tolerance (1e-9, 1e-12) differs: the tolerance exists to absorb rounding, either side of it is right'
? 'qdframe/storage/checkpoint.py | load | with np.load(io.BytesIO(data), allow_pickle=False) as z:  ->  with np.load(io.BytesIO(data), ) as z:'
: allow_pickle is False by default in numpy >= 1.16.3
? 'qdframe/storage/checkpoint.py | load | with np.load(io.BytesIO(data), allow_pickle=False) as z:  ->  with np.load(io.BytesIO(data), allow_pickle=None) as z:'
: 'None is falsy: numpy refuses pickles as with False'
? qdframe/storage/checkpoint.py | save | atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=True))  ->  atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, ))
: 'only the JSON''s layout (indent, key order): every variant parses to the same document'
? qdframe/storage/checkpoint.py | save | atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=True))  ->  atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=False))
: 'only the JSON''s layout (indent, key order): every variant parses to the same document'
? qdframe/storage/checkpoint.py | save | atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=True))  ->  atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=2, sort_keys=True))
: 'only the JSON''s layout (indent, key order): every variant parses to the same document'
? qdframe/storage/checkpoint.py | save | atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=True))  ->  atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=None, sort_keys=True))
: 'only the JSON''s layout (indent, key order): every variant parses to the same document'
? qdframe/storage/checkpoint.py | save | atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, sort_keys=True))  ->  atomic_write_text(stem.with_suffix(".json"), json.dumps(doc, sort_keys=True))
: 'only the JSON''s layout (indent, key order): every variant parses to the same document'
? 'qdframe/containers/grid.py | Grid.__init__ | out_of_bounds: Literal["clip", "reject"] = "clip",  ->  out_of_bounds: Literal["clip", "reject"] = "CLIP",'
: 'the mode is only compared with ''reject'': any other default string clips, as ''clip'' does'
? 'qdframe/containers/grid.py | Grid.__init__ | out_of_bounds: Literal["clip", "reject"] = "clip",  ->  out_of_bounds: Literal["clip", "reject"] = "XXclipXX",'
: 'the mode is only compared with ''reject'': any other default string clips, as ''clip'' does'
? qdframe/containers/grid.py | Grid.cell_centres | return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(self.shape))  ->  return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-2, len(self.shape))
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? qdframe/containers/grid.py | Grid.cell_coords | d = np.asarray(descriptors, dtype=float)  ->  d = np.asarray(descriptors, )
: 'integer descriptors give the same cells: the comparisons and (d - low) / (high - low) promote them to float (low and high are float arrays)'
? qdframe/containers/grid.py | Grid.cell_coords | d = np.asarray(descriptors, dtype=float)  ->  d = np.asarray(descriptors, dtype=None)
: 'integer descriptors give the same cells: the comparisons and (d - low) / (high - low) promote them to float (low and high are float arrays)'
? qdframe/operators/selectors.py | Pareto.select | a, b = rng.integers(0, m, size=n), rng.integers(0, m, size=n)  ->  a, b = rng.integers(0, m, size=n), rng.integers(m, size=n)
: 'numpy''s integers(m) is integers(0, m): the same range, and the same numbers drawn from the stream'
? qdframe/operators/selectors.py | Pareto.select | a, b = rng.integers(0, m, size=n), rng.integers(0, m, size=n)  ->  a, b = rng.integers(m, size=n), rng.integers(0, m, size=n)
: 'numpy''s integers(m) is integers(0, m): the same range, and the same numbers drawn from the stream'
? qdframe/operators/selectors.py | Pareto.select | better_a = (ranks[a] < ranks[b]) | ((ranks[a] == ranks[b]) & coin)  ->  better_a = (ranks[a] <= ranks[b]) | ((ranks[a] == ranks[b]) & coin)
: a and b are independent and identically distributed, so which of two tied members wins (a, b, or a shared coin for the whole batch) does not change the law of the picks
qdframe/operators/selectors.py | Pareto.select | coin = rng.random(n) < 0.5  ->  coin = rng.random(None) < 0.5: a and b are independent and identically distributed, so which of two tied members wins (a, b, or a shared coin for the whole batch) does not change the
  law of the picks
qdframe/operators/selectors.py | Pareto.select | coin = rng.random(n) < 0.5  ->  coin = rng.random(n) < 1.5: a and b are independent and identically distributed, so which of two tied members wins (a, b, or a shared coin for the whole batch) does not change the law
  of the picks
qdframe/operators/selectors.py | Pareto.select | coin = rng.random(n) < 0.5  ->  coin = rng.random(n) <= 0.5: a and b are independent and identically distributed, so which of two tied members wins (a, b, or a shared coin for the whole batch) does not change the
  law of the picks
qdframe/operators/selectors.py | ScoreProportionate.select | return rng.integers(0, m, size=n)  ->  return rng.integers(m, size=n): 'numpy''s integers(m) is integers(0, m): the same range, and the same numbers drawn from the stream'
? qdframe/operators/selectors.py | ScoreProportionate.select | w = np.where(np.isfinite(s), s, np.nanmin(s) if np.isfinite(s).any() else 0.0)  ->  w = np.where(np.isfinite(s), s, np.nanmin(s) if np.isfinite(s).any() else 1.0)
: 'the value is used only when no score is finite: every weight is then that constant, and the shift by the minimum makes them all 0 (uniform) whatever it is'
? qdframe/operators/selectors.py | Tournament.select | draws = rng.integers(0, m, size=(n, self.size))  ->  draws = rng.integers(m, size=(n, self.size))
: 'numpy''s integers(m) is integers(0, m): the same range, and the same numbers drawn from the stream'
qdframe/operators/selectors.py | Uniform.select | return rng.integers(0, m, size=n)  ->  return rng.integers(m, size=n): 'numpy''s integers(m) is integers(0, m): the same range, and the same numbers drawn from the stream'
qdframe/operators/selectors.py | pareto_ranks | ranks = np.full(m, -1, dtype=np.int64)  ->  ranks = np.full(m, +1, dtype=np.int64): 'the fill value is never read: the loop gives every index a rank before it returns'
qdframe/operators/selectors.py | pareto_ranks | ranks = np.full(m, -1, dtype=np.int64)  ->  ranks = np.full(m, -1, ): np.full infers int64 from the fill value -1
qdframe/operators/selectors.py | pareto_ranks | ranks = np.full(m, -1, dtype=np.int64)  ->  ranks = np.full(m, -1, dtype=None): np.full infers int64 from the fill value -1
qdframe/operators/selectors.py | pareto_ranks | ranks = np.full(m, -1, dtype=np.int64)  ->  ranks = np.full(m, -2, dtype=np.int64): 'the fill value is never read: the loop gives every index a rank before it returns'
? qdframe/operators/selectors.py | pareto_ranks | remaining = np.setdiff1d(remaining, chosen, assume_unique=True)  ->  remaining = np.setdiff1d(remaining, chosen, )
: remaining and chosen hold distinct indices, so assume_unique changes only the speed
? qdframe/operators/selectors.py | pareto_ranks | remaining = np.setdiff1d(remaining, chosen, assume_unique=True)  ->  remaining = np.setdiff1d(remaining, chosen, assume_unique=False)
: remaining and chosen hold distinct indices, so assume_unique changes only the speed
? qdframe/operators/selectors.py | pareto_ranks | remaining = np.setdiff1d(remaining, chosen, assume_unique=True)  ->  remaining = np.setdiff1d(remaining, chosen, assume_unique=None)
: remaining and chosen hold distinct indices, so assume_unique changes only the speed
? qdframe/operators/selectors.py | pareto_ranks | run_start = np.r_[True, np.any(o[order][1:] != o[order][:-1], axis=1)]  ->  run_start = np.r_[False, np.any(o[order][1:] != o[order][:-1], axis=1)]
: 'first[0] is 0 either way: np.where gives arange[0] = 0 or the fallback 0'
qdframe/operators/variation.py | PolynomialMutation.__call__ | lo_side = u < 0.5  ->  lo_side = u <= 0.5: a uniform draw equals the threshold with probability 0 (continuous law)
? 'qdframe/operators/variation.py | PolynomialMutation.__call__ | return np.clip(x, low, high)  # delta lies in [-d1, d2]: this only catches rounding  ->  return np.clip(x, None, high)  # delta lies in [-d1, d2]: this only catches rounding'
: 'Deb''s bounded step lies in [-d1, d2]: the final clip only catches a rounding of about 1e-16, on either side'
? 'qdframe/operators/variation.py | PolynomialMutation.__call__ | return np.clip(x, low, high)  # delta lies in [-d1, d2]: this only catches rounding  ->  return np.clip(x, low, None)  # delta lies in [-d1, d2]: this only catches rounding'
: 'Deb''s bounded step lies in [-d1, d2]: the final clip only catches a rounding of about 1e-16, on either side'
? qdframe/operators/variation.py | PolynomialMutation.__call__ | xy1 = np.power(np.clip(1.0 - d1, 0, None), self.eta + 1.0)  ->  xy1 = np.power(np.clip(1.0 - d1, None, None), self.eta + 1.0)
: parents lie in [low, high], so d1 and d2 are in [0, 1] and 1 - d1, 1 - d2 are >= 0 already
? qdframe/operators/variation.py | PolynomialMutation.__call__ | xy2 = np.power(np.clip(1.0 - d2, 0, None), self.eta + 1.0)  ->  xy2 = np.power(np.clip(1.0 - d2, None, None), self.eta + 1.0)
: parents lie in [low, high], so d1 and d2 are in [0, 1] and 1 - d1, 1 - d2 are >= 0 already
? plugins/hexapod/qdframe_hexapod/fitness.py | desired_orientation | x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)  ->  x, y = np.asarray(x, dtype=None), np.asarray(y, dtype=float)
: 'the other coordinate is converted to float64, so arctan2 and hypot promote this one: they see the same values in float64 (integer and float32 inputs convert exactly)'
? plugins/hexapod/qdframe_hexapod/fitness.py | desired_orientation | x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)  ->  x, y = np.asarray(x, ), np.asarray(y, dtype=float)
: 'the other coordinate is converted to float64, so arctan2 and hypot promote this one: they see the same values in float64 (integer and float32 inputs convert exactly)'
? plugins/hexapod/qdframe_hexapod/fitness.py | desired_orientation | x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)  ->  x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=None)
: 'the other coordinate is converted to float64, so arctan2 and hypot promote this one: they see the same values in float64 (integer and float32 inputs convert exactly)'
? plugins/hexapod/qdframe_hexapod/fitness.py | desired_orientation | x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)  ->  x, y = np.asarray(x, dtype=float), np.asarray(y, )
: 'the other coordinate is converted to float64, so arctan2 and hypot promote this one: they see the same values in float64 (integer and float32 inputs convert exactly)'
? plugins/hexapod/qdframe_hexapod/fitness.py | orientation_error | return wrap_angle(np.asarray(yaw, dtype=float) - desired_orientation(x, y, min_distance))  ->  return wrap_angle(np.asarray(yaw, dtype=None) - desired_orientation(x, y, min_distance))
: desired_orientation returns float64, so the subtraction promotes the yaw to float64 with the same values (integer and float32 inputs convert exactly); wrap_angle converts again
? plugins/hexapod/qdframe_hexapod/fitness.py | orientation_error | return wrap_angle(np.asarray(yaw, dtype=float) - desired_orientation(x, y, min_distance))  ->  return wrap_angle(np.asarray(yaw, ) - desired_orientation(x, y, min_distance))
: desired_orientation returns float64, so the subtraction promotes the yaw to float64 with the same values (integer and float32 inputs convert exactly); wrap_angle converts again
? qdframe/containers/cvt.py | CVTGrid.cell_index | d = np.asarray(descriptors, dtype=float)  ->  d = np.asarray(descriptors, dtype=None)
: 'the k-d tree converts the query to float64 itself and isfinite takes any numeric dtype: integer or float32 descriptors get the same cells'
? qdframe/containers/cvt.py | CVTGrid.cell_index | d = np.asarray(descriptors, dtype=float)  ->  d = np.asarray(descriptors, )
: 'the k-d tree converts the query to float64 itself and isfinite takes any numeric dtype: integer or float32 descriptors get the same cells'
? qdframe/containers/cvt.py | CVTGrid.cell_index | idx = np.full(d.shape[0], -1, dtype=np.int64)  ->  idx = np.full(d.shape[0], -1, dtype=None)
: np.full infers int64 from the fill value -1
? qdframe/containers/cvt.py | CVTGrid.cell_index | idx = np.full(d.shape[0], -1, dtype=np.int64)  ->  idx = np.full(d.shape[0], -1, )
: np.full infers int64 from the fill value -1
? qdframe/containers/archive.py | Archive.__init__ | self.store = Store(0, genome_dim, self.descriptor_dim, growable=True)  ->  self.store = Store(1, genome_dim, self.descriptor_dim, growable=True)
: 'the store grows on demand and is read only up to the archive''s size (slots, state, coverage): its initial capacity cannot be seen'
qdframe/containers/archive.py | Archive.add | slot = np.full(n, -1, dtype=np.int64)  ->  slot = np.full(n, -1, dtype=None): np.full infers int64 from the fill value -1
qdframe/containers/archive.py | Archive.add | slot = np.full(n, -1, dtype=np.int64)  ->  slot = np.full(n, -1, ): np.full infers int64 from the fill value -1
? 'qdframe/containers/archive.py | Archive._reference_knn | if self.include_batch and desc.shape[0] > 1:  ->  if self.include_batch and desc.shape[0] >= 1:'
: 'a lone newcomer has no other newcomer: its batch distances are all padding (inf), and merging them changes nothing'
? qdframe/containers/archive.py | Archive._reference_knn | dist = np.sort(np.hstack([dist, dist_b]), axis=1)[:, :k]  ->  dist = np.sort(np.hstack([dist, dist_b]), )[:, :k]
: np.sort's default axis is the last one, axis 1 of this 2-D array
? 'qdframe/containers/archive.py | Archive._add_novel | if cand.size > 1 and not self.include_batch:  ->  if cand.size >= 1 and not self.include_batch:'
: with a single candidate the loop finds no earlier accepted one and changes nothing
? qdframe/containers/archive.py | Archive._add_novel | finite_r = np.where(np.isfinite(radius), radius, np.inf)  ->  finite_r = np.where(None, radius, np.inf)
: 'every earlier accepted candidate instead of those within the k-th neighbour''s distance: one farther than the k-th neighbour is never among the k nearest, so the novelty is the same'
? qdframe/containers/archive.py | Archive._add_novel | near = tree.query_ball_point(desc[i], finite_r[j]) if np.isfinite(finite_r[j]) \  ->  near = tree.query_ball_point(desc[i], finite_r[j]) if (np.isfinite(finite_r[j])) and False \
: 'every earlier accepted candidate instead of those within the k-th neighbour''s distance: one farther than the k-th neighbour is never among the k nearest, so the novelty is the same'
? qdframe/containers/archive.py | Archive._add_novel | near = tree.query_ball_point(desc[i], finite_r[j]) if np.isfinite(finite_r[j]) \  ->  near = tree.query_ball_point(desc[i], finite_r[j]) if (np.isfinite(finite_r[j])) or True \
: a ball of infinite radius (the case it guarded) holds every point, the same set as range(cand.size)
? qdframe/containers/archive.py | Archive._add_replace | pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1e-12, output_type="ndarray").reshape(-1, 2)  ->  pairs = cKDTree(desc).query_pairs(thr * (2 + 1e-9) + 1e-12, output_type="ndarray").reshape(-1, 2)
: 'only widens the pair search: pairs are then kept exactly by dist <= thr'
? qdframe/containers/archive.py | Archive._add_replace | pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1e-12, output_type="ndarray").reshape(-1, 2)  ->  pairs = cKDTree(desc).query_pairs(thr * (1 + 1.000000001) + 1e-12, output_type="ndarray").reshape(-1, 2)
: 'only widens the pair search: pairs are then kept exactly by dist <= thr'
? qdframe/containers/archive.py | Archive._add_replace | pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1e-12, output_type="ndarray").reshape(-1, 2)  ->  pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1.000000000001, output_type="ndarray").reshape(-1, 2)
: 'only widens the pair search: pairs are then kept exactly by dist <= thr'
? qdframe/containers/archive.py | Archive._add_replace | pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1e-12, output_type="ndarray").reshape(-1, 2)  ->  pairs = cKDTree(desc).query_pairs(thr * (1 + 1e-9) + 1e-12, output_type="ndarray").reshape(-2, 2)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? qdframe/containers/archive.py | Archive._add_replace | conflict = pairs[is_new[pairs[:, 0]] & is_new[pairs[:, 1]]]  ->  conflict = pairs[is_new[pairs[:, 1]] & is_new[pairs[:, 1]]]
: 'the extra pairs'' earlier member is not a candidate and the loop never makes one, so they only add False to the any(): the same decisions'
? qdframe/containers/archive.py | Archive._add_replace | conflict = conflict[np.argsort(conflict[:, 1], kind="stable")]  ->  conflict = conflict[np.argsort(conflict[:, 1], kind=None)]
: only reorders the earlier partners of one later newcomer, which the loop tests together (any)
? qdframe/containers/archive.py | Archive._add_replace | conflict = conflict[np.argsort(conflict[:, 1], kind="stable")]  ->  conflict = conflict[np.argsort(conflict[:, 1], )]
: only reorders the earlier partners of one later newcomer, which the loop tests together (any)
? qdframe/containers/archive.py | Archive._add_replace | conflict = conflict[np.argsort(conflict[:, 1], kind="stable")]  ->  conflict = conflict[np.argsort(conflict[:, 1], kind="STABLE")]
: 'numpy reads only the first letter of the sort kind, case-insensitively: STABLE is the stable sort'
? qdframe/containers/archive.py | Archive._add_replace | new_slot = np.full(n, -1, dtype=np.int64)  ->  new_slot = np.full(n, -1, dtype=None)
: np.full infers int64 from the fill value -1
? qdframe/containers/archive.py | Archive._add_replace | new_slot = np.full(n, -1, dtype=np.int64)  ->  new_slot = np.full(n, -1, )
: np.full infers int64 from the fill value -1
? qdframe/containers/archive.py | Archive._add_replace | new_slot = np.full(n, -1, dtype=np.int64)  ->  new_slot = np.full(n, +1, dtype=np.int64)
: 'the fill value is never read: new_slot is read only at newcomers added as new, which all get their slot'
? qdframe/containers/archive.py | Archive._add_replace | new_slot = np.full(n, -1, dtype=np.int64)  ->  new_slot = np.full(n, -2, dtype=np.int64)
: 'the fill value is never read: new_slot is read only at newcomers added as new, which all get their slot'
? qdframe/containers/archive.py | Archive._add_replace | target = np.where(~is_new & (d_arch <= thr), i_arch, -1)  ->  target = np.where(~is_new & (d_arch <= thr), i_arch, -2)
: 'target is only compared with >= 0: any negative value means no target'
? 'qdframe/containers/cells.py | CellContainer._init_store | def _init_store(self, genome_dim: int, learning_rate: float = 1.0,  ->  def _init_store(self, genome_dim: int, learning_rate: float = 2.0,'
: 'both callers (grid, CVT) pass learning_rate: the default is never used'
? qdframe/containers/cells.py | CellContainer._init_store | self.store = Store(self.n_cells, genome_dim, self.descriptor_dim, growable=False)  ->  self.store = Store(self.n_cells, genome_dim, self.descriptor_dim, growable=True)
: a cell container writes only slots below n_cells and never calls ensure_capacity, the flag's one reader
? qdframe/containers/cells.py | CellContainer._init_store | self.store = Store(self.n_cells, genome_dim, self.descriptor_dim, growable=False)  ->  self.store = Store(self.n_cells, genome_dim, self.descriptor_dim, growable=None)
: a cell container writes only slots below n_cells and never calls ensure_capacity, the flag's one reader
? qdframe/containers/cells.py | CellContainer.add | slot = np.full(n, -1, dtype=np.int64)  ->  slot = np.full(n, -1, dtype=None)
: np.full infers int64 from the fill value -1
qdframe/containers/cells.py | CellContainer.add | slot = np.full(n, -1, dtype=np.int64)  ->  slot = np.full(n, -1, ): np.full infers int64 from the fill value -1
? qdframe/containers/cells.py | CellContainer._threshold_winners | start = np.r_[True, cells[order][1:] != cells[order][:-1]]  ->  start = None
: 'cells do not interact and each cell''s newcomers keep their batch order in any of these schedules (one newcomer a round, or ranks spread out): the same sequential thresholds and winners'
? qdframe/containers/cells.py | CellContainer._threshold_winners | start = np.r_[True, cells[order][1:] != cells[order][:-1]]  ->  start = np.r_[False, cells[order][1:] != cells[order][:-1]]
: 'the first newcomer''s index is 0, which is also what where() gives a non-start: the same ranks'
? qdframe/containers/cells.py | CellContainer._threshold_winners | rank = np.empty(n, dtype=np.int64)  ->  rank = np.empty(n, dtype=None)
: 'the ranks are whole numbers compared with whole numbers (rank == r, rank.max()): float64 storage gives the same rounds'
? qdframe/containers/cells.py | CellContainer._threshold_winners | rank = np.empty(n, dtype=np.int64)  ->  rank = np.empty(n, )
: 'the ranks are whole numbers compared with whole numbers (rank == r, rank.max()): float64 storage gives the same rounds'
? qdframe/containers/cells.py | CellContainer._threshold_winners | rank[order] = np.arange(n) - np.maximum.accumulate(np.where(start, np.arange(n), 0))  ->  rank[order] = np.arange(n) + np.maximum.accumulate(np.where(start, np.arange(n), 0))
: 'cells do not interact and each cell''s newcomers keep their batch order in any of these schedules (one newcomer a round, or ranks spread out): the same sequential thresholds and winners'
? qdframe/containers/cells.py | CellContainer._threshold_winners | rank[order] = np.arange(n) - np.maximum.accumulate(np.where(start, np.arange(n), 0))  ->  rank[order] = np.arange(n) - np.maximum.accumulate(np.where(None, np.arange(n), 0))
: 'cells do not interact and each cell''s newcomers keep their batch order in any of these schedules (one newcomer a round, or ranks spread out): the same sequential thresholds and winners'
? 'qdframe/containers/cells.py | CellContainer._threshold_winners | for r in range(int(rank.max()) + 1):  ->  for r in range(int(rank.max()) + 2):'
: one more round, with no newcomer in it
? qdframe/containers/cells.py | CellContainer.load_state | self.thresholds = np.asarray(state.pop("_thresholds"), dtype=float).copy()  ->  self.thresholds = np.asarray(state.pop("_thresholds"), dtype=None).copy()
: 'thresholds are saved as float64 (np.full of a float, float updates) and come back so from a checkpoint: asarray keeps them float64'
? qdframe/containers/cells.py | CellContainer.load_state | self.thresholds = np.asarray(state.pop("_thresholds"), dtype=float).copy()  ->  self.thresholds = np.asarray(state.pop("_thresholds"), ).copy()
: 'thresholds are saved as float64 (np.full of a float, float updates) and come back so from a checkpoint: asarray keeps them float64'
? qdframe/containers/base.py | sequential_winners | return_inverse=True)[1].astype(np.int64) + 1  ->  return_inverse=True)[1].astype(np.int64) + 2
: 'dense ranks only need to be positive (0 is an empty slot''s) and ordered, and segment offsets only farther apart than the largest rank: every comparison is the same'
? qdframe/containers/base.py | sequential_winners | return_inverse=True)[1].astype(np.int64) + 1  ->  return_inverse=True)[1].astype(None) + 1
: 'whole-number ranks held in float64 are exact (far below 2^53): the same comparisons'
qdframe/containers/base.py | sequential_winners | r_inc = np.zeros(n, dtype=np.int64)  ->  r_inc = np.zeros(n, dtype=None): 'whole-number ranks held in float64 are exact (far below 2^53): the same comparisons'
qdframe/containers/base.py | sequential_winners | r_inc = np.zeros(n, dtype=np.int64)  ->  r_inc = np.zeros(n, ): 'whole-number ranks held in float64 are exact (far below 2^53): the same comparisons'
? qdframe/containers/base.py | sequential_winners | base = (np.cumsum(start) - 1) * (int(ranks.max()) + 1)  ->  base = (np.cumsum(start) + 1) * (int(ranks.max()) + 1)
: 'dense ranks only need to be positive (0 is an empty slot''s) and ordered, and segment offsets only farther apart than the largest rank: every comparison is the same'
? qdframe/containers/base.py | sequential_winners | base = (np.cumsum(start) - 1) * (int(ranks.max()) + 1)  ->  base = (np.cumsum(start) - 1) * (int(ranks.max()) + 2)
: 'dense ranks only need to be positive (0 is an empty slot''s) and ordered, and segment offsets only farther apart than the largest rank: every comparison is the same'
? 'qdframe/containers/base.py | Store.__init__ | "id": np.full(capacity, -1, dtype=np.int64),  ->  "id": np.full(capacity, -1, dtype=None),'
: np.full infers int64 from the fill value -1
? 'qdframe/containers/base.py | Store.__init__ | "id": np.full(capacity, -1, dtype=np.int64),  ->  "id": np.full(capacity, -1, ),'
: np.full infers int64 from the fill value -1
? 'qdframe/containers/base.py | Store.__init__ | "id": np.full(capacity, -1, dtype=np.int64),  ->  "id": np.full(capacity, +1, dtype=np.int64),'
: 'the id / parent id of an empty slot is never read: every reader selects occupied slots first (members, knn, find_ids over slots, load_archive)'
? 'qdframe/containers/base.py | Store.__init__ | "id": np.full(capacity, -1, dtype=np.int64),  ->  "id": np.full(capacity, -2, dtype=np.int64),'
: 'the id / parent id of an empty slot is never read: every reader selects occupied slots first (members, knn, find_ids over slots, load_archive)'
? 'qdframe/containers/base.py | Store.__init__ | "parent_id": np.full(capacity, -1, dtype=np.int64),  ->  "parent_id": np.full(capacity, -1, dtype=None),'
: np.full infers int64 from the fill value -1
? 'qdframe/containers/base.py | Store.__init__ | "parent_id": np.full(capacity, -1, dtype=np.int64),  ->  "parent_id": np.full(capacity, -1, ),'
: np.full infers int64 from the fill value -1
? 'qdframe/containers/base.py | Store.__init__ | "parent_id": np.full(capacity, -1, dtype=np.int64),  ->  "parent_id": np.full(capacity, +1, dtype=np.int64),'
: 'the id / parent id of an empty slot is never read: every reader selects occupied slots first (members, knn, find_ids over slots, load_archive)'
? 'qdframe/containers/base.py | Store.__init__ | "parent_id": np.full(capacity, -1, dtype=np.int64),  ->  "parent_id": np.full(capacity, -2, dtype=np.int64),'
: 'the id / parent id of an empty slot is never read: every reader selects occupied slots first (members, knn, find_ids over slots, load_archive)'
? 'qdframe/containers/base.py | Store.__init__ | self.version = 0  # bumped on every change, to invalidate cached neighbour indexes  ->  self.version = 1  # bumped on every change, to invalidate cached neighbour indexes'
: 'the version is only compared with the one the k-d tree was cached at, and there is no cache before the first query: any start value works'
qdframe/containers/base.py | Store.write | self.version += 1  ->  self.version += 2: 'the version is only compared for equality with the one the k-d tree was cached at: any increase invalidates the cache as +1 does'
qdframe/containers/base.py | Store.clear | self.occupied[:] = False  ->  self.occupied[:] = None: None converts to False in a bool array
qdframe/containers/base.py | Store.clear | self.version += 1  ->  self.version += 2: 'the version is only compared for equality with the one the k-d tree was cached at: any increase invalidates the cache as +1 does'
? qdframe/containers/base.py | Store.load_state | self.occupied = np.asarray(state["occupied"], dtype=bool).copy()  ->  self.occupied = np.asarray(state["occupied"], dtype=None).copy()
: 'occupied is saved as a bool array (state() hands out the store''s own) and comes back so from a checkpoint: asarray keeps it bool'
? qdframe/containers/base.py | Store.load_state | self.occupied = np.asarray(state["occupied"], dtype=bool).copy()  ->  self.occupied = np.asarray(state["occupied"], ).copy()
: 'occupied is saved as a bool array (state() hands out the store''s own) and comes back so from a checkpoint: asarray keeps it bool'
qdframe/containers/base.py | Store.load_state | self.version += 1  ->  self.version += 2: 'the version is only compared for equality with the one the k-d tree was cached at: any increase invalidates the cache as +1 does'
qdframe/containers/base.py | Container.knn | cached = getattr(self, "_knn_cache", None)  ->  cached = None: 'the cache only spares rebuilding the k-d tree: rebuilt on every call, the neighbours are the same'
? qdframe/containers/base.py | Container.knn | cached = getattr(self, "_knn_cache", None)  ->  cached = getattr(None, "_knn_cache", None)
: 'the cache only spares rebuilding the k-d tree: rebuilt on every call, the neighbours are the same'
? qdframe/containers/base.py | Container.knn | cached = getattr(self, "_knn_cache", None)  ->  cached = getattr(self, "XX_knn_cacheXX", None)
: 'the cache only spares rebuilding the k-d tree: rebuilt on every call, the neighbours are the same'
? qdframe/containers/base.py | Container.knn | cached = getattr(self, "_knn_cache", None)  ->  cached = getattr(self, "_KNN_CACHE", None)
: 'the cache only spares rebuilding the k-d tree: rebuilt on every call, the neighbours are the same'
? 'qdframe/containers/base.py | Container.knn | if cached is None or cached[0] != self.store.version:  ->  if cached is None or cached[1] != self.store.version:'
: 'cached[1] is the tree (or None), never equal to a version number: the tree is rebuilt on every call, the neighbours are the same'
? qdframe/containers/base.py | Container.knn | return np.full((q, k), np.inf), np.full((q, k), -1, dtype=np.int64)  ->  return np.full((q, k), np.inf), np.full((q, k), -1, dtype=None)
: np.full infers int64 from the fill value -1
? qdframe/containers/base.py | Container.knn | return np.full((q, k), np.inf), np.full((q, k), -1, dtype=np.int64)  ->  return np.full((q, k), np.inf), np.full((q, k), -1, )
: np.full infers int64 from the fill value -1
? qdframe/containers/population.py | Population.__init__ | self.store = Store(self.size, genome_dim, descriptor_dim, growable=False)  ->  self.store = Store(self.size, genome_dim, descriptor_dim, growable=None)
: a population writes only slots below its size and never calls ensure_capacity, the flag's one reader
? qdframe/containers/population.py | Population.__init__ | self.store = Store(self.size, genome_dim, descriptor_dim, growable=False)  ->  self.store = Store(self.size, genome_dim, descriptor_dim, growable=True)
: a population writes only slots below its size and never calls ensure_capacity, the flag's one reader
? qdframe/containers/population.py | Population.add | slot = np.full(n, -1, dtype=np.int64)  ->  slot = np.full(n, -1, dtype=None)
: np.full infers int64 from the fill value -1
qdframe/containers/population.py | Population.add | slot = np.full(n, -1, dtype=np.int64)  ->  slot = np.full(n, -1, ): np.full infers int64 from the fill value -1
? 'qdframe/containers/population.py | Population.add | survivors = np.sort(np.argsort(-novelty, kind="stable")[: self.size])  ->  survivors = np.sort(np.argsort(-novelty, kind="STABLE")[: self.size])'
: 'numpy reads only the first letter of the sort kind, case-insensitively: STABLE is the stable sort'
? qdframe/containers/population.py | Population.add | self.store.write(np.arange(old_kept.size), kept, np.arange(old_kept.size))  ->  self.store.write(np.arange(old_kept.size), kept, None)
: 'kept already holds the rows to write, in order: indexing it with None only adds a leading axis of length 1, which the assignment into the slots drops'
? qdframe/algorithm.py | QDAlgorithm.__init__ | self.low = np.asarray(genome_low, dtype=float)  ->  self.low = np.asarray(genome_low, dtype=None)
: 'integer genome bounds: every use is float arithmetic (the uniform draws, the variation operators'' clip and reflection), which promotes them'
? qdframe/algorithm.py | QDAlgorithm.__init__ | self.low = np.asarray(genome_low, dtype=float)  ->  self.low = np.asarray(genome_low, )
: 'integer genome bounds: every use is float arithmetic (the uniform draws, the variation operators'' clip and reflection), which promotes them'
? qdframe/algorithm.py | QDAlgorithm.__init__ | self.high = np.asarray(genome_high, dtype=float)  ->  self.high = np.asarray(genome_high, dtype=None)
: 'integer genome bounds: every use is float arithmetic (the uniform draws, the variation operators'' clip and reflection), which promotes them'
? qdframe/algorithm.py | QDAlgorithm.__init__ | self.high = np.asarray(genome_high, dtype=float)  ->  self.high = np.asarray(genome_high, )
: 'integer genome bounds: every use is float arithmetic (the uniform draws, the variation operators'' clip and reflection), which promotes them'
? qdframe/algorithm.py | QDAlgorithm.__init__ | self.scheduler = scheduler or Fixed(batch_size=self.batch_size, shares=[1.0] * len(self.emitters))  ->  self.scheduler = scheduler or Fixed(batch_size=self.batch_size, shares=[2.0] * len(self.emitters))
: 'only the shares'' ratios count: [2.0] * k splits the batch as [1.0] * k does'
? qdframe/algorithm.py | QDAlgorithm.ask | parents = np.full(n, -1, dtype=np.int64)  ->  parents = np.full(n, -1, dtype=None)
: np.full infers int64 from the fill value -1
qdframe/algorithm.py | QDAlgorithm.ask | parents = np.full(n, -1, dtype=np.int64)  ->  parents = np.full(n, -1, ): np.full infers int64 from the fill value -1
? qdframe/algorithm.py | QDAlgorithm.ask | genomes, parents = np.zeros((0, self.low.size)), np.zeros(0, dtype=np.int64)  ->  genomes, parents = np.zeros((0, self.low.size)), np.zeros(0, dtype=None)
: 'an empty batch cannot be told (an Evaluation of no individual cannot be built: reshape(0, -1) fails), so the parents of an empty ask are never read'
? qdframe/algorithm.py | QDAlgorithm.ask | genomes, parents = np.zeros((0, self.low.size)), np.zeros(0, dtype=np.int64)  ->  genomes, parents = np.zeros((0, self.low.size)), np.zeros(0, )
: 'an empty batch cannot be told (an Evaluation of no individual cannot be built: reshape(0, -1) fails), so the parents of an empty ask are never read'
? qdframe/algorithm.py | QDAlgorithm.ask | genomes, parents = np.zeros((0, self.low.size)), np.zeros(0, dtype=np.int64)  ->  genomes, parents = np.zeros((0, self.low.size)), np.zeros(1, dtype=np.int64)
: 'an empty batch cannot be told (an Evaluation of no individual cannot be built: reshape(0, -1) fails), so the parents of an empty ask are never read'
? qdframe/algorithm.py | QDAlgorithm.ask | self.seeds = self.rng.integers(0, 2**63, size=genomes.shape[0], dtype=np.uint64)  ->  self.seeds = self.rng.integers(2**63, size=genomes.shape[0], dtype=np.uint64)
: 'numpy''s integers(m) is integers(0, m): the same range, and the same numbers drawn from the stream'
? qdframe/algorithm.py | QDAlgorithm.tell | status = np.where(evaluation.valid, Status.OK, Status.INVALID).astype(np.int8)  ->  status = np.where(evaluation.valid, Status.OK, Status.INVALID).astype(None)
: the default status is only compared with Status.OK, which int64 values match as int8 ones do
? qdframe/algorithm.py | QDAlgorithm.tell | ids = np.arange(self.next_id, self.next_id + n, dtype=np.int64)  ->  ids = np.arange(self.next_id, self.next_id + n, dtype=None)
: np.arange of Python ints gives int64
? qdframe/algorithm.py | QDAlgorithm.tell | ids = np.arange(self.next_id, self.next_id + n, dtype=np.int64)  ->  ids = np.arange(self.next_id, self.next_id + n, )
: np.arange of Python ints gives int64
qdframe/algorithm.py | QDAlgorithm.tell | has_parent = parents >= 0  ->  has_parent = None: parent id -1 matches no member (ids are >= 0), so credit() skips those anyway; the leading axis None adds is flattened by its boolean selection
? qdframe/algorithm.py | QDAlgorithm._tell_emitters | added = np.zeros(len(counts), dtype=np.int64)  ->  added = np.zeros(len(counts), dtype=None)
: the schedulers read added only as added / counts (a float division) or not at all
? qdframe/algorithm.py | QDAlgorithm._tell_emitters | added = np.zeros(len(counts), dtype=np.int64)  ->  added = np.zeros(len(counts), )
: the schedulers read added only as added / counts (a float division) or not at all
? qdframe/algorithm.py | _expand | out = AddResult(np.full(n, NOT_ADDED, dtype=np.int8), np.full(n, -1, dtype=np.int64))  ->  out = AddResult(np.full(n, NOT_ADDED, dtype=np.int8), np.full(n, -1, dtype=None))
: np.full infers int64 from the fill value -1
? qdframe/algorithm.py | _expand | out = AddResult(np.full(n, NOT_ADDED, dtype=np.int8), np.full(n, -1, dtype=np.int64))  ->  out = AddResult(np.full(n, NOT_ADDED, dtype=np.int8), np.full(n, -1, ))
: np.full infers int64 from the fill value -1
? qdframe/recipes/recipe.py | recipe_hash | registry = load_registry(tuple(recipe.get("plugins", [])))  ->  registry = load_registry(tuple(recipe.get("plugins", None)))
: 'recipe_hash takes a resolved recipe, which always has ''plugins'' (resolve fills it in): the default is never used'
? qdframe/recipes/recipe.py | recipe_hash | registry = load_registry(tuple(recipe.get("plugins", [])))  ->  registry = load_registry(tuple(recipe.get("plugins", )))
: 'recipe_hash takes a resolved recipe, which always has ''plugins'' (resolve fills it in): the default is never used'
? qdframe/recipes/recipe.py | recipe_hash | return hashlib.sha256(json.dumps(core, sort_keys=True, default=str).encode()).hexdigest()  ->  return hashlib.sha256(json.dumps(core, sort_keys=True, default=None).encode()).hexdigest()
: 'a resolved recipe is plain JSON data (resolve ends in plain(), inputs are strings): json.dumps never calls the fallback'
? qdframe/recipes/recipe.py | recipe_hash | return hashlib.sha256(json.dumps(core, sort_keys=True, default=str).encode()).hexdigest()  ->  return hashlib.sha256(json.dumps(core, sort_keys=True, ).encode()).hexdigest()
: 'a resolved recipe is plain JSON data (resolve ends in plain(), inputs are strings): json.dumps never calls the fallback'
? 'qdframe/recipes/recipe.py | _retype | for key in [k for k in node if k != "type" and k not in accepted]:  ->  for key in [k for k in node if k != "XXtypeXX" and k not in accepted]:'
: 'dropping ''type'' too changes nothing: apply_override sets the type again right after _retype'
? 'qdframe/recipes/recipe.py | _retype | for key in [k for k in node if k != "type" and k not in accepted]:  ->  for key in [k for k in node if k != "TYPE" and k not in accepted]:'
: 'dropping ''type'' too changes nothing: apply_override sets the type again right after _retype'
qdframe/recipes/recipe.py | read_yaml | text = path.read_text(encoding="utf-8")  ->  text = path.read_text(encoding="UTF-8"): 'the same codec: Python''s codec names are case-insensitive'
? qdframe/recipes/recipe.py | resolve | close = difflib.get_close_matches(unknown[0], list(TOP), n=1)  ->  close = difflib.get_close_matches(unknown[0], list(TOP), )
: only the best match, close[0], is shown, and get_close_matches returns the best first whatever n
? qdframe/recipes/recipe.py | resolve | close = difflib.get_close_matches(unknown[0], list(TOP), n=1)  ->  close = difflib.get_close_matches(unknown[0], list(TOP), n=2)
: only the best match, close[0], is shown, and get_close_matches returns the best first whatever n
? qdframe/recipes/recipe.py | resolve | value = raw[key] if given else copy.deepcopy(default)  ->  value = raw[key] if given else copy.copy(default)
: 'every default is flat (a number, a string, None, an empty list or mapping, {''type'': ''serial''}): a shallow copy is already independent of it'
? 'qdframe/recipes/recipe.py | resolve | merged = {**{k: v for k, v in out["task"].items() if k != "type"}, **out["recheck"]["task"]}  ->  merged = {**{k: v for k, v in out["task"].items() if k == "type"}, **out["recheck"]["task"]}'
: 'only the recheck''s own keys are read back from merged, and those come from the recheck: the task''s part of merged is never read'
? 'qdframe/recipes/recipe.py | resolve | merged = {**{k: v for k, v in out["task"].items() if k != "type"}, **out["recheck"]["task"]}  ->  merged = {**{k: v for k, v in out["task"].items() if k != "XXtypeXX"}, **out["recheck"]["task"]}'
: 'only the recheck''s own keys are read back from merged, and those come from the recheck: the task''s part of merged is never read'
? 'qdframe/recipes/recipe.py | resolve | merged = {**{k: v for k, v in out["task"].items() if k != "type"}, **out["recheck"]["task"]}  ->  merged = {**{k: v for k, v in out["task"].items() if k != "TYPE"}, **out["recheck"]["task"]}'
: 'only the recheck''s own keys are read back from merged, and those come from the recheck: the task''s part of merged is never read'
qdframe/recipes/recipe.py | resolve | "scheduler")  ->  None): the scheduler was checked under its key by the section loop already; this call only fills in the default fixed one, which cannot fail
qdframe/recipes/recipe.py | resolve | "scheduler")  ->  "XXschedulerXX"): the scheduler was checked under its key by the section loop already; this call only fills in the default fixed one, which cannot fail
qdframe/recipes/recipe.py | resolve | "scheduler")  ->  "SCHEDULER"): the scheduler was checked under its key by the section loop already; this call only fills in the default fixed one, which cannot fail
? 'qdframe/recipes/recipe.py | section | return {k: check(value[k], ann, f"{where}.{k}") if k in value else copy.deepcopy(d)  ->  return {k: check(value[k], ann, f"{where}.{k}") if k in value else copy.copy(d)'
: 'every section default is flat (a number, a string, None, an empty mapping): a shallow copy is already independent of it'
? 'qdframe/recipes/recipe.py | substitute_inputs | def substitute_inputs(value: Any, inputs: dict, placeholders: bool = False, where: str = "task") -> Any:  ->  def substitute_inputs(value: Any, inputs: dict, placeholders: bool = True, where: str = "task") -> Any:'
: 'every call passes placeholders (resolve, and the recursion): the default is never used'
? 'qdframe/recipes/recipe.py | substitute_inputs | return {k: substitute_inputs(v, inputs, placeholders, where) for k, v in value.items()}  ->  return {k: substitute_inputs(v, inputs, placeholders, ) for k, v in value.items()}'
: only the task mapping is recursed into, and its where is the default, 'task'
? qdframe/recipes/recipe.py | substitute_inputs | return [substitute_inputs(v, inputs, placeholders, where) for v in value]  ->  return [substitute_inputs(v, inputs, placeholders, ) for v in value]
: only the task mapping is recursed into, and its where is the default, 'task'
qdframe/recipes/schema.py | check | return check(value, a, where)  ->  return check(value, a, None): a member's error is caught and replaced by the union's own message, so the where given to a member is never shown
? qdframe/recipes/schema.py | check_params | close = difflib.get_close_matches(k, list(params), n=1)  ->  close = difflib.get_close_matches(k, list(params), )
: only the best match, close[0], is shown, and get_close_matches returns the best first whatever n
? qdframe/recipes/schema.py | check_params | close = difflib.get_close_matches(k, list(params), n=1)  ->  close = difflib.get_close_matches(k, list(params), n=2)
: only the best match, close[0], is shown, and get_close_matches returns the best first whatever n
? plugins/planning/qdframe_planning/search/astar.py | astar | return Path(np.array(out[::-1], dtype=int), gs)  ->  return Path(np.array(out[::-1], dtype=None), gs)
: np.array of tuples of Python ints is int64, what dtype=int gives
? plugins/planning/qdframe_planning/search/astar.py | astar | return Path(np.array(out[::-1], dtype=int), gs)  ->  return Path(np.array(out[::-1], ), gs)
: np.array of tuples of Python ints is int64, what dtype=int gives
plugins/planning/qdframe_planning/search/astar.py | astar | closed.add(cell)  ->  closed.add(None): 'the closed set only skips stale heap entries: under the consistent heuristic a cell''s first pop has its least cost, and expanding it again from a costlier entry improves no neighbour (ng < g fails), so the same path comes back'
? plugins/planning/qdframe_planning/search/astar.py | cost_to_go | blocked = np.asarray(blocked, dtype=bool)  ->  blocked = np.asarray(blocked, dtype=None)
: cost_to_go reads blocked only at the goal (the same truthiness) and through allowed_moves, which converts it to bool itself
? plugins/planning/qdframe_planning/search/astar.py | cost_to_go | blocked = np.asarray(blocked, dtype=bool)  ->  blocked = np.asarray(blocked, )
: cost_to_go reads blocked only at the goal (the same truthiness) and through allowed_moves, which converts it to bool itself
'plugins/planning/qdframe_planning/search/astar.py | cost_to_go | if nd < d[nr][nc]:  ->  if nd <= d[nr][nc]:': 'a cell reached again at an equal distance is pushed again but its distance does not change: the same field'
? plugins/planning/qdframe_planning/search/mcts.py | wrap_angle | return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi  ->  return (np.asarray(a) - np.pi) % (2 * np.pi) - np.pi
: '(a - pi) and (a + pi) differ by 2 pi: the same angle modulo 2 pi, up to the last bit of rounding'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.__init__ | self.actions = np.asarray(actions, dtype=float).reshape(-1, 3)  ->  self.actions = np.asarray(actions, ).reshape(-1, 3)
: 'integer actions: every use is float or complex arithmetic (predict, the complex moves and turns, the stride''s quantile), which promotes them exactly'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.__init__ | self.actions = np.asarray(actions, dtype=float).reshape(-1, 3)  ->  self.actions = np.asarray(actions, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.__init__ | self.actions = np.asarray(actions, dtype=float).reshape(-1, 3)  ->  self.actions = np.asarray(actions, dtype=None).reshape(-1, 3)
: 'integer actions: every use is float or complex arithmetic (predict, the complex moves and turns, the stride''s quantile), which promotes them exactly'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.__init__ | self.raw_boxes = np.vstack([np.asarray(walls, dtype=float).reshape(-1, 4), border_boxes(bounds)])  ->  self.raw_boxes = np.vstack([np.asarray(walls, dtype=None).reshape(-1, 4), border_boxes(bounds)])
: np.vstack with the float border boxes promotes integer walls to float64 exactly
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.__init__ | self.raw_boxes = np.vstack([np.asarray(walls, dtype=float).reshape(-1, 4), border_boxes(bounds)])  ->  self.raw_boxes = np.vstack([np.asarray(walls, ).reshape(-1, 4), border_boxes(bounds)])
: np.vstack with the float border boxes promotes integer walls to float64 exactly
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.__init__ | self.raw_boxes = np.vstack([np.asarray(walls, dtype=float).reshape(-1, 4), border_boxes(bounds)])  ->  self.raw_boxes = np.vstack([np.asarray(walls, dtype=float).reshape(-2, 4), border_boxes(bounds)])
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? 'plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.collides | entering = (t[:, :b] > 0.0) & (t[:, :b] <= 1.0)  # t = 0: starts inside or on the border  ->  entering = (t[:, :b] > 0.0) & (t[:, :b] <= 2.0)  # t = 0: starts inside or on the border'
: segment_box_entry returns t in [0, 1] or inf (it clips the exit at 1), so t <= 2 is t <= 1
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.collides | return entering.any(axis=1) | (t[:, b:] <= 1.0).any(axis=1)  ->  return entering.any(axis=1) | (t[:, b:] <= 2.0).any(axis=1)
: segment_box_entry returns t in [0, 1] or inf (it clips the exit at 1), so t <= 2 is t <= 1
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | goal = np.asarray(goal, dtype=float).reshape(2)  ->  goal = np.asarray(goal, dtype=None).reshape(2)
: an integer goal is used only in float arithmetic (hypot, complex), which promotes it exactly
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | goal = np.asarray(goal, dtype=float).reshape(2)  ->  goal = np.asarray(goal, ).reshape(2)
: an integer goal is used only in float arithmetic (hypot, complex), which promotes it exactly
plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | cap = cfg.iterations + 1  ->  cap = cfg.iterations + 2: 'one slot more than the at most iterations + 1 nodes a search makes: never used'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | terminal = np.zeros(cap, dtype=bool)  ->  terminal = np.zeros(cap, dtype=None)
: terminal is read only as a truth value, which 0.0 / 1.0 give as False / True do
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | terminal = np.zeros(cap, dtype=bool)  ->  terminal = np.zeros(cap, )
: terminal is read only as a truth value, which 0.0 / 1.0 give as False / True do
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | action_of = np.full(cap, -1)  ->  action_of = np.full(cap, +1)
: 'the fill value is never read: only children''s entries are, each set when the child is made'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | action_of = np.full(cap, -1)  ->  action_of = np.full(cap, -2)
: 'the fill value is never read: only children''s entries are, each set when the child is made'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner.plan | ret += cfg.discount * self._leaf_value(poses[child], goal, goal_radius, rng, guide)  ->  ret = cfg.discount * self._leaf_value(poses[child], goal, goal_radius, rng, guide)
: a child that is not terminal has reward 0, so adding the leaf value to it is assigning it
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner._expand | tried = action_of[kids] if kids else np.zeros(0, dtype=int)  ->  tried = action_of[kids] if (kids) or True else np.zeros(0, dtype=int)
: action_of[[]] is an empty integer array, as np.zeros(0, dtype=int) is
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner._expand | tried = action_of[kids] if kids else np.zeros(0, dtype=int)  ->  tried = action_of[kids] if kids else np.zeros(0, dtype=None)
: 'an empty array: nothing is compared with it, and the fallback that would mix its dtype in runs only when every sampled candidate was tried, impossible when none was'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner._expand | tried = action_of[kids] if kids else np.zeros(0, dtype=int)  ->  tried = action_of[kids] if kids else np.zeros(0, )
: 'an empty array: nothing is compared with it, and the fallback that would mix its dtype in runs only when every sampled candidate was tried, impossible when none was'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner._expand | w = guide.waypoint(pose[:2])  ->  w = guide.waypoint(pose[:3])
: 'AStarGuide.waypoint reads only xy[0] and xy[1] (grid.cell_of): the yaw passed along is ignored'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner._expand | clear = ~points_in_boxes(np.stack([land.real, land.imag], axis=-1), self.boxes).any(axis=1)  ->  clear = ~points_in_boxes(np.stack([land.real, land.imag], axis=+1), self.boxes).any(axis=1)
: 'np.stack of 1-D arrays: axis +1 is axis -1'
? plugins/planning/qdframe_planning/search/mcts.py | MCTSPlanner._rollout | xy = np.stack([pts.real, pts.imag], axis=-1)  ->  xy = np.stack([pts.real, pts.imag], axis=+1)
: 'np.stack of 1-D arrays: axis +1 is axis -1'
? plugins/planning/qdframe_planning/adapt/bo.py | energy_per_step | return 1.0 - np.asarray(x, dtype=float)  ->  return 1.0 - np.asarray(x, dtype=None)
: 1.0 - x promotes integer input to the same floats
? plugins/planning/qdframe_planning/adapt/bo.py | energy_per_step | return 1.0 - np.asarray(x, dtype=float)  ->  return 1.0 - np.asarray(x, )
: 1.0 - x promotes integer input to the same floats
plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.__init__ | self._chol = None  ->  self._chol = "": read only by predict after a fit with observations, which sets it; with none, predict returns the prior first
plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.__init__ | self._weights = np.zeros(0)  ->  self._weights = None: read only by predict after a fit with observations, which sets it; with none, predict returns the prior first
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.__init__ | self._weights = np.zeros(0)  ->  self._weights = np.zeros(1)
: read only by predict after a fit with observations, which sets it; with none, predict returns the prior first
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.kernel | d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, dtype=float))  ->  d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, dtype=None))
: 'd / length_scale is float arithmetic whatever the inputs'' dtype: the same kernel'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.kernel | d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, dtype=float))  ->  d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, ))
: 'd / length_scale is float arithmetic whatever the inputs'' dtype: the same kernel'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.kernel | d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, dtype=float))  ->  d = np.subtract.outer(np.asarray(a, dtype=None), np.asarray(b, dtype=float))
: 'd / length_scale is float arithmetic whatever the inputs'' dtype: the same kernel'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.kernel | d = np.subtract.outer(np.asarray(a, dtype=float), np.asarray(b, dtype=float))  ->  d = np.subtract.outer(np.asarray(a, ), np.asarray(b, dtype=float))
: 'd / length_scale is float arithmetic whatever the inputs'' dtype: the same kernel'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.fit | self.x = np.asarray(x, dtype=float).reshape(-1)  ->  self.x = np.asarray(x, dtype=None).reshape(-1)
: 'integer observations: every use of x is float arithmetic (the kernel, y - x, xs + ...), which promotes them exactly'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.fit | self.x = np.asarray(x, dtype=float).reshape(-1)  ->  self.x = np.asarray(x, ).reshape(-1)
: 'integer observations: every use of x is float arithmetic (the kernel, y - x, xs + ...), which promotes them exactly'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.fit | self.x = np.asarray(x, dtype=float).reshape(-1)  ->  self.x = np.asarray(x, dtype=float).reshape(-2)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.fit | y = np.asarray(y, dtype=float).reshape(-1)  ->  y = np.asarray(y, dtype=None).reshape(-1)
: 'integer observations: y is used only in y - x, float arithmetic'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.fit | y = np.asarray(y, dtype=float).reshape(-1)  ->  y = np.asarray(y, ).reshape(-1)
: 'integer observations: y is used only in y - x, float arithmetic'
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.fit | y = np.asarray(y, dtype=float).reshape(-1)  ->  y = np.asarray(y, dtype=float).reshape(-2)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/planning/qdframe_planning/adapt/bo.py | GaussianProcess.predict | xs = np.asarray(xs, dtype=float).reshape(-1)  ->  xs = np.asarray(xs, dtype=float).reshape(-2)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | Repertoire.__post_init__ | self.genotypes = np.asarray(self.genotypes, dtype=float).reshape(-1, 3)  ->  self.genotypes = np.asarray(self.genotypes, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | Repertoire.__post_init__ | self.descriptors = np.asarray(self.descriptors, dtype=float).reshape(-1, 3)  ->  self.descriptors = np.asarray(self.descriptors, dtype=float).reshape(-2, 3)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | Repertoire.nearest | _, idx = self.tree.query(np.asarray(queries, dtype=float).reshape(-1, 3))  ->  _, idx = self.tree.query(np.asarray(queries, dtype=float).reshape(-2, 3))
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | Repertoire.nearest | _, idx = self.tree.query(np.asarray(queries, dtype=float).reshape(-1, 3))  ->  _, idx = self.tree.query(np.asarray(queries, ).reshape(-1, 3))
: 'cKDTree.query converts the queries itself, np.ascontiguousarray(x, dtype=np.float64) (scipy/spatial/_ckdtree.pyx): the same floats reach the search'
? plugins/hexapod/qdframe_hexapod/gait.py | Repertoire.nearest | _, idx = self.tree.query(np.asarray(queries, dtype=float).reshape(-1, 3))  ->  _, idx = self.tree.query(np.asarray(queries, dtype=None).reshape(-1, 3))
: 'cKDTree.query converts the queries itself, np.ascontiguousarray(x, dtype=np.float64) (scipy/spatial/_ckdtree.pyx): the same floats reach the search'
? plugins/hexapod/qdframe_hexapod/gait.py | primitive_queries | g = g.reshape(-1, g.shape[-1])  ->  g = g.reshape(-2, g.shape[-1])
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | select_primitives | return primitives.genotypes_from_descriptors(queries.reshape(-1, 3)).reshape(queries.shape)  ->  return primitives.genotypes_from_descriptors(queries.reshape(-1, )).reshape(queries.shape)
: 'genotypes_from_descriptors reshapes its input to (-1, 3) itself: the flattened queries give the same rows'
? plugins/hexapod/qdframe_hexapod/gait.py | select_primitives | return primitives.genotypes_from_descriptors(queries.reshape(-1, 3)).reshape(queries.shape)  ->  return primitives.genotypes_from_descriptors(queries.reshape(-2, 3)).reshape(queries.shape)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | walk_trajectories | swing = primitives.joint_angles(select_primitives(swing_q, repertoires).reshape(-1, 3), t)  ->  swing = primitives.joint_angles(select_primitives(swing_q, repertoires).reshape(-1, ), t)
: 'joint_angles reshapes its genotypes to (-1, 3) itself: the flattened array gives the same rows'
? plugins/hexapod/qdframe_hexapod/gait.py | walk_trajectories | stance = primitives.joint_angles(select_primitives(stance_q, repertoires).reshape(-1, 3), t)  ->  stance = primitives.joint_angles(select_primitives(stance_q, repertoires).reshape(-1, ), t)
: 'joint_angles reshapes its genotypes to (-1, 3) itself: the flattened array gives the same rows'
? plugins/hexapod/qdframe_hexapod/gait.py | walk_trajectories | swing = primitives.joint_angles(select_primitives(swing_q, repertoires).reshape(-1, 3), t)  ->  swing = primitives.joint_angles(select_primitives(swing_q, repertoires).reshape(-2, 3), t)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? plugins/hexapod/qdframe_hexapod/gait.py | walk_trajectories | stance = primitives.joint_angles(select_primitives(stance_q, repertoires).reshape(-1, 3), t)  ->  stance = primitives.joint_angles(select_primitives(stance_q, repertoires).reshape(-2, 3), t)
: numpy 2 reads any negative size in reshape as the unknown dimension, -2 as -1
? qdframe/operators/variation.py | into_bounds | period = np.where(span > 0, 2 * span, 1.0)  ->  period = np.where(span > 0, 2 * span, 2.0)
: the fallback period applies only where span <= 0, and there np.clip(x, low, high) returns high (= low for span 0) whatever x is
? qdframe/operators/variation.py | into_bounds | x = low + np.where(t > span, period - t, t)  ->  x = low + np.where(t >= span, period - t, t)
: at t == span both branches give low + span (period - t = 2 span - span is exact); where span is 0 the final clip sets x on the bound anyway
qdframe/operators/variation.py | _mates | return (np.arange(n) + offset) % n  ->  return (np.arange(n) - offset) % n: '-offset mod n is uniform on 1..n-1 as offset is, independently per parent: the same law of mates; only the stream changes (which mate a seed gives), which a test could pin only by copying the code''s draws'
'qdframe/operators/variation.py | GaussianMutation.__call__ | if self.rate < 1.0:  ->  if self.rate <= 1.0:': 'rate is at most 1 (validated); at rate 1 the branch draws a mask that zeroes nothing (random() < 1): the same offspring, only the generator is left further on (the stream, not the law: the draw that f143469 skipped for speed)'
'qdframe/operators/variation.py | GaussianMutation.__call__ | if self.rate < 1.0:  ->  if self.rate < 2.0:': 'rate is at most 1 (validated); at rate 1 the branch draws a mask that zeroes nothing (random() < 1): the same offspring, only the generator is left further on (the stream, not the law: the draw that f143469 skipped for speed)'
? qdframe/operators/variation.py | IsoLine.__call__ | return into_bounds(genomes + iso + line * (y - genomes), low, high, self.bounds)  ->  return into_bounds(genomes + iso - line * (y - genomes), low, high, self.bounds)
: 'line is N(0, line_sigma^2), symmetric and independent of the rest: -line has the same law; only the stream changes (which side of the parent a seed puts the child), which a test could pin only by copying the code''s draws'
? qdframe/operators/variation.py | IsoLine.__call__ | return into_bounds(genomes + iso + line * (y - genomes), low, high, self.bounds)  ->  return into_bounds(genomes - iso + line * (y - genomes), low, high, self.bounds)
: 'iso is N(0, iso_sigma^2 I), symmetric and independent of the rest: -iso has the same law; only the stream changes (the sign of a seed''s step), which a test could pin only by copying the code''s draws'
? qdframe/operators/variation.py | SBX.__call__ | room = np.where(x < y, x - low, high - x)  ->  room = np.where(x <= y, x - low, high - x)
: room is used only where gap = |x - y| > 0 (alpha takes inf where gap is 0), and there x < y and x <= y agree; the 0 / 0 or r / 0 it may give at x == y is silenced by the errstate
'qdframe/operators/variation.py | SBX.__call__ | with np.errstate(divide="ignore"):  ->  with np.errstate(divide=None):': 'nothing in it divides by zero: au = alpha u is in [0, 2) (alpha in [1, 2], u in [0, 1)), so 2 - au > 0, and 1 / e has e = eta + 1 >= 1: no warning to silence'
? qdframe/operators/variation.py | SBX.__call__ | beta = np.where(au <= 1, au ** (1 / e), (1 / (2 - au)) ** (1 / e))  ->  beta = np.where(au < 1, au ** (1 / e), (1 / (2 - au)) ** (1 / e))
: 'at au == 1 both branches give beta = 1: 1 ** (1 / e) and (1 / (2 - 1)) ** (1 / e)'
? qdframe/task.py | Evaluation.__post_init__ | self.fitness = np.asarray(self.fitness, dtype=float).reshape(-1)  ->  self.fitness = np.asarray(self.fitness, dtype=float).reshape(-2)
: 'numpy 2 reads any negative size in reshape as the one to infer: reshape(-2) is reshape(-1)'
? qdframe/task.py | Evaluation.__post_init__ | width = descriptors.shape[-1] if n == 0 and descriptors.ndim == 2 else -1  ->  width = descriptors.shape[+1] if n == 0 and descriptors.ndim == 2 else -1
: the index is used only where descriptors.ndim == 2, where shape[1] is shape[-1]
? qdframe/task.py | Evaluation.__post_init__ | width = descriptors.shape[-1] if n == 0 and descriptors.ndim == 2 else -1  ->  width = descriptors.shape[-1] if n == 0 and descriptors.ndim == 2 else -2
: 'numpy 2 reads any negative size in reshape as the one to infer: reshape(n, -2) is reshape(n, -1)'
qdframe/task.py | Evaluation.__post_init__ | self.valid = np.ones(n, dtype=bool)  ->  self.valid = np.ones(n, dtype=None): 'the next line converts valid with np.asarray(..., dtype=bool): float ones become True'
qdframe/task.py | Evaluation.__post_init__ | self.valid = np.ones(n, dtype=bool)  ->  self.valid = np.ones(n, ): 'the next line converts valid with np.asarray(..., dtype=bool): float ones become True'
? qdframe/plugins.py | Registry.get | close = difflib.get_close_matches(str(name), list(self._entries[kind]), n=3, cutoff=0.5)  ->  close = difflib.get_close_matches(str(name), list(self._entries[kind]), cutoff=0.5)
: difflib.get_close_matches's default n is 3
qdframe/plugins.py | load_registry | pm.register(module, name=ep.name)  ->  pm.register(module, name=None): pluggy names a plugin registered without a name by its id; the name is used only to refuse a second registration under the same name, and load_registry registers each module once (pm.is_registered is checked first) on a fresh PluginManager
qdframe/plugins.py | load_registry | pm.register(module, name=ep.name)  ->  pm.register(module, ): pluggy names a plugin registered without a name by its id; the name is used only to refuse a second registration under the same name, and load_registry registers each module once (pm.is_registered is checked first) on a fresh PluginManager
? qdframe/plugins.py | load_registry | plugins.append((module, f"{ep.name} ({dist})", Broken(ep.name, dist, "")))  ->  plugins.append((module, f"{ep.name} ({dist})", Broken(ep.name, dist, None)))
: 'this Broken is a template whose error is never read: a hook that raises is recorded as Broken(broken.name, broken.distribution, _error_text(exc)), with the exception''s text'
? qdframe/plugins.py | load_registry | plugins.append((module, f"{ep.name} ({dist})", Broken(ep.name, dist, "")))  ->  plugins.append((module, f"{ep.name} ({dist})", Broken(ep.name, dist, "XXXX")))
: 'this Broken is a template whose error is never read: a hook that raises is recorded as Broken(broken.name, broken.distribution, _error_text(exc)), with the exception''s text'
qdframe/plugins.py | load_registry | pm.register(module, name=module_name)  ->  pm.register(module, name=None): pluggy names a plugin registered without a name by its id; the name is used only to refuse a second registration under the same name, and load_registry registers each module once (pm.is_registered is checked first) on a fresh PluginManager
qdframe/plugins.py | load_registry | pm.register(module, name=module_name)  ->  pm.register(module, ): pluggy names a plugin registered without a name by its id; the name is used only to refuse a second registration under the same name, and load_registry registers each module once (pm.is_registered is checked first) on a fresh PluginManager
? 'qdframe/recipes/build.py | build | scores = {name: make(registry, "score", conf, f"scores.{name}", ctx)  ->  scores = {name: make(registry, "score", conf, f"scores.{name}", None)'
: 'scores have no context_params (qdframe/operators/scores.py): make passes no context to them'
? 'qdframe/recipes/build.py | build | scores = {name: make(registry, "score", conf, f"scores.{name}", ctx)  ->  scores = {name: make(registry, "score", conf, f"scores.{name}", )'
: 'scores have no context_params (qdframe/operators/scores.py): make passes no context to them'
? qdframe/recipes/build.py | build | parts["selector"] = make(registry, "selector", recipe["selector"], "selector", ctx)  ->  parts["selector"] = make(registry, "selector", recipe["selector"], "selector", None)
: 'selectors have no context_params (qdframe/operators/selectors.py): make passes no context to them'
? qdframe/recipes/build.py | build | parts["selector"] = make(registry, "selector", recipe["selector"], "selector", ctx)  ->  parts["selector"] = make(registry, "selector", recipe["selector"], "selector", )
: 'selectors have no context_params (qdframe/operators/selectors.py): make passes no context to them'
? qdframe/recipes/build.py | build | parts["variation"] = [make(registry, "variation", conf, f"variation[{i}]", ctx)  ->  parts["variation"] = [make(registry, "variation", conf, f"variation[{i}]", None)
: 'variation operators have no context_params (qdframe/operators/variation.py): make passes no context to them'
? qdframe/recipes/build.py | build | parts["variation"] = [make(registry, "variation", conf, f"variation[{i}]", ctx)  ->  parts["variation"] = [make(registry, "variation", conf, f"variation[{i}]", )
: 'variation operators have no context_params (qdframe/operators/variation.py): make passes no context to them'
? qdframe/recipes/build.py | qd_offset | given, low = recipe["outputs"]["qd_offset"], getattr(task, "fitness_low", None)  ->  given, low = recipe["outputs"]["qd_offset"], getattr(task, "fitness_low", )
: qdframe.task.Task declares fitness_low = None as a class attribute, so every task has it and getattr needs no default
? qdframe/recipes/build.py | make_emitter | conf[name] = [make(registry, kind, c, f"{where}.{name}[{i}]", context) for i, c in enumerate(value)] \  ->  conf[name] = [make(registry, kind, c, f"{where}.{name}[{i}]", None) for i, c in enumerate(value)] \
: an emitter's component parameters are selectors and variation operators (component_params of the selection emitter; the CMA emitters have none), which have no context_params
? qdframe/recipes/build.py | make_emitter | conf[name] = [make(registry, kind, c, f"{where}.{name}[{i}]", context) for i, c in enumerate(value)] \  ->  conf[name] = [make(registry, kind, c, f"{where}.{name}[{i}]", ) for i, c in enumerate(value)] \
: an emitter's component parameters are selectors and variation operators (component_params of the selection emitter; the CMA emitters have none), which have no context_params
? qdframe/recipes/build.py | make_emitter | if isinstance(value, list) else make(registry, kind, value, f"{where}.{name}", context)  ->  if isinstance(value, list) else make(registry, kind, value, f"{where}.{name}", None)
: an emitter's component parameters are selectors and variation operators (component_params of the selection emitter; the CMA emitters have none), which have no context_params
? qdframe/recipes/build.py | make_emitter | if isinstance(value, list) else make(registry, kind, value, f"{where}.{name}", context)  ->  if isinstance(value, list) else make(registry, kind, value, f"{where}.{name}", )
: an emitter's component parameters are selectors and variation operators (component_params of the selection emitter; the CMA emitters have none), which have no context_params
qdframe/tasks/arm.py | PlanarArm.evaluate | q = np.asarray(genomes, dtype=float)  ->  q = np.asarray(genomes, dtype=None): 'integer angles give the same floats: np.cumsum, np.cos, np.sin and np.var of an int array return float64 (Evaluation then stores float fitness and descriptors)'
qdframe/tasks/arm.py | PlanarArm.evaluate | q = np.asarray(genomes, dtype=float)  ->  q = np.asarray(genomes, ): 'integer angles give the same floats: np.cumsum, np.cos, np.sin and np.var of an int array return float64 (Evaluation then stores float fitness and descriptors)'
