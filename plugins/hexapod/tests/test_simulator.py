"""The simulator contract on every engine: the same behavioural tests run on pybullet and MuJoCo,
checked against physics expectations and, for MuJoCo, against pybullet within stated tolerances."""

import json
import math
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering; read when mujoco is first imported

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from hexapod_cases import BACKWARD, FORWARD, TURN_LEFT, bang_bang  # noqa: E402
from qdframe_hexapod.gait import walk_trajectories  # noqa: E402
from qdframe_hexapod.robot import PEXOD, urdf_text  # noqa: E402
from qdframe_hexapod.engines import ENGINES, Box, make_simulator  # noqa: E402


@pytest.fixture(scope="module", params=ENGINES)
def sim(request):
    """One world per engine for the module (building it is the slow part); no conftest.py on
    purpose: the core's tests import their own ``conftest`` module by name."""
    s = make_simulator(request.param)
    s.engine = request.param
    yield s
    s.close()


engines = pytest.mark.parametrize("engine", ENGINES)


def walk(sim, genome, **kw):
    return sim.run(walk_trajectories(genome[None], sim.timestep)[0], **kw)


def joint_angles(sim) -> np.ndarray:
    """The robot's joint angles now (n_joints,) rad, read from the engine."""
    if hasattr(sim, "data"):
        return sim.data.qpos[7:].copy()
    return np.array([q[0] for q in sim.client.getJointStates(sim.robot, list(range(sim.spec.n_joints)))])


def body_height(sim) -> float:
    """Height of the body centre now, m."""
    if hasattr(sim, "data"):
        return float(sim.data.qpos[2])
    return sim.client.getBasePositionAndOrientation(sim.robot)[0][2]


def self_contacts(sim) -> int:
    """Contacts between two robot links now."""
    if hasattr(sim, "data"):
        robot = sim.model.geom_bodyid[sim.data.contact.geom] > 0
        return int((robot[:, 0] & robot[:, 1]).sum())
    return len(sim.client.getContactPoints(bodyA=sim.robot, bodyB=sim.robot))


def test_deterministic_across_resets_and_instances(sim):
    a1 = walk(sim, FORWARD)
    walk(sim, TURN_LEFT)
    a2 = walk(sim, FORWARD)
    assert np.array_equal(a1.pose, a2.pose) and np.array_equal(a1.world_pose, a2.world_pose)
    with make_simulator(sim.engine) as other:
        a3 = walk(other, FORWARD)
    assert np.array_equal(a1.pose, a3.pose)


def test_forward_and_backward_walks(sim):
    fwd = walk(sim, FORWARD)
    assert fwd.valid
    assert fwd.pose[0] > 0.5 and abs(fwd.pose[1]) < 0.1 and abs(fwd.pose[2]) < 0.15
    back = walk(sim, BACKWARD)
    assert back.valid and back.pose[0] < -0.5


def test_turning_directions(sim):
    left = walk(sim, TURN_LEFT)
    assert left.valid and left.pose[2] > 1.5
    mirrored = np.r_[TURN_LEFT[3:6], TURN_LEFT[0:3], TURN_LEFT[9:12], TURN_LEFT[6:9]]
    right = walk(sim, mirrored)
    assert right.pose[2] < -1.5


def test_mujoco_walks_like_pybullet():
    """The calibrated MuJoCo servo: the reference walks (0.6 m, or a 3 rad turn) end within 10 cm
    and 0.3 rad of pybullet's at 240 Hz (random controllers: a median 5.5 cm apart)."""
    with make_simulator("pybullet") as pb, make_simulator("mujoco") as mj:
        for genome in (FORWARD, BACKWARD, TURN_LEFT):
            a, b = walk(pb, genome), walk(mj, genome)
            assert np.hypot(*(a.pose[:2] - b.pose[:2])) < 0.1, (a.pose, b.pose)
            assert abs(a.pose[2] - b.pose[2]) < 0.3, (a.pose, b.pose)


@engines
def test_servo_is_first_order_with_the_time_constant(engine):
    """In free fall (no contact) a yaw step of 0.3 rad reaches 1 - 1/e of the step after tau = 30 ms
    and 95 % after 3 tau, the first-order servo both engines model."""
    steps = 240
    traj = np.zeros((steps, 18))
    traj[1:, 0] = 0.3
    seen = []
    with make_simulator(engine, spawn_clearance=2.0, settle_time=0.0, airborne_time=10.0,
                        launch_height=10.0) as s:
        s.run(traj[:40], on_step=lambda k: seen.append(joint_angles(s)[0]))
    q = np.array(seen) / 0.3  # step k ends at t = (k + 1) dt; the target jumps at the end of step 0
    tau_steps = round(0.03 * 240)
    assert 0.55 < q[tau_steps] < 0.72, q[:12]
    assert q[3 * tau_steps] > 0.92


