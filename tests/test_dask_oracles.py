"""The Dask executor's bookkeeping (qdframe/executors/dask.py), in this process, without a cluster.

A stand-in client, scheduler, futures and clock: each test writes what the scheduler answers and
when, and checks what the executor asks of it (which job to which worker, with which deadline),
what it records (results, failures, retries) and what it raises, with the messages written here.
The real cluster runs in tests/test_executors.py and test_executor_oracles.py.
"""

from __future__ import annotations

import math
import warnings
from collections import deque
from types import SimpleNamespace

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")
from distributed.scheduler import KilledWorker  # noqa: E402

from qdframe.executors import DaskExecutor  # noqa: E402
from qdframe.executors import dask as dx  # noqa: E402
from qdframe.executors.base import Batch, Failure  # noqa: E402
from qdframe.task import Evaluation, TaskSpec  # noqa: E402


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


class Clock:
    def __init__(self, t=100.0):
        self.t = t
        self.sleeps: list[float] = []

    def monotonic(self):
        return self.t

    def sleep(self, s):
        self.sleeps.append(s)
        self.t += s


class Future:
    _n = 0

    def __init__(self, status="pending", result=None, exc=None, key=None):
        Future._n += 1
        self.key = key or f"job-{Future._n}"
        self.status, self._result, self._exc = status, result, exc
        self.released = self.cancelled = False

    def result(self):
        if self._exc is not None:
            raise self._exc
        return self._result

    def exception(self):
        return self._exc

    def release(self):
        self.released = True

    def cancel(self):
        self.cancelled = True


class Client:
    """Records every request; answers nthreads with ``workers`` and scheduler calls with
    ``scheduler`` (a SimpleNamespace as the scheduler-side functions read)."""

    def __init__(self, workers=None, scheduler=None, on_submit=None):
        self.workers = dict(workers or {})
        self.scheduler = scheduler or SimpleNamespace(tasks={}, workers={}, allowed_failures=0)
        self.on_submit = on_submit
        self.log: list = []
        self.submitted: list = []

    def nthreads(self, callback_timeout=None):
        self.log.append(("nthreads", callback_timeout))
        return dict(self.workers)

    def run_on_scheduler(self, fn, *args, callback_timeout=None):
        self.log.append(("run_on_scheduler", fn.__name__, args, callback_timeout))
        return fn(*args, dask_scheduler=self.scheduler)

    def submit(self, fn, *args, **kwargs):
        future = self.on_submit(fn, args, kwargs) if self.on_submit else Future()
        self.submitted.append((fn, args, kwargs, future))
        return future

    def cancel(self, futures):
        self.log.append(("cancel", [f.key for f in futures]))


def executor(monkeypatch, clock=None, workers=None, ready=(), timeout=None, retries=0, **options):
    """A DaskExecutor as _start leaves it, on the stand-in client and clock."""
    ex = DaskExecutor(timeout=timeout, retries=retries, **options)
    ex._client = Client(workers)
    ex._spec, ex._token = TaskSpec("scripted", {"log_dir": "/nonexistent"}, ("qdtest_tasks",)), "tok"
    clock = clock or Clock()
    monkeypatch.setattr(dx, "time", SimpleNamespace(monotonic=clock.monotonic, sleep=clock.sleep))
    ex._workers, ex._workers_at = dict(workers or {}), clock.t
    ex._setting_up, ex._ready = {}, set(ready)
    ex.clock = clock
    return ex


def batch_of(n, timeout=None, retries=0, chunk=1, counters=None):
    g = np.zeros((n, 4))
    g[:, 0] = np.arange(n) / 8
    from qdframe.executors.base import Counters
    return Batch(g, np.arange(500, 500 + n, dtype=np.uint64), chunk, retries, timeout, 2, {}, counters or Counters())


def result_of(job) -> Evaluation:
    x = np.asarray(job) / 8
    return Evaluation(-x ** 2, np.column_stack([x, x]))


# -- requests to the scheduler, connecting ------------------------------------------------------


def test_each_request_is_given_the_call_limit_and_a_timeout_says_what_was_asked(monkeypatch):
    ex = executor(monkeypatch)
    seen = []

    def method(*args, callback_timeout=None, **kwargs):
        seen.append((args, callback_timeout, kwargs))
        return "answer"

    assert ex._call("its workers", method, 1, 2, x=3) == "answer"
    assert seen == [((1, 2), 60.0, {"x": 3})]

    def slow(callback_timeout=None):
        raise TimeoutError

    with pytest.raises(RuntimeError) as info:
        ex._call("its workers", slow)
    assert str(info.value) == ("the dask scheduler of the local cluster did not answer a request for its workers "
                               "in 60 s; it is overloaded or gone")
    assert info.value.__cause__ is None and info.value.__suppress_context__
    ex.address = "tcp://10.1.2.3:8786"
    with pytest.raises(RuntimeError) as info:
        ex._call("jobs' states", slow)
    assert str(info.value) == ("the dask scheduler at tcp://10.1.2.3:8786 did not answer a request for jobs' "
                               "states in 60 s; it is overloaded or gone")


@pytest.mark.parametrize("error", [OSError("Timed out trying to connect"), TimeoutError("late")])
def test_connecting_is_bounded_and_a_failure_names_the_scheduler(monkeypatch, error):
    made = []

    def client(address, timeout=None):
        made.append((address, timeout))
        if address == "tcp://down:1":
            raise error
        return "a client"

    monkeypatch.setattr(distributed, "Client", client)
    ex = DaskExecutor()
    assert ex._connect("tcp://up:1") == "a client" and made == [("tcp://up:1", 60.0)]
    cluster = SimpleNamespace(scheduler_address="tcp://down:1")
    with pytest.raises(RuntimeError) as info:
        ex._connect("tcp://down:1")
    assert str(info.value) == (f"could not connect to the dask scheduler at tcp://down:1 in 60 s ({error}); "
                               "is it running and reachable?")
    assert info.value.__suppress_context__
    monkeypatch.setattr(distributed, "Client", lambda address, timeout=None: (_ for _ in ()).throw(OSError("no")))
    with pytest.raises(RuntimeError) as info:
        ex._connect(cluster)  # a LocalCluster: named by its scheduler's address
    assert str(info.value).startswith("could not connect to the dask scheduler at tcp://down:1 in 60 s (no)")


