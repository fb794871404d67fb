"""Running a recipe into a run folder: the loop, metrics, checkpoints and resume.

``start_run(recipe, out)`` refuses an existing folder unless ``overwrite``; ``resume_run(out)``
continues from the newest checkpoint and, the executors being deterministic, ends exactly
where the uninterrupted run would have.

Length: the runner and the ways a run starts, resumes, continues or is extended share the checks of a folder's state (its recipe hash, checkpoints and metrics); the progress display is in progress.py.
"""

from __future__ import annotations

import json
import os
import socket
import time
from collections import Counter
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import yaml

from qdframe import __version__
from qdframe.storage import checkpoint
from qdframe.runs import interrupts
from qdframe.recipes.build import Built, build, make_executor, task_context
from qdframe.executors.cache import counted, evaluate
from qdframe.individuals import IMPROVED, NEW, AddResult, Individuals
from qdframe.task import Status
from qdframe.storage.checkpoint import atomic_write_text
from qdframe.errors import CheckpointError, UserError
from qdframe.storage.lock import FolderLock
from qdframe.runs.metrics import MetricsFile, measure
from qdframe.storage.outputs import OutputFolder
from qdframe.recipes.recipe import plain, recipe_hash, resolve
from qdframe.storage.results import RunDir, load_archive, process_alive, read_metrics
from qdframe.runs.progress import progress_display


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


