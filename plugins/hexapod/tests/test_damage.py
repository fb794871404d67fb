"""Damage (world.py's ``damage`` option, robot.py's removed_legs / tibia_scales): the URDF each kind
makes, what the simulated robot then does, and the refusals of bad damage."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hexapod_cases import FORWARD

from qdframe.errors import UserError
from qdframe_hexapod.robot import PEXOD, urdf_text
from qdframe_hexapod.engines.contract import ENGINES
from qdframe_hexapod.world import HexapodRobot

TIMESTEP = 1 / 120


def links(spec):
    return {link.get("name"): link for link in ET.fromstring(urdf_text(spec)).iter("link")}


def test_a_removed_leg_touches_nothing_and_keeps_one_percent_of_its_mass():
    spec = HexapodRobot(damage=[{"leg": 1, "kind": "removed"}]).spec
    intact, damaged = links(PEXOD), links(spec)
    for name, link in damaged.items():
        mass = float(link.find("inertial/mass").get("value"))
        full = float(intact[name].find("inertial/mass").get("value"))
        if name.startswith("leg1_"):
            assert link.find("collision") is None and link.find("visual") is not None
            assert mass == pytest.approx(0.01 * full)
        else:
            assert len(link.findall("collision")) == len(intact[name].findall("collision")) > 0
            assert mass == full


def test_a_shortened_leg_has_a_shorter_tibia_and_its_foot_at_the_end():
    spec = HexapodRobot(damage=[{"leg": 4, "kind": "shortened", "factor": 0.6}]).spec
    tibia = links(spec)["leg4_tibia"]
    cylinder = tibia.find("collision/geometry/cylinder")
    assert float(cylinder.get("length")) == pytest.approx(0.6 * PEXOD.tibia_length)
    foot = [c for c in tibia.findall("collision") if c.find("geometry/sphere") is not None][0]
    assert float(foot.find("origin").get("xyz").split()[2]) == pytest.approx(-0.6 * PEXOD.tibia_length)
    assert float(links(spec)["leg3_tibia"].find("collision/geometry/cylinder").get("length")) == PEXOD.tibia_length


@pytest.mark.parametrize("engine", ENGINES)
def test_a_stuck_leg_holds_its_angles_while_the_others_walk(engine):
    angles = [0.2, -0.3, 0.3]
    robot = HexapodRobot(timestep=TIMESTEP, engine=engine, cycles=2, damage=[{"leg": 2, "kind": "stuck", "angles": angles}])
    traj = robot.trajectory(FORWARD, 0.0)
    assert (traj[:, 6:9] == angles).all() and np.ptp(traj[:, 3:6], axis=0).max() > 0.1
    robot.build([], [])
    seen = []
    sim = robot.simulator
    original = sim.run

    def run(*args, on_step=None, **kw):  # record the joints at every step
        def record(k):
            seen.append(sim.joint_angles())
            if on_step:
                on_step(k)
        return original(*args, on_step=record, **kw)

    sim.run = run
    robot.execute(FORWARD, (0.0, 0.0, 0.0))
    robot.close()
    q = np.array(seen)
    assert np.abs(q[len(q) // 4:, 6:9] - angles).max() < 0.05  # after the first steps, held there
    assert np.ptp(q[:, 3:6], axis=0).max() > 0.1  # the next leg walks


@pytest.mark.parametrize("engine", ENGINES)
def test_damage_changes_the_walk_and_the_intact_robot_is_unchanged(engine):
    def walk(damage):
        robot = HexapodRobot(timestep=TIMESTEP, engine=engine, damage=damage)
        robot.build([], [])
        pose = robot.execute(FORWARD, (0.0, 0.0, 0.0)).pose
        robot.close()
        return pose

    intact = walk(None)
    assert np.array_equal(walk([]), intact)
    for damage in ([{"leg": 0, "kind": "removed"}, {"leg": 4, "kind": "removed"}],
                   [{"leg": 1, "kind": "shortened", "factor": 0.4}]):
        assert np.hypot(*(walk(damage)[:2] - intact[:2])) > 0.02, damage


def test_a_removed_legs_links_have_no_geoms_in_mujoco():
    import mujoco  # a dependency of the hexapod plugin
    from qdframe_hexapod.engines.mujoco_engine import build_model

    model, _, _ = build_model(HexapodRobot(damage=[{"leg": 3, "kind": "removed"}]).spec)
    bodies = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(b)) for b in model.geom_bodyid]
    assert not any(b.startswith("leg3_") for b in bodies if b)
    assert sum(b.startswith("leg0_") for b in bodies if b) == 4  # coxa, femur, tibia and foot


@pytest.mark.parametrize("damage, message", [
    ([{"leg": 1}], r"damage\[0\]: expected a mapping with leg and kind"),
    ([{"leg": 1, "kind": "bent"}], r"damage\[0\]\.kind: must be one of removed, stuck, shortened"),
    ([{"leg": 6, "kind": "removed"}], r"damage\[0\]\.leg: must be a leg index in \[0, 6\)"),
    ([{"leg": 1, "kind": "removed"}, {"leg": 1, "kind": "stuck"}], r"damage\[1\]\.leg: leg 1 is damaged twice"),
    ([{"leg": 1, "kind": "shortened", "factor": 1.5}], r"damage\[0\]\.factor: must be a number in \(0, 1\)"),
    ([{"leg": 1, "kind": "stuck", "angles": [0, 0, 2.0]}], r"damage\[0\]\.angles: must be \[yaw, elevation"),
    ([{"leg": 1, "kind": "removed", "factor": 0.5}], r"damage\[0\]: unknown key 'factor' for kind removed"),
])
def test_bad_damage_is_refused_naming_the_entry(damage, message):
    with pytest.raises(UserError, match=message):
        HexapodRobot(damage=damage)
