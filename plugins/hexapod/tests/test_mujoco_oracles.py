"""The engines' box contacts and the MuJoCo engine's viewer and renderer, against values written
here: a robot standing on a platform touches it with its six feet (the tibia links 2, 5, ..., 17)
and nothing else, a robot lying on a pillar with its body (link -1), both along the vertical;
MuJoCo holds a (link, box) pair for contact_release s after it was last reported (5 steps at 1/240
s), counted from the run's own steps in a reset-free run too; play() paces the run in real time
(no later than (k + 1) dt after its start) and its camera follows the body; render() grabs every
``every``-th step, its camera on the body. The viewer, the renderer and the clock are stand-ins:
no window, no GL."""

import math
import types

import numpy as np
import pytest
from PIL import Image

from qdframe_hexapod.engines import ENGINES, Box, make_simulator
from stand_ins import Clock  # plugins/hexapod/tests

DT = 1 / 240
PLATFORM = Box((0.0, 0.0, 0.01), (0.5, 0.5, 0.01))  # top at 2 cm, wider than the robot's feet
PILLAR = Box((0.0, 0.0, 0.1), (0.05, 0.05, 0.1))  # top at 20 cm, under the body only
TIBIAS = [3 * leg + 2 for leg in range(6)]


def contacts_each_step(sim, traj, **kw):
    seen = []
    result = sim.run(traj, on_step=lambda k: seen.append(sorted(sim.box_contacts())), **kw)
    return result, seen


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("kind", ["obstacles", "walls"])
def test_box_contacts_name_the_touching_link_and_box(engine, kind):
    """Dropped 1 cm above a platform (an obstacle, or a wall): after settling, the six feet touch
    it, the contact normals vertical, one onset per foot at the run's first step (6 collisions, or
    6 wall contacts). Dropped 1 cm onto a pillar (a wall) narrower than its body, its legs hanging
    in the air: the body touches it."""
    with make_simulator(engine, spawn_clearance=0.03, **{kind: [PLATFORM]}) as s:
        r, seen = contacts_each_step(s, np.zeros((12, 18)))
        onsets = (6, 0) if kind == "obstacles" else (0, 6)
        assert r.valid and (r.collisions, r.wall_contacts) == onsets
        (platform,) = s.obstacle_ids | s.wall_ids
        for now in seen:
            assert [(link, box) for link, box, _ in now] == [(t, platform) for t in TIBIAS]
            assert all(type(link) is int and type(box) is int for link, box, _ in now)  # indices
            assert all(abs(nz) > 0.99 for _, _, nz in now)
    with make_simulator(engine, walls=[PILLAR], spawn_clearance=0.07) as s:
        r, seen = contacts_each_step(s, np.zeros((12, 18)))
        (pillar,) = s.wall_ids
        assert r.valid and r.collisions == 0 and r.wall_contacts == 1
        for now in seen:
            assert {(link, box) for link, box, _ in now} == {(-1, pillar)}
            assert all(abs(nz) > 0.99 for _, _, nz in now)


def test_mujoco_holds_a_contact_for_the_release_time():
    """contact_release 0.02 s at 1/240 s: 5 steps. The robot stands on the platform; lifted 1 m
    at the end of step 9, its feet were last reported at step 9, held through steps 10-14 and
    released at step 15. A reset-free run after 30 steps on the platform, lifted before it
    starts: last reported at its step -1, released at its step 5 (not 30 steps later)."""
    with make_simulator("mujoco", obstacles=[PLATFORM], spawn_clearance=0.03, launch_height=10.0,
                        airborne_time=10.0) as s:
        assert s.release_steps == 5
        counts = []

        def lift_at_9(k):
            if k == 9:
                s.data.qpos[2] += 1.0
            counts.append(len(s.box_contacts()))

        s.run(np.zeros((20, 18)), on_step=lift_at_9)
        assert counts == [6] * 15 + [0] * 5
        s.run(np.zeros((30, 18)))
        s.data.qpos[2] += 1.0
        s.data.qvel[:] = 0.0
        _, seen = contacts_each_step(s, np.zeros((10, 18)), reset=False)
        assert [len(now) for now in seen] == [6] * 5 + [0] * 5



