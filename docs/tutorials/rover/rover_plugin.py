"""A robot that is not made of legs: a differential-drive rover, kinematic (no physics engine).

The whole plugin of the tutorial's last section (docs/tutorials/robot-plugin.md): a task that
MAP-Elites evolves wheel-speed controllers with, and a robot that executes them for planners.
"""

import numpy as np

from qdframe.plugins import hookimpl
from qdframe.robot import Robot, Step, run_task
from qdframe.task import Evaluation, Task


def arc(v_left, v_right, wheelbase: float, duration: float):
    """Final (x, y, yaw) in the start frame (m, m, rad) of wheel speeds (n,) m/s held for duration s."""
    v, w = (v_left + v_right) / 2, (v_right - v_left) / wheelbase
    turn = w * duration
    straight = np.abs(turn) < 1e-9
    safe = np.where(straight, 1.0, w)
    x = np.where(straight, v * duration, v / safe * np.sin(turn))
    y = np.where(straight, 0.0, v / safe * (1 - np.cos(turn)))
    return x, y, np.arctan2(np.sin(turn), np.cos(turn))


class RoverTask(Task):
    """Genome (v_left, v_right) in [-1, 1]^2 m/s held for ``duration`` s -> final (x, y) m in the
    start frame; fitness -(v_left^2 + v_right^2) / 2 (m^2/s^2: slow is cheap); extra yaw (rad)."""

    def __init__(self, *, duration: float = 2.0, wheelbase: float = 0.3):
        if duration <= 0 or wheelbase <= 0:
            raise ValueError(f"duration and wheelbase must be > 0, got {duration}, {wheelbase}")
        self.duration, self.wheelbase = duration, wheelbase
        self.genome_dim, self.genome_low, self.genome_high = 2, np.full(2, -1.0), np.full(2, 1.0)
        self.descriptor_dim = 2
        self.descriptor_low, self.descriptor_high = np.full(2, -duration), np.full(2, duration)
        self.descriptor_names = ("final x in the start frame (m)", "final y (m)")
        self.fitness_name, self.fitness_low = "-mean squared wheel speed (m^2/s^2)", -1.0

    def evaluate(self, genomes, seeds):
        vl, vr = genomes[:, 0], genomes[:, 1]
        x, y, yaw = arc(vl, vr, self.wheelbase, self.duration)
        return Evaluation(-(vl ** 2 + vr ** 2) / 2, np.column_stack([x, y]), extras={"yaw": yaw})


class RoverRobot(Robot):
    """Executes a rover run's controllers (``walks``: its folder) from world poses; a wall within
    ``radius`` of the path is one wall contact and stops the rover where it first touched."""

    adaptable = {}  # nothing for an adaptation to set: plans give swing {policy: fixed}

    def __init__(self, *, walks: str, radius: float = 0.15):
        task = run_task(walks, ["rover"])
        self.duration, self.wheelbase = task.get("duration", 2.0), task.get("wheelbase", 0.3)
        self.radius, self.walls = radius, np.zeros((0, 4))

    def build(self, walls, obstacles):
        self.walls = np.array([[c[0] - h[0], c[1] - h[1], c[0] + h[0], c[1] + h[1]] for c, h in walls])

    def execute(self, genome, pose, **params):
        x0, y0, yaw0 = (float(v) for v in pose)
        t = np.linspace(0, self.duration, 50)[1:]
        x, y, yaw = arc(np.full(t.size, genome[0]), np.full(t.size, genome[1]), self.wheelbase, t)
        c, s = np.cos(yaw0), np.sin(yaw0)
        path = np.column_stack([x0 + c * x - s * y, y0 + s * x + c * y, yaw0 + yaw])
        r = self.radius
        hit = np.zeros(len(path), dtype=bool)
        for x_lo, y_lo, x_hi, y_hi in self.walls:
            hit |= (path[:, 0] > x_lo - r) & (path[:, 0] < x_hi + r) & (path[:, 1] > y_lo - r) & (path[:, 1] < y_hi + r)
        end = path[np.argmax(hit) - 1] if hit.any() else path[-1]
        if hit.any() and np.argmax(hit) == 0:
            end = np.array([x0, y0, yaw0])
        energy = float((genome[0] ** 2 + genome[1] ** 2) / 2 * self.duration)
        return Step(pose=end, collisions=0, wall_contacts=int(hit.any()), valid=True, energy=energy)


@hookimpl
def qdframe_register(registry):
    registry.add("task", "rover", RoverTask)
    registry.add("robot", "rover", RoverRobot)