class Runner:
    """Drives one run: ask, evaluate on the executor, tell, record, checkpoint."""

    def __init__(self, recipe: dict, run: RunDir, built: Built, extra_status: dict | None = None,
                 on_first_generation=None):
        self.recipe, self.run, self.built = recipe, run, built
        self.extra_status = dict(extra_status or {})
        self.on_first_generation = on_first_generation  # called once a generation is recorded
        self.algo = built.algorithm
        self.hash = recipe_hash(recipe)
        out = recipe["outputs"]
        self.metrics = MetricsFile(run.metrics(out["metrics"]), out["metrics"], self.algo.metric_columns())
        self.failed = 0
        self.invalid = 0
        self.elapsed_before = 0.0  # s of wall time in earlier sessions of this run (checkpointed)
        self.checkpoint_seconds = 0.0  # s of that and this session's time spent checkpointing
        self.session_start = time.perf_counter()
        # (generation, evaluations) of the last metrics row: what run.json says (None: no row yet)
        self.recorded: tuple[int | None, int] = (None, 0)

    @property
    def elapsed(self) -> float:
        """Wall time of the run so far, s: earlier sessions (to their last checkpoint) and this one."""
        return self.elapsed_before + time.perf_counter() - self.session_start

    # -- budget ------------------------------------------------------------------------------
    def done(self) -> bool:
        b = self.recipe["budget"]
        if b["generations"] is not None:  # the initial batch is generation 0
            return self.algo.generation > b["generations"]
        return counted(self.algo, self.recipe) >= b["evaluations"]

    def limit(self) -> int | None:
        """The most evaluations the next batch may use (None: no limit)."""
        b = self.recipe["budget"]
        return None if b["evaluations"] is None else b["evaluations"] - counted(self.algo, self.recipe)

    # -- files -------------------------------------------------------------------------------
    def write_status(self, status: str, **extra) -> None:
        doc = {"status": status, "qdframe_version": __version__, "recipe_hash": self.hash,
               "name": self.recipe["name"], "generation": self.recorded[0],
               "evaluations": self.recorded[1], "failed": self.failed,
               "invalid": self.invalid, "elapsed_s": round(self.elapsed, 3),
               "checkpoint_s": round(self.checkpoint_seconds, 3), "updated": _now(),
               **self.extra_status, **extra}
        if status == "running":  # so that `qdframe status` can tell a run whose process is gone
            doc.update(pid=os.getpid(), host=socket.gethostname())
        # written on the way out of a Ctrl-C or an error without a fsync, which can stall on a busy disk
        atomic_write_text(self.run.status, json.dumps(doc, indent=1),
                          durable=status not in ("interrupted", "failed"))

    def save_checkpoint(self) -> None:
        t0 = time.perf_counter()
        meta, arrays = self.algo.state()
        meta.update(recipe_hash=self.hash, failed=self.failed, invalid=self.invalid,
                    elapsed_s=self.elapsed, checkpoint_s=self.checkpoint_seconds)
        self.run.checkpoints.mkdir(exist_ok=True)
        checkpoint.save(self.run.checkpoints / f"checkpoint-{self.algo.generation:06d}", meta, arrays)
        keep = max(1, self.recipe["checkpoint"]["keep"])
        for old in self.run.checkpoint_stems()[:-keep]:
            old.with_suffix(".json").unlink(missing_ok=True)
            old.with_suffix(".npz").unlink(missing_ok=True)
        self.write_status("running")
        self.checkpoint_seconds += time.perf_counter() - t0

    def restore(self, stem: Path, *, final: bool = False) -> None:
        """Load the checkpoint at stem, once it agrees with its file name, the recipe's budget and
        the metrics the run recorded (CheckpointError naming what disagrees otherwise); nothing
        is written (``truncate_metrics`` then drops the rows after it). ``final``: stem is the
        state a complete run ended with (RUN/container, or RUN/container-unchecked before a
        re-check), which has no counters of its own: they are summed from the metrics."""
        meta, arrays = checkpoint.load(stem)
        if meta.get("recipe_hash") != self.hash:
            raise CheckpointError(f"{stem}.json: made by a different recipe than "
                                  f"{self.run.recipe} (recipe hash mismatch); refusing to resume")
        row = self._check_checkpoint(stem, meta, final)
        try:
            self.algo.load_state(meta, arrays)
        except (KeyError, ValueError) as exc:
            raise CheckpointError(f"{stem}.npz: does not fit this recipe's containers ({exc})") from None
        if len(self.algo.container) != int(row["size"]):
            raise CheckpointError(f"{stem}.npz: holds {len(self.algo.container):,} members where "
                                  f"{self.metrics.path.name} recorded {int(row['size']):,} at generation "
                                  f"{int(row['generation'])}; the checkpoint and the metrics disagree, "
                                  f"so the run cannot be resumed: start it again")
        if final:
            rows = [r for r in read_metrics(self.run.path) if int(r["generation"]) <= int(row["generation"])]
            self.failed, self.invalid = (sum(int(r[k]) for r in rows) for k in ("failed", "invalid"))
            self.elapsed_before, self.checkpoint_seconds = float(row["elapsed_s"]), float(row["checkpoint_s"])
        else:
            self.failed, self.invalid = int(meta["failed"]), int(meta["invalid"])
            self.elapsed_before = float(meta["elapsed_s"])
            self.checkpoint_seconds = float(meta.get("checkpoint_s", 0.0))
        self.session_start = time.perf_counter()
        self.recorded = (int(row["generation"]), int(row["evaluations"]))

    def truncate_metrics(self) -> None:
        """Drop the metrics rows after the restored state (written past it, or a re-check's)."""
        self.metrics.truncate(self.algo.generation - 1)

    def _check_checkpoint(self, stem: Path, meta: dict, final: bool = False) -> dict:
        """The metrics row of the generation the checkpoint meta holds, once the two agree and
        the checkpoint is within the recipe's budget (final: a final state, named otherwise)."""
        where = f"{stem}.json"
        try:
            generation, evaluations, next_id = (int(meta[k]) for k in ("generation", "evaluations", "next_id"))
        except (KeyError, TypeError, ValueError):
            raise CheckpointError(f"{where}: lacks its generation and evaluation counts") from None
        named = stem.name.removeprefix("checkpoint-")
        misnamed = not final and (not named.isdigit() or int(named) != generation)
        if misnamed or next_id != evaluations or generation < 1:
            raise CheckpointError(f"{where}: says generation {generation:,} and {evaluations:,} "
                                  f"evaluations (ids to {next_id:,}), which its name and counts do not "
                                  f"bear out; resume from an earlier checkpoint (delete this pair)")
        done = generation - 1  # the newest generation the checkpoint holds (0: the initial batch)
        budget = self.recipe["budget"]
        if budget["generations"] is not None and done > budget["generations"]:
            raise CheckpointError(
                f"{where}: holds generation {done:,}, past the budget of {budget['generations']:,} "
                f"generations in {self.run.recipe} (lowered after the run was checkpointed); raise "
                f"budget.generations to at least {done:,} there, or start a new run")
        simulated = (self.recipe.get("evaluation") or {}).get("budget_counts") == "simulated"
        spent = evaluations - int(meta.get("reused", 0)) * simulated  # what the budget counts
        if budget["evaluations"] is not None and spent > budget["evaluations"]:
            raise CheckpointError(
                f"{where}: holds {spent:,} evaluations, past the budget of "
                f"{budget['evaluations']:,} in {self.run.recipe} (lowered after the run was "
                f"checkpointed); raise budget.evaluations to at least {spent:,} there, or start a new run")
        try:
            rows = read_metrics(self.run.path)
        except UserError:
            raise CheckpointError(f"{self.metrics.path}: missing; the run's metrics cannot be "
                                  f"continued from {stem.name}: start the run again") from None
        row = next((r for r in rows if int(r["generation"]) == done), None)
        if row is None or int(row["evaluations"]) != evaluations:
            recorded = "no row" if row is None else f"{int(row['evaluations']):,} evaluations"
            raise CheckpointError(f"{where}: holds generation {done:,} with {evaluations:,} evaluations, "
                                  f"where {self.metrics.path.name} has {recorded} for it; the checkpoint "
                                  f"and the metrics disagree, so the run cannot be resumed: start it again")
        return row

    # -- loop --------------------------------------------------------------------------------
    def loop(self, progress: bool = True) -> None:
        """Run to the budget; on an error or an interrupt, run.json says so and the run can be
        resumed from its newest checkpoint."""
        try:
            self._loop(progress)
        except KeyboardInterrupt:
            self.write_status("interrupted", stopped=_now())
            raise
        except BaseException as exc:
            self.write_status("failed", stopped=_now(), error=f"{type(exc).__name__}: {exc}")
            raise

    def checkpoint_due(self, last: float) -> bool:
        """A periodic checkpoint is due at a multiple of ``every`` generations once at least
        ``min_seconds`` of wall time have passed since the last one (``last``, perf_counter s)."""
        policy = self.recipe["checkpoint"]
        return bool(policy["every"]) and self.algo.generation % policy["every"] == 0 \
            and time.perf_counter() - last >= policy["min_seconds"] and not self.done()

    def _loop(self, progress: bool) -> None:
        bar = progress_display(self.recipe, self.algo.generation, counted(self.algo, self.recipe), progress)
        executor = make_executor(self.recipe, self.built.registry)
        last_checkpoint = time.perf_counter()
        try:
            executor.start(self.built.spec)
            while not self.done():
                interrupts.check()  # a Ctrl-C that Python lost on the way
                t0 = time.perf_counter()
                genomes = self.algo.ask(self.limit())
                evaluation, status = evaluate(executor, self.algo, genomes)  # through the cache, if any
                result = self.algo.tell(evaluation, status)
                if self.algo.generation == 1:
                    self.check_first_batch(evaluation, status, executor.last_failures)
                dt = time.perf_counter() - t0
                self.failed += int((status == Status.FAILED).sum())
                self.invalid += int((status == Status.INVALID).sum())
                row = self.metrics_row(result, status, len(genomes), dt)
                self.record(row)
                if self.on_first_generation is not None:
                    self.on_first_generation()
                    self.on_first_generation = None
                if bar is not None:
                    bar.update(row)
                if self.checkpoint_due(last_checkpoint):
                    self.save_checkpoint()
                    last_checkpoint = time.perf_counter()
        finally:
            executor.close()
            if bar is not None:
                bar.close()
        if self.recipe["recheck"] is not None:
            self.recheck()
        meta, arrays = self.algo.state()
        checkpoint.save(self.run.final, {**meta, "recipe_hash": self.hash}, arrays)
        self.write_status("complete", finished=_now())

    def record(self, row: dict) -> None:
        """Append a generation's metrics row; run.json's generation and evaluations are the
        last row's (the loop's own counter is the next generation to run)."""
        self.metrics.append(row)
        self.recorded = (int(row["generation"]), int(row["evaluations"]))

    def check_first_batch(self, evaluation, status: np.ndarray, failures: dict[int, str]) -> None:
        """Stop (UserError) when no individual of the first batch is usable: a task whose
        settings cannot give a result would otherwise run its whole budget to an empty one.
        Before the batch is recorded, so a new run folder is not kept."""
        usable = (status == Status.OK) & evaluation.valid
        n = len(status)
        if n == 0 or usable.any():
            return
        failed = int((status == Status.FAILED).sum())
        if failed:
            last = Counter(m.strip().splitlines()[-1] for m in failures.values() if m.strip())
            common = last.most_common(1)[0][0] if last else "no message"
            reason = f"{failed:,} failed, the commonest error: {common}"
        else:
            flags = {k: int(v[status == Status.INVALID].sum()) for k, v in evaluation.extras.items()
                     if v.dtype == bool and v.ndim == 1}
            top = max(flags, key=flags.get) if flags and max(flags.values()) else None
            reason = f"the commonest reason: {top}, {flags[top]:,} of {n:,}" if top else \
                "the task gives no reason"
        raise UserError(f"{self.run.path}: none of the {n:,} individuals of the first batch gave a "
                        f"usable result ({reason}); the task's settings ({self.recipe['task']['type']}) "
                        f"cannot give one, so the run stops here and keeps nothing")

    def metrics_row(self, result, status: np.ndarray, n: int, dt: float) -> dict:
        """The metrics of the generation just told (``result``: its AddResult)."""
        return {"generation": self.algo.generation - 1, "evaluations": self.algo.evaluations,
                "simulated": self.algo.simulated, "reused": self.algo.reused,
                **measure(self.algo.container, qd_offset=self.built.qd_offset),
                "new": int((result.status == NEW).sum()),
                "improved": int((result.status == IMPROVED).sum()),
                "invalid": int((status == Status.INVALID).sum()),
                "failed": int((status == Status.FAILED).sum()),
                "evals_per_s": round(n / dt, 3) if dt > 0 else 0.0,
                "elapsed_s": round(self.elapsed, 3),
                "checkpoint_s": round(self.checkpoint_seconds, 3), **self.algo.emitter_stats}

    def recheck(self) -> None:
        """Re-evaluate the final members with the task parameters of ``recheck.task`` (say, a
        finer timestep after a fast run) and rebuild the container from those results alone.
        The container as evolved is kept as RUN/container-unchecked; RUN/recheck.json says how
        far the descriptors moved and how many members were kept; the metrics get one more row
        (one more generation, the re-evaluations counted), so final figures match the container."""
        from qdframe.recipes.build import make
        from qdframe.task import TaskSpec

        old = self.algo.container
        meta, arrays = self.algo.state()
        checkpoint.save(self.run.unchecked, {**meta, "recipe_hash": self.hash}, arrays)
        members = old.members()
        spec = self.built.spec
        spec = TaskSpec(spec.name, {**spec.params, **self.recipe["recheck"]["task"]}, spec.plugins)
        executor = make_executor(self.recipe, self.built.registry)
        t0 = time.perf_counter()
        try:
            executor.start(spec)
            seeds = self.algo.rng.integers(0, 2**63, size=len(members), dtype=np.uint64)
            evaluation, status = executor.evaluate(members.genome, seeds)
        finally:
            executor.close()
        usable = (status == Status.OK) & evaluation.valid
        fresh = Individuals(members.genome, evaluation.descriptors, evaluation.fitness, members.id,
                            members.parent_id, dict(evaluation.extras)).take(np.flatnonzero(usable))
        container = make(self.built.registry, "container", self.recipe["container"], "container",
                         task_context(self.built.task))
        added = container.add(fresh)
        self.algo.container = container
        dt = time.perf_counter() - t0
        self.algo.generation += 1
        self.algo.evaluations += len(members)
        self.algo.emitter_stats = {}  # a re-evaluation, not an emitter's generation
        result = AddResult(np.zeros(len(members), dtype=np.int8), np.full(len(members), -1))
        result.status[np.flatnonzero(usable)] = added.status
        self.failed += int((status == Status.FAILED).sum())
        self.invalid += int((status == Status.INVALID).sum())
        self.record(self.metrics_row(result, status, len(members), dt))
        shift = np.linalg.norm(evaluation.descriptors[usable] - members.descriptor[usable], axis=1)
        report = {
            "task": self.recipe["recheck"]["task"], "members_before": len(members),
            "valid_after": int(usable.sum()), "members_after": len(container),
            "kept_cell": int((old.cell_index(fresh.descriptor) == old.cell_index(
                members.descriptor[usable])).sum()) if hasattr(old, "cell_index") else None,
            "descriptor_shift_median": float(np.median(shift)) if shift.size else None,
            "descriptor_shift_p90": float(np.percentile(shift, 90)) if shift.size else None,
            "fitness_change_median": float(np.median(evaluation.fitness[usable] -
                                                     members.fitness[usable])) if shift.size else None,
            "added": int(added.added.sum()),
        }
        atomic_write_text(self.run.recheck_report, json.dumps(report, indent=1))