def real_time_sleeps(steps, dt, every, cost):
    """Sleeps of a loop that shows a frame (taking ``cost`` s) every ``every`` steps and, after
    step k, waits until (k + 1) dt after its start, never less than nothing."""
    t, out = 0.0, []
    for k in range(steps):
        if k % every == 0:
            t += cost
        wait = max(0.0, (k + 1) * dt - t)
        out.append(wait)
        t += wait
    return out


def test_mujoco_play_paces_the_run_in_real_time_and_follows_the_body(monkeypatch):
    """60 frames a second at 240 Hz: a frame (viewer.sync) every 4 steps, taking 3 dt here, and
    after step k a sleep until (k + 1) dt after the start; the viewer's camera tracks the body
    (id 1) from 1 m, azimuth 120, elevation -30, no panels; a brighter headlight (0.4, 0.7); the
    viewer's thread ended when play returns."""
    import threading

    import mujoco
    import mujoco.viewer

    import qdframe_hexapod.engines.mujoco_engine as ms

    clock = Clock()
    opened = []

    class Viewer:
        def __init__(self, model, data, **kw):
            self.model, self.data, self.kw, self.synced = model, data, kw, []
            self.cam = types.SimpleNamespace(type=None, trackbodyid=None, distance=None, azimuth=None, elevation=None)
            self.done = threading.Event()
            self.thread = threading.Thread(target=self.done.wait, daemon=True)
            self.thread.start()
            opened.append(self)

        def sync(self):
            self.synced.append(self.data.time)
            clock.now += 3 * DT

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.done.set()

    monkeypatch.setattr(mujoco.viewer, "launch_passive", Viewer)
    monkeypatch.setattr(ms, "time", types.SimpleNamespace(perf_counter=clock.perf_counter, sleep=clock.sleep))
    with make_simulator("mujoco") as s:
        traj = np.zeros((21, 18))
        r = s.play(traj, start_pose=(0.5, -0.4, 1.0))
        assert opened[0].model is s.model and opened[0].data is s.data
        light = s.model.vis.headlight
        np.testing.assert_allclose(light.ambient, 0.4)
        np.testing.assert_allclose(light.diffuse, 0.7)
    (v,) = opened
    assert r.steps == 21 and r.valid
    np.testing.assert_allclose(r.start_world_pose, [0.5, -0.4, 1.0], atol=0.01)
    assert v.kw == {"show_left_ui": False, "show_right_ui": False}
    assert v.cam.type == mujoco.mjtCamera.mjCAMERA_TRACKING and v.cam.trackbodyid == 1
    assert (v.cam.distance, v.cam.azimuth, v.cam.elevation) == (1.0, 120.0, -30.0)
    np.testing.assert_allclose(v.synced, 0.5 + DT * np.array([1, 5, 9, 13, 17, 21]))  # after steps 0, 4, ..., 20 (0.5 s settled)
    np.testing.assert_allclose(clock.slept, real_time_sleeps(21, DT, 4, 3 * DT), rtol=0, atol=1e-12)
    assert clock.now == pytest.approx(1000.0 + 23 * DT, abs=1e-9)  # the last frame (step 20's, 3 dt) runs late
    assert not v.thread.is_alive()
    # 60 frames a second at 152 Hz: a frame every round(152 / 60) = 3 steps (steps 0, 3, 6 of 7)
    with make_simulator("mujoco", timestep=1 / 152, settle_time=0.0) as s:
        s.play(np.zeros((7, 18)))
    assert len(opened[1].synced) == 3
    # at 80 Hz a frame every round(80 / 60) = 1 step
    with make_simulator("mujoco", timestep=1 / 80, settle_time=0.0) as s:
        s.play(np.zeros((3, 18)))
    assert len(opened[2].synced) == 3


