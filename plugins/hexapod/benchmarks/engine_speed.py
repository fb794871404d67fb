"""Speed of the engines side by side, each at its faithful timestep, through qdframe's executors.

Prints walks/s of hexapod_walk (uniform random genomes, exact-inverse repertoire) on 1 worker and
on 2 workers (process executor, jobs of 2) for pybullet at 240 Hz and MuJoCo at 300 Hz (and 240 Hz),
the ratio to pybullet, then for MuJoCo: the share of a walk spent outside mj_step (the same number
of raw mj_step calls timed alone), and a walk stepped by mujoco.rollout (C-side stepping, one call
per walk, no early stop or contact counting; and one call for all walks) against the Python loop.
Every rate is the best of REPEATS timings (the machine is shared: the best is the least disturbed).
Usage: python engine_speed.py [n_walks]
"""

import os
import sys
import time

import numpy as np

from qdframe.executors import ProcessExecutor, SerialExecutor
from qdframe.task import TaskSpec
from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.engines.mujoco_engine import FAITHFUL_TIMESTEP, MujocoSimulator

CASES = [("pybullet", 1 / 240), ("mujoco", FAITHFUL_TIMESTEP), ("mujoco", 1 / 240)]
REPEATS = 3


def best(timed) -> float:
    """The shortest of REPEATS calls of timed(), s."""
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        timed()
        times.append(time.perf_counter() - t0)
    return min(times)


def rate(executor, spec: TaskSpec, genomes: np.ndarray) -> float:
    with executor:
        executor.start(spec)
        executor.evaluate(genomes[:4], np.zeros(4, dtype=np.uint64))  # warm up every worker
        return len(genomes) / best(lambda: executor.evaluate(genomes, np.zeros(len(genomes), dtype=np.uint64)))


def mujoco_breakdown(genomes: np.ndarray, dt: float) -> None:
    import mujoco
    import mujoco.rollout

    trajs = walk_trajectories(genomes, dt)
    sim = MujocoSimulator(timestep=dt)
    m, d = sim.model, sim.data
    steps = sum(sim.run(tr).steps + sim.settle_steps for tr in trajs)
    loop = best(lambda: [sim.run(tr) for tr in trajs])

    def raw_steps():
        for _ in range(steps):
            mujoco.mj_step(m, d)

    raw = best(raw_steps)
    print(f"mujoco {1 / dt:.0f} Hz: Simulator.run {len(trajs) / loop:.1f} walks/s; raw mj_step "
          f"{steps / raw:,.0f} steps/s; outside mj_step: {1 - raw / loop:.1%} of a walk")
    # the same walks (settle + trajectory) as open-loop controls stepped in C
    controls = np.concatenate([np.repeat(trajs[:, :1], sim.settle_steps, axis=1), trajs], axis=1)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_resetData(m, d)
    d.qpos[2] = sim.spawn_height
    mujoco.mj_getState(m, d, state, spec)
    initial = np.tile(state, (len(trajs), 1))
    for tr, init in zip(trajs, initial):  # joints at the controller's t = 0 pose
        init[1 + 7:1 + 7 + tr.shape[1]] = tr[0]
    one = best(lambda: [mujoco.rollout.rollout(m, d, initial[i:i + 1], controls[i:i + 1])
                        for i in range(len(trajs))])
    batch = best(lambda: mujoco.rollout.rollout(m, d, initial, controls))
    print(f"mujoco {1 / dt:.0f} Hz: rollout, one call per walk {len(trajs) / one:.1f} walks/s; one call "
          f"for all {len(trajs)} walks {len(trajs) / batch:.1f} walks/s (Python loop: {len(trajs) / loop:.1f})")
    sim.close()


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 60
    genomes = np.random.default_rng(0).random((n, 12))
    print(f"hexapod_walk, {n} random walks, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")
    print(f"{'engine':>9} {'timestep':>9} {'1 worker /s':>12} {'2 workers /s':>13} {'x pybullet (1 / 2)':>19}")
    base = None
    for engine, dt in CASES:
        spec = TaskSpec("hexapod_walk", {"engine": engine, "timestep": dt})
        one = rate(SerialExecutor(), spec, genomes)
        two = rate(ProcessExecutor(workers=2, chunk_size=2), spec, genomes)
        base = base or (one, two)
        print(f"{engine:>9} {1 / dt:>6.0f} Hz {one:>12.2f} {two:>13.2f} {one / base[0]:>10.1f} / "
              f"{two / base[1]:.1f}", flush=True)
    print(f"load average {os.getloadavg()[0]:.2f}")
    mujoco_breakdown(genomes, FAITHFUL_TIMESTEP)


if __name__ == "__main__":
    main()
