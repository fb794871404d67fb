"""The process pool (qdframe/executors/process.py) against oracles written here, kept fast.

Two kinds of tests. A few on a real pool of spawned workers running tests/support/qdtest_tasks.py's
``scripted`` task, which sleeps, raises, dies or hangs on purpose, individual by individual (its
genome is (x, action, sleep, turns); fitness -x^2 and descriptors (x, (seed mod 1000) / 1000) on
exact binary fractions, so every value is known here): result order, the seeds each genome is
sent with, chunking, a worker that dies, a worker past its deadline, clean shutdown. And the
pool's bookkeeping driven in this process with stand-in workers, a stand-in clock and a stand-in
``multiprocessing.connection.wait`` (what each call is given is written here): which worker gets a
job, the deadline it gets, what is done with each message, death and timeout, and close's grace.
The worker loop itself (``_worker_main``) is run here too, on a pipe filled beforehand.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import socket
import time
from collections import deque
from types import SimpleNamespace

import numpy as np
import pytest
from qdtest_tasks import ALWAYS, DIE, HANG, OK, RAISE, UNSENDABLE

from qdframe.executors import ProcessExecutor, Status
from qdframe.executors import process as proc
from qdframe.executors.base import Batch, Counters, Failure
from qdframe.task import Evaluation, TaskSpec

COUNTER_NAMES = ["evaluated", "ok", "invalid", "failed", "retried", "errors", "non_finite", "timeouts",
                 "worker_deaths"]


def counters(**given) -> dict:
    return {k: given.get(k, 0) for k in COUNTER_NAMES}


def scripted(log_dir, **params) -> TaskSpec:
    return TaskSpec("scripted", {"log_dir": str(log_dir), **params}, ("qdtest_tasks",))


def population(n: int, base: int, **misbehaving) -> tuple[np.ndarray, np.ndarray]:
    """n individuals, x_i = (i - 8) / 16, seeds base + i; misbehaving i<index>=(action, sleep, turns)."""
    g = np.zeros((n, 4))
    g[:, 0] = (np.arange(n) - 8) / 16
    for name, (action, sleep, turns) in misbehaving.items():
        g[int(name[1:]), 1:] = action, sleep, turns
    return g, np.arange(base, base + n, dtype=np.uint64)


def fitness_of(n: int) -> np.ndarray:
    return np.array([-(((i - 8) / 16) ** 2) for i in range(n)])


def descriptors_of(n: int, base: int) -> np.ndarray:
    return np.array([[(i - 8) / 16, ((base + i) % 1000) / 1000] for i in range(n)])


def log_lines(log_dir) -> list[tuple[str, int, tuple[int, ...]]]:
    path = log_dir / "calls.log"
    out = []
    for line in path.read_text().splitlines() if path.exists() else []:
        kind, pid, *rest = line.split()
        out.append((kind, int(pid), tuple(int(s) for s in rest[0].split(",")) if rest else ()))
    return out


def evals_of(log_dir, seeds) -> list[tuple[int, tuple[int, ...]]]:
    """(pid, seeds) of the evaluations of these seeds, in the order they started."""
    mine = {int(s) for s in seeds}
    return [(pid, s) for kind, pid, s in log_lines(log_dir) if kind == "eval" and set(s) <= mine]


def attempts(log_dir, seeds) -> list[int]:
    return [os.path.getsize(p) if (p := log_dir / f"attempts-{int(s)}").exists() else 0 for s in seeds]


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def workers_alive() -> list[int]:
    return [p.pid for p in multiprocessing.active_children() if p.name == "qdframe-worker"]


# -- a real pool, shared by the tests below (each uses its own seeds) ---------------------------------


@pytest.fixture(scope="module")
def pool(tmp_path_factory):
    log_dir = tmp_path_factory.mktemp("process-pool")
    ex = ProcessExecutor(workers=2, retries=0)
    ex.start(scripted(log_dir))
    ex.log_dir = log_dir
    yield ex
    ex.close()


@pytest.fixture
def options(pool):
    """The shared pool, its chunk size, timeout and retries set back after the test."""
    yield pool
    pool.chunk_size, pool.timeout, pool.retries = None, None, 0


def test_results_land_on_their_genomes_whatever_order_jobs_finish(options):
    """Jobs of 2; the first ones sleep longest so they finish last. Each genome gets its own
    fitness, descriptors and seed back; each job is sent exactly its chunk's seeds; both workers
    take part; nothing is retried."""
    ex = options
    ex.chunk_size = 2
    base = 2000
    genomes, seeds = population(8, base, i0=(OK, 0.4, 0), i2=(OK, 0.2, 0))
    pids = ex.pids
    ev, status = ex.evaluate(genomes, seeds)
    assert same_bits(status, np.zeros(8, np.int8))
    assert same_bits(ev.fitness, fitness_of(8))
    assert same_bits(ev.descriptors, descriptors_of(8, base))
    assert same_bits(ev.extras["seed"], seeds) and same_bits(ev.extras["twice"], 2 * genomes[:, 0])
    assert same_bits(ev.extras["pair"], np.column_stack([genomes[:, 0], -genomes[:, 0]]))
    assert set(ev.extras["pid"]) == set(pids) and ex.pids == pids
    evals = evals_of(ex.log_dir, seeds)
    assert sorted(s for _, s in evals) == [(2000, 2001), (2002, 2003), (2004, 2005), (2006, 2007)]
    assert {pid for pid, _ in evals} == set(pids)
    assert attempts(ex.log_dir, seeds) == [1] * 8
    assert ex.last_failures == {}


def test_default_chunk_is_about_four_jobs_per_worker(options):
    """No chunk size: ceil(n / (4 x 2 workers)) individuals a job: 3 for 17, 1 for 3."""
    ex = options
    g17, s17 = population(17, 2100)
    g3, s3 = population(3, 2200)
    before = ex.counters.as_dict()
    ev, status = ex.evaluate(g17, s17)
    assert same_bits(ev.fitness, fitness_of(17)) and same_bits(status, np.zeros(17, np.int8))
    ex.evaluate(g3, s3)
    assert sorted(s for _, s in evals_of(ex.log_dir, s17)) == [
        (2100, 2101, 2102), (2103, 2104, 2105), (2106, 2107, 2108), (2109, 2110, 2111), (2112, 2113, 2114),
        (2115, 2116)]
    assert sorted(s for _, s in evals_of(ex.log_dir, s3)) == [(2200,), (2201,), (2202,)]
    after = ex.counters.as_dict()
    assert after["evaluated"] - before["evaluated"] == 20 and after["ok"] - before["ok"] == 20


def test_a_worker_that_dies_is_replaced_and_its_jobs_retried_alone(options):
    """Jobs of 2, no retries: (0, 1) dies on 1's first attempt: both alone, both fine (a failed
    job of several charges no one); (2, 3) dies on 3 every time: 2 alone fine, 3 alone dies and
    is FAILED, its message naming the dead worker and exit code 3. Three deaths, three
    replacements; the other results are the formula."""
    ex = options
    ex.chunk_size = 2
    base = 2300
    genomes, seeds = population(6, base, i1=(DIE, 0, 1), i3=(DIE, 0, ALWAYS))
    before = ex.counters.as_dict()
    ev, status = ex.evaluate(genomes, seeds)
    assert same_bits(status, np.array([0, 0, 0, 2, 0, 0], np.int8))
    assert same_bits(np.delete(ev.fitness, 3), np.delete(fitness_of(6), 3)) and np.isnan(ev.fitness[3])
    assert np.isnan(ev.descriptors[3]).all() and not ev.valid[3]
    assert attempts(ex.log_dir, seeds) == [2, 2, 2, 2, 1, 1]
    evals = dict((s, pid) for pid, s in evals_of(ex.log_dir, seeds))
    dead = {evals[(2300, 2301)], evals[(2302, 2303)], evals[(2303,)]}
    assert len(dead) == 3 and ex.last_failures == {3: f"worker {evals[(2303,)]} died (exit code 3)"}
    delta = {k: v - before[k] for k, v in ex.counters.as_dict().items()}
    assert delta == counters(evaluated=6, ok=5, failed=1, retried=4, worker_deaths=3)
    ev2, status2 = ex.evaluate(*population(4, 2350))  # the replaced pool goes on
    assert same_bits(status2, np.zeros(4, np.int8)) and not set(ev2.extras["pid"]) & dead
    assert len(ex.pids) == 2 and not set(ex.pids) & dead


def test_a_worker_past_its_deadline_is_killed_and_the_job_failed_as_a_timeout(options):
    """Timeout 0.75 s an individual, jobs of 2, no retries: the job (0, 1) with 1 hanging is
    killed after 1.5 s, both retried alone, 0 fine, 1 killed after 0.75 s, FAILED as a timeout;
    the other job's slow individual (0.2 s of its 1.5 s) is not killed."""
    ex = options
    ex.chunk_size, ex.timeout = 2, 0.75
    base = 2400
    genomes, seeds = population(4, base, i1=(HANG, 0, ALWAYS), i2=(OK, 0.2, 0))
    before = ex.counters.as_dict()
    ev, status = ex.evaluate(genomes, seeds)
    assert same_bits(status, np.array([0, 2, 0, 0], np.int8))
    assert same_bits(np.delete(ev.fitness, 1), np.delete(fitness_of(4), 1))
    evals = dict((s, pid) for pid, s in evals_of(ex.log_dir, seeds))
    assert ex.last_failures == {1: f"worker {evals[(2401,)]} killed after 0.75 s"}
    assert attempts(ex.log_dir, seeds) == [2, 2, 1, 1]
    delta = {k: v - before[k] for k, v in ex.counters.as_dict().items()}
    assert delta == counters(evaluated=4, ok=3, failed=1, retried=2, timeouts=2)
    assert evals[(2400, 2401)] not in ex.pids and evals[(2401,)] not in ex.pids