def seed_initial(recipe: dict, built: Built) -> None:
    """Give the loop the genomes of ``init_from``'s final container as its initial batch
    (UserError if they do not fit the task's genome: length and bounds)."""
    if recipe["init_from"] is None:
        return
    path, task = recipe["init_from"], built.task
    genomes = load_archive(path)["genome"]
    if genomes.shape[0] == 0:
        raise UserError(f"init_from: {path} has no members to start from")
    if genomes.shape[1] != task.genome_dim:
        raise UserError(f"init_from: {path} has genomes of {genomes.shape[1]} values; the task "
                        f"({recipe['task']['type']}) takes {task.genome_dim}")
    low, high = np.asarray(task.genome_low, dtype=float), np.asarray(task.genome_high, dtype=float)
    if np.any(genomes < low - 1e-9) or np.any(genomes > high + 1e-9):
        raise UserError(f"init_from: {path} has genomes outside the task's genome bounds")
    built.algorithm.init_genomes = genomes


def start_run(recipe: dict, out: str | Path, *, overwrite: bool = False, progress: bool = True,
              extra_status: dict | None = None) -> RunDir:
    """Run a resolved recipe into a new run folder ``out``; ``extra_status`` is kept in its
    run.json (a pipeline records its stage hash there)."""
    run = RunDir(out)
    built = build(recipe)  # every component is built, and the initial genomes read,
    seed_initial(recipe, built)  # before anything is written
    inputs = [p for v in recipe["inputs"].values() for p in ([v] if isinstance(v, str) else v)]
    with OutputFolder(run.path, "run", overwrite=overwrite, marker=False,
                      inputs=inputs + [recipe["init_from"]] * (recipe["init_from"] is not None),
                      hint=f"`qdframe resume {run.path}` continues it") as folder:
        # a run that fails before its first generation is recorded leaves no folder behind
        atomic_write_text(run.recipe, yaml.safe_dump(plain(recipe), sort_keys=False))
        runner = Runner(recipe, run, built, {**(extra_status or {}), "created": _now()},
                        on_first_generation=folder.produced)
        runner.write_status("running")
        runner.loop(progress)
    return run


