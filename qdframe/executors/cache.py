"""The evaluation cache: nothing simulated twice for a task whose result depends on the genome alone.

A task that declares ``deterministic = True`` (qdframe.task.Task) gives the same result for the
same genome, whatever its seed and whatever was evaluated before. For such a task the loop keeps
the results of the genomes it evaluated (an LRU of ``evaluation.cache_size`` entries), and an
offspring that is a bitwise copy of one of them - its parent, unmutated (at 3 % per gene, 69 % of
layer 2's offspring), or any earlier genome still remembered - takes the stored result (fitness,
descriptors, valid, extras) instead of an evaluation. A copy of a genome evaluated earlier in the
same batch takes that one's result. The seed is not part of the key: by its declaration such a
task ignores it (for a seed-dependent task a repeat of a 63-bit random seed never happens, so a
cache would never hit, and none is made).

Only results the task gave are stored, valid or not (Status OK and INVALID, the robot that fell
over falls over again); a FAILED individual (raised, hung, died, non-finite) is not, and a copy of
one failed in the same batch is evaluated itself, as it would be without the cache.

The archive is bit-identical to evaluating every genome (tests/test_cache.py), so the cache is not
part of the recipe hash. It changes only the counts of the metrics' ``simulated`` (evaluations
that ran the task) and ``reused`` (those that took a stored result) columns, cumulative, with
``simulated + reused = evaluations``, and - with ``evaluation.budget_counts: simulated`` - where a
``budget.evaluations`` ends. Its entries are checkpointed with the loop (``cache/*`` arrays, in
LRU order), so a resumed run reuses exactly what the uninterrupted one would have.

Memory per entry: the key (the genome's bytes, 8 per gene, in a bytes object of 33 more), an
OrderedDict entry and the stored result, 8 (fitness) + 8 per descriptor + 1 (valid) + the extras'
bytes: 286 bytes for layer 2 (12 genes, 2 descriptors, extras of 3 floats and 2 booleans), measured
by tracemalloc in benchmarks/bench_evaluation_cache.py, so the default 20,000 entries hold 5.5 MiB
(and as much again in a checkpoint, where the entries are saved). In general about 8 bytes per gene,
descriptor and float extra plus 150.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from qdframe.task import Evaluation, Status

DEFAULT_SIZE = 20_000


class EvaluationCache:
    """An LRU of at most ``size`` evaluated genomes and their results; see the module docstring.

    ``evaluate(executor, genomes, seeds)`` is the executor's ``evaluate`` with the copies taken
    from memory; it returns (Evaluation, status, reused), ``reused`` (n,) bool marking the
    individuals that took a stored result.
    """

    def __init__(self, size: int = DEFAULT_SIZE) -> None:
        if size < 1:
            raise ValueError(f"cache_size must be >= 1 entries, got {size}")
        self.size = int(size)
        self._slots: OrderedDict[bytes, int] = OrderedDict()  # key -> row of the arrays, oldest first
        self._free: list[int] = []  # rows given up by evicted entries
        self.genome_dim: int | None = None
        self.fitness = np.zeros(0)
        self.descriptors = np.zeros((0, 0))
        self.valid = np.zeros(0, dtype=bool)
        self.extras: dict[str, np.ndarray] = {}

    def __len__(self) -> int:
        return len(self._slots)

    # -- keys and storage --------------------------------------------------------------------
    @staticmethod
    def keys(genomes: np.ndarray) -> list[bytes]:
        """One key per genome row: its float64 bytes (bitwise equality; -0.0 is not 0.0)."""
        g = np.ascontiguousarray(genomes, dtype=np.float64)
        if g.shape[0] == 0:
            return []
        return g.view(np.dtype((np.void, 8 * g.shape[1]))).reshape(-1).tolist()

    def _allocate(self, evaluation: Evaluation, capacity: int) -> None:
        """Grow the result arrays to ``capacity`` rows (their layout from ``evaluation``)."""
        old = len(self.fitness)
        if old == 0:
            d = evaluation.descriptors.shape[1]
            self.descriptors = np.zeros((0, d))
            self.extras = {k: np.zeros((0, *v.shape[1:]), v.dtype) for k, v in evaluation.extras.items()}
        grow = capacity - old
        self.fitness = np.concatenate([self.fitness, np.zeros(grow)])
        self.descriptors = np.concatenate([self.descriptors, np.zeros((grow, self.descriptors.shape[1]))])
        self.valid = np.concatenate([self.valid, np.zeros(grow, dtype=bool)])
        self.extras = {k: np.concatenate([v, np.zeros((grow, *v.shape[1:]), v.dtype)])
                       for k, v in self.extras.items()}
        self._free.extend(range(capacity - 1, old - 1, -1))  # handed out in increasing order

    def _store(self, keys: list[bytes], evaluation: Evaluation, rows: np.ndarray) -> None:
        """Remember evaluation's rows under their keys (the newest entries), evicting the oldest."""
        kept, slots = [], []
        for i in map(int, rows):
            key = keys[i]
            if key in self._slots:
                continue
            if not self._free:
                if len(self._slots) >= self.size:
                    _, slot = self._slots.popitem(last=False)
                    self._free.append(slot)
                else:
                    self._allocate(evaluation, min(self.size, max(64, 2 * len(self.fitness))))
            slot = self._free.pop()
            self._slots[key] = slot
            kept.append(i)
            slots.append(slot)
        if len(kept) > len(set(slots)):  # more rows than the cache holds: the last write of a row wins
            last = {s: i for i, s in zip(kept, slots)}
            slots, kept = list(last), list(last.values())
        self.fitness[slots] = evaluation.fitness[kept]
        self.descriptors[slots] = evaluation.descriptors[kept]
        self.valid[slots] = evaluation.valid[kept]
        for k, v in self.extras.items():
            v[slots] = evaluation.extras[k][kept]

    # -- evaluation --------------------------------------------------------------------------
    def evaluate(self, executor, genomes: np.ndarray, seeds: np.ndarray
                 ) -> tuple[Evaluation, np.ndarray, np.ndarray]:
        """(Evaluation, status, reused) of genomes (n, genome_dim) with seeds (n,): the copies of
        remembered genomes, and of genomes evaluated earlier in this batch, without a simulation."""
        genomes = np.asarray(genomes, dtype=float)
        seeds = np.asarray(seeds)
        n = len(genomes)
        if n == 0:
            evaluation, status = executor.evaluate(genomes, seeds)
            return evaluation, status, np.zeros(0, dtype=bool)
        if self.genome_dim is None:
            self.genome_dim = genomes.shape[1]
        keys = self.keys(genomes)
        slot = np.full(n, -1, dtype=np.int64)  # the cache row of a remembered genome
        first = np.full(n, -1, dtype=np.int64)  # the earlier row of this batch with the same genome
        seen: dict[bytes, int] = {}
        for i, key in enumerate(keys):
            s = self._slots.get(key)
            if s is not None:
                self._slots.move_to_end(key)  # used: the newest entry
                slot[i] = s
            else:
                j = seen.setdefault(key, i)
                if j != i:
                    first[i] = j
        hit, copy = slot >= 0, first >= 0
        fresh = np.flatnonzero(~hit & ~copy)
        ev, st = executor.evaluate(genomes[fresh], seeds[fresh]) if fresh.size else (None, None)
        failures = {int(fresh[i]): m for i, m in executor.last_failures.items()} if fresh.size else {}
        out = _Out(n, ev, self)
        if ev is not None:
            out.put(fresh, ev, np.arange(fresh.size), st)
        if hit.any():
            rows = np.flatnonzero(hit)
            cached = Evaluation(self.fitness[slot[rows]], self.descriptors[slot[rows]],
                                self.valid[slot[rows]], {k: v[slot[rows]] for k, v in self.extras.items()})
            out.put(rows, cached, np.arange(rows.size),
                    np.where(cached.valid, Status.OK, Status.INVALID).astype(np.int8))
        copies = np.flatnonzero(copy)
        again = copies[out.status[first[copies]] == Status.FAILED]  # copies of a failed genome
        taken = np.setdiff1d(copies, again)
        if taken.size:
            out.put(taken, out.evaluation(), first[taken], out.status[first[taken]])
        if again.size:  # evaluated themselves, as they would be without the cache
            ev2, st2 = executor.evaluate(genomes[again], seeds[again])
            failures.update({int(again[i]): m for i, m in executor.last_failures.items()})
            out.put(again, ev2, np.arange(again.size), st2)
        executor.last_failures = failures
        evaluation = out.evaluation()
        simulated = np.concatenate([fresh, again])
        self._store(keys, evaluation, np.sort(simulated[out.status[simulated] != Status.FAILED]))
        reused = hit.copy()
        reused[taken] = True
        return evaluation, out.status, reused

    # -- state -------------------------------------------------------------------------------
    def state(self) -> dict[str, np.ndarray]:
        """The entries as arrays, oldest first: genome, fitness, descriptors, valid, extras/NAME."""
        if not self._slots:
            return {}
        rows = np.fromiter(self._slots.values(), dtype=np.int64, count=len(self._slots))
        genome = np.frombuffer(b"".join(self._slots.keys()), dtype=np.float64).reshape(len(rows), -1)
        return {"genome": genome.copy(), "fitness": self.fitness[rows], "descriptors": self.descriptors[rows],
                "valid": self.valid[rows], **{f"extras/{k}": v[rows] for k, v in self.extras.items()}}

    def load_state(self, arrays: dict[str, np.ndarray]) -> None:
        """Restore the entries of ``state()`` (the newest ``size`` of them, if it holds more)."""
        self.__init__(self.size)
        if "genome" not in arrays or len(arrays["genome"]) == 0:
            return
        keep = slice(max(0, len(arrays["genome"]) - self.size), None)
        genome = np.asarray(arrays["genome"], dtype=np.float64)[keep]
        self.genome_dim = genome.shape[1]
        extras = {k[len("extras/"):]: np.asarray(v)[keep] for k, v in arrays.items() if k.startswith("extras/")}
        saved = Evaluation(np.asarray(arrays["fitness"])[keep], np.asarray(arrays["descriptors"])[keep],
                           np.asarray(arrays["valid"])[keep], extras)
        self._store(self.keys(genome), saved, np.arange(len(genome)))


