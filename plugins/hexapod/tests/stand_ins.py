"""Stand-ins the engine tests share."""

import numpy as np


class Clock:
    """time.perf_counter and time.sleep: time passes only in sleep() (and where a test adds to
    ``now`` itself, a frame's cost say)."""

    def __init__(self, start=1000.0):
        self.now, self.slept = start, []

    def perf_counter(self):
        return self.now

    def sleep(self, s):
        assert s >= 0
        self.slept.append(s)
        self.now += s


class ScriptedEngine:
    """An engine stand-in for the walking robot: box contacts scripted per step ({step: [contact,
    ...]}), then the given run results in turn; every run's trajectory, start pose and reset
    recorded in ``calls``; every joint at ``joint_angle`` rad."""

    def __init__(self, script, results, joint_angle=0.05):
        self.script, self.results, self.calls, self.k = script, list(results), [], -1
        self.joint_angle = joint_angle

    def run(self, traj, *, start_pose, on_step, reset):
        self.calls.append({"traj": np.array(traj), "start_pose": start_pose, "reset": reset})
        for k in range(len(traj)):
            self.k = k
            on_step(k)
        return self.results.pop(0)

    def box_contacts(self):
        return self.script.get(self.k, [])

    def joint_angles(self):
        return np.full(18, self.joint_angle)

    def close(self):
        pass


def one_primitive_repertoires(folder, phis):
    """One leg repertoire file per phi in ``folder``, each holding the single primitive
    (a1, a2, phi) = (0, 0, phi) with its descriptor ((1 - phi) / 2, (1 - phi) / 2, 0.5); their paths."""
    sources = []
    for leg, phi in enumerate(phis):
        path = folder / f"leg{leg}.npz"
        np.savez(path, genome=np.array([[0.0, 0.0, phi]]), descriptor=np.array([[(1 - phi) / 2, (1 - phi) / 2, 0.5]]))
        sources.append(str(path))
    return sources