def resume_run(out: str | Path, *, progress: bool = True, budget: dict | None = None,
               extra_status: dict | None = None, on_extend=None) -> RunDir:
    """Continue the run folder ``out`` from its newest checkpoint (or from scratch if none).
    A complete run whose budget in its recipe.yaml is larger than what it did is extended from
    its final state (RUN/container, or RUN/container-unchecked before a re-check), ending as a
    run made with that budget from the start would; a smaller one is refused. ``budget`` (a
    resolved recipe's ``budget``) replaces the one in recipe.yaml, written there once the run is
    found to continue; ``extra_status`` goes into run.json (a pipeline's new stage hash);
    ``on_extend(text)`` is told "extended from generation 20 to 40" before an extension runs."""
    run = RunDir(out)
    if not run.path.is_dir():
        raise UserError(f"{run.path}: no such run folder")
    with FolderLock(run.path):  # one writer: a second resume (or a run into it) is refused
        runner, start, extension = _prepare_resume(run, budget, extra_status)
        _continue(runner, start, extension, budget, progress, on_extend)
    return run


def _prepare_resume(run: RunDir, budget: dict | None, extra_status: dict | None):
    """(runner restored, the state it starts from or None, the extension's text or None):
    every check made and nothing written (UserError otherwise)."""
    status = run.read_status()
    if "recipe_hash" not in status:
        raise UserError(f"{run.path}: not a qdframe run folder (its run.json is a pipeline stage's)")
    complete = status.get("status") == "complete"
    if process_alive(status):
        raise UserError(f"{run.path}: still running in process {status['pid']}; stop it first")
    raw = run.read_recipe()
    if budget is not None and isinstance(raw, dict):
        raw = {**raw, "budget": dict(budget)}
    recipe = resolve(raw)
    built = build(recipe, check_offset=False)  # a saved run keeps the offset it was started with
    keep = {k: status[k] for k in ("stage_hash", "created") if k in status}
    runner = Runner(recipe, run, built, {**keep, **(extra_status or {})})
    if status.get("recipe_hash") != runner.hash:
        raise CheckpointError(f"{run.recipe}: does not match the recipe this run was started with "
                              f"(recipe hash mismatch)")
    stems = run.checkpoint_stems()
    end = run.unchecked if recipe["recheck"] is not None else run.final  # the loop's last state
    has_end = end.with_suffix(".json").exists() and end.with_suffix(".npz").exists()
    start = stems[-1] if stems else None
    # a complete run ends at its final state; an interrupted extension's newest state may be it
    from_end = has_end and (complete or start is None or _generation(end) > _generation(start))
    if complete and not has_end:
        raise _refusal(f"{run.path}: run is already complete, and its final state ({end.name}.npz + "
                       f".json) is missing, so it cannot be extended: start it again (--overwrite)",
                       "its final state is missing")
    if from_end:
        start = end
    if start is not None:
        runner.restore(start, final=from_end)
    else:
        seed_initial(recipe, built)
    extension = None
    if complete:
        extension = _extension(runner)
    return runner, start, extension