# -- the workers there are ----------------------------------------------------------------------


def test_workers_are_looked_up_at_most_every_half_second(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1})
    ex._client.workers = {"tcp://a": 1, "tcp://b": 2}
    ex.clock.t += 0.5
    assert ex._current_workers() == {"tcp://a": 1} and ex._client.log == []  # 0.5 s: not yet
    ex.clock.t += 0.01
    assert ex._current_workers() == {"tcp://a": 1, "tcp://b": 2}
    assert ex._client.log == [("nthreads", 60.0)] and ex._workers_at == ex.clock.t
    ex.clock.t += 0.2
    ex._current_workers()
    assert len(ex._client.log) == 1


def test_a_local_cluster_missing_a_worker_it_specifies_is_scaled_back_up(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1})
    scaled = []
    ex._cluster = SimpleNamespace(workers={"w0": 1}, worker_spec={"w0": 1, "w1": 1}, scale=scaled.append)
    ex._workers_at = -math.inf
    ex._current_workers()
    assert scaled == [2]
    ex._cluster.workers = {"w0": 1, "w1": 1}
    ex._workers_at = -math.inf
    ex._current_workers()
    assert scaled == [2]  # all there: not again


# -- handing out jobs -------------------------------------------------------------------------------


def test_each_idle_worker_thread_gets_one_job_pinned_to_it_with_its_deadline(monkeypatch):
    """Worker a has 2 threads, one busy; b has 1: two jobs go out, in order, to a then b, each
    with its own genomes and seeds, pinned loosely (may run elsewhere), never cached (pure=False);
    deadline: now + 0.25 s an individual."""
    ex = executor(monkeypatch, workers={"tcp://a": 2, "tcp://b": 1}, timeout=0.25)
    batch = batch_of(6, timeout=0.25, chunk=2)
    busy = Future()
    inflight = {busy: (np.array([99]), "tcp://a", None)}
    ex._submit(batch, inflight)
    assert [j.tolist() for j in batch.pending] == [[4, 5]]
    (f1, a1, k1, fut1), (f2, a2, k2, fut2) = ex._client.submitted
    assert f1 is dx._evaluate and f2 is dx._evaluate
    assert a1[:2] == ("tok", ex._spec) and same_bits(a1[2], batch.genomes[[0, 1]]) and same_bits(a1[3], batch.seeds[[0, 1]])
    assert same_bits(a2[2], batch.genomes[[2, 3]]) and same_bits(a2[3], np.array([502, 503], np.uint64))
    assert k1 == {"workers": ["tcp://a"], "allow_other_workers": True, "pure": False}
    assert k2["workers"] == ["tcp://b"]
    assert inflight[fut1][0].tolist() == [0, 1] and inflight[fut1][1:] == ("tcp://a", 100.5)
    assert inflight[fut2][1:] == ("tcp://b", 100.5)
    ex._submit(batch, inflight)  # every thread busy: nothing more
    assert len(ex._client.submitted) == 2
    ex.timeout = batch.timeout = None
    del inflight[busy]
    ex._submit(batch, inflight)
    (_, _, _, fut3), = ex._client.submitted[2:]
    assert inflight[fut3][1:] == ("tcp://a", None) and not batch.pending


def test_jobs_of_a_worker_that_left_and_that_dask_keeps_waiting_are_handed_out_again(monkeypatch):
    scheduler = SimpleNamespace(tasks={})
    ex = executor(monkeypatch, workers={"tcp://a": 1})
    ex._client.scheduler = scheduler
    stays, stranded, running_elsewhere = Future(key="s"), Future(key="x"), Future(key="r")
    scheduler.tasks = {"x": SimpleNamespace(state="no-worker"), "r": SimpleNamespace(state="processing")}
    inflight = {stays: (np.array([0]), "tcp://a", None), stranded: (np.array([1]), "tcp://gone", 5.0),
                running_elsewhere: (np.array([2]), "tcp://gone", None)}
    batch = batch_of(4)
    batch.pending.clear()
    batch.pending.append(np.array([3]))
    ex._requeue_stranded(batch, inflight)
    assert set(inflight) == {stays, running_elsewhere} and stranded.cancelled and not running_elsewhere.cancelled
    assert [j.tolist() for j in batch.pending] == [[1], [3]]  # first in line
    assert ex._client.log == [("run_on_scheduler", "_stranded", (["x", "r"],), 60.0)]
    ex._client.log.clear()
    ex._requeue_stranded(batch, {stays: (np.array([0]), "tcp://a", None)})
    assert ex._client.log == []  # no job on a worker that left: no question


# -- deadlines -------------------------------------------------------------------------------------


def test_a_job_past_its_deadline_on_a_set_up_worker_is_killed_and_failed_as_a_timeout(monkeypatch):
    """At 100.0: a job due at 100.0 running on a set-up worker is killed (its worker through
    _kill) and fails as a timeout; one due then but still queued, or on a worker setting up,
    gets a new deadline; one due later or with none is left alone."""
    ex = executor(monkeypatch, ready={"tcp://a"}, timeout=0.25)
    killed = []
    ex._kill = killed.append
    scheduler = SimpleNamespace(tasks={"late": SimpleNamespace(processing_on=SimpleNamespace(address="tcp://a")),
                                       "new": SimpleNamespace(processing_on=SimpleNamespace(address="tcp://b")),
                                       "queued": SimpleNamespace(processing_on=None)})
    ex._client.scheduler = scheduler
    late, new, queued, later, never = (Future(key=k) for k in ("late", "new", "queued", "later", "never"))
    inflight = {late: (np.array([0, 1]), "tcp://a", 100.0), new: (np.array([2]), "tcp://b", 99.0),
                queued: (np.array([3]), "tcp://a", 50.0), later: (np.array([4]), "tcp://a", 100.001),
                never: (np.array([5]), "tcp://a", None)}
    batch = batch_of(6, timeout=0.25)
    batch.pending.clear()
    ex._expire(batch, inflight)
    assert killed == ["tcp://a"] and late.cancelled and late not in inflight
    assert batch.failures == {0: "worker tcp://a killed after 0.5 s", 1: "worker tcp://a killed after 0.5 s"}
    assert batch.counters.timeouts == 1 and [j.tolist() for j in batch.pending] == [[0], [1]]
    assert inflight[new][1:] == ("tcp://b", 100.25) and inflight[queued][1:] == ("tcp://a", 100.25)
    assert inflight[later][2] == 100.001 and inflight[never][2] is None
    assert ex._client.log == [("run_on_scheduler", "_processing_on", (["late", "new", "queued"],), 60.0)]
    ex._client.log.clear()
    ex._expire(batch, {later: inflight[later]})
    assert ex._client.log == []  # none late: no question