def test_results_that_cannot_be_sent_are_errors_and_the_worker_lives(options):
    ex = options
    ex.chunk_size = 1
    genomes, seeds = population(2, 2500, i1=(UNSENDABLE, 0, ALWAYS))
    before = ex.counters.as_dict()
    ev, status = ex.evaluate(genomes, seeds)
    assert same_bits(status, np.array([0, 2], np.int8))
    delta = {k: v - before[k] for k, v in ex.counters.as_dict().items()}
    assert delta == counters(evaluated=2, ok=1, failed=1, errors=1)  # no death
    assert ex.last_failures[1].startswith("cannot send the result back:\nTraceback (most recent call last):")


def test_a_worker_killed_between_batches_is_replaced_and_counted(options):
    ex = options
    for w in ex._pool:  # replacements from the tests before: their setup done (a death during setup ends the batch)
        if not w.ready:
            assert w.conn.poll(60)
            w.handshake(w.conn.recv())
    victim = ex.pids[0]
    os.kill(victim, signal.SIGKILL)
    deadline = time.monotonic() + 30
    while victim in workers_alive() and time.monotonic() < deadline:
        time.sleep(0.02)  # active_children() reaps it once it is gone
    before = ex.counters.worker_deaths
    ev, status = ex.evaluate(*population(4, 2600))
    assert same_bits(status, np.zeros(4, np.int8)) and same_bits(ev.fitness, fitness_of(4))
    assert ex.counters.worker_deaths == before + 1 and victim not in ex.pids and len(ex.pids) == 2


