"""The pybullet engine's set-up, viewer and renderer against values written here: its quiet import
(fd 2 pointing to /dev/null while pybullet loads, restored after, no file descriptor left open),
GUI only when asked, the run rules' defaults (0.5 s settling, 0.3 m launch height, 0.25 s
airborne, contacts every 10 steps), the robot loaded at (0, 0, spawn height) facing +x, legs that
pass through each other by default, static boxes (mass 0) at their centre and yaw with the
obstacles' and walls' colours; play() paces the run in real time, its camera following the body
every 8 steps; render()'s camera on the body. The clock and a recording stand-in of the pybullet
client replace time and the GUI: no window."""

import importlib.abc
import importlib.machinery
import math
import os
import sys
import types

import numpy as np
import pytest
from PIL import Image

import qdframe_hexapod.engines.pybullet_engine as pbs
from qdframe_hexapod.robot import PEXOD
from qdframe_hexapod.engines import Box, make_simulator
from stand_ins import Clock  # plugins/hexapod/tests

DT = 1 / 240


def open_fds() -> set[str]:
    return set(os.listdir("/proc/self/fd"))


def test_pybullet_is_imported_with_its_stderr_silenced(monkeypatch, capfd):
    """A stand-in 'pybullet' that writes to fd 2 when imported: nothing reaches stderr, fd 2 works
    again afterwards, no descriptor is left open; an imported pybullet is returned as it is."""
    fake = types.ModuleType("pybullet")

    class Finder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
        def find_spec(self, name, path, target=None):
            return importlib.machinery.ModuleSpec(name, self) if name == "pybullet" else None

        def create_module(self, spec):
            return fake

        def exec_module(self, module):
            os.write(2, b"pybullet build time: noise\n")

    monkeypatch.delitem(sys.modules, "pybullet")
    monkeypatch.setattr(sys, "meta_path", [Finder()] + sys.meta_path)
    before = open_fds()
    capfd.readouterr()
    sys.stderr.write("before ")
    assert pbs._import_pybullet_quietly() is fake
    os.write(2, b"after")
    assert capfd.readouterr().err == "before after"
    assert open_fds() == before
    assert pbs._import_pybullet_quietly() is fake  # already imported: not again
    assert capfd.readouterr().err == ""


def test_a_gui_window_only_when_asked(monkeypatch):
    real = pbs.pybullet.connect
    asked = []
    monkeypatch.setattr(pbs.pybullet, "connect", lambda mode: (asked.append(mode), real(pbs.pybullet.DIRECT))[1])
    make_simulator("pybullet", gui=True).close()
    make_simulator("pybullet").close()
    assert asked == [pbs.pybullet.GUI, pbs.pybullet.DIRECT]


def test_the_run_rules_defaults_and_where_the_robot_is_loaded():
    with make_simulator("pybullet") as s:
        assert (s.settle_steps, s.launch_height, s.airborne_steps, s.contact_check_every) == (120, 0.3, 60, 10)
        assert s.spawn_height == pytest.approx(PEXOD.standing_height + 0.01)
        pos, quat = s.client.getBasePositionAndOrientation(s.robot)
        np.testing.assert_allclose(pos, [0.0, 0.0, PEXOD.standing_height + 0.01], atol=1e-12)
        np.testing.assert_allclose(quat, [0, 0, 0, 1], atol=1e-12)
        # reset-free from the start: the run starts where the robot was loaded
        r = s.run(np.zeros((1, 18)), reset=False)
        np.testing.assert_allclose(r.start_world_pose, [0, 0, 0], atol=1e-9)


def test_legs_pass_through_each_other_by_default():
    """Left-front yawed back and left-middle forward, 1.2 rad each: their links cross; without
    self-collision (the default) both reach their targets."""
    crossed = np.zeros((120, 18))
    crossed[:, 0], crossed[:, 3] = -1.2, 1.2
    with make_simulator("pybullet", settle_time=0.1) as s:
        s.run(crossed)
        q = s.joint_angles()
    assert abs(q[0] + 1.2) + abs(q[3] - 1.2) < 0.02


def test_boxes_are_static_at_their_centre_and_yaw_in_their_colours():
    obstacle = Box((1.0, 0.5, 0.05), (0.05, 0.1, 0.05), yaw=0.6)
    wall = Box((-2.0, 0.0, 0.5), (0.05, 2.0, 0.5), yaw=-1.0)
    with make_simulator("pybullet", obstacles=[obstacle], walls=[wall]) as s:
        p = s.client
        for ids, box, rgba in ((s.obstacle_ids, obstacle, (0.6, 0.4, 0.3, 1)), (s.wall_ids, wall, (0.5, 0.5, 0.55, 1))):
            (body,) = ids
            pos, quat = p.getBasePositionAndOrientation(body)
            np.testing.assert_allclose(pos, box.centre, atol=1e-12)
            np.testing.assert_allclose(quat, [0, 0, math.sin(box.yaw / 2), math.cos(box.yaw / 2)], atol=1e-7)
            assert p.getDynamicsInfo(body, -1)[0] == 0.0  # static
            (visual,) = p.getVisualShapeData(body)
            np.testing.assert_allclose(visual[3], 2 * np.array(box.half_extents), atol=1e-7)  # full extents
            np.testing.assert_allclose(visual[7], rgba, atol=1e-7)


class Recorder:
    """The simulator's pybullet client with the calls of the names given recorded."""

    def __init__(self, client, names):
        self.client, self.names, self.calls = client, names, []

    def __getattr__(self, name):
        f = getattr(self.client, name)
        if name not in self.names:
            return f

        def record(*args, **kw):
            out = f(*args, **kw)
            self.calls.append((name, args, kw, out))
            return out
        return record