# -- killing a worker ---------------------------------------------------------------------------------


class KillClient(Client):
    def __init__(self, answer, listed_for=0.0, clock=None):
        super().__init__()
        self.answer, self.listed_for, self.clock = answer, listed_for, clock
        self.start = None

    def run(self, fn, *args, **kwargs):
        self.log.append(("run", fn.__name__, args, kwargs))
        if isinstance(self.answer, BaseException):
            raise self.answer
        self.start = self.clock.t
        return self.answer

    def run_on_scheduler(self, fn, *args, callback_timeout=None):
        self.log.append(("has_worker", args, callback_timeout))
        listed = self.clock.t - self.start < self.listed_for
        return fn(*args, dask_scheduler=SimpleNamespace(workers=set(args) if listed else set()))


def test_kill_goes_through_the_nanny_and_waits_until_the_scheduler_drops_the_worker(monkeypatch):
    ex = executor(monkeypatch, ready={"tcp://a", "tcp://b"})
    ex._client = KillClient({"tcp://a": None}, listed_for=0.05, clock=ex.clock)
    ex._kill("tcp://a")
    assert ex._ready == {"tcp://b"} and ex._workers_at == -math.inf
    assert ex._client.log[0] == ("run", "_kill_worker_process", (),
                                 {"workers": ["tcp://a"], "nanny": True, "callback_timeout": 60.0})
    asks = [e for e in ex._client.log if e[0] == "has_worker"]
    assert asks[0] == ("has_worker", ("tcp://a",), 60.0)
    assert len(asks) == 4 and ex.clock.sleeps == [0.02] * 3  # listed at 0, .02, .04; gone at .06


def test_kill_of_a_worker_the_scheduler_never_drops_warns_after_ten_seconds(monkeypatch):
    ex = executor(monkeypatch)
    ex._client = KillClient({"tcp://a": None}, listed_for=math.inf, clock=ex.clock)
    with pytest.warns(UserWarning) as record:
        ex._kill("tcp://a")
    assert [str(w.message) for w in record] == [
        "the dask scheduler still lists worker tcp://a 10 s after it was killed; going on"]
    assert 9.9 < ex.clock.t - 100.0 < 10.03 and set(ex.clock.sleeps) == {0.02}


def test_kill_without_a_nanny_warns_and_a_worker_already_gone_is_no_error(monkeypatch):
    ex = executor(monkeypatch)
    ex._client = KillClient({}, clock=ex.clock)
    with pytest.warns(UserWarning) as record:
        ex._kill("tcp://a")
    assert [str(w.message) for w in record] == ["dask worker tcp://a hung past its deadline but has no nanny to kill it"]
    assert [e[0] for e in ex._client.log] == ["run"]
    ex._client = KillClient(KeyError("tcp://a"), clock=ex.clock)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ex._kill("tcp://a")
    assert [e[0] for e in ex._client.log] == ["run"]
    ex._client = KillClient(OSError("unreachable"), clock=ex.clock)
    with pytest.raises(RuntimeError) as info:
        ex._kill("tcp://a")
    assert str(info.value) == ("could not reach the nanny of dask worker tcp://a, hung past its deadline, to kill "
                               "it: unreachable")
    assert info.value.__suppress_context__


# -- setups that take too long ---------------------------------------------------------------------


def test_a_job_that_keeps_a_worker_setting_up_past_the_setup_limit_raises(monkeypatch):
    """Jobs on workers without the task (or gone) are looked up; a job running on a worker setting
    up is timed from when first seen there (again if it moves); past setup_limit: an error."""
    ex = executor(monkeypatch, workers={"tcp://a": 1, "tcp://b": 1}, ready={"tcp://a"})
    ex.setup_limit = 10.0
    on = {}
    ex._client.scheduler = SimpleNamespace(tasks=on)
    fa, fb, fgone = Future(key="fa"), Future(key="fb"), Future(key="fg")
    inflight = {fa: (np.array([0]), "tcp://a", None), fgone: (np.array([2]), "tcp://gone", None),
                fb: (np.array([1]), "tcp://b", None)}
    on.update(fb=SimpleNamespace(processing_on=SimpleNamespace(address="tcp://b")),
              fg=SimpleNamespace(processing_on=SimpleNamespace(address="tcp://a")))
    ex._check_setups(inflight)
    assert ex._client.log == [("run_on_scheduler", "_processing_on", (["fg", "fb"],), 60.0)]
    assert ex._setting_up == {"fb": ("tcp://b", 100.0)}  # fg runs on a set-up worker
    ex.clock.t = 110.0
    ex._check_setups(inflight)  # 10 s: not past the limit
    assert ex._setting_up == {"fb": ("tcp://b", 100.0)}
    on["fb"] = SimpleNamespace(processing_on=SimpleNamespace(address="tcp://c"))  # moved: timed afresh
    ex.clock.t = 110.5
    ex._check_setups(inflight)
    assert ex._setting_up == {"fb": ("tcp://c", 110.5)}
    ex.clock.t = 120.6
    with pytest.raises(RuntimeError) as info:
        ex._check_setups(inflight)
    assert str(info.value) == ("dask worker tcp://c did not finish the task's setup in 10 s "
                               "(DaskExecutor.setup_limit): its setup() hangs, or raise setup_limit if it is this slow")
    ex._client.log.clear()
    ex._check_setups({fa: inflight[fa]})  # only set-up workers: nothing asked, nothing kept
    assert ex._client.log == [] and ex._setting_up == {}


# -- no workers ------------------------------------------------------------------------------------


class Cluster:
    def __init__(self, client, started=True):
        self.client, self.started = client, started
        self.scaled: list[int] = []

    def scale(self, n):
        self.scaled.append(n)