# -- a pool of its own: setup, shutdown, the worker object ----------------------------------------


def test_close_ends_every_worker_cleanly_and_closes_its_task(tmp_path):
    """close() asks the worker to stop: it closes its task and exits 0 (not killed). (Each of
    several workers: the stand-in test of close below.)"""
    ex = ProcessExecutor(workers=1)
    ex.start(scripted(tmp_path))
    processes = [w.process for w in ex._pool]
    pids = ex.pids
    assert [p.pid for p in processes] == pids and all(p.daemon for p in processes)
    assert [p.name for p in processes] == ["qdframe-worker"]
    ex.close()
    assert [p.exitcode for p in processes] == [0]
    assert sorted(pid for kind, pid, _ in log_lines(tmp_path) if kind == "close") == sorted(pids)
    assert ex._pool == [] and ex.pids == []
    ex.close()  # twice: nothing more


def test_a_setup_that_ends_its_process_fails_start_with_the_exit_code(tmp_path):
    ex = ProcessExecutor(workers=1)
    others = set(workers_alive())  # the shared pool's
    with pytest.raises(RuntimeError) as info:
        ex.start(scripted(tmp_path, setups_ok=0))
    assert str(info.value) == "a worker process died during task setup (exit code 4)"
    assert info.value.__cause__ is None and info.value.__suppress_context__
    assert ex._pool == [] and set(workers_alive()) <= others