def test_mujoco_render_grabs_every_nth_step_with_the_camera_on_the_body(monkeypatch, tmp_path):
    """A stand-in renderer: render() asks for one of (width, height), grabs steps 0, 5, 10 of 12
    into frame_00000.png ... (folders made as needed), its camera looking at the body from
    ``distance`` at azimuth 120, elevation -30, and closes it; the defaults are every 8 steps,
    480 x 360, 1 m."""
    import qdframe_hexapod.engines.mujoco_engine as ms

    made = []

    class Renderer:
        def __init__(self, model, width, height):
            self.model, self.size, self.scenes, self.closed = model, (width, height), [], False
            made.append(self)

        def update_scene(self, data, camera):
            self.scenes.append((camera.lookat.copy(), data.qpos[:3].copy(), camera.distance, camera.azimuth,
                                camera.elevation))

        def render(self):
            w, h = self.size
            img = np.zeros((h, w, 3), dtype=np.uint8)
            img[:, :, 0] = len(self.scenes)  # which frame, in the red channel
            return img

        def close(self):
            self.closed = True

    monkeypatch.setattr(ms, "offscreen_renderer", Renderer)
    with make_simulator("mujoco") as s:
        out = tmp_path / "a" / "b"
        r, frames = s.render(np.zeros((12, 18)), out, every=5, width=40, height=30, distance=0.7,
                             start_pose=(1.0, 2.0, 0.0))
        assert r.steps == 12
        (rend,) = made
        assert rend.model is s.model and rend.size == (40, 30) and rend.closed
        assert frames == [out / f"frame_{i:05d}.png" for i in range(3)]
        for i, path in enumerate(frames):
            img = np.asarray(Image.open(path))
            assert img.shape == (30, 40, 3) and (img[:, :, 0] == i + 1).all()
        for lookat, body, distance, azimuth, elevation in rend.scenes:
            np.testing.assert_array_equal(lookat, body)
            assert (distance, azimuth, elevation) == (0.7, 120.0, -30.0)
        np.testing.assert_allclose(rend.scenes[0][1][:2], [1.0, 2.0], atol=0.01)
        _, frames = s.render(np.zeros((17, 18)), tmp_path / "defaults")
        assert len(frames) == 3 and made[1].size == (480, 360) and made[1].scenes[0][2] == 1.0
        assert made[1].closed


def test_mujoco_offscreen_renderer_failure_is_one_line_naming_the_backend(monkeypatch):
    import mujoco

    from qdframe_hexapod.engines.mujoco_engine import build_model, offscreen_renderer

    asked = []

    def broken(model, height, width):
        asked.append((model, height, width))
        raise OSError("no display")

    monkeypatch.setattr(mujoco, "Renderer", broken)
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    model = build_model()[0]
    with pytest.raises(RuntimeError) as err:
        offscreen_renderer(model, 64, 48)
    assert asked == [(model, 48, 64)]
    assert str(err.value) == ("MuJoCo cannot render offscreen here (MUJOCO_GL=osmesa): no display; set "
                              "MUJOCO_GL=egl (GPU/EGL) or MUJOCO_GL=osmesa (libOSMesa) and retry")
    assert err.value.__cause__ is None and err.value.__suppress_context__
    monkeypatch.delenv("MUJOCO_GL")
    with pytest.raises(RuntimeError, match=r"^MuJoCo cannot render offscreen here \(MUJOCO_GL=unset \(glfw: needs a "
                                           r"display\)\): no display;"):
        offscreen_renderer(model, 64, 48)