def test_no_workers_on_a_users_cluster_is_given_up_after_the_limit(monkeypatch):
    ex = executor(monkeypatch)
    ex.address = "tcp://sched:8786"
    idle = ex._no_workers(None)
    assert idle == (100.0, 100.0, 0)
    ex.clock.t = 400.0  # 300 s: not past
    assert ex._no_workers(idle) == idle and ex._workers_at == -math.inf
    ex.clock.t = 400.5
    with pytest.raises(RuntimeError) as info:
        ex._no_workers(idle)
    assert str(info.value) == "no dask worker at tcp://sched:8786 took a job for 300 s: the cluster has no workers left"


def test_no_workers_on_the_local_cluster_gets_a_fresh_set_after_the_grace(monkeypatch):
    ex = executor(monkeypatch, workers=None)
    ex._requested = 3
    waits = []
    ex._client.wait_for_workers = lambda n, timeout=None: waits.append((n, timeout)) or ex.clock.sleep(2.0)
    ex._cluster = Cluster(ex._client)
    idle = (50.0, 70.0, 1)
    ex.clock.t = 100.0  # 30 s since the last restart: not past the grace
    assert ex._no_workers(idle) == idle and ex._cluster.scaled == []
    ex.clock.t = 100.5
    with pytest.warns(UserWarning) as record:
        again = ex._no_workers(idle)
    assert [str(w.message) for w in record] == ["the local dask cluster had no worker for 30 s; starting 3 new ones"]
    assert ex._cluster.scaled == [0, 3] and waits == [(1, 120.0)] and again == (50.0, 102.5, 2)
    ex.clock.t = 200.0
    with pytest.raises(RuntimeError) as info:
        ex._no_workers((40.0, 100.0, 3))
    assert str(info.value) == ("the local dask cluster had no worker for 160 s after 3 restarts of its 3 workers; "
                               "their processes die before taking a job (see the dask log above)")

    def never(n, timeout=None):
        ex.clock.sleep(timeout)
        raise TimeoutError

    ex._client.wait_for_workers = never
    with pytest.warns(UserWarning), pytest.raises(RuntimeError) as info:
        ex._no_workers((40.0, 100.0, 2))
    assert str(info.value) == ("the local dask cluster had no worker for 280 s: none of 3 new ones started in "
                               "120 s; see the dask log above")
    assert info.value.__suppress_context__


# -- the batch loop ----------------------------------------------------------------------------------


def test_the_loop_requeues_a_setup_job_settles_results_and_deaths_and_releases_each_future(monkeypatch):
    """One worker of one thread. Its first job comes back unrun (it set the task up instead) and
    goes first in line again; a job whose worker died is a death (both individuals queued alone);
    an error of another kind is an error; every other job is the formula."""
    ex = executor(monkeypatch, workers={"tcp://a": 1}, retries=1)
    script = deque([("finished", None), ("finished", "ok"), ("error", KilledWorker("k", SimpleNamespace(address="tcp://b"), 0)), ("finished", "ok"),
                    ("finished", "ok"), ("error", ValueError("bad")), ("finished", "ok")])

    def on_submit(fn, args, kwargs):
        status, what = script.popleft()
        job = ((args[3] - 500).astype(int)).tolist()
        if status == "finished":
            return Future("finished", ("tcp://a", None if what is None else result_of(job)))
        return Future("error", exc=what)

    ex._client.on_submit = on_submit
    waits = []

    def wait(futures, timeout=None, return_when=None):
        waits.append((len(futures), timeout, return_when))
        return SimpleNamespace(done={f for f in futures if f.status != "pending"})

    monkeypatch.setattr(distributed, "wait", wait)
    batch = batch_of(5, chunk=2, retries=1)
    ex._run(batch)
    # jobs: (0,1) unrun, (0,1) ok, (2,3) died, (4) ok, (2) ok, (3) error, (3) ok
    assert [((a[3] - 500).astype(int)).tolist() for _, a, _, _ in ex._client.submitted] == [
        [0, 1], [0, 1], [2, 3], [4], [2], [3], [3]]
    assert all(f.released for *_, f in ex._client.submitted)
    ev, status = batch.result()
    assert same_bits(status, np.zeros(5, np.int8)) and same_bits(ev.fitness, -(np.arange(5) / 8) ** 2)
    c = batch.counters
    assert (c.worker_deaths, c.errors, c.retried) == (1, 1, 3) and batch.failures == {}
    assert ex._ready == {"tcp://a"} and waits[0] == (1, 0.2, "FIRST_COMPLETED")  # jobs wait: a short poll
    assert waits[-1] == (1, 1.0, "FIRST_COMPLETED")  # none waits: the stranded check's pace


def test_the_loop_raises_a_failed_setup_and_waits_for_workers_when_there_are_none(monkeypatch):
    ex = executor(monkeypatch, workers={})
    calls = []
    ex._no_workers = lambda idle: calls.append(idle) or ("idle", len(calls))

    def nthreads(callback_timeout=None):
        return {"tcp://a": 1} if len(calls) >= 2 else {}

    ex._client.nthreads = nthreads
    ex._client.on_submit = lambda fn, args, kwargs: Future("finished", ("", Failure("setup", "Traceback: no")))
    monkeypatch.setattr(distributed, "wait", lambda futures, timeout=None, return_when=None: SimpleNamespace(
        done=set(futures)))
    ex._workers_at = -math.inf
    with pytest.raises(RuntimeError) as info:
        ex._run(batch_of(1))
    assert str(info.value) == "task setup failed on a dask worker:\nTraceback: no"
    # no worker at 100.0, 100.2, 100.4 (looked up at most every 0.5 s): a short sleep each; one at 100.6
    assert calls == [None, ("idle", 1), ("idle", 2)] and ex.clock.sleeps == [0.2, 0.2, 0.2]