def test_a_worker_objects_pipe_ends_with_its_process(tmp_path):
    """The parent keeps no copy of the worker's end of the pipe: the worker's death is the end of
    the pipe. kill() ends the process and closes the parent's end."""
    w = proc._Worker(multiprocessing.get_context("spawn"), scripted(tmp_path))
    try:
        assert w.conn.poll(60)
        message = w.conn.recv()
        assert message == ("ready", w.process.pid)
        assert (w.ready, w.pid, w.job, w.deadline) == (False, None, None, None)  # handshake is the caller's
        w.handshake(message)
        assert (w.ready, w.pid) == (True, w.process.pid)
        os.kill(w.process.pid, signal.SIGKILL)
        assert w.conn.poll(30)  # end of file, not a message
        with pytest.raises(EOFError):
            w.conn.recv()
    finally:
        w.kill()
    assert w.process.exitcode == -signal.SIGKILL and w.conn.closed and not w.process.is_alive()


# -- the worker loop, run in this process on a pipe filled beforehand -----------------------------


def run_worker_loop(spec, jobs, end_of_file=False):
    """Run _worker_main here on a pipe holding ``jobs`` then None (or, end_of_file, the end of
    what this side writes); the worker's messages and the SIGINT handler it left."""
    parent, child = multiprocessing.Pipe()  # a socket pair on POSIX
    for job in jobs:
        parent.send(job)
    if end_of_file:
        socket.socket(fileno=os.dup(parent.fileno())).shutdown(socket.SHUT_WR)
    else:
        parent.send(None)
    previous = signal.getsignal(signal.SIGINT)
    try:
        proc._worker_main(child, spec)
        handler = signal.getsignal(signal.SIGINT)
    finally:
        signal.signal(signal.SIGINT, previous)
    out = []
    while parent.poll(0):
        out.append(parent.recv())
    return out, handler


def test_worker_loop_sets_up_says_ready_answers_each_job_and_closes(tmp_path):
    genomes, seeds = population(3, 2700, i2=(RAISE, 0, ALWAYS))
    messages, handler = run_worker_loop(scripted(tmp_path), [(genomes[:2], seeds[:2]), (genomes[2:], seeds[2:])])
    assert handler == signal.SIG_IGN  # Ctrl-C is the parent's business
    assert messages[0] == ("ready", os.getpid()) and len(messages) == 3
    ev = messages[1]
    assert isinstance(ev, Evaluation) and same_bits(ev.fitness, fitness_of(2))
    assert same_bits(ev.extras["seed"], seeds[:2])
    failure = messages[2]
    assert isinstance(failure, Failure) and failure.kind == "error"
    assert failure.message.rstrip().endswith("RuntimeError: scripted failure for seed 2702")
    assert [k for k, _, _ in log_lines(tmp_path)] == ["setup", "eval", "eval", "close"]


def test_worker_loop_sends_an_error_for_a_result_that_cannot_be_pickled(tmp_path):
    genomes, seeds = population(2, 2750, i1=(UNSENDABLE, 0, ALWAYS))
    messages, _ = run_worker_loop(scripted(tmp_path), [(genomes, seeds), (genomes[:1], seeds[:1])])
    assert messages[0] == ("ready", os.getpid()) and len(messages) == 3
    assert isinstance(messages[1], Failure) and messages[1].kind == "error"
    assert messages[1].message.startswith("cannot send the result back:\nTraceback (most recent call last):")
    assert same_bits(messages[2].fitness, fitness_of(1))  # the loop goes on


def test_worker_loop_ends_at_end_of_file_and_still_closes_its_task(tmp_path):
    genomes, seeds = population(1, 2780)
    messages, _ = run_worker_loop(scripted(tmp_path), [(genomes, seeds)], end_of_file=True)
    assert messages[0] == ("ready", os.getpid()) and len(messages) == 2
    assert same_bits(messages[1].fitness, fitness_of(1))
    assert [k for k, _, _ in log_lines(tmp_path)] == ["setup", "eval", "close"]


def test_worker_loop_reports_a_failed_setup_and_builds_nothing_more(tmp_path):
    parent, child = multiprocessing.Pipe()
    previous = signal.getsignal(signal.SIGINT)
    try:
        proc._worker_main(child, scripted(tmp_path, setups_ok=0, setup_raises=True))
    finally:
        signal.signal(signal.SIGINT, previous)
    kind, text = parent.recv()
    assert kind == "setup-error" and text.startswith("Traceback (most recent call last):")
    assert text.rstrip().endswith("RuntimeError: scripted setup failure")
    assert not parent.poll(0)  # no "ready", and it did not wait for jobs
    assert [k for k, _, _ in log_lines(tmp_path)] == ["setup"]  # no close of a task never set up