def _refusal(message: str, short: str) -> UserError:
    """A UserError that also says, in ``short``, why a pipeline runs the folder again instead."""
    exc = UserError(message)
    exc.short = short
    return exc


def _generation(stem: Path) -> int:
    """The loop's generation counter a checkpoint pair's JSON holds (-1 if unreadable)."""
    try:
        return int(json.loads(stem.with_suffix(".json").read_text())["generation"])
    except (OSError, ValueError, KeyError, TypeError):
        return -1


def _extension(runner: Runner) -> str:
    """What extending the complete run restored in runner does ("extended from generation 20 to
    40"), once its budget is larger than what it did and its last batch was not cut to the old
    evaluation budget (UserError otherwise)."""
    run, recipe, algo = runner.run, runner.recipe, runner.algo
    budget = recipe["budget"]
    done, evaluations = runner.recorded
    if runner.done():
        key = "generations" if budget["generations"] is not None else "evaluations"
        raise _refusal(f"{run.path}: run is already complete; to extend it, raise budget.{key} in "
                       f"{run.recipe} above {budget[key]:,} and resume it", "its budget is not larger")
    if budget["evaluations"] is not None:  # a last batch cut to the old budget ends differently
        rows = [r for r in read_metrics(run.path) if int(r["generation"]) <= done]
        made = evaluations - (int(rows[-2]["evaluations"]) if len(rows) > 1 else 0)
        if done == 0 and recipe["init_from"] is not None:  # the initial batch: init_from's members
            seed_initial(recipe, runner.built)
            full = len(algo.init_genomes)
        elif done == 0 and algo.init_size > 0:  # or init_size random genomes
            full = algo.init_size
        else:
            full = int(np.sum(algo.scheduler.counts(done)))
        if made < full:
            raise _refusal(f"{run.path}: its last batch was cut to {made:,} of {full:,} genomes to end "
                           f"at its budget, so it cannot be extended as a run made with the larger "
                           f"budget would go on: start it again (--overwrite)",
                           f"its last batch was cut to {made:,} genomes to end at its old budget")
        simulated = (recipe.get("evaluation") or {}).get("budget_counts") == "simulated"
        return (f"extended from {counted(algo, recipe):,} to {budget['evaluations']:,} "
                f"{'simulated ' if simulated else ''}evaluations")
    return f"extended from generation {done:,} to {budget['generations']:,}"