def test_the_loop_waits_until_the_nearest_deadline_or_a_short_poll(monkeypatch):
    """Timeout 0.5 s, one thread, two jobs: while the second waits, at most 0.2 s a wait (workers
    may join); then at most the stranded check's 1 s, never past the running job's deadline; a
    wait that times out is no result."""
    ex = executor(monkeypatch, workers={"tcp://a": 1}, timeout=0.5)
    waits = []

    def wait(futures, timeout=None, return_when=None):
        waits.append(round(timeout, 6))
        ex.clock.t = round(ex.clock.t + 0.1, 6)
        if len(waits) == 5:
            raise TimeoutError
        if len(waits) in (3, 6):
            for f in futures:
                job = int(ex._client.submitted[-1][1][3][0]) - 500
                f.status, f._result = "finished", ("tcp://a", result_of([job]))
        return SimpleNamespace(done={f for f in futures if f.status != "pending"})

    ex._expire = lambda batch, inflight: None
    ex._requeue_stranded = lambda batch, inflight: None
    ex._check_setups = lambda inflight: None
    monkeypatch.setattr(distributed, "wait", wait)
    batch = batch_of(2, timeout=0.5)
    ex._run(batch)
    assert waits == [0.2, 0.2, 0.2, 0.5, 0.4, 0.3]
    assert same_bits(batch.result()[1], np.zeros(2, np.int8))


# -- setting up at start, closing -------------------------------------------------------------------


def test_setup_at_start_runs_once_on_each_worker_and_a_death_there_is_an_error(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1, "tcp://b": 1})
    answers = {"tcp://a": Future("finished", "tcp://a"), "tcp://b": Future("finished", "tcp://b")}
    ex._client.on_submit = lambda fn, args, kwargs: answers[kwargs["workers"][0]]
    monkeypatch.setattr(distributed, "wait", lambda fs, timeout=None, return_when=None: SimpleNamespace(
        done={f for f in fs if f.status != "pending"}))
    ex._setup_workers({"tcp://a": 1, "tcp://b": 1})
    assert ex._ready == {"tcp://a", "tcp://b"}
    for fn, args, kwargs, _ in ex._client.submitted:
        assert fn is dx._setup and args == ("tok", ex._spec)
        assert kwargs["allow_other_workers"] is False and kwargs["pure"] is False
    assert sorted(k["workers"][0] for _, _, k, _ in ex._client.submitted) == ["tcp://a", "tcp://b"]
    answers["tcp://b"] = Future("error", exc=KilledWorker("k", SimpleNamespace(address="tcp://b"), 0))
    ex._ready.clear()
    with pytest.raises(RuntimeError) as info:
        ex._setup_workers({"tcp://a": 1, "tcp://b": 1})
    killed = KilledWorker("k", SimpleNamespace(address="tcp://b"), 0)
    assert str(info.value) == f"dask worker tcp://b died during task setup ({killed})"
    answers["tcp://b"] = Future("error", exc=ValueError("setup raised"))
    with pytest.raises(ValueError, match="setup raised"):
        ex._setup_workers({"tcp://b": 1})


def test_setup_at_start_is_given_up_after_the_limit_and_a_gone_worker_is_passed_over(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1})
    ex.setup_limit = 3.0
    hangs = Future(key="hangs")
    ex._client.on_submit = lambda fn, args, kwargs: hangs
    polls = []

    def wait(fs, timeout=None, return_when=None):
        polls.append(timeout)
        ex.clock.t += timeout
        raise TimeoutError

    monkeypatch.setattr(distributed, "wait", wait)
    with pytest.raises(RuntimeError) as info:
        ex._setup_workers({"tcp://a": 1})
    assert str(info.value) == ("1 of 1 dask workers did not finish the task's setup in 3 s "
                               "(DaskExecutor.setup_limit): its setup() hangs, or raise setup_limit if it is this slow")
    assert polls == [1.0, 1.0, 1.0] and ("cancel", ["hangs"]) in ex._client.log
    # a worker that left: its setup, stranded, is cancelled and passed over
    gone = Future(key="gone")
    ex._client.on_submit = lambda fn, args, kwargs: gone
    ex._client.scheduler = SimpleNamespace(tasks={"gone": SimpleNamespace(state="no-worker")})
    ex._workers_at = -math.inf
    ex._client.workers = {"tcp://a": 1}
    ex._setup_workers({"tcp://left": 1})
    assert gone.cancelled and ex._ready == set()


class CloseClient(Client):
    def __init__(self, run_error=None, close_error=None):
        super().__init__()
        self.run_error, self.close_error = run_error, close_error

    def run(self, fn, *args, **kwargs):
        self.log.append(("run", fn.__name__, args, kwargs))
        if self.run_error:
            raise self.run_error

    def close(self, timeout=None):
        self.log.append(("close", timeout))
        if self.close_error:
            raise self.close_error


class CloseCluster:
    def __init__(self, error=None):
        self.error, self.closed = error, []

    def close(self, timeout=None):
        self.closed.append(timeout)
        if self.error:
            raise self.error


def test_close_tears_down_the_task_then_the_client_then_the_cluster(monkeypatch):
    ex = executor(monkeypatch)
    client, cluster = CloseClient(), CloseCluster()
    ex._client, ex._cluster = client, cluster
    ex._close()
    assert client.log == [("run", "_teardown", ("tok",), {"on_error": "ignore", "callback_timeout": 60.0}),
                          ("close", 60.0)]
    assert cluster.closed == [60.0] and (ex._client, ex._cluster, ex._token) == (None, None, None)
    ex._close()  # nothing left
    assert len(client.log) == 2 and cluster.closed == [60.0]


def test_close_tries_every_step_and_names_those_that_ran_out(monkeypatch):
    ex = executor(monkeypatch)
    client, cluster = CloseClient(TimeoutError(), TimeoutError()), CloseCluster(TimeoutError())
    ex._client, ex._cluster = client, cluster
    with pytest.raises(RuntimeError) as info:
        ex._close()
    assert str(info.value) == (
        "the task's close() on the dask workers took more than 60 s; closing the dask client took more than 60 s; "
        "closing the local dask cluster took more than 60 s (its worker processes may still run): given up "
        "(results already returned are not affected)")
    assert [e[0] for e in client.log] == ["run", "close"] and cluster.closed == [60.0]


def test_close_warns_instead_while_another_error_is_on_its_way_out(monkeypatch):
    ex = executor(monkeypatch)
    ex._client, ex._cluster = CloseClient(ValueError("scheduler gone")), CloseCluster(TimeoutError())
    with pytest.warns(UserWarning) as record:
        try:
            raise KeyError("the batch's own error")
        except KeyError:
            ex._close()
    assert [str(w.message) for w in record] == [
        "could not close the task on the dask workers: ValueError('scheduler gone')",
        "closing the local dask cluster took more than 60 s (its worker processes may still run): given up "
        "(results already returned are not affected)"]