# -- the pool's bookkeeping, with stand-in workers, clock and wait --------------------------------

RealWorker = proc._Worker


class FakeProcess:
    def __init__(self, alive=True, exitcode=None, ends_on_join=False):
        self.sentinel = object()
        self.alive, self.exitcode, self.ends_on_join = alive, exitcode, ends_on_join
        self.joins: list = []
        self.kills = 0

    def is_alive(self):
        return self.alive

    def join(self, timeout=None):
        self.joins.append(timeout)
        if self.ends_on_join:
            self.alive = False

    def kill(self):
        self.kills += 1
        self.alive = False
        self.exitcode = -9 if self.exitcode is None else self.exitcode


class FakeConn:
    def __init__(self, *incoming, send_fails=False):
        self.incoming, self.send_fails = deque(incoming), send_fails
        self.sent: list = []
        self.closed = False

    def send(self, obj):
        if self.send_fails:
            raise OSError("broken pipe")
        self.sent.append(obj)

    def recv(self):
        item = self.incoming.popleft()
        if isinstance(item, BaseException):
            raise item
        return item

    def close(self):
        self.closed = True


class FakeWorker(RealWorker):
    """A _Worker without a process: the real kill() and handshake() on stand-ins."""

    def __init__(self, pid=11, ready=True, job=None, deadline=None, conn=None, process=None):
        self.conn, self.process = conn or FakeConn(), process or FakeProcess()
        self.ready, self.pid, self.job, self.deadline = ready, pid, job, deadline


class Rig:
    """A ProcessExecutor whose pool, clock, wait and new workers are stand-ins."""

    def __init__(self, monkeypatch, pool, clock=(5.0,), ready=(), timeout=None, retries=0, n=4):
        self.ex = ProcessExecutor(workers=len(pool), timeout=timeout, retries=retries)
        self.ex._pool, self.ex._ctx, self.ex._spec = list(pool), "CTX", "SPEC"
        self.times = deque(clock)
        self.waits: list = []
        self.ready = ready
        self.made: list = []
        monkeypatch.setattr(proc, "time", SimpleNamespace(monotonic=self.now))
        monkeypatch.setattr(proc, "wait", self.wait)
        monkeypatch.setattr(proc, "_Worker", self.new_worker)
        g = np.zeros((n, 4))
        g[:, 0] = np.arange(n) / 4
        self.batch = Batch(g, np.arange(100, 100 + n, dtype=np.uint64), 1, retries, timeout, 2, {},
                           self.ex.counters)
        self.batch.pending.clear()

    def now(self):
        return self.times.popleft() if len(self.times) > 1 else self.times[0]

    def wait(self, objects, timeout):
        self.waits.append((list(objects), timeout))
        return [o for w in self.ready for o in (w,)]

    def new_worker(self, ctx, spec):
        w = FakeWorker(pid=None, ready=False)
        self.made.append((ctx, spec, w))
        return w


def result_of(*indices) -> Evaluation:
    x = np.array(indices) / 4
    return Evaluation(-x ** 2, np.column_stack([x, x]))


def test_wait_is_given_every_pipe_and_process_and_the_nearest_deadline(monkeypatch):
    a, b, c = FakeWorker(1, job=np.array([0]), deadline=10.0), FakeWorker(2, job=np.array([1]), deadline=7.5), FakeWorker(3)
    rig = Rig(monkeypatch, [a, b, c], clock=(5.0,))
    rig.ex._wait(rig.batch)
    assert rig.waits == [([a.conn, b.conn, c.conn, a.process.sentinel, b.process.sentinel, c.process.sentinel], 2.5)]
    assert rig.ex._pool == [a, b, c] and not rig.made and a.job.tolist() == [0] and b.job.tolist() == [1]
    rig.ex._pool = [c]
    rig.ex._wait(rig.batch)
    assert rig.waits[-1][1] is None  # no deadline: wait for ever


