import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from hexapod_cases import BACKWARD, FORWARD, TURN_LEFT, bang_bang
from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.robot import PEXOD, urdf_text
from qdframe_hexapod.simulator import Box, Simulator


@pytest.fixture(scope="module")
def sim():
    """One world for the module (building it is the slow part); no conftest.py on purpose: the
    core's tests import their own ``conftest`` module by name."""
    s = Simulator()
    yield s
    s.close()


def walk(sim, genome, **kw):
    return sim.run(walk_trajectories(genome[None], sim.timestep)[0], **kw)


def test_deterministic_across_resets_and_instances(sim):
    a1 = walk(sim, FORWARD)
    walk(sim, TURN_LEFT)
    a2 = walk(sim, FORWARD)
    assert np.array_equal(a1.pose, a2.pose) and np.array_equal(a1.world_pose, a2.world_pose)
    with Simulator() as other:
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


def test_start_pose_in_world_and_start_frame(sim):
    ref = walk(sim, FORWARD)
    moved = walk(sim, FORWARD, start_pose=(1.0, -2.0, math.pi / 2))
    np.testing.assert_allclose(moved.pose, ref.pose, atol=0.02)
    np.testing.assert_allclose(moved.start_world_pose[:2], [1.0, -2.0], atol=0.01)
    # facing +y in the world, walking forward moves +y
    assert moved.world_pose[1] - moved.start_world_pose[1] > 0.5


def test_flip_is_invalid_and_stops_early():
    with Simulator(launch_height=10.0, airborne_time=10.0) as s:
        r = s.run(bang_bang(1200, s.timestep, 2.0, math.pi / 4, -math.pi / 4, 1.0))
    assert r.flipped and not r.valid and r.steps < 1200
    assert r.max_tilt >= math.pi / 2


def test_launch_is_invalid(sim):
    r = sim.run(bang_bang(1200, sim.timestep, 3.0, math.pi / 4, math.pi / 4, 1.0))
    assert r.launched and not r.valid and r.steps < 1200


def test_falling_from_height_counts_as_airborne():
    with Simulator(spawn_clearance=1.0, settle_time=0.01) as s:
        r = s.run(np.zeros((240, 18)))
    assert r.launched and not r.valid


def test_obstacle_collisions_counted():
    traj = walk_trajectories(FORWARD[None], 1 / 240)[0]
    with Simulator(obstacles=[Box((0.45, 0.0, 0.05), (0.05, 0.4, 0.05))]) as s:
        hit = s.run(traj)
        away = s.run(traj, start_pose=(0.0, 3.0, 0.0))
    assert hit.collisions > 0
    assert away.collisions == 0


def test_self_collision_between_legs():
    crossed = np.zeros((120, 18))
    crossed[:, 0], crossed[:, 3] = -1.2, 1.2  # left-front yaws back, left-middle forward: they cross
    reached = {}
    for on in (False, True):
        with Simulator(self_collision=on, settle_time=0.1) as s:
            contacts = []
            s.run(crossed, on_step=lambda k: contacts.append(
                len(s.client.getContactPoints(bodyA=s.robot, bodyB=s.robot))))
            joints = np.array([q[0] for q in s.client.getJointStates(s.robot, list(range(6)))])
            reached[on] = np.abs(joints - crossed[-1, :6]).sum()  # distance from the targets
            assert (sum(contacts) > 0) == on
            if on:
                assert walk(s, FORWARD).pose[0] > 0.5
    assert reached[False] < 0.02  # the legs pass through each other
    assert reached[True] > 0.1  # the legs block and deflect each other


def test_render_frames(sim, tmp_path):
    traj = walk_trajectories(FORWARD[None], sim.timestep)[0][:30]
    result, frames = sim.render(traj, tmp_path, every=10, width=64, height=48)
    assert len(frames) == 3 and result.steps == 30
    img = Image.open(frames[0])
    assert img.size == (64, 48)
    assert np.asarray(img).std() > 0  # not a blank image


@pytest.mark.parametrize("change", [dict(femur_mass=0.18, coxa_mass=0.05), dict(segment_radius=0.02)])
def test_other_robot_specs_load(change):
    spec = replace(PEXOD, **change)
    assert "e-" not in urdf_text(spec)  # positional numbers only
    with Simulator(spec=spec, settle_time=0.1) as s:
        r = s.run(np.zeros((24, 18)))
    assert r.valid and abs(r.pose[0]) < 0.01


def test_deterministic_in_a_fresh_process(sim):
    code = (
        "import json\n"
        "from hexapod_cases import TURN_LEFT\n"
        "from qdframe_hexapod.gait import walk_trajectories\n"
        "from qdframe_hexapod.simulator import Simulator\n"
        "print(json.dumps(Simulator().run(walk_trajectories(TURN_LEFT[None], 1 / 240)[0]).pose.tolist()))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).parent).stdout.strip().splitlines()[-1]
    assert json.loads(out) == walk(sim, TURN_LEFT).pose.tolist()


def test_standing_still_does_not_creep(sim):
    r = sim.run(np.zeros((1200, 18)), start_pose=(1.0, 1.0, 0.5))
    assert np.abs(r.pose[:2]).max() < 1e-3 and abs(r.pose[2]) < 2e-3


def test_importing_the_simulator_prints_nothing():
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-c", "import qdframe_hexapod.simulator"], capture_output=True,
                       text=True)
    assert r.returncode == 0 and r.stdout == "" and r.stderr == ""  # pybullet's banner is silenced