# -- start ----------------------------------------------------------------------------------------


class StartClient(Client):
    def __init__(self, workers, started=None, allowed=0):
        super().__init__(workers, SimpleNamespace(allowed_failures=allowed))
        self.started = started
        self.waited = []

    def wait_for_workers(self, n, timeout=None):
        self.waited.append((n, timeout))
        if self.started is not None:
            self.workers = self.started
            raise TimeoutError


def start_rig(monkeypatch, client, **options):
    import dask

    made = []

    class LocalCluster:
        def __init__(self, **kwargs):
            made.append((kwargs, dask.config.get("distributed.scheduler.allowed-failures")))
            self.scaled = []

        def scale(self, n):
            self.scaled.append(n)

    monkeypatch.setattr(distributed, "LocalCluster", LocalCluster)
    ex = DaskExecutor(**options)
    connected, setups = [], []
    ex._connect = lambda where: connected.append(where) or client
    ex._setup_workers = setups.append
    monkeypatch.setattr(dx, "time", SimpleNamespace(monotonic=lambda: 42.0, sleep=None))
    return ex, made, connected, setups


def test_start_makes_a_local_cluster_that_re_runs_nothing_and_waits_for_its_workers(monkeypatch):
    client = StartClient({"tcp://a": 1, "tcp://b": 1, "tcp://c": 1})
    ex, made, connected, setups = start_rig(monkeypatch, client, workers=3)
    spec = TaskSpec("sphere", {}, ())
    ex._start(spec)
    (kwargs, allowed), = made
    assert kwargs == {"n_workers": 0, "threads_per_worker": 1, "processes": True, "memory_limit": 1 / 3,
                      "dashboard_address": ":0"}
    assert allowed == 0  # SCHEDULER_CONFIG while the cluster is made
    assert connected == [ex._cluster] and ex._cluster.scaled == [3] and client.waited == [(3, 120.0)]
    assert ex.workers == 3 and ex._workers == client.workers and ex._workers_at == 42.0
    assert ex._spec is spec and len(ex._token) == 32 and int(ex._token, 16) >= 0
    assert setups == [client.workers] and ex._ready == set() and ex._setting_up == {}
    assert ("nthreads", 60.0) in client.log


def test_start_gives_up_a_local_cluster_whose_workers_do_not_all_start(monkeypatch):
    client = StartClient({}, started={"tcp://a": 1})
    ex, made, connected, setups = start_rig(monkeypatch, client, workers=3)
    with pytest.raises(RuntimeError) as info:
        ex._start(TaskSpec("sphere", {}, ()))
    assert str(info.value) == ("the local dask cluster started 1 of its 3 workers in 120 s; see the dask log above "
                               "for why, or ask for fewer workers")
    assert info.value.__suppress_context__ and setups == []


@pytest.mark.parametrize("allowed", [0, 2])
def test_start_on_a_users_scheduler_warns_if_it_re_runs_jobs_of_dead_workers(monkeypatch, allowed):
    client = StartClient({"tcp://a": 2, "tcp://b": 4}, allowed=allowed)
    ex, made, connected, setups = start_rig(monkeypatch, client, address="tcp://s:8786", workers=1)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        ex._start(TaskSpec("sphere", {}, ()))
    assert made == [] and connected == ["tcp://s:8786"] and ex._cluster is None
    assert ("run_on_scheduler", "_allowed_failures", (), 60.0) in client.log
    assert [str(w.message) for w in record] == ([] if not allowed else [
        "the scheduler at tcp://s:8786 re-runs a job whose worker died 2 more times "
        "(distributed.scheduler.allowed-failures) before the executor retries it alone; set it to 0 (SCHEDULER_CONFIG)"])
    assert ex.workers == 6 and setups == [{"tcp://a": 2, "tcp://b": 4}]  # worker threads of the cluster


def test_start_on_a_scheduler_without_workers_counts_one_slot(monkeypatch):
    client = StartClient({})
    ex, *_ = start_rig(monkeypatch, client, address="tcp://s:8786")
    ex._start(TaskSpec("sphere", {}, ()))
    assert ex.workers == 1


def test_options_and_defaults():
    ex = DaskExecutor(workers=3, chunk_size=4, timeout=0.5, retries=1)
    assert (ex.workers, ex._requested, ex.chunk_size, ex.timeout, ex.retries) == (3, 3, 4, 0.5, 1)
    assert (ex._cluster, ex._client, ex._token) == (None, None, None)
    assert DaskExecutor(workers=1).workers == 1


# -- what a request that times out names ---------------------------------------------------------------


class SilentClient(Client):
    """Answers what ``answers`` lists (by method name), times out on every other request."""

    def __init__(self, answers=(), **kwargs):
        super().__init__(**kwargs)
        self.answers = set(answers)

    def nthreads(self, callback_timeout=None):
        if "nthreads" not in self.answers:
            raise TimeoutError
        return super().nthreads(callback_timeout)

    def run_on_scheduler(self, fn, *args, callback_timeout=None):
        if fn.__name__ not in self.answers:
            raise TimeoutError
        return super().run_on_scheduler(fn, *args, callback_timeout=callback_timeout)

    def run(self, fn, *args, **kwargs):
        if fn.__name__ not in self.answers:
            raise TimeoutError
        return {"tcp://a": None}


def timed_out(call) -> str:
    with pytest.raises(RuntimeError) as info:
        call()
    text = str(info.value)
    assert text.startswith("the dask scheduler of the local cluster did not answer a request for ")
    assert text.endswith(" in 60 s; it is overloaded or gone")
    return text[len("the dask scheduler of the local cluster did not answer a request for "):-len(" in 60 s; it is overloaded or gone")]