def test_a_deadline_reached_kills_that_worker_only_and_fails_its_job_as_a_timeout(monkeypatch):
    """Timeout 0.25 s an individual: a job of 2 at its deadline (5.0 at 5.0) is killed after 0.5 s;
    one whose deadline is a hair later is not; wait is not given a negative timeout."""
    later = FakeWorker(1, job=np.array([2]), deadline=5.001)
    due = FakeWorker(2, job=np.array([0, 1]), deadline=4.0)
    rig = Rig(monkeypatch, [later, due], clock=(5.0,), timeout=0.25)
    rig.ex._wait(rig.batch)
    assert rig.waits[0][1] == 0.0
    assert due.process.kills == 1 and due.conn.closed and later.process.kills == 0
    assert rig.ex._pool[0] is later and rig.ex._pool[1] is rig.made[0][2] and rig.made[0][:2] == ("CTX", "SPEC")
    assert rig.batch.failures == {0: "worker 2 killed after 0.5 s", 1: "worker 2 killed after 0.5 s"}
    assert [j.tolist() for j in rig.batch.pending] == [[0], [1]] and rig.ex.counters.timeouts == 1
    assert later.job.tolist() == [2] and later.deadline == 5.001
    exact = FakeWorker(3, job=np.array([3]), deadline=6.0)
    rig.ex._pool = [exact]
    rig.times = deque([6.0])
    rig.ex._wait(rig.batch)
    assert exact.process.kills == 1 and rig.batch.failures[3] == "worker 3 killed after 0.25 s"


def test_each_message_is_handled_by_its_own_worker_in_one_wait(monkeypatch):
    """In one wait: a result is settled on its job; a replacement's first message is its
    handshake; a result that cannot be unpickled fails its job as an error, worker kept."""
    done = FakeWorker(1, job=np.array([1, 3]), deadline=9.0, conn=FakeConn(result_of(1, 3)))
    fresh = FakeWorker(None, ready=False, conn=FakeConn(("ready", 4242)))
    garbled = FakeWorker(2, job=np.array([0]), deadline=9.0, conn=FakeConn(ValueError("bad pickle")))
    last = FakeWorker(3, job=np.array([2]), conn=FakeConn(result_of(2)))
    rig = Rig(monkeypatch, [garbled, done, fresh, last], clock=(5.0,))
    rig.ready = [garbled.conn, done.conn, fresh.conn, last.conn]
    rig.ex._wait(rig.batch)
    assert rig.ex._pool == [garbled, done, fresh, last] and not rig.made
    assert all(w.process.kills == 0 for w in rig.ex._pool)
    assert (fresh.ready, fresh.pid, fresh.job) == (True, 4242, None)
    for w in (done, garbled, last):
        assert (w.job, w.deadline) == (None, None)
    assert same_bits(rig.batch.status, np.array([2, 0, 0, 0], np.int8))
    assert same_bits(rig.batch.fitness[1:], -(np.array([1, 2, 3]) / 4) ** 2)
    assert rig.batch.failures == {0: "cannot read the result: ValueError('bad pickle')"}
    assert rig.ex.counters.errors == 1 and list(rig.batch.pending) == []


def test_a_setup_error_in_a_replacement_is_raised(monkeypatch):
    fresh = FakeWorker(None, ready=False, conn=FakeConn(("setup-error", "Traceback: boom")))
    rig = Rig(monkeypatch, [fresh])
    rig.ready = [fresh.conn]
    with pytest.raises(RuntimeError) as info:
        rig.ex._wait(rig.batch)
    assert str(info.value) == "task setup failed in a worker process:\nTraceback: boom"


@pytest.mark.parametrize("error", [EOFError(), OSError("reset")])
def test_a_pipe_that_closes_mid_job_is_a_death_of_that_job(monkeypatch, error):
    """The worker is given a second to end, killed, its job failed as a death (a job of 2:
    both queued alone, no one charged), and a new worker takes its place."""
    other = FakeWorker(1, job=np.array([3]), deadline=9.0)
    dying = FakeWorker(7, job=np.array([0, 2]), deadline=9.0, conn=FakeConn(error),
                       process=FakeProcess(exitcode=3, ends_on_join=True))
    rig = Rig(monkeypatch, [other, dying])
    rig.ready = [dying.conn]
    rig.ex._wait(rig.batch)
    assert dying.process.joins[0] == 1.0 and dying.process.kills == 1 and dying.conn.closed
    assert rig.batch.failures == {0: "worker 7 died (exit code 3)", 2: "worker 7 died (exit code 3)"}
    assert [j.tolist() for j in rig.batch.pending] == [[0], [2]] and rig.batch.attempts.tolist() == [0] * 4
    assert rig.ex.counters.worker_deaths == 1 and rig.ex.counters.retried == 2
    assert rig.ex._pool[0] is other and rig.ex._pool[1] is rig.made[0][2] and len(rig.made) == 1
    assert rig.made[0][:2] == ("CTX", "SPEC")  # the pool's context and task
    assert other.job.tolist() == [3] and other.process.kills == 0


