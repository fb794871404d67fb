"""Agreement between the engines on the same controllers: pybullet at 240 Hz, MuJoCo at its faithful
1/300 s (engines.mujoco_engine.FAITHFUL_TIMESTEP).

Prints the straight walks of both engines (strides forward and reversed), then for n uniform random
layer-2 genomes and n uniform random baseline genomes: the distribution of the final-point
differences (median, p90, max), the median yaw difference, validity agreement, Spearman rank
agreement of the travelled distance, and the reached region (x, y ranges, cells of the 100 x 100
grid each engine fills, and the cells both fill); last, box contact onsets (trips and other
onsets of the planning robot, world.HexapodRobot) on a patch of low boxes at swing heights x = 0
and 0.4. Usage: python engine_agreement.py [n]
"""

import sys

import numpy as np
from scipy.stats import spearmanr

from qdframe_hexapod.engines.mujoco_engine import FAITHFUL_TIMESTEP
from qdframe_hexapod.tasks import HexapodSingleLayerTask, HexapodWalkTask
from qdframe_hexapod.world import HexapodRobot

ENGINES = {"pybullet": 1 / 240, "mujoco": FAITHFUL_TIMESTEP}
LOW, HIGH, SHAPE = np.array([-1.25, -0.8]), np.array([1.25, 0.8]), np.array([100, 100])


def evaluate(cls, genomes: np.ndarray) -> dict:
    out = {}
    for engine, dt in ENGINES.items():
        task = cls(engine=engine, timestep=dt)
        try:
            ev = task.evaluate(genomes)
        finally:
            task.close()
        out[engine] = (ev.descriptors, ev.extras["yaw"], ev.valid)
    return out


def cells(points: np.ndarray) -> set:
    idx = np.clip(((points - LOW) / (HIGH - LOW) * SHAPE).astype(int), 0, SHAPE - 1)
    return set(map(tuple, idx.tolist()))


def report(label: str, out: dict) -> None:
    (a, ya, va), (b, yb, vb) = out["pybullet"], out["mujoco"]
    both = va & vb
    d = np.hypot(*(a[both] - b[both]).T)
    yaw = np.abs(np.angle(np.exp(1j * (ya[both] - yb[both]))))
    rho = spearmanr(np.hypot(*a[both].T), np.hypot(*b[both].T)).statistic
    print(f"{label}: {len(a)} controllers, valid pybullet {va.mean():.3f} mujoco {vb.mean():.3f} "
          f"agree {np.mean(va == vb):.3f}")
    print(f"  final-point difference median {np.median(d):.4f} m, p90 {np.percentile(d, 90):.4f} m, "
          f"max {d.max():.4f} m; median travel pybullet {np.median(np.hypot(*a[both].T)):.4f} m, "
          f"mujoco {np.median(np.hypot(*b[both].T)):.4f} m; median yaw difference {np.median(yaw):.4f} rad; "
          f"Spearman (distance) {rho:.3f}")
    for engine, (p, _, v) in out.items():
        print(f"  {engine:8s} x {p[v, 0].min():+.3f} .. {p[v, 0].max():+.3f} m, y {p[v, 1].min():+.3f} .. "
              f"{p[v, 1].max():+.3f} m, cells {len(cells(p[v]))}")
    print(f"  cells filled by both: {len(cells(a[va]) & cells(b[vb]))}")


def terrain(height: tuple[float, float], spacing: float = 0.1, fill: float = 0.8, seed: int = 1) -> list:
    """Boxes ((centre), (half extents)) on a jittered grid around the origin, the planning arenas' rule."""
    rng = np.random.default_rng(seed)
    boxes = []
    for x in np.arange(-1.15, 1.2, spacing):
        for y in np.arange(-0.75, 0.8, spacing):
            if rng.random() < fill:
                side = rng.uniform(0.03, 0.07, size=2)
                h = rng.uniform(*height)
                jitter = rng.uniform(-1, 1, size=2) * (spacing - side) / 2
                boxes.append(((x + jitter[0], y + jitter[1], h / 2), (side[0] / 2, side[1] / 2, h / 2)))
    return boxes


def contact_onsets(genomes: np.ndarray) -> None:
    print(f"box contact onsets of {len(genomes)} walks on a patch of boxes (trips / other onsets)")
    for height in ((0.02, 0.04), (0.05, 0.07)):
        counts = []
        for engine, dt in ENGINES.items():
            robot = HexapodRobot(timestep=dt, engine=engine)
            robot.build([], terrain(height))
            for x in (0.0, 0.4):
                trips = other = 0
                for g in genomes:
                    trips += robot.execute(g, (0.0, 0.0, 0.0), x).collisions
                    other += robot.last_other_contacts
                counts.append(f"{engine} x={x}: {trips} / {other}")
            robot.close()
        print(f"  boxes {height[0]:.2f}-{height[1]:.2f} m high: " + ", ".join(counts))


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    strides = [(0.3, 0.7), (0.2, 0.8), (0.0, 1.0)]
    straight = np.array([[s] * 6 + [e] * 6 for s, e in strides] + [[e] * 6 + [s] * 6 for s, e in strides])
    out = evaluate(HexapodWalkTask, straight)
    print("straight walks (stride p_s -> p_e): final x, y in m, pybullet | mujoco")
    for g, a, b in zip(straight, out["pybullet"][0], out["mujoco"][0]):
        print(f"  {g[0]:.1f} -> {g[6]:.1f}: {a[0]:+.3f} {a[1]:+.3f} | {b[0]:+.3f} {b[1]:+.3f}")
    rng = np.random.default_rng(7)
    report("layer 2, random", evaluate(HexapodWalkTask, rng.random((n, 12))))
    report("baseline, random", evaluate(HexapodSingleLayerTask, rng.uniform(-1, 1, (n, 18))))
    turn_left = [0.8, 0.8, 0.8, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.8, 0.8, 0.8]
    contact_onsets(np.vstack([straight[[1, 4]], [turn_left], np.random.default_rng(3).random((7, 12))]))


if __name__ == "__main__":
    main()