def test_a_request_that_times_out_says_what_it_asked_for(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1}, ready={"tcp://a"}, timeout=0.5)
    f = Future(key="k")
    ex._client = SilentClient()
    ex._workers_at = -math.inf
    assert timed_out(ex._current_workers) == "its workers"
    ex._workers_at = ex.clock.t
    batch = batch_of(2, timeout=0.5)
    assert timed_out(lambda: ex._requeue_stranded(batch, {f: (np.array([0]), "tcp://gone", None)})) == "jobs' states"
    assert timed_out(lambda: ex._check_setups({f: (np.array([0]), "tcp://new", None)})) == "jobs' states"
    assert timed_out(lambda: ex._expire(batch, {f: (np.array([0]), "tcp://a", 99.0)})) == "jobs' states"
    assert timed_out(lambda: ex._kill("tcp://a")) == "killing worker tcp://a"
    ex._client = SilentClient(answers={"_kill_worker_process"})
    assert timed_out(lambda: ex._kill("tcp://a")) == "its workers"
    ex._client = SilentClient(answers={"nthreads"})
    ex._client.on_submit = lambda fn, args, kwargs: Future(key="setup")
    monkeypatch.setattr(distributed, "wait", lambda fs, timeout=None, return_when=None: SimpleNamespace(done=set()))
    ex._workers_at = -math.inf
    assert timed_out(lambda: ex._setup_workers({"tcp://left": 1})) == "jobs' states"


def test_a_start_whose_scheduler_does_not_answer_says_what_it_asked_for(monkeypatch):
    client = SilentClient()
    ex, *_ = start_rig(monkeypatch, client)
    ex.address = None
    ex._connect = lambda where: client
    ex._start = DaskExecutor._start.__get__(ex)
    monkeypatch.setattr(distributed, "LocalCluster", lambda **kwargs: SimpleNamespace(scale=lambda n: None))
    client.wait_for_workers = lambda n, timeout=None: None
    assert timed_out(lambda: ex._start(TaskSpec("sphere", {}, ()))) == "its workers"
    ex.address = "tcp://s:1"
    with pytest.raises(RuntimeError) as info:
        ex._start(TaskSpec("sphere", {}, ()))
    assert str(info.value) == ("the dask scheduler at tcp://s:1 did not answer a request for its settings in 60 s; "
                               "it is overloaded or gone")
    client.answers = {"_allowed_failures"}
    client.scheduler = SimpleNamespace(allowed_failures=0)
    with pytest.raises(RuntimeError) as info:
        ex._start(TaskSpec("sphere", {}, ()))
    assert str(info.value) == ("the dask scheduler at tcp://s:1 did not answer a request for its workers in 60 s; "
                               "it is overloaded or gone")


def test_kill_asks_no_more_once_the_kill_limit_is_reached(monkeypatch):
    """The scheduler is asked until 10 s after the kill, not at 10 s."""
    ex = executor(monkeypatch)
    ex._client = KillClient({"tcp://a": None}, listed_for=math.inf, clock=ex.clock)
    ex.clock.sleep = lambda s: setattr(ex.clock, "t", 110.0)  # the first pause lasts until the limit
    monkeypatch.setattr(dx, "time", SimpleNamespace(monotonic=ex.clock.monotonic, sleep=ex.clock.sleep))
    with pytest.warns(UserWarning):
        ex._kill("tcp://a")
    assert [e[0] for e in ex._client.log] == ["run", "has_worker"]


# -- setups at start: one wait per first finished setup, no lookups while they finish -----------------


def test_setups_wait_for_the_first_to_finish_and_look_for_gone_workers_only_when_none_did(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1, "tcp://b": 1})
    futures = {"tcp://a": Future(key="sa"), "tcp://b": Future(key="sb")}
    ex._client.on_submit = lambda fn, args, kwargs: futures[kwargs["workers"][0]]
    waits = []

    def wait(fs, timeout=None, return_when=None):
        waits.append((sorted(f.key for f in fs), timeout, return_when))
        for f in futures.values():  # one more finishes each wait: a, then b
            if f.status == "pending":
                f.status, f._result = "finished", "tcp://" + f.key[1]
                break
        return SimpleNamespace(done={f for f in fs if f.status != "pending"})

    monkeypatch.setattr(distributed, "wait", wait)
    ex._workers_at = -math.inf
    ex._setup_workers({"tcp://a": 1, "tcp://b": 1})
    assert waits == [(["sa", "sb"], 1.0, "FIRST_COMPLETED"), (["sb"], 1.0, "FIRST_COMPLETED")]
    assert ex._ready == {"tcp://a", "tcp://b"} and ex._client.log == []  # no lookup: each wait had a result


# -- the batch loop: deadlines, stranded jobs, setup checks, no workers ----------------------------


def scripted_wait(ex, events, step=0.5):
    """A distributed.wait that advances the clock ``step`` s and then runs events[i](futures) on call i."""
    calls = []

    def wait(futures, timeout=None, return_when=None):
        calls.append(round(timeout, 6))
        assert len(calls) <= len(events), "the loop waited more often than scripted"
        ex.clock.t += step
        events[len(calls) - 1](futures)
        return SimpleNamespace(done={f for f in futures if f.status != "pending"})

    return wait, calls


def finish(*which):
    """An event: the futures of these jobs (by first index) finish with the formula."""
    def event(futures):
        for f in futures:
            if f.first in which:
                f.status, f._result = "finished", (f.address, result_of(f.job))
    return event


def submit_recorder(ex, submitted):
    def on_submit(fn, args, kwargs):
        f = Future()
        f.job = ((args[3] - 500).astype(int)).tolist()
        f.first, f.address = f.job[0], kwargs["workers"][0]
        submitted.append((f.job, f.address))
        return f
    return on_submit


def test_the_loop_kills_a_job_past_its_deadline_and_retries_it_elsewhere(monkeypatch):
    """Timeout 1 s, workers a and b: job 1 finishes at 100.5; job 0, running on a, is late at
    101.0: a is killed, job 0 fails as a timeout and is retried on b (a has left)."""
    ex = executor(monkeypatch, workers={"tcp://a": 1, "tcp://b": 1}, ready={"tcp://a", "tcp://b"}, timeout=1.0,
                  retries=1)
    ex._setting_up = {"stale": ("tcp://x", 0.0)}
    submitted, killed = [], []
    ex._client.on_submit = submit_recorder(ex, submitted)
    ex._client.scheduler = SimpleNamespace(tasks={})

    def kill(address):
        killed.append(address)
        ex._client.workers = {"tcp://b": 1}

    ex._kill = kill

    def late(futures):
        for f in futures:
            ex._client.scheduler.tasks[f.key] = SimpleNamespace(processing_on=SimpleNamespace(address=f.address))

    wait, waits = scripted_wait(ex, [finish(1), late, finish(0)])
    monkeypatch.setattr(distributed, "wait", wait)
    batch = batch_of(2, timeout=1.0, retries=1)
    ex._run(batch)
    assert submitted == [([0], "tcp://a"), ([1], "tcp://b"), ([0], "tcp://b")] and killed == ["tcp://a"]
    assert waits == [1.0, 0.5, 1.0]
    ev, status = batch.result()
    assert same_bits(status, np.zeros(2, np.int8)) and same_bits(ev.fitness, -(np.arange(2) / 8) ** 2)
    assert (batch.counters.timeouts, batch.counters.retried) == (1, 1)
    assert ex._setting_up == {}  # looked at setups once jobs were in flight: nothing setting up