def test_a_worker_whose_pipe_closed_but_which_lingers_is_killed_as_dead(monkeypatch):
    """The pipe ends but the process is still there a second later (no sentinel yet): it is
    killed, and its job fails as a death all the same."""
    lingering = FakeWorker(7, job=np.array([1]), deadline=9.0, conn=FakeConn(EOFError()))
    rig = Rig(monkeypatch, [lingering], retries=1)
    rig.ready = [lingering.conn]
    rig.ex._wait(rig.batch)
    assert lingering.process.joins[0] == 1.0 and lingering.process.kills == 1
    assert rig.batch.failures == {1: "worker 7 died (exit code -9)"} and rig.ex.counters.worker_deaths == 1
    assert [j.tolist() for j in rig.batch.pending] == [[1]] and rig.ex._pool == [rig.made[0][2]]


def test_a_worker_that_died_without_a_job_is_counted_and_replaced(monkeypatch):
    """Seen by its sentinel, or found not alive: a death counted, nothing settled."""
    by_sentinel = FakeWorker(5, process=FakeProcess(alive=False, exitcode=-9))
    found_dead = FakeWorker(6, process=FakeProcess(alive=False, exitcode=1))
    fine = FakeWorker(8)
    rig = Rig(monkeypatch, [by_sentinel, fine, found_dead])
    rig.ready = [by_sentinel.process.sentinel]
    rig.ex._wait(rig.batch)
    assert rig.ex.counters.worker_deaths == 2 and rig.batch.failures == {} and list(rig.batch.pending) == []
    assert [w for _, _, w in rig.made] == [rig.ex._pool[0], rig.ex._pool[2]] and rig.ex._pool[1] is fine
    assert by_sentinel.process.kills == 1 and found_dead.process.kills == 1 and fine.process.kills == 0


def test_a_death_seen_by_the_sentinel_fails_the_job_it_had(monkeypatch):
    w = FakeWorker(9, job=np.array([1]), deadline=50.0, process=FakeProcess(alive=False, exitcode=3))
    rig = Rig(monkeypatch, [w], retries=1)
    rig.ready = [w.process.sentinel]
    rig.ex._wait(rig.batch)
    assert rig.batch.failures == {1: "worker 9 died (exit code 3)"} and rig.batch.attempts.tolist() == [0, 1, 0, 0]
    assert [j.tolist() for j in rig.batch.pending] == [[1]] and rig.ex.counters.worker_deaths == 1


def test_a_replacement_that_dies_before_it_is_ready_ends_the_batch(monkeypatch):
    w = FakeWorker(None, ready=False, process=FakeProcess(alive=False, exitcode=4))
    rig = Rig(monkeypatch, [w])
    rig.ready = [w.process.sentinel]
    with pytest.raises(RuntimeError) as info:
        rig.ex._wait(rig.batch)
    assert str(info.value) == "a replacement worker died during task setup (exit code 4)"


def test_send_gives_the_job_its_genomes_seeds_and_deadline(monkeypatch):
    """Timeout 0.5 s an individual: a job of 2 sent at 5.0 is due at 6.0; each genome goes with
    its own seed; a pipe that breaks on send leaves the job with the worker (its death is seen
    in wait)."""
    w = FakeWorker(1)
    rig = Rig(monkeypatch, [w], clock=(5.0,), timeout=0.5)
    rig.ex._send(w, rig.batch, np.array([3, 1]))
    (genomes, seeds), = w.conn.sent
    assert same_bits(genomes, rig.batch.genomes[[3, 1]]) and same_bits(seeds, np.array([103, 101], np.uint64))
    assert w.job.tolist() == [3, 1] and w.deadline == 6.0
    broken = FakeWorker(2, conn=FakeConn(send_fails=True))
    rig.batch.timeout = None
    rig.ex._send(broken, rig.batch, np.array([0]))
    assert broken.job.tolist() == [0] and broken.deadline is None