def test_mujoco_world_geoms_as_built():
    """build_model's world: an infinite floor plane (size 0 0: infinite to the renderer too) at the
    origin, level, light grey; obstacle boxes brown, walls grey-blue; the world's geoms collide
    with nothing by their own type bits (contype 0) and with every robot geom; its default is no
    self-collision (robot geoms' conaffinity 0)."""
    from qdframe_hexapod.engines.mujoco_engine import build_model

    box = Box((1.0, 0.0, 0.05), (0.05, 0.05, 0.05))
    model, obstacles, walls = build_model(obstacles=[box], walls=[box])
    floor = 0
    assert model.geom_bodyid[floor] == 0 and model.geom_type[floor] == 0  # mjGEOM_PLANE
    np.testing.assert_array_equal(model.geom_size[floor], [0.0, 0.0, 0.05])
    np.testing.assert_array_equal(model.geom_pos[floor], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(model.geom_quat[floor], [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(model.geom_rgba[floor], [0.8, 0.8, 0.8, 1], rtol=1e-6)
    np.testing.assert_allclose(model.geom_rgba[obstacles[0]], [0.6, 0.4, 0.3, 1], rtol=1e-6)
    np.testing.assert_allclose(model.geom_rgba[walls[0]], [0.5, 0.5, 0.55, 1], rtol=1e-6)
    world = [floor, *obstacles, *walls]
    robot = [g for g in range(model.ngeom) if model.geom_bodyid[g] > 0]
    assert all(model.geom_contype[g] == 0 for g in world)
    assert all(model.geom_conaffinity[g] & model.geom_contype[r] for g in world for r in robot)
    assert all(model.geom_conaffinity[r] == 0 for r in robot)
    # its servo defaults: tau 0.03 s, kv 1, at 240 Hz: gain kv / tau on the target
    np.testing.assert_allclose(model.actuator_gainprm[:, 0], 1.0 / 0.03)
    np.testing.assert_allclose(model.actuator_biasprm[:, :3], np.tile([0.0, -1.0 / 0.03, -1.0], (18, 1)))
    assert model.opt.timestep == 1 / 240
    with make_simulator("mujoco") as s:  # the simulator's default too
        m = s.model
        assert all(m.geom_conaffinity[g] == 0 for g in range(m.ngeom) if m.geom_bodyid[g] > 0)


@pytest.mark.parametrize("engine", ENGINES)
def test_run_edges_shape_empty_continuation_and_contact_checks(engine):
    """A trajectory of 17 joints (or one row) is refused naming its shape; an empty reset-free run
    runs no step; the flags are False (not just falsy) on a plain run; a reset-free run going on
    on the platform counts no onset for the feet already on it; a robot standing on the ground,
    its contacts checked every step, is never airborne even if airborne_time is one step."""
    with make_simulator(engine, obstacles=[PLATFORM], spawn_clearance=0.03) as s:
        for bad in (np.zeros((5, 17)), np.zeros(18)):
            with pytest.raises(ValueError) as err:
                s.run(bad)
            assert str(err.value) == f"trajectory must be (steps, 18), got {bad.shape}"
        first = s.run(np.zeros((12, 18)))
        assert first.flipped is False and first.launched is False and first.collisions == 6
        on = s.run(np.zeros((12, 18)), reset=False)
        assert on.valid and on.collisions == 0 and on.steps == 12
        empty = s.run(np.zeros((0, 18)), reset=False)
        assert empty.steps == 0 and empty.collisions == 0
        np.testing.assert_allclose(empty.pose, [0, 0, 0], atol=1e-12)
    with make_simulator(engine, airborne_time=DT, contact_check_every=1) as s:
        assert s.airborne_steps == 1
        r = s.run(np.zeros((30, 18)))
        assert r.valid and r.steps == 30


def test_mujoco_defaults_its_servo_settings_and_its_joint_order_check(monkeypatch):
    """The run rules' defaults (0.5 s settling, 0.3 m launch height, 0.25 s airborne, contacts every
    10 steps); servo_damping and armature reach the model (bias -kv on the velocity, the joints'
    armature); a URDF whose legs 0 and 1 MuJoCo would order the other way round is refused naming
    both orders; close() lets the model and its data go."""
    import qdframe_hexapod.engines.mujoco_engine as ms
    from qdframe_hexapod.robot import PEXOD, urdf_text

    with make_simulator("mujoco", servo_damping=2.0, armature=0.002, servo_tau=0.05) as s:
        assert (s.settle_steps, s.launch_height, s.airborne_steps, s.contact_check_every) == (120, 0.3, 60, 10)
        m = s.model
        np.testing.assert_allclose(m.actuator_gainprm[:, 0], 2.0 / 0.05)
        np.testing.assert_allclose(m.actuator_biasprm[:, :3], np.tile([0.0, -2.0 / 0.05, -2.0], (18, 1)))
        np.testing.assert_allclose(m.dof_armature[6:], 0.002)
        joints = [f"leg{i}_{j}" for i in range(6) for j in ("yaw", "elevation", "extension")]
        assert [m.actuator(a).name for a in range(m.nu)] == joints  # one servo per joint, named after it
        assert [m.joint(int(m.actuator_trnid[a, 0])).name for a in range(m.nu)] == joints
    assert s.model is None and s.data is None

    def swapped(spec=PEXOD):
        return urdf_text(spec).replace("leg0_", "legX_").replace("leg1_", "leg0_").replace("legX_", "leg1_")

    monkeypatch.setattr(ms, "urdf_text", swapped)
    expected = [f"leg{i}_{j}" for i in range(6) for j in ("yaw", "elevation", "extension")]
    names = expected[3:6] + expected[:3] + expected[6:]
    with pytest.raises(RuntimeError) as err:
        make_simulator("mujoco")
    assert str(err.value) == f"MuJoCo ordered the joints {names}, expected {expected}"