def _continue(runner: Runner, start: Path | None, extension: str | None, budget: dict | None,
              progress: bool, on_extend) -> None:
    """Run a prepared resume: drop the metrics rows past its state (a re-check's report with
    its row), write the new budget into recipe.yaml, say it is running, loop to the budget."""
    run = runner.run
    if start is not None:
        runner.truncate_metrics()
        if extension is not None:
            run.recheck_report.unlink(missing_ok=True)  # it describes the container being superseded
    else:
        runner.metrics.path.unlink(missing_ok=True)
    if budget is not None:
        stored = run.read_recipe()
        if stored.get("budget") != runner.recipe["budget"]:
            atomic_write_text(run.recipe, yaml.safe_dump(plain({**stored, "budget": runner.recipe["budget"]}),
                                                         sort_keys=False))
    runner.write_status("running")  # `qdframe status`: running (and, extended, to the new budget)
    if extension is not None and on_extend is not None:
        on_extend(extension)
    runner.loop(progress)


class NotContinued(UserError):
    """A run folder that a pipeline cannot continue to a new budget; the message is the short
    reason its log gives (no ", " in it: the log joins its folders with those)."""


def continue_run(out: str | Path, budget: dict, extra_status: dict, *, progress: bool = True) -> str:
    """A pipeline's run folder whose stage changed only in its budget, continued to ``budget``:
    "extended from generation 20 to 40" (a complete run), or "resumed" (an interrupted one).
    NotContinued, nothing written, when it cannot be (a budget below the old one, a last batch
    cut to the old evaluation budget, a missing or damaged final state): the pipeline runs it
    again, saying why."""
    run = RunDir(out)
    with FolderLock(run.path):
        stored = (run.read_recipe() or {}).get("budget") or {}
        for key in ("generations", "evaluations"):
            old, new = stored.get(key), budget.get(key)
            if old is not None and new is not None and new < old:
                raise NotContinued(f"its budget was lowered from {old:,} to {new:,} {key}")
        try:
            runner, start, extension = _prepare_resume(run, budget, extra_status)
        except UserError as exc:
            raise NotContinued(getattr(exc, "short", "it could not be continued from its checkpoints "
                                       "(`qdframe resume` on it says why)")) from None
        _continue(runner, start, extension, budget, progress, None)
    return extension or "resumed"