def test_run_gives_jobs_only_to_idle_ready_live_workers_until_all_are_settled(monkeypatch):
    idle, setting_up, dead = FakeWorker(1), FakeWorker(None, ready=False), FakeWorker(3, process=FakeProcess(alive=False))
    busy = FakeWorker(4, job=np.array([3]))
    rig = Rig(monkeypatch, [idle, setting_up, dead, busy])
    rig.batch.pending.extend([np.array([0]), np.array([1]), np.array([2])])
    rounds = []

    def wait(batch):
        rounds.append({w.pid: None if w.job is None else w.job.tolist() for w in rig.ex._pool})
        for w in rig.ex._pool:
            if w.job is not None:
                job, w.job = w.job, None
                batch.settle(job, result_of(*job))

    rig.ex._wait = wait
    rig.ex._run(rig.batch)
    assert rounds == [{1: [0], None: None, 3: None, 4: [3]}, {1: [1], None: None, 3: None, 4: [2]}]
    assert [s[1].tolist() for s in idle.conn.sent] == [[100], [101]] and [s[1].tolist() for s in busy.conn.sent] == [[102]]
    assert setting_up.conn.sent == [] and dead.conn.sent == []
    assert same_bits(rig.batch.status, np.zeros(4, np.int8))
    rounds.clear()
    busy.job = np.array([1])
    rig.ex._run(rig.batch)  # nothing pending, one job in flight: waited for
    assert rounds == [{1: None, None: None, 3: None, 4: [1]}]


def test_close_asks_each_worker_to_stop_and_kills_it_after_a_five_second_grace(monkeypatch):
    """close at 100.0: the grace ends at 105.0; the first worker is joined for 4 s (at 101.0) and
    still runs: killed; the second is joined for 0 s (at 107.0), and had stopped."""
    stuck = FakeWorker(1, conn=FakeConn(send_fails=True))
    stops = FakeWorker(2, process=FakeProcess(ends_on_join=True))
    rig = Rig(monkeypatch, [stuck, stops], clock=(100.0, 101.0, 107.0))
    rig.ex._close()
    assert stops.conn.sent == [None]
    assert stuck.process.joins == [4.0, None] and stuck.process.kills == 1
    assert stops.process.joins == [0.0] and stops.process.kills == 0
    assert stuck.conn.closed and stops.conn.closed and rig.ex._pool == []


def test_options_defaults_and_pids():
    ex = ProcessExecutor()
    assert (ex.chunk_size, ex.timeout, ex.retries, ex.start_method) == (None, None, 2, "spawn")
    assert ex.workers == (os.cpu_count() or 1) and ex.pids == [] and ex._pool == []
    assert ProcessExecutor(workers=1).workers == 1
    ex._pool = [FakeWorker(5), FakeWorker(None, ready=False)]
    assert ex.pids == [5, None]
    ex = ProcessExecutor(workers=2, chunk_size=3, timeout=0.5, retries=0)
    assert (ex.workers, ex.chunk_size, ex.timeout, ex.retries) == (2, 3, 0.5, 0)
    with pytest.raises(ValueError) as info:
        ProcessExecutor(workers=-1)
    assert str(info.value) == "workers must be >= 1, got -1"


def test_one_worker_when_the_number_of_cores_is_unknown(monkeypatch):
    monkeypatch.setattr(proc.os, "cpu_count", lambda: None)
    assert ProcessExecutor().workers == 1 and ProcessExecutor(workers=3).workers == 3


@pytest.mark.parametrize("method", ["spawn", "forkserver"])
def test_start_makes_the_workers_in_the_chosen_context_and_replacements_the_same(monkeypatch, method):
    """start builds one worker per slot with the start method's context and the task, waits for
    each one's handshake; a replacement gets the same context and task."""
    made = []

    def new_worker(ctx, spec):
        w = FakeWorker(pid=None, ready=False, conn=FakeConn(("ready", 500 + len(made))))
        made.append((ctx, spec, w))
        return w

    monkeypatch.setattr(proc, "_Worker", new_worker)
    ex = ProcessExecutor(workers=2, start_method=method, timeout=1.0, retries=0)
    spec = TaskSpec("sphere", {}, ())
    ex._start(spec)
    context = multiprocessing.get_context(method)
    assert [(c, s) for c, s, _ in made] == [(context, spec)] * 2 and ex.pids == [500, 501]
    dead = ex._pool[1]
    dead.process.alive = False
    monkeypatch.setattr(proc, "wait", lambda objects, timeout: [dead.process.sentinel])
    batch = Batch(np.zeros((1, 2)), np.zeros(1, np.uint64), 1, 0, None, 2, {}, ex.counters)
    ex._wait(batch)
    assert made[2][:2] == (context, spec) and ex._pool[1] is made[2][2] and ex.counters.worker_deaths == 1