def test_the_loop_hands_out_again_a_job_stranded_on_a_worker_that_left(monkeypatch):
    ex = executor(monkeypatch, workers={"tcp://a": 1}, ready={"tcp://a", "tcp://b"})
    submitted = []
    ex._client.on_submit = submit_recorder(ex, submitted)
    ex._client.scheduler = SimpleNamespace(tasks={})

    def leave(futures):
        ex._client.workers = {"tcp://b": 1}
        for f in futures:
            ex._client.scheduler.tasks[f.key] = SimpleNamespace(state="no-worker", processing_on=None)

    wait, waits = scripted_wait(ex, [leave, finish(0)], step=0.6)  # past the 0.5 s between lookups
    monkeypatch.setattr(distributed, "wait", wait)
    batch = batch_of(1)
    ex._run(batch)
    assert submitted == [([0], "tcp://a"), ([0], "tcp://b")]
    assert same_bits(batch.result()[1], np.zeros(1, np.int8)) and batch.counters.retried == 0


def test_the_loop_looks_at_setups_once_a_second_while_jobs_run(monkeypatch):
    """Waits end at 100.5, 101.0, 101.5, 102.0, 102.5 (the job done): setups looked at after the
    first and once 1 s had passed (101.5), not after the job was done."""
    ex = executor(monkeypatch, workers={"tcp://a": 1}, ready={"tcp://a"})
    submitted, checks = [], []
    ex._client.on_submit = submit_recorder(ex, submitted)
    ex._setting_up = {"other": ("tcp://a", 1.0)}
    ex._check_setups = lambda inflight: checks.append((ex.clock.t, [f.job for f in inflight]))
    ex._requeue_stranded = lambda batch, inflight: None
    nothing = lambda futures: None  # noqa: E731

    def done_and_seen(futures):
        for f in futures:
            ex._setting_up[f.key] = ("tcp://a", 100.0)
        finish(0)(futures)

    wait, waits = scripted_wait(ex, [nothing, nothing, nothing, nothing, done_and_seen])
    monkeypatch.setattr(distributed, "wait", wait)
    ex._run(batch_of(1))
    assert checks == [(100.5, [[0]]), (101.5, [[0]])]
    assert ex._setting_up == {"other": ("tcp://a", 1.0)}  # the finished job's entry is dropped


def test_the_loop_starts_a_new_idle_period_after_jobs_ran(monkeypatch):
    """No worker at first (idle from None), then one runs job 0 and dies with it; with no worker
    again, the idle period starts afresh (None), not where the first one was."""
    ex = executor(monkeypatch, workers={}, retries=1)
    ex._client.workers = {}
    submitted, idles = [], []
    ex._client.on_submit = submit_recorder(ex, submitted)
    real = ex._no_workers

    def no_workers(idle):
        idles.append(idle)
        if len(idles) == 2:
            ex._client.workers = {"tcp://a": 1}
        if len(idles) == 4:
            ex._client.workers = {"tcp://a": 1}
        return real(idle)

    ex._no_workers = no_workers

    def dies(futures):
        for f in futures:
            f.status, f._exc = "error", KilledWorker("k", SimpleNamespace(address="tcp://a"), 0)
        ex._client.workers = {}

    wait, waits = scripted_wait(ex, [dies, finish(0)])
    monkeypatch.setattr(distributed, "wait", wait)
    batch = batch_of(1, retries=1)
    ex._run(batch)
    assert idles[0] is None and idles[1] == (100.0, 100.0, 0)
    assert idles[2] is None and len(idles) == 4 and idles[3] == (idles[3][0], idles[3][0], 0)
    assert submitted == [([0], "tcp://a"), ([0], "tcp://a")] and same_bits(batch.result()[1], np.zeros(1, np.int8))


def test_a_job_that_failed_for_good_says_how(monkeypatch):
    """No retries: an error and a worker's death, each in dask's words; after a failed job the
    workers are looked up again at once."""
    ex = executor(monkeypatch, workers={"tcp://a": 1})
    killed = KilledWorker("k", SimpleNamespace(address="tcp://a"), 0)
    outcomes = deque([Future("error", exc=ValueError("bad")), Future("error", exc=killed)])
    ex._client.on_submit = lambda fn, args, kwargs: outcomes.popleft()
    monkeypatch.setattr(distributed, "wait", lambda fs, timeout=None, return_when=None: SimpleNamespace(
        done={f for f in fs if f.status != "pending"}))
    batch = batch_of(2)
    ex._run(batch)
    assert batch.failures == {0: "dask job error: ValueError('bad')", 1: f"dask job error: {killed!r}"}
    assert (batch.counters.errors, batch.counters.worker_deaths) == (1, 1)
    assert [e for e in ex._client.log if e[0] == "nthreads"] == [("nthreads", 60.0)]  # before job 1, at once


def test_setups_that_all_finish_in_the_last_wait_before_the_limit_are_not_late(monkeypatch):
    """Both setups finish in one wait that ends as setup_limit runs out: every one is taken, no error."""
    ex = executor(monkeypatch, workers={"tcp://a": 1, "tcp://b": 1})
    ex.setup_limit = 1.0
    futures = {"tcp://a": Future("finished", "tcp://a"), "tcp://b": Future("finished", "tcp://b")}
    ex._client.on_submit = lambda fn, args, kwargs: futures[kwargs["workers"][0]]

    def wait(fs, timeout=None, return_when=None):
        ex.clock.t += timeout  # the limit's end
        return SimpleNamespace(done=set(fs))

    monkeypatch.setattr(distributed, "wait", wait)
    ex._setup_workers({"tcp://a": 1, "tcp://b": 1})
    assert ex._ready == {"tcp://a", "tcp://b"}