def test_start_pose_in_world_and_start_frame(sim):
    ref = walk(sim, FORWARD)
    moved = walk(sim, FORWARD, start_pose=(1.0, -2.0, math.pi / 2))
    np.testing.assert_allclose(moved.pose, ref.pose, atol=0.02)
    np.testing.assert_allclose(moved.start_world_pose[:2], [1.0, -2.0], atol=0.01)
    # facing +y in the world, walking forward moves +y
    assert moved.world_pose[1] - moved.start_world_pose[1] > 0.5


@engines
def test_flip_is_invalid_and_stops_early(engine):
    with make_simulator(engine, launch_height=10.0, airborne_time=10.0) as s:
        r = s.run(bang_bang(1200, s.timestep, 2.0, math.pi / 4, -math.pi / 4, 1.0))
    assert r.flipped and not r.valid and r.steps < 1200
    assert r.max_tilt >= math.pi / 2


def test_launch_is_invalid(sim):
    r = sim.run(bang_bang(1200, sim.timestep, 3.0, math.pi / 4, math.pi / 4, 1.0))
    assert r.launched and not r.valid and r.steps < 1200


@engines
def test_falling_from_height_counts_as_airborne(engine):
    """Dropped from 1 m above standing height: launched once it touched nothing for 0.25 s (60
    steps), and by then the body has fallen g t^2 / 2 = 0.307 m (free fall, the physics oracle)."""
    heights = []
    with make_simulator(engine, spawn_clearance=1.0, settle_time=0.0) as s:
        r = s.run(np.zeros((240, 18)), on_step=lambda k: heights.append(body_height(s)))
    assert r.launched and not r.valid and r.steps == 61 and r.max_rise == 0.0
    assert s.spawn_height - heights[59] == pytest.approx(9.81 * 0.25**2 / 2, abs=0.01)


@engines
def test_obstacle_and_wall_contacts_counted(engine):
    traj = walk_trajectories(FORWARD[None], 1 / 240)[0]
    with make_simulator(engine, obstacles=[Box((0.45, 0.0, 0.05), (0.05, 0.4, 0.05))],
                        walls=[Box((0.0, 3.25, 0.25), (1.0, 0.05, 0.25))]) as s:
        hit = s.run(traj)
        away = s.run(traj, start_pose=(0.0, 1.5, 0.0))
        wall = s.run(traj, start_pose=(0.0, 2.5, math.pi / 2))  # walks into the wall
    assert hit.collisions > 0 and hit.wall_contacts == 0
    assert hit.pose[0] < 0.4  # the box stops a 0.6 m walk
    assert away.collisions == 0 and away.wall_contacts == 0
    assert wall.wall_contacts > 0 and wall.collisions == 0
    assert wall.world_pose[1] < 3.2 - 0.05  # the body stays in front of the wall


@engines
def test_self_collision_between_legs(engine):
    crossed = np.zeros((120, 18))
    crossed[:, 0], crossed[:, 3] = -1.2, 1.2  # left-front yaws back, left-middle forward: they cross
    reached = {}
    for on in (False, True):
        with make_simulator(engine, self_collision=on, settle_time=0.1) as s:
            contacts = []
            s.run(crossed, on_step=lambda k: contacts.append(self_contacts(s)))
            joints = joint_angles(s)[:6]
            reached[on] = np.abs(joints - crossed[-1, :6]).sum()  # distance from the targets
            assert (sum(contacts) > 0) == on
            if on:
                assert walk(s, FORWARD).pose[0] > 0.5
    assert reached[False] < 0.02  # the legs pass through each other
    assert reached[True] > 0.1  # the legs block and deflect each other


def test_render_frames(sim, tmp_path):
    traj = walk_trajectories(FORWARD[None], sim.timestep)[0][:30]
    try:
        result, frames = sim.render(traj, tmp_path, every=10, width=64, height=48)
    except RuntimeError as exc:  # MuJoCo without EGL / OSMesa: the one-line reason
        assert "cannot render offscreen" in str(exc)
        pytest.skip(f"needs a system GL library for offscreen rendering (EGL or OSMesa), absent here: {exc}")
    assert len(frames) == 3 and result.steps == 30
    img = Image.open(frames[0])
    assert img.size == (64, 48)
    assert np.asarray(img).std() > 0  # not a blank image