def test_play_paces_the_run_in_real_time_and_follows_the_body(monkeypatch):
    """21 steps at 240 Hz, the GUI's panels hidden first; the camera put at the body every 8 steps
    (steps 0, 8, 16) from ``distance`` at yaw 30, pitch -30, each of those frames taking 3 dt here;
    after step k a sleep until (k + 1) dt after the start, never negative."""
    clock = Clock()
    monkeypatch.setattr(pbs, "time", types.SimpleNamespace(perf_counter=clock.perf_counter, sleep=clock.sleep))

    class Window:
        """The client, its GUI calls recorded (a frame costs 3 dt)."""

        def __init__(self, real):
            self.real, self.calls = real, []

        def configureDebugVisualizer(self, *args):
            self.calls.append(("gui", args))

        def resetDebugVisualizerCamera(self, *args):
            self.calls.append(("camera", args))
            clock.now += 3 * DT

        def getBasePositionAndOrientation(self, *args):
            out = self.real.getBasePositionAndOrientation(*args)
            self.calls.append(("base", args, out[0]))
            return out

        def __getattr__(self, name):
            return getattr(self.real, name)

    with make_simulator("pybullet") as s:
        window = s._p = Window(s._p)
        try:
            r = s.play(np.zeros((21, 18)), start_pose=(0.3, 0.2, 0.0), distance=0.8)
        finally:
            s._p = window.real
    assert r.steps == 21 and r.valid
    assert window.calls[0] == ("gui", (pbs.pybullet.COV_ENABLE_GUI, 0))
    cams = [c for c in window.calls if c[0] == "camera"]
    bases = [c for c in window.calls if c[0] == "base"]
    assert len(cams) == len(bases) == 3
    for cam, base in zip(cams, bases):
        assert base[1] == (s.robot,) and cam[1] == (0.8, 30, -30, base[2])
    assert abs(bases[0][2][0] - 0.3) < 0.01 and abs(bases[0][2][1] - 0.2) < 0.01
    t, expected = 0.0, []
    for k in range(21):
        if k % 8 == 0:
            t += 3 * DT
        wait = max(0.0, (k + 1) * DT - t)
        expected.append(wait)
        t += wait
    np.testing.assert_allclose(clock.slept, expected, rtol=0, atol=1e-12)
    assert clock.now == pytest.approx(1000.0 + 21 * DT, abs=1e-9)
    with make_simulator("pybullet") as s:  # the default distance
        window = s._p = Window(s._p)
        try:
            s.play(np.zeros((1, 18)))
        finally:
            s._p = window.real
    assert [c[1][0] for c in window.calls if c[0] == "camera"] == [1.0]


def test_render_puts_the_camera_on_the_body_and_saves_what_it_sees(tmp_path):
    """Frames of steps 0, 5, 10 of 12: a 60 deg field of view at the image's aspect ratio (near
    0.05 m, far 20 m), the camera at ``distance`` from the body at yaw 30, pitch -30, roll 0, z
    up (axis 2), TinyRenderer; each PNG is the RGB of the image pybullet returned. Defaults:
    every 8 steps, 480 x 360, 1 m."""
    with make_simulator("pybullet") as s:
        rec = Recorder(s.client, {"computeProjectionMatrixFOV", "computeViewMatrixFromYawPitchRoll",
                                  "getCameraImage", "getBasePositionAndOrientation"})
        real, s._p = s._p, rec
        try:
            out = tmp_path / "a" / "b"
            r, frames = s.render(np.zeros((12, 18)), out, every=5, width=40, height=30, distance=0.7,
                                 start_pose=(1.0, 2.0, 0.0))
            calls = list(rec.calls)
            rec.calls.clear()
            _, default_frames = s.render(np.zeros((17, 18)), tmp_path / "defaults")
        finally:
            s._p = real
    assert r.steps == 12 and frames == [out / f"frame_{i:05d}.png" for i in range(3)]
    (proj,) = [c for c in calls if c[0] == "computeProjectionMatrixFOV"]
    assert proj[1] == (60, 40 / 30, 0.05, 20)
    views = [c for c in calls if c[0] == "computeViewMatrixFromYawPitchRoll"]
    bases = [c for c in calls if c[0] == "getBasePositionAndOrientation"]
    images = [c for c in calls if c[0] == "getCameraImage"]
    assert len(views) == len(bases) == len(images) == 3
    for view, base, image, path in zip(views, bases, images, frames):
        assert view[1] == (base[3][0], 0.7, 30, -30, 0, 2)
        assert image[1] == (40, 30, view[3], proj[3]) and image[2] == {"renderer": pbs.pybullet.ER_TINY_RENDERER}
        rgba = np.asarray(image[3][2], dtype=np.uint8).reshape(30, 40, 4)
        np.testing.assert_array_equal(np.asarray(Image.open(path)), rgba[:, :, :3])
    assert abs(bases[0][3][0][0] - 1.0) < 0.01
    assert len(default_frames) == 3
    assert [c[1][:2] for c in rec.calls if c[0] == "getCameraImage"] == [(480, 360)] * 3
    assert [c[1][1] for c in rec.calls if c[0] == "computeViewMatrixFromYawPitchRoll"] == [1.0] * 3
    assert Image.open(default_frames[0]).size == (480, 360)


def test_close_disconnects_once():
    s = make_simulator("pybullet")
    client = s.client.id
    assert pbs.pybullet.isConnected(physicsClientId=client)
    s.close()
    assert not pbs.pybullet.isConnected(physicsClientId=client)
    s.close()  # a second close does nothing