class _Out:
    """The batch's result arrays, filled part by part."""

    def __init__(self, n: int, ev: Evaluation | None, cache: EvaluationCache) -> None:
        from qdframe.executors.base import _filled

        like = ev if ev is not None else Evaluation(cache.fitness[:0], cache.descriptors[:0],
                                                    cache.valid[:0], {k: v[:0] for k, v in cache.extras.items()})
        layout = {k: (v.dtype, v.shape[1:]) for k, v in cache.extras.items()}
        layout.update({k: (v.dtype, v.shape[1:]) for k, v in like.extras.items()})
        self.fitness = np.full(n, np.nan)
        self.descriptors = np.full((n, like.descriptors.shape[1]), np.nan)
        self.valid = np.zeros(n, dtype=bool)
        self.status = np.full(n, Status.FAILED, dtype=np.int8)
        self.extras = {k: _filled((n, *shape), dtype) for k, (dtype, shape) in layout.items()}

    def put(self, rows: np.ndarray, ev: Evaluation, src: np.ndarray, status: np.ndarray) -> None:
        self.fitness[rows] = ev.fitness[src]
        self.descriptors[rows] = ev.descriptors[src]
        self.valid[rows] = ev.valid[src]
        self.status[rows] = status
        for k, v in ev.extras.items():
            if k in self.extras:
                self.extras[k][rows] = v[src]

    def evaluation(self) -> Evaluation:
        """The arrays as an Evaluation (views: the batch's own, not copied)."""
        return Evaluation(self.fitness, self.descriptors, self.valid, self.extras)