@engines
@pytest.mark.parametrize("change", [dict(femur_mass=0.18, coxa_mass=0.05), dict(segment_radius=0.02)])
def test_other_robot_specs_load(engine, change):
    spec = replace(PEXOD, **change)
    assert "e-" not in urdf_text(spec)  # positional numbers only
    with make_simulator(engine, spec=spec, settle_time=0.1) as s:
        r = s.run(np.zeros((24, 18)))
    assert r.valid and abs(r.pose[0]) < 0.01


def test_deterministic_in_a_fresh_process(sim):
    code = (
        "import json\n"
        "from hexapod_cases import TURN_LEFT\n"
        "from qdframe_hexapod.gait import walk_trajectories\n"
        "from qdframe_hexapod.engines import make_simulator\n"
        f"sim = make_simulator({sim.engine!r})\n"
        "print(json.dumps(sim.run(walk_trajectories(TURN_LEFT[None], 1 / 240)[0]).pose.tolist()))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).parent).stdout.strip().splitlines()[-1]
    assert json.loads(out) == walk(sim, TURN_LEFT).pose.tolist()


def test_standing_still_does_not_creep(sim):
    r = sim.run(np.zeros((1200, 18)), start_pose=(1.0, 1.0, 0.5))
    assert np.abs(r.pose[:2]).max() < 1e-3 and abs(r.pose[2]) < 2e-3


def test_unknown_engine_is_refused():
    with pytest.raises(ValueError, match="engine must be one of 'pybullet', 'mujoco', got 'ode'"):
        make_simulator("ode")


def test_importing_the_simulator_prints_nothing():
    r = subprocess.run([sys.executable, "-c", "import qdframe_hexapod.engines.pybullet_engine, qdframe_hexapod.engines.mujoco_engine"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout == "" and r.stderr == ""  # pybullet's banner is silenced


# where each engine stops integrating a walk stably (benchmarks/timestep_bound.py): the last
# timestep measured stable, and the next one measured, at which walks fall over or fly off
STABLE_EDGE = {"pybullet": (1 / 40, 1 / 36), "mujoco": (1 / 80, 1 / 70)}


@engines
def test_the_timestep_bound_is_where_walks_stop_being_stable(engine):
    """At MAX_TIMESTEP the straight and turning walks stay valid; one measured step coarser, none
    does (the bound is not arbitrary); the tasks and the planning robot refuse what is above it."""
    from qdframe_hexapod.engines.contract import MAX_TIMESTEP, check_timestep
    from qdframe_hexapod.tasks import WalkTask
    from qdframe_hexapod.world import HexapodRobot

    stable, unstable = STABLE_EDGE[engine]
    assert MAX_TIMESTEP[engine] == stable
    genomes = np.array([FORWARD, BACKWARD, TURN_LEFT])
    for timestep, valid in ((stable, True), (unstable, False)):
        with make_simulator(engine, timestep=timestep) as s:
            results = [s.run(t) for t in walk_trajectories(genomes, timestep)]
        assert [r.valid for r in results] == [valid] * len(genomes), (timestep, results)
    assert check_timestep(stable, engine) == stable
    for bad, message in ((0, "timestep must be > 0 s, got 0"), (-0.01, "timestep must be > 0 s, got -0.01"),
                         (1.0, f"timestep 1 s is above the {stable:g} s ({1 / stable:g} Hz) that {engine} integrates stably")):
        for make in (lambda: WalkTask(timestep=bad, engine=engine), lambda: HexapodRobot(timestep=bad, engine=engine)):
            with pytest.raises(ValueError, match=f"^{message.replace('(', '[(]').replace(')', '[)]')}"):
                make()


def test_a_timestep_that_cannot_run_is_one_line_from_validate_and_run(tmp_path):
    recipe = Path(__file__).resolve().parents[3] / "recipes" / "hexapod-single-layer-quick.yaml"
    for value, message in (("0", "timestep must be > 0 s, got 0"), ("-1e-3", "timestep must be > 0 s, got -0.001"),
                           ("1.0", "timestep 1 s is above the 0.025 s (40 Hz) that pybullet integrates stably")):
        for command in (["validate", recipe], ["run", recipe, "--out", tmp_path / "o", "--quiet"]):
            r = subprocess.run([sys.executable, "-m", "qdframe.cli", *map(str, command), "--set", f"task.timestep={value}"],
                               capture_output=True, text=True)
            assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr
            assert message in r.stderr, r.stderr
    assert not (tmp_path / "o").exists()