def evaluate(executor, algo, genomes: np.ndarray) -> tuple[Evaluation, np.ndarray]:
    """Evaluate the genomes of ``algo``'s last ask on ``executor``, through ``algo.cache`` if the
    loop has one (copies taken from it, counted in ``algo.reused``); (Evaluation, status)."""
    if getattr(algo, "cache", None) is None:
        return executor.evaluate(genomes, algo.seeds)
    evaluation, status, reused = algo.cache.evaluate(executor, genomes, algo.seeds)
    algo.reused += int(reused.sum())
    return evaluation, status


STALL = 1_000  # generations in a row that simulate nothing before a simulated budget gives up


def counted(algo, recipe: dict) -> int:
    """The evaluations that count toward ``budget.evaluations``: all offspring (the default) or,
    with ``evaluation.budget_counts: simulated``, those the task was run for. A UserError when
    STALL generations in a row simulated nothing (a loop that makes only copies, say with no
    variation, would never reach such a budget)."""
    if (recipe.get("evaluation") or {}).get("budget_counts") != "simulated":
        return algo.evaluations
    simulated = algo.evaluations - getattr(algo, "reused", 0)
    last, since = getattr(algo, "_simulated_since", (None, algo.generation))
    if simulated != last:
        algo._simulated_since = (simulated, algo.generation)
    elif algo.generation - since >= STALL:
        from qdframe.errors import UserError

        raise UserError(f"evaluation.budget_counts: simulated: {STALL:,} generations in a row simulated "
                        f"nothing (every offspring was a copy of a genome already evaluated: variation "
                        f"that leaves genomes unchanged?), so budget.evaluations "
                        f"({recipe['budget']['evaluations']:,} simulated) cannot be reached; stopped at "
                        f"{simulated:,}")
    return simulated


def make_cache(recipe: dict, task) -> EvaluationCache | None:
    """The loop's cache for a resolved recipe: one when ``evaluation.cache`` is on and the task
    declares itself deterministic, else None."""
    conf = recipe.get("evaluation") or {}
    if not conf.get("cache", True) or not getattr(task, "deterministic", False):
        return None
    return EvaluationCache(int(conf.get("cache_size", DEFAULT_SIZE)))
