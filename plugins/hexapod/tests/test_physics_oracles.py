"""The physics against oracles that do not come from the code under test: walks whose outcome
geometry fixes (a robot stepping in place, one turning in place by the angle its feet sweep), the
tripod's phase against the gait's formula and a first-order servo's response (both engines), the
model each engine builds from a LeggedSpec against the spec's numbers (forward kinematics, masses,
inertias of boxes and cylinders), each damage kind's effect on the model, the world's frame changes
written out with cos / sin, and the safety flags on states constructed by hand.

Few, short walks: the whole file runs in a few seconds."""

import math

import numpy as np
import pytest
from hexapod_cases import FORWARD, TURN_LEFT
from scipy.spatial.transform import Rotation

from qdframe_hexapod.gait import walk_trajectories
from qdframe_hexapod.robot import PEXOD
from qdframe_hexapod.engines import ENGINES, Box, make_simulator
from qdframe_hexapod.engines.contract import in_frame, planar_pose
from stand_ins import ScriptedEngine  # plugins/hexapod/tests

DT = 1 / 240
YAW_SCALE, LIFT_SCALE = math.pi / 8, math.pi / 4  # the primitives' amplitudes (thesis section 3.2.1)
TAU = 0.03  # the servos' time constant, s (the tasks' default servo_tau)
TRIPOD_A, TRIPOD_B = (0, 2, 4), (1, 3, 5)  # left-front, left-rear, right-middle swing first
MIRROR = [3, 4, 5, 0, 1, 2]  # leg i's mirror image across the body's x axis


@pytest.fixture(scope="module", params=ENGINES)
def sim(request):
    s = make_simulator(request.param)
    s.engine = request.param
    yield s
    s.close()


def record(sim, traj, **kw):
    """Run traj and return (result, joint angles (steps, 18) after each step)."""
    seen = []
    result = sim.run(traj, on_step=lambda k: seen.append(sim.joint_angles()), **kw)
    return result, np.array(seen)


# -- geometry of the walk ----------------------------------------------------------------------


def foot_xy(leg: int, p: float, spec=PEXOD) -> np.ndarray:
    """The foot of ``leg`` in the body frame, tibia vertical (elevation 0), at yaw position p in
    [0, 1] (p = 0.5 + yaw / (2 pi/8)): hip + (coxa + femur) along the leg's rest direction turned
    by the yaw, towards +x on both sides."""
    hx, hy = spec.hips[leg]
    yaw = (p - 0.5) * 2 * YAW_SCALE
    if hy > 0:  # a left leg points to +y, turned forwards (clockwise seen from above)
        angle = math.pi / 2 + spec.splays[leg] - yaw
    else:
        angle = -math.pi / 2 - spec.splays[leg] + yaw
    reach = spec.coxa_length + spec.femur_length
    return np.array([hx + reach * math.cos(angle), hy + reach * math.sin(angle)])


def rigid_rotation(a: np.ndarray, b: np.ndarray) -> float:
    """Angle of the least-squares rotation taking points a (k, 2) to b (k, 2) (Kabsch)."""
    a, b = a - a.mean(axis=0), b - b.mean(axis=0)
    u, _, vt = np.linalg.svd(a.T @ b)
    r = (u @ vt).T
    return math.atan2(r[1, 0], r[0, 0])


def test_stepping_in_place_ends_where_it_started(sim):
    """p_s = p_e for every leg: the feet lift and land where they were, the yaw never moves, so
    nothing can carry the body anywhere. Measured: 2 mm (pybullet), 6 mm (MuJoCo) after 2 cycles."""
    traj = walk_trajectories(np.full((1, 12), 0.5), DT, cycles=2)[0]
    assert np.ptp(traj[:, 0::3]) == 0 and np.ptp(traj[:, 1::3]) > 1.5  # the yaw holds, the legs lift
    r = sim.run(traj, start_pose=(0.3, -0.2, 0.7))
    assert r.valid and r.steps == len(traj)
    assert np.hypot(*r.pose[:2]) < 0.01 and abs(r.pose[2]) < 0.01, r.pose
    np.testing.assert_allclose(r.start_world_pose, [0.3, -0.2, 0.7], atol=0.01)


def test_a_symmetric_turn_turns_by_the_angle_its_feet_sweep(sim):
    """TURN_LEFT: in each stance the three feet of a tripod move, relative to the body, from their
    p_e to their p_s positions (elevation 0 at both ends, so those are plain planar forward
    kinematics); feet that hold the ground turn the body by minus that rigid rotation (Kabsch),
    0.263 rad a half cycle for both tripods (they are mirror images), 1.053 rad in 2 cycles. The
    gait is left-right symmetric, so the body turns in place. Tolerance 15 %: the model ignores
    the feet's slip and the rolling of the foot sphere, and the body's rise through the stance
    (measured: +8 % pybullet, +10.5 % MuJoCo); a reversed yaw, a swapped tripod or side, or a
    doubled amplitude is off by far more."""
    p_s, p_e = TURN_LEFT[:6], TURN_LEFT[6:]
    per_half = [-rigid_rotation(np.array([foot_xy(leg, p_e[leg]) for leg in tri]),
                                np.array([foot_xy(leg, p_s[leg]) for leg in tri])) for tri in (TRIPOD_A, TRIPOD_B)]
    assert per_half == pytest.approx([0.26332, 0.26332], abs=1e-4)
    predicted = 4 * per_half[0]  # 2 cycles, 4 stances
    left = sim.run(walk_trajectories(TURN_LEFT[None], DT, cycles=2)[0])
    right = sim.run(walk_trajectories(np.r_[TURN_LEFT[MIRROR], TURN_LEFT[6:][MIRROR]][None], DT, cycles=2)[0])
    assert left.valid and right.valid
    assert left.pose[2] == pytest.approx(predicted, rel=0.15), left.pose
    assert right.pose[2] == pytest.approx(-predicted, rel=0.15), right.pose
    assert np.hypot(*left.pose[:2]) < 0.03 and np.hypot(*right.pose[:2]) < 0.03  # in place


def first_order(t: np.ndarray, kind: str, amplitude: float) -> np.ndarray:
    """Response at times t of dq/dt = (u - q) / TAU to u = amplitude sin(w t) from q(0) = 0
    ("sin"), or to u = amplitude cos(w t) from q(0) = amplitude ("cos"), w = 2 pi (1 Hz)."""
    w = 2 * math.pi
    c = w * TAU
    if kind == "sin":
        return amplitude / (1 + c * c) * (np.sin(w * t) - c * np.cos(w * t) + c * np.exp(-t / TAU))
    steady = amplitude / (1 + c * c) * (np.cos(w * t) + c * np.sin(w * t))
    return steady + (amplitude - amplitude / (1 + c * c)) * np.exp(-t / TAU)


def test_the_tripods_phase_in_the_targets_and_in_both_engines(sim):
    """FORWARD (every leg 0.2 -> 0.8) for one cycle. The gait's formula: a swing has a1 = 0.6,
    a2 = -1, phi = 0.6 and a stance a1 = -0.6, a2 = 1, phi = -0.6, so over the cycle the legs that
    swing first (0, 2, 4) command elevation -pi/4 sin(2 pi t) (lifted in the first half, pressing in
    the second) and yaw -0.6 pi/8 cos(2 pi t), the others the opposite signs; the extension is
    minus the elevation. The engines' joints follow a first-order servo (TAU) of those targets:
    the closed form of its response, within 0.06 rad of the joints read after every step
    (measured: at most 0.044 rad; the tripods swapped would be 1.5 rad off)."""
    traj = walk_trajectories(FORWARD[None], DT, cycles=1)[0]
    t = np.arange(len(traj)) * DT
    w = 2 * math.pi
    b = 0.6 * YAW_SCALE
    for leg in range(6):
        sign = -1.0 if leg in TRIPOD_A else 1.0
        np.testing.assert_allclose(traj[:, 3 * leg], sign * b * np.cos(w * t), atol=1e-12)
        np.testing.assert_allclose(traj[:, 3 * leg + 1], sign * LIFT_SCALE * np.sin(w * t), atol=1e-12)
        np.testing.assert_allclose(traj[:, 3 * leg + 2], -sign * LIFT_SCALE * np.sin(w * t), atol=1e-12)
    result, q = record(sim, traj)
    assert result.valid
    after = t + DT  # step k's angles are read at t = (k + 1) dt
    half = len(t) // 2
    for leg in range(6):
        sign = -1.0 if leg in TRIPOD_A else 1.0
        lift = sign * first_order(after, "sin", LIFT_SCALE)
        assert np.abs(q[:, 3 * leg + 1] - lift).max() < 0.06, leg
        assert np.abs(q[:, 3 * leg + 2] + lift).max() < 0.06, leg
        assert np.abs(q[:, 3 * leg] - sign * first_order(after, "cos", b)).max() < 0.06, leg
        # which legs are in the air: the swing-first tripod in the first half cycle, then the other
        lifted = q[half // 4: 3 * half // 4, 3 * leg + 1].max(), q[half + half // 4: half + 3 * half // 4, 3 * leg + 1].max()
        if leg in TRIPOD_A:
            assert lifted[0] < -0.4 and q[half + half // 4: half + 3 * half // 4, 3 * leg + 1].min() > 0.4
        else:
            assert lifted[1] < -0.4 and q[half // 4: 3 * half // 4, 3 * leg + 1].min() > 0.4


# -- the model each engine builds from the spec ---------------------------------------------------


def link_frames(spec, q: np.ndarray, z: float) -> np.ndarray:
    """(n_joints, 3) world positions of the joint frames (the frame of link j is joint j's) with
    the body at (0, 0, z), level, facing +x, and joints q: hip; hip + coxa along the yawed leg;
    + femur turned down by the elevation (elevation > 0 pushes the femur towards the ground)."""
    out = []
    for leg, (hx, hy) in enumerate(spec.hips):
        yaw, elevation = q[3 * leg], q[3 * leg + 1]
        rest = math.pi / 2 + spec.splays[leg] if hy > 0 else -math.pi / 2 - spec.splays[leg]
        angle = rest - yaw if hy > 0 else rest + yaw  # yaw > 0: the foot forward on both sides
        u = np.array([math.cos(angle), math.sin(angle), 0.0])
        hip = np.array([hx, hy, z])
        knee = hip + spec.coxa_length * u
        ankle = knee + spec.femur_length * (math.cos(elevation) * u + np.array([0, 0, -math.sin(elevation)]))
        out += [hip, knee, ankle]
    return np.array(out)


def engine_link_frames(sim, q: np.ndarray, z: float) -> np.ndarray:
    """The same positions, read from the engine's own forward kinematics."""
    if sim.engine == "mujoco":
        import mujoco

        d = mujoco.MjData(sim.model)
        d.qpos[:7] = [0, 0, z, 1, 0, 0, 0]
        d.qpos[7:] = q
        mujoco.mj_kinematics(sim.model, d)
        return d.xpos[2:2 + len(q)].copy()  # body 1 is the body, 2 + j the link of joint j
    p = sim.client
    p.resetBasePositionAndOrientation(sim.robot, [0, 0, z], [0, 0, 0, 1])
    for j, v in enumerate(q):
        p.resetJointState(sim.robot, j, float(v), 0.0)
    return np.array([p.getLinkState(sim.robot, j, computeForwardKinematics=True)[4] for j in range(len(q))])


def test_the_built_model_has_the_specs_geometry_and_joint_signs(sim):
    """The engine's forward kinematics against the spec's hips, splays and segment lengths, at the
    zero pose and at a pose with every yaw +0.3 (feet forward) and elevation +0.4 (femurs down)."""
    zero = np.zeros(18)
    np.testing.assert_allclose(engine_link_frames(sim, zero, 1.0), link_frames(PEXOD, zero, 1.0), rtol=0, atol=1e-7)
    bent = np.tile([0.3, 0.4, -0.4], 6)
    frames = engine_link_frames(sim, bent, 1.0)
    np.testing.assert_allclose(frames, link_frames(PEXOD, bent, 1.0), rtol=0, atol=1e-7)  # pybullet: float precision
    # hand-checked: leg 1 (left-middle, no splay) yawed 0.3 puts its knee 0.06 sin 0.3 ahead of the hip
    assert frames[4, 0] - frames[3, 0] == pytest.approx(0.06 * math.sin(0.3), abs=1e-7)
    assert frames[5, 2] == pytest.approx(1.0 - 0.085 * math.sin(0.4), abs=1e-7)


def cylinder_inertia(m: float, r: float, length: float) -> list[float]:
    """Principal moments of a solid cylinder: m r^2 / 2 about its axis, m (3 r^2 + l^2) / 12 across."""
    return [m * r * r / 2, m * (3 * r * r + length * length) / 12, m * (3 * r * r + length * length) / 12]


def engine_masses(sim) -> tuple[float, list[float], list[list[float]]]:
    """(body mass, link masses (n_joints,), principal inertias sorted (1 + n_joints, 3)) from the engine."""
    if sim.engine == "mujoco":
        m = sim.model
        return float(m.body_mass[1]), m.body_mass[2:].tolist(), [sorted(i) for i in m.body_inertia[1:].tolist()]
    p = sim.client
    info = [p.getDynamicsInfo(sim.robot, j) for j in range(-1, 18)]
    return info[0][0], [i[0] for i in info[1:]], [sorted(i[2]) for i in info]


def test_masses_and_inertias_are_the_specs_boxes_and_cylinders(sim):
    """Masses from the spec; inertias: the body a solid box, m (b^2 + c^2) / 12; in MuJoCo (which
    reads the URDF's inertia) the segments solid cylinders. pybullet is loaded without
    URDF_USE_INERTIA_FROM_FILE, so Bullet computes the segments' inertia from their collision
    shapes (the coxa's 2.25e-6 kg m^2 about its axis where the cylinder has 1e-6): only the box,
    whose shape is exact, is checked there."""
    spec = PEXOD
    body, links, inertias = engine_masses(sim)
    assert body == spec.body_mass
    assert links == pytest.approx([spec.coxa_mass, spec.femur_mass, spec.tibia_mass] * 6, abs=1e-12)
    assert body + sum(links) == pytest.approx(spec.total_mass) == pytest.approx(1.84)
    bx, by, bz = spec.body_size
    np.testing.assert_allclose(inertias[0], sorted([(by**2 + bz**2) / 12, (bx**2 + bz**2) / 12, (bx**2 + by**2) / 12]),
                               rtol=1e-6)
    if sim.engine == "pybullet":
        return
    r = spec.segment_radius
    for leg in range(6):
        for seg, (mass, length) in enumerate([(0.02, 0.06), (0.08, 0.085), (0.04, 0.14)]):
            np.testing.assert_allclose(inertias[1 + 3 * leg + seg], sorted(cylinder_inertia(mass, r, length)), rtol=1e-6)


def test_joint_limits_torque_and_friction_are_the_specs():
    spec = PEXOD
    with make_simulator("pybullet") as pb:
        p = pb.client
        names = [p.getJointInfo(pb.robot, j)[1].decode() for j in range(p.getNumJoints(pb.robot))]
        assert names == [f"leg{i}_{k}" for i in range(6) for k in ("yaw", "elevation", "extension")]
        for j in range(18):
            info = p.getJointInfo(pb.robot, j)
            limit = (spec.yaw_limit, spec.elevation_limit, spec.extension_limit)[j % 3]
            assert info[8:12] == (-limit, limit, spec.servo_torque, spec.servo_max_velocity)
            assert p.getDynamicsInfo(pb.robot, j)[1] == spec.foot_friction
        assert p.getDynamicsInfo(pb.ground, -1)[1] == 1.0
        params = p.getPhysicsEngineParameters()
        assert params["fixedTimeStep"] == DT and params["gravityAccelerationZ"] == -9.81
    box = Box((1.0, 0.0, 0.05), (0.05, 0.05, 0.05), yaw=0.4)
    with make_simulator("mujoco", obstacles=[box], walls=[box], timestep=1 / 300, servo_tau=0.05) as mj:
        import mujoco

        m = mj.model
        assert m.opt.timestep == 1 / 300 and m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        assert m.nu == 18 and (m.actuator_forcerange == [-spec.servo_torque, spec.servo_torque]).all()
        np.testing.assert_allclose(m.jnt_range[1:, 1], [spec.yaw_limit, spec.elevation_limit, spec.extension_limit] * 6)
        np.testing.assert_allclose(m.jnt_range[1:, 0], -m.jnt_range[1:, 1])
        # torque = kv ((target - q) / tau - dq/dt): gain kv / tau on the target, bias -kv / tau q - kv dq/dt
        np.testing.assert_allclose(m.actuator_gainprm[:, 0], 1.0 / 0.05)
        np.testing.assert_allclose(m.actuator_biasprm[:, :3], np.tile([0.0, -1.0 / 0.05, -1.0], (18, 1)))
        assert (m.dof_armature[6:] == 0.001).all() and (m.dof_armature[:6] == 0).all()
        floor, *boxes = [g for g in range(m.ngeom) if m.geom_bodyid[g] == 0]
        assert m.geom_friction[floor, 0] == spec.foot_friction  # Bullet's product foot x ground 1.0
        assert [m.geom_friction[g, 0] for g in boxes] == [0.5 * spec.foot_friction] * 2  # foot x Bullet's 0.5
        assert all(m.geom_priority[g] > 0 for g in [floor, *boxes])  # their friction wins
        for g in boxes:
            np.testing.assert_allclose(m.geom_size[g], box.half_extents)
            np.testing.assert_allclose(m.geom_pos[g], box.centre)
            np.testing.assert_allclose(m.geom_quat[g], [math.cos(0.2), 0, 0, math.sin(0.2)])
        assert sorted(mj.obstacle_ids | mj.wall_ids) == boxes and len(mj.obstacle_ids) == 1


@pytest.mark.parametrize("self_collision", [False, True])
def test_mujoco_collision_filter_follows_the_leg_rule(self_collision):
    """MuJoCo collides geoms a and b iff contype_a & conaffinity_b or contype_b & conaffinity_a
    (its documented filter): links of different legs meet only with self_collision, a leg never
    meets itself or the body, and every robot geom meets the floor."""
    with make_simulator("mujoco", self_collision=self_collision) as mj:
        m = mj.model
        leg = [-2 if b == 0 else (-1 if b == 1 else (b - 2) // 3) for b in m.geom_bodyid]  # -2 world, -1 body
        for a in range(m.ngeom):
            for b in range(a + 1, m.ngeom):
                meets = bool(m.geom_contype[a] & m.geom_conaffinity[b] or m.geom_contype[b] & m.geom_conaffinity[a])
                if -2 in (leg[a], leg[b]):
                    expected = leg[a] != leg[b]
                elif leg[a] == -1 or leg[b] == -1 or leg[a] == leg[b]:
                    expected = False
                else:
                    expected = self_collision
                assert meets == expected, (a, b, leg[a], leg[b])


# -- damage in the built model --------------------------------------------------------------------


def test_each_damage_kind_in_both_engines_models():
    """removed: the leg's links have no collision shape and 1 % of their masses; shortened: its
    tibia (and the foot at its end) factor x tibia_length; the other legs untouched."""
    from qdframe_hexapod.world import damaged_spec

    spec, stuck = damaged_spec(PEXOD, [{"leg": 1, "kind": "removed"}, {"leg": 4, "kind": "shortened", "factor": 0.6},
                                       {"leg": 5, "kind": "stuck"}])
    assert spec.removed_legs == (1,) and spec.tibia_scales == (1, 1, 1, 1, 0.6, 1)
    assert list(stuck) == [5] and (stuck[5] == 0).all()
    assert spec.total_mass == pytest.approx(1.0 + (5 + 0.01) * 0.14)
    with make_simulator("pybullet", spec=spec) as pb:
        p = pb.client
        for j in range(18):
            shapes = p.getCollisionShapeData(pb.robot, j)
            mass = p.getDynamicsInfo(pb.robot, j)[0]
            full = (PEXOD.coxa_mass, PEXOD.femur_mass, PEXOD.tibia_mass)[j % 3]
            assert (len(shapes) == 0) == (j // 3 == 1), j
            assert mass == pytest.approx(full * (0.01 if j // 3 == 1 else 1.0)), j
        # the tibia's lowest point (foot sphere's bottom) below its joint: factor x 0.14 + 0.02
        pb.run(np.zeros((2, 18)))
        for leg, length in ((4, 0.6 * 0.14), (3, 0.14)):
            j = 3 * leg + 2
            frame = p.getLinkState(pb.robot, j, computeForwardKinematics=True)[4]
            foot = [s for s in p.getCollisionShapeData(pb.robot, j) if s[2] == 2][0]  # the sphere
            com = p.getDynamicsInfo(pb.robot, j)[3]
            assert com[2] + foot[5][2] == pytest.approx(-length)  # the foot's centre in the link frame
            assert foot[3][0] == spec.foot_radius
            assert frame[2] > 0.0
    with make_simulator("mujoco", spec=spec) as mj:
        m = mj.model
        bodies = m.geom_bodyid
        assert not any(2 + 3 <= b < 2 + 6 for b in bodies)  # leg 1's three links: no geom
        np.testing.assert_allclose(m.body_mass[5:8], 0.01 * np.array([0.02, 0.08, 0.04]))
        for leg, length in ((4, 0.6 * 0.14), (3, 0.14)):
            tibia = [g for g in range(m.ngeom) if bodies[g] == 2 + 3 * leg + 2]
            kinds = {int(m.geom_type[g]): g for g in tibia}
            cyl, ball = kinds[int(__import__("mujoco").mjtGeom.mjGEOM_CYLINDER)], kinds[int(__import__("mujoco").mjtGeom.mjGEOM_SPHERE)]
            assert m.geom_size[cyl, 1] == pytest.approx(length / 2)  # MuJoCo's half-length
            assert m.geom_pos[ball, 2] == pytest.approx(-length) and m.geom_size[ball, 0] == 0.02


# -- frames ------------------------------------------------------------------------------------


def test_in_frame_is_the_rotation_by_minus_the_start_yaw():
    # start (1, 1) facing +y: the world point (2, 3) is 2 m ahead and 1 m to the right
    np.testing.assert_allclose(in_frame(np.array([2.0, 3.0, 1.0]), np.array([1.0, 1.0, math.pi / 2])),
                               [2.0, -1.0, 1.0 - math.pi / 2], atol=1e-12)
    start, world = np.array([0.5, -0.3, 2.2]), np.array([-0.4, 0.9, -2.9])
    c, s = math.cos(2.2), math.sin(2.2)
    dx, dy = -0.9, 1.2
    np.testing.assert_allclose(in_frame(world, start), [c * dx + s * dy, -s * dx + c * dy, -5.1 + 2 * math.pi],
                               atol=1e-12)
    assert in_frame(np.array([0.0, 0.0, math.pi]), np.zeros(3))[2] == pytest.approx(math.pi)  # (-pi, pi]


def test_planar_pose_is_scipys_yaw():
    rng = np.random.default_rng(5)
    for quat in rng.normal(size=(20, 4)):
        quat /= np.linalg.norm(quat)
        w, x, y, z = quat
        yaw = Rotation.from_quat([x, y, z, w]).as_euler("ZYX")[0]
        np.testing.assert_allclose(planar_pose(0.3, -0.7, w, x, y, z), [0.3, -0.7, yaw], atol=1e-12)


def engine_yaw(sim) -> float:
    if sim.engine == "mujoco":
        w, x, y, z = sim.data.qpos[3:7]
    else:
        x, y, z, w = sim.client.getBasePositionAndOrientation(sim.robot)[1]
    return Rotation.from_quat([x, y, z, w]).as_euler("ZYX")[0]


def test_a_run_reports_the_world_pose_and_the_start_frame_consistently(sim):
    """world = start + R(start yaw) start-frame pose, yaw added (and wrapped); the world yaw is the
    engine's quaternion's."""
    start = (1.0, -2.0, 2.8)
    r = sim.run(walk_trajectories(TURN_LEFT[None], DT, cycles=1)[0], start_pose=start)
    assert r.valid
    np.testing.assert_allclose(r.start_world_pose, start, atol=0.01)
    c, s = math.cos(r.start_world_pose[2]), math.sin(r.start_world_pose[2])
    x, y, yaw = r.pose
    np.testing.assert_allclose(r.world_pose[:2], r.start_world_pose[:2] + [c * x - s * y, s * x + c * y], atol=1e-9)
    assert r.world_pose[2] == pytest.approx(r.start_world_pose[2] + yaw - 2 * math.pi, abs=1e-9)  # 2.8 + 0.55 wraps
    assert r.world_pose[2] == pytest.approx(engine_yaw(sim), abs=1e-9)


# -- the safety flags on constructed states ----------------------------------------------------------


def place(sim, z: float, rotation: Rotation, vz: float = 0.0) -> None:
    """Put the robot's body at (0, 0, z) with ``rotation``, joints at zero, moving up at vz m/s."""
    x, y, qz, w = rotation.as_quat()
    if sim.engine == "mujoco":
        sim.data.qpos[:7] = [0, 0, z, w, x, y, qz]
        sim.data.qpos[7:] = 0
        sim.data.qvel[:] = 0
        sim.data.qvel[2] = vz
    else:
        p = sim.client
        p.resetBasePositionAndOrientation(sim.robot, [0, 0, z], [x, y, qz, w])
        p.resetBaseVelocity(sim.robot, [0, 0, vz], [0, 0, 0])
        for j in range(18):
            p.resetJointState(sim.robot, j, 0.0, 0.0)


@pytest.mark.parametrize("engine", ENGINES)
def test_flags_on_constructed_states(engine):
    """Upside down (tilt pi): flipped at the first step. Tilted 60 deg in free fall (no torque turns
    it): not flipped, max_tilt 60 deg, launched once it has touched nothing for airborne_time (0.1 s:
    24 steps). Thrown up at 3 m/s, far from the ground: launched when it has risen launch_height
    0.2 m, at t = (v - sqrt(v^2 - 2 g h)) / g = 0.0766 s, in the 19th step (semi-implicit Euler,
    z_n = n v dt - g dt^2 n (n + 1) / 2, crosses 0.2 m between steps 18 and 19 with 4 mm to spare
    either side; pybullet's default damping costs it 1 mm by then)."""
    with make_simulator(engine, airborne_time=0.1, contact_check_every=1) as s:
        s.engine = engine
        place(s, 1.0, Rotation.from_euler("x", math.pi))
        r = s.run(np.zeros((50, 18)), reset=False)
        assert r.flipped and not r.launched and not r.valid and r.steps == 1
        assert r.max_tilt == pytest.approx(math.pi, abs=1e-3)
        place(s, 1.0, Rotation.from_euler("y", 100, degrees=True))
        r = s.run(np.zeros((50, 18)), reset=False)
        assert r.flipped and r.steps == 1 and r.max_tilt == pytest.approx(math.radians(100), abs=1e-3)
        place(s, 1.0, Rotation.from_euler("ZX", [0.4, math.pi / 3]))
        r = s.run(np.zeros((50, 18)), reset=False)
        assert r.launched and not r.flipped and r.steps == 25
        assert r.max_tilt == pytest.approx(math.pi / 3, abs=0.01) and r.max_rise == 0.0
        np.testing.assert_allclose(r.pose, [0, 0, 0], atol=1e-3)  # straight down, no turn
    with make_simulator(engine, airborne_time=10.0, launch_height=0.2) as s:
        s.engine = engine
        place(s, 1.0, Rotation.identity(), vz=3.0)
        r = s.run(np.zeros((60, 18)), reset=False)
        t = (3.0 - math.sqrt(9.0 - 2 * 9.81 * 0.2)) / 9.81
        n = np.arange(1, 30)
        euler = n * 3.0 * DT - 9.81 * DT**2 * n * (n + 1) / 2
        assert r.launched and not r.flipped and r.steps == math.ceil(t / DT) == 1 + np.argmax(euler > 0.2) == 19
        assert 0.2 < r.max_rise < 0.2 + 3.0 * DT and r.max_tilt == pytest.approx(0.0, abs=1e-6)


# -- the tasks: what they hand the engine and what they make of its results ----------------------------


class ScriptedSimulator:
    """A stand-in engine: records the trajectories it is given and returns scripted results, so
    the task's mapping from results to an Evaluation is checked against values written here."""

    def __init__(self, results):
        self.results, self.given = list(results), []

    def run(self, traj):
        self.given.append(np.array(traj))
        return self.results[len(self.given) - 1]


def result(x, y, yaw, flipped=False, launched=False, tilt=0.1):
    from qdframe_hexapod.engines.contract import RunResult

    pose = np.array([x, y, yaw])
    return RunResult(pose=pose, world_pose=pose + 1, start_world_pose=np.ones(3), flipped=flipped,
                     launched=launched, max_tilt=tilt, max_rise=0.0, collisions=0, wall_contacts=0, steps=1)


def direction_error(x, y, yaw):
    """theta = wrap(yaw - 2 atan2(y, x)), the tangent 0 within 0.1 m of the start (fitness.py's
    definition, written out)."""
    beta = 0.0 if math.hypot(x, y) < 0.1 else 2 * math.atan2(y, x)
    return (yaw - beta + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("orientation, lowest", [("direction", -math.pi), ("axis", -math.pi / 2),
                                                 ("unwrapped", -2 * math.pi)])
def test_walk_evaluation_maps_each_result_in_order(orientation, lowest):
    """130 genomes (more than one chunk of 64): each genome's trajectory (clipped to [0, 1]) goes to
    the engine in order; descriptors are the final (x, y), invalid walks (flipped or launched) score
    the orientation's lowest fitness, valid ones -|theta| read as ``orientation``."""
    from qdframe_hexapod.tasks import HexapodWalkTask

    rng = np.random.default_rng(2)
    n = 130
    genomes = rng.uniform(-0.3, 1.3, size=(n, 12))
    poses = rng.uniform([-1, -0.7, -3], [1, 0.7, 3], size=(n, 3))
    poses[5, :2] = [0.05, -0.03]  # closer than 0.1 m: the tangent is 0
    flags = [(i % 7 == 3, i % 11 == 4) for i in range(n)]
    task = HexapodWalkTask(orientation=orientation, timestep=1 / 100, cycles=1)
    task.simulator = ScriptedSimulator([result(*p, *f, tilt=0.01 * i) for i, (p, f) in enumerate(zip(poses, flags))])
    ev = task.evaluate(genomes)
    assert len(task.simulator.given) == n
    for i in (0, 63, 64, 65, 129):
        np.testing.assert_array_equal(task.simulator.given[i],
                                      walk_trajectories(np.clip(genomes[i], 0, 1)[None], 1 / 100, cycles=1)[0])
    np.testing.assert_array_equal(ev.descriptors, poses[:, :2])
    valid = np.array([not (a or b) for a, b in flags])
    np.testing.assert_array_equal(ev.valid, valid)
    theta = np.array([direction_error(*p) for p in poses])
    reading = {"direction": -np.abs(theta), "axis": -np.minimum(np.abs(theta), math.pi - np.abs(theta)),
               "unwrapped": -np.abs(poses[:, 2] - np.where(np.hypot(*poses[:, :2].T) < 0.1, 0.0,
                                                            (2 * np.arctan2(poses[:, 1], poses[:, 0]) + math.pi) % (2 * math.pi) - math.pi))}
    np.testing.assert_allclose(ev.fitness, np.where(valid, reading[orientation], lowest), atol=1e-12)
    assert task.fitness_low == lowest
    np.testing.assert_allclose(ev.extras["orientation_error"], theta, atol=1e-12)
    np.testing.assert_array_equal(ev.extras["yaw"], poses[:, 2])
    np.testing.assert_allclose(ev.extras["max_tilt"], 0.01 * np.arange(n))
    np.testing.assert_array_equal(ev.extras["flipped"], [f[0] for f in flags])
    np.testing.assert_array_equal(ev.extras["launched"], [f[1] for f in flags])


def test_the_tasks_trajectories_follow_their_parameters():
    """swing_height x: the swing's height 1 - x, a2 = 1 - 2 (1 - x); coupling "thesis": the stance's
    height x, "swing_only": 0 (a2 = 1); cycles; the quadruped's trot swings legs 0 and 3 first; the
    baseline's yaw clipped to +-yaw_limit over ``duration``."""
    from qdframe_hexapod.tasks import HexapodSingleLayerTask, HexapodWalkTask
    from qdframe_quadruped.tasks import QuadrupedSingleLayerTask, QuadrupedWalkTask

    w = 2 * math.pi
    for coupling, stance_a2 in (("thesis", 1 - 2 * 0.3), ("swing_only", 1.0)):
        task = HexapodWalkTask(swing_height=0.3, coupling=coupling, cycles=2, timestep=1 / 100)
        traj = task.trajectories(FORWARD[None])[0]
        assert traj.shape == (200, 18)
        t = np.arange(200) / 100
        first_half = (t % 1) < 0.5
        swing_a2 = 1 - 2 * (1 - 0.3)
        for leg in range(6):
            a2 = np.where(first_half == (leg in TRIPOD_A), swing_a2, stance_a2)
            # each primitive runs its half cycle from its own t = 0
            np.testing.assert_allclose(traj[:, 3 * leg + 1], LIFT_SCALE * a2 * np.sin(w * (t % 0.5)), atol=1e-12)
    quad = QuadrupedWalkTask(timestep=1 / 100, cycles=1).trajectories(np.full((1, 8), 0.5))[0]
    assert quad.shape == (100, 12)
    lifted = quad[:50, 1::3].min(axis=0) < -0.5
    assert lifted.tolist() == [True, False, False, True]
    g = np.zeros((1, 18))
    g[0, 0::3] = 1.0  # a1 = 1, a2 = 0, phi = 0: yaw = -pi/8 (cos 2 pi t - 1), up to pi/4
    base = HexapodSingleLayerTask(duration=2.0, timestep=1 / 50, yaw_limit=0.3).trajectories(g)[0]
    t = np.arange(100) / 50
    assert base.shape == (100, 18)
    np.testing.assert_allclose(base[:, 0::3], np.tile(np.clip(-YAW_SCALE * (np.cos(w * t) - 1), -0.3, 0.3)[:, None], 6))
    assert QuadrupedSingleLayerTask(duration=1.0, timestep=1 / 50).trajectories(np.zeros((1, 12)))[0].shape == (50, 12)


def test_the_tasks_pass_their_physics_settings_to_the_engine():
    """timestep, servo_tau, self_collision and the robot reach the model the task's engine builds."""
    from qdframe_hexapod.tasks import HexapodSingleLayerTask, HexapodWalkTask
    from qdframe_quadruped.tasks import QuadrupedWalkTask

    for task in (HexapodWalkTask(engine="mujoco", timestep=1 / 300, servo_tau=0.05, self_collision=True),
                 HexapodSingleLayerTask(engine="mujoco", timestep=1 / 300, servo_tau=0.05, self_collision=True),
                 QuadrupedWalkTask(engine="mujoco", timestep=1 / 300, servo_tau=0.05, self_collision=True)):
        task.setup()
        m = task.simulator.model
        try:
            assert m.opt.timestep == 1 / 300 and m.nu == task.spec.n_joints
            np.testing.assert_allclose(m.actuator_gainprm[:, 0], 1 / 0.05)
            assert m.geom_conaffinity[m.geom_bodyid > 1].all()  # legs collide with other legs
        finally:
            task.close()
        assert task.simulator is None
    pb = HexapodWalkTask()
    pb.setup()
    sim = pb.simulator
    pb.setup()
    assert pb.simulator is sim  # one simulator per worker, made once
    pb.close()
    pb.close()  # closing twice is harmless


def test_the_tasks_interfaces_are_the_documented_ones():
    from qdframe_hexapod.tasks import HexapodPrimitiveTask, HexapodSingleLayerTask, HexapodWalkTask
    from qdframe_quadruped.tasks import QuadrupedPrimitiveTask, QuadrupedSingleLayerTask, QuadrupedWalkTask

    for cls, dim in ((HexapodPrimitiveTask, 3), (QuadrupedPrimitiveTask, 3)):
        t = cls(leg=cls.spec.n_legs - 1)
        assert t.leg == cls.spec.n_legs - 1 and t.genome_dim == dim and t.descriptor_dim == 3
        assert (t.genome_low == -1).all() and (t.genome_high == 1).all() and t.genome_low.shape == (3,)
        assert (t.descriptor_low == 0).all() and (t.descriptor_high == 1).all() and t.descriptor_high.shape == (3,)
        assert t.descriptor_names == ("start position p_s", "end position p_e", "height h")
        assert t.fitness_name == "none: always 0 (novelty search)" and t.fitness_low == 0.0
        ev = t.evaluate([[0.5, -1.0, 0.0], [0.2, 0.4, 0.6]])
        np.testing.assert_allclose(ev.descriptors, [[0.5, 1.0, 1.0], [0.2, 0.4, 0.3]])
    with pytest.raises(ValueError, match=r"^leg must be in 0\.\.5, got -1$"):
        HexapodPrimitiveTask(leg=-1)
    assert HexapodPrimitiveTask(leg=0).leg == 0
    for cls, genome, box in ((HexapodWalkTask, 12, (1.25, 0.8)), (QuadrupedWalkTask, 8, (0.6, 0.6)),
                             (HexapodSingleLayerTask, 18, (1.25, 0.8)), (QuadrupedSingleLayerTask, 12, (0.6, 0.6))):
        t = cls()
        assert t.genome_dim == genome and t.descriptor_dim == 2
        low = 0.0 if "Walk" in cls.__name__ else -1.0
        np.testing.assert_array_equal(t.genome_low, np.full(genome, low))
        np.testing.assert_array_equal(t.genome_high, np.ones(genome))
        np.testing.assert_array_equal(t.descriptor_high, box)
        np.testing.assert_array_equal(t.descriptor_low, -np.array(box))
        assert t.descriptor_low.dtype == float and t.descriptor_names == ("final x in the start frame (m)", "final y (m)")
        assert t.fitness_name == "-|arrival-orientation error| (rad)" and t.fitness_low == -math.pi
        assert t.timestep == 1 / 240 and t.engine == "pybullet" and t.self_collision is False
        assert t.servo_tau == 0.03 and t.min_distance == 0.1 and t.orientation == "direction"
    assert HexapodWalkTask(orientation="axis").fitness_name == "-|arrival-orientation error| (rad), read as 'axis'"
    assert HexapodSingleLayerTask().duration == 5.0 and HexapodSingleLayerTask().yaw_limit == YAW_SCALE
    assert HexapodWalkTask().cycles == 5 and HexapodWalkTask().swing_height == 0.0
    assert HexapodWalkTask().coupling == "swing_only" and HexapodWalkTask().repertoires is None
    assert HexapodWalkTask(cycles=1).cycles == 1


@pytest.mark.parametrize("make, message", [
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodWalkTask(orientation="line"),
     "orientation must be one of direction, unwrapped, axis, got 'line'"),
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodWalkTask(cycles=0),
     r"cycles must be >= 1 \(gait cycles a controller walks\), got 0"),
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodWalkTask(repertoires=["a"] * 5), "repertoires must list 6 legs, got 5"),
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodSingleLayerTask(yaw_limit=0.0), "yaw_limit must be > 0 rad, got 0.0"),
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodWalkTask(timestep=0.015), "timestep 0.015 s must divide 0.5 s"),
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodSingleLayerTask(timestep=1 / 240, duration=0.001),
     "timestep 0.004166666666666667 s must divide 0.001 s"),
    (lambda: __import__("qdframe_hexapod.tasks").tasks.HexapodWalkTask(timestep=0.02, engine="mujoco"),
     "timestep 0.02 s is above the 0.0125 s"),
])
def test_the_tasks_refuse_bad_settings_in_one_line(make, message):
    with pytest.raises(ValueError, match=f"^{message}"):
        make()


def layer1_run(folder, genome, descriptor):
    """A complete run folder holding a container of the given arrays (as the core writes one)."""
    import json

    from qdframe.storage import checkpoint

    folder.mkdir()
    n = len(genome)
    checkpoint.save(folder / "container", {"generation": 0}, {
        "container/occupied": np.ones(n, dtype=bool), "container/genome": genome, "container/descriptor": descriptor,
        "container/fitness": np.zeros(n), "container/id": np.arange(n), "container/parent_id": -np.ones(n, int)})
    (folder / "run.json").write_text(json.dumps({"status": "complete", "recipe_hash": "x"}))
    return folder


def test_load_repertoire_reads_run_folders_and_names_what_is_wrong(tmp_path):
    from qdframe_hexapod.tasks import load_leg_repertoire

    d = np.array([[0.1, 0.9, 1.0], [0.5, 0.5, 0.0]])
    g = np.array([[0.8, -1.0, 0.8], [0.0, 1.0, 0.0]])
    rep = load_leg_repertoire(layer1_run(tmp_path / "leg0", g, d))
    np.testing.assert_array_equal(rep.genotypes, g)
    np.testing.assert_array_equal(rep.descriptors, d)
    one = load_leg_repertoire({"genome": g[:1], "descriptor": d[:1]})  # one primitive is a repertoire
    assert len(one.genotypes) == 1
    np.savez(tmp_path / "wide.npz", genome=np.zeros((3, 12)), descriptor=np.zeros((3, 2)))
    (tmp_path / "junk.npz").write_text("not numpy")
    cases = [
        (tmp_path / "none.npz", f"legs: {tmp_path / 'none.npz'} does not exist"),
        (tmp_path / "junk.npz", f"legs: {tmp_path / 'junk.npz'} is not a run folder or an .npz file ("),
        (tmp_path / "wide.npz", f"legs: {tmp_path / 'wide.npz'} is not a layer-1 leg repertoire: its genomes have 12 "
                                f"values and its descriptors 2 (a leg repertoire, a run of a primitive task, has 3 and 3)"),
        ({"genome": g, "descriptor": np.zeros((2, 2))}, "legs: the given arrays is not a layer-1 leg repertoire: its "
                                                        "genomes have 3 values and its descriptors 2 ("),
        ({"genome": np.zeros((2, 12)), "descriptor": d}, "legs: the given arrays is not a layer-1 leg repertoire: its "
                                                         "genomes have 12 values and its descriptors 3 ("),
        ({"genome": np.zeros(3), "descriptor": np.zeros((2, 3, 1))}, "legs: the given arrays is not a layer-1 leg "
                                                                      "repertoire: its genomes have ? values and its descriptors ? ("),
        ({"genome": g}, "legs: the given arrays is not a layer-1 leg repertoire: its genomes have 3 values and its descriptors 0 ("),
        ({"genome": np.zeros((0, 3)), "descriptor": np.zeros((0, 3))}, "legs: the given arrays has no primitives"),
    ]
    for source, message in cases:
        with pytest.raises(ValueError) as err:
            load_leg_repertoire(source, "legs")
        assert str(err.value).startswith(message), (str(err.value), message)
    with pytest.raises(ValueError, match=r"^repertoire: the given arrays has no primitives$"):
        load_leg_repertoire({"genome": np.zeros((0, 3)), "descriptor": np.zeros((0, 3))})
    from qdframe_hexapod.tasks import HexapodWalkTask

    with pytest.raises(ValueError, match=r"^repertoires\[0\]: .* does not exist$"):
        HexapodWalkTask(repertoires=[str(tmp_path / "none.npz")] * 6)


# -- versatility and the layer-1 study, on run folders made here ------------------------------------


def run_folder(folder, recipe: dict, **parts):
    """A complete run folder: recipe.yaml and one checkpoint holding each part's arrays."""
    import json

    import yaml

    from qdframe.storage import checkpoint

    folder.mkdir(parents=True)
    arrays = {}
    for part, values in parts.items():
        n = len(values["genome"])
        arrays[f"{part}/occupied"] = np.ones(n, dtype=bool)
        for k, v in {"fitness": np.zeros(n), "id": np.arange(n), "parent_id": -np.ones(n, int), **values}.items():
            arrays[f"{part}/{k}"] = np.asarray(v)
    checkpoint.save(folder / "container", {"generation": 0}, arrays)
    (folder / "run.json").write_text(json.dumps({"status": "complete", "recipe_hash": "x"}))
    (folder / "recipe.yaml").write_text(yaml.safe_dump(recipe))
    return folder


def nearest(points: np.ndarray, queries: np.ndarray) -> np.ndarray:
    """Index of the nearest point for each query, by brute force."""
    return np.argmin(((queries[:, None, :] - points[None, :, :]) ** 2).sum(axis=-1), axis=1)


@pytest.mark.parametrize("coupling, x", [("swing_only", 0.0), ("thesis", 0.3)])
def test_versatility_counts_the_used_candidates_by_brute_force(tmp_path, coupling, x):
    from qdframe_hexapod.study.versatility import face_queries, versatility

    faces = face_queries(2)
    np.testing.assert_allclose(faces, [[a, b, h] for h in (0.0, 1.0) for a in (0.25, 0.75) for b in (0.25, 0.75)])
    rng = np.random.default_rng(4)
    legs = []
    # a primitive on the face h = 0 whose Voronoi cell there is +-1 mm around (0.5025, 0.5025): the
    # 200-a-side lattice has a point in it, a 201-a-side one none (its points near 0.5 are 0.5, 0.505);
    # the neighbours' distances differ, so no lattice point is a tie
    cluster = np.array([[0.5025, 0.5025, 0], [0.5005, 0.5025, 0], [0.5046, 0.5025, 0], [0.5025, 0.5006, 0], [0.5025, 0.5047, 0]])
    for leg in range(6):
        d = np.vstack([rng.uniform(size=(30 + leg, 3)), cluster])
        np.savez(tmp_path / f"leg{leg}.npz", genome=rng.uniform(-1, 1, size=(len(d), 3)), descriptor=d)
        legs.append(d)
    genomes = rng.uniform(size=(5, 12))
    task = {"type": "hexapod_walk", "repertoires": [str(tmp_path / f"leg{i}.npz") for i in range(6)]}
    if x:  # else the defaults: swing_height 0, coupling swing_only
        task.update(coupling=coupling, swing_height=x)
    run = run_folder(tmp_path / "layer2", {"task": task},
                     container={"genome": genomes, "descriptor": np.zeros((5, 2))})
    v = versatility(run, resolution=8)
    lattice = face_queries(8)
    assert lattice.shape == (128, 3)
    assert v["controllers"] == 5 and len(v["legs"]) == 6
    for leg, d in enumerate(legs):
        candidates = set(nearest(d, lattice).tolist())
        p_s, p_e = genomes[:, leg], genomes[:, 6 + leg]
        swing = np.column_stack([p_s, p_e, np.full(5, 1 - x)])
        stance = np.column_stack([p_e, p_s, np.full(5, x if coupling == "thesis" else 0.0)])
        used = set(nearest(d, np.vstack([swing, stance])).tolist()) & candidates
        assert v["legs"][leg] == {"leg": leg, "repertoire": len(d), "candidates": len(candidates), "used": len(used),
                                  "versatility": len(used) / len(candidates)}
    assert v["mean"] == pytest.approx(np.mean([row["versatility"] for row in v["legs"]]))
    bare = run_folder(tmp_path / "bare", {"task": {"type": "hexapod_walk"}}, container={"genome": genomes, "descriptor": np.zeros((5, 2))})
    with pytest.raises(ValueError, match=r"bare: the run names no layer-1 repertoires \(task\.repertoires\)$"):
        versatility(bare)
    assert face_queries().shape == (2 * 200**2, 3)
    default = versatility(run)  # the default lattice, 200 a side
    lattice = face_queries(200)
    for leg, d in enumerate(legs):
        assert default["legs"][leg]["candidates"] == len(set(nearest(d, lattice).tolist()))


def cells_filled(points: np.ndarray, n: int) -> float:
    return len({tuple(np.minimum((p * n).astype(int), n - 1)) for p in points}) / n**3


def test_layer1_study_of_a_run_made_here(tmp_path, capsys):
    """Archive members born by generation from their ids (init 4, batches of 2), coverage by
    counting the distinct cells, the random collection redrawn as documented."""
    from qdframe.cli import main
    from qdframe_hexapod.study import layer1 as L

    ids = np.array([0, 2, 5, 6, 9, 11])  # generations 0, 0, 1, 2, 3, 4
    rng = np.random.default_rng(8)
    desc = rng.uniform(size=(6, 3))
    desc[0] = [0.5, 0.5, 0.5]  # in the central cube
    desc[1] = [1.0, 0.0, 0.999]  # on the faces: the last cells
    pop = rng.uniform(size=(3, 3))
    run = run_folder(tmp_path / "leg0", {"init_size": 4, "batch_size": 2, "budget": {"generations": 4}},
                     container={"genome": np.zeros((6, 3)), "descriptor": desc, "id": ids},
                     population={"genome": np.zeros((3, 3)), "descriptor": pop})
    s = L.study(run, seed=3)
    assert s["grids"] == [5, 10, 20] and s["generations"] == [0, 1, 2, 3, 4]
    order = np.argsort([0, 0, 1, 2, 3, 4], kind="stable")
    assert s["archive_size"] == [2, 3, 4, 5, 6]
    for g in (5, 10, 20):
        assert s["archive_coverage"][g] == pytest.approx([cells_filled(desc[order][:c], g) for c in (2, 3, 4, 5, 6)])
        assert s["final"]["archive"][f"coverage_{g}"] == pytest.approx(cells_filled(desc, g))
        assert s["final"]["population"][f"coverage_{g}"] == pytest.approx(cells_filled(pop, g))
    assert L.coverage(np.array([[1.0, 1.0, 1.0], [0.99, 0.99, 0.99], [0.0, 0.0, 0.0]]), 2) == 2 / 8
    assert L.coverage(np.zeros((0, 3)), 5) == 0.0
    assert s["final"]["archive"]["size"] == 6 and s["final"]["population"]["size"] == 3
    assert s["final"]["archive"]["centre_share"] == pytest.approx(np.mean(np.all(np.abs(desc - 0.5) < 0.25, axis=1)))
    # the random collection: draws of 2 x size uniform genotypes, the invalid ones dropped
    draw = np.random.default_rng(3).uniform(-1, 1, size=(6, 3))
    draw = draw[(np.abs(draw[:, 0] + (1 - draw[:, 2]) / 2 - 0.5) <= 0.5)]
    expected = np.column_stack([(1 - draw[:, 2]) / 2, (1 - draw[:, 2]) / 2 + draw[:, 0], (1 - draw[:, 1]) / 2])
    assert len(expected) == 3  # the first draw is enough
    np.testing.assert_allclose(L.random_collection(3, 3), expected)
    many = L.random_collection(500, 1)
    assert many.shape == (500, 3) and (many[:, 1] >= 0).all() and (many[:, 1] <= 1).all()
    assert s["final"]["random"]["size"] == 3
    assert s["final"]["random"]["coverage_10"] == pytest.approx(cells_filled(L.random_collection(3, 3), 10))
    empty = L.slice_spread(np.array([[0.1, 0.5, 0.5]]))
    assert empty["size"] == 0 and math.isnan(empty["cv"])
    # the command: the JSON, the figure and one line per collection
    assert main(["layer1-study", str(run), "--out", str(tmp_path / "study")]) == 0
    out = capsys.readouterr().out
    written = __import__("json").loads((tmp_path / "study" / "layer1_study.json").read_text())
    assert written["archive_size"] == s["archive_size"] and written["final"] == __import__("json").loads(
        __import__("json").dumps(s["final"]))
    assert (tmp_path / "study" / "layer1_evolution.png").read_bytes()[:4] == b"\x89PNG"
    lines = out.splitlines()
    cov = ", ".join(f"{g}^3 {cells_filled(desc, g):.1%}" for g in (5, 10, 20))
    assert lines[0] == f"   archive:      6 primitives, coverage {cov}"
    assert lines[1].startswith("population:      3 primitives, coverage 5^3 ")
    assert lines[2].startswith("    random:      3 primitives")
    share = s["final"]["archive"]["centre_share"]
    cut = s["final"]["archive"]["slice"]
    tail = f" (uniform about {(cut['size'] / 100) ** -0.5:.3f})" if cut["size"] else ""
    assert lines[3] == (f"   archive: {share:.1%} in the central cube (uniform 12.5%); slice of {cut['size']} "
                        f"starting in [0.45, 0.55): cell counts' CV {cut['cv']:.3f}{tail}")
    assert lines[4:] == [str(tmp_path / "study" / "layer1_study.json"), str(tmp_path / "study" / "layer1_evolution.png")]
    assert main(["layer1-study", str(run)]) == 0  # the default folder: RUN_DIR/layer1-study
    assert (run / "layer1-study" / "layer1_study.json").exists()


# -- the planning robot over a scripted engine: trips, steps, reset-free runs ------------------------




def world_result(pose, valid=True, walls=0):
    from qdframe_hexapod.engines.contract import RunResult

    return RunResult(pose=np.zeros(3), world_pose=np.array(pose, dtype=float), start_world_pose=np.zeros(3),
                     flipped=not valid, launched=False, max_tilt=0.0, max_rise=0.0, collisions=99,
                     wall_contacts=walls, steps=1)


def test_trips_are_swinging_legs_running_into_box_sides():
    """Half cycles of 60 steps (1/120 s): legs 0, 2, 4 swing in steps 0-59, 120-179, the others in
    60-119. Box 7 is terrain, box 9 a wall. Counted by hand: onsets at steps 10 (leg 0, side),
    70 (leg 1, side), 130 (leg 0, side) are trips; 20 (leg 1 in stance), 30 (leg 0 landing on a
    top, |n_z| 0.9), 80 (the body), 131 (leg 1 in stance) are other contacts; the contact present
    at step 0 and its continuation, a continuing contact and the wall are neither."""
    from qdframe_hexapod.world import HexapodRobot

    script = {0: [(2, 7, 0.0)], 1: [(2, 7, 0.0)], 10: [(1, 7, 0.1)], 20: [(4, 7, 0.0)], 30: [(0, 7, 0.9)],
              40: [(5, 9, 0.0)], 70: [(4, 7, -0.2)], 80: [(-1, 7, 0.0)], 130: [(1, 7, 0.1)],
              131: [(1, 7, 0.1), (3, 7, 0.0)]}
    robot = HexapodRobot(timestep=1 / 120, cycles=2, transition=0.1)
    robot.simulator, robot.obstacle_ids = ScriptedEngine(script, [world_result([1.0, 2.0, 0.5], walls=2)]), frozenset({7})
    step = robot.execute(FORWARD, (0.0, 0.0, 0.0), 0.25)
    assert (step.collisions, robot.last_other_contacts, step.wall_contacts) == (3, 4, 2)
    assert step.valid and step.energy == 0.75 and step.seconds == 2.0
    np.testing.assert_array_equal(step.pose, [1.0, 2.0, 0.5])
    call = robot.simulator.calls[0]
    assert call["reset"] is True and call["start_pose"] == (0.0, 0.0, 0.0) and len(call["traj"]) == 240
    # from the pose it reported: reset-free, a 12-step ramp from the joints' angles (0.05) first;
    # swing half cycles now counted from the controller's own first step (12): by hand, step 5 (in the
    # ramp) and 80 (leg 0, whose stance half began at 72) are other contacts, 67 and 73 trips
    script2 = {5: [(1, 7, 0.1)], 67: [(0, 7, 0.1)], 73: [(4, 7, 0.1)], 80: [(2, 7, 0.1)]}
    robot.simulator = ScriptedEngine(script2, [world_result([1.5, 2.0, 0.5], valid=False), world_result([0, 0, 0])])
    step = robot.execute(FORWARD, step.pose, 0.0)
    assert (step.collisions, robot.last_other_contacts) == (2, 2) and not step.valid
    assert step.seconds == pytest.approx(252 / 120) and step.energy == 1.0
    call = robot.simulator.calls[0]
    assert call["reset"] is False
    first = robot.trajectory(FORWARD, 0.0)
    ramp = np.array([0.05 + (first[0] - 0.05) * (i + 1) / 12 for i in range(12)])
    np.testing.assert_allclose(call["traj"][:12], ramp, atol=1e-15)
    np.testing.assert_array_equal(call["traj"][12:], first)
    # an invalid step (a fall): the next controller is placed and settled anew, no ramp
    robot.execute(FORWARD, step.pose, 0.0)
    assert robot.simulator.calls[1]["reset"] is True and len(robot.simulator.calls[1]["traj"]) == 240


def test_the_planning_robot_trajectory_follows_its_settings():
    from qdframe_hexapod.world import HexapodRobot

    robot = HexapodRobot(timestep=1 / 100, cycles=1, coupling="thesis",
                         damage=[{"leg": 3, "kind": "stuck", "angles": [0.1, 0.2, -0.2]}])
    traj = robot.trajectory(FORWARD, 0.3)
    t = np.arange(100) / 100
    assert traj.shape == (100, 18)
    np.testing.assert_allclose(traj[:50, 1], LIFT_SCALE * (1 - 2 * 0.7) * np.sin(2 * math.pi * t[:50]), atol=1e-12)
    np.testing.assert_allclose(traj[:50, 4], LIFT_SCALE * (1 - 2 * 0.3) * np.sin(2 * math.pi * t[:50]), atol=1e-12)
    assert (traj[:, 9:12] == [0.1, 0.2, -0.2]).all()
    assert robot.radius == pytest.approx(brute_footprint(PEXOD) + 0.02, abs=1e-6)
    assert HexapodRobot(radius=0.5).radius == 0.5 and HexapodRobot(margin=0.1).radius == pytest.approx(brute_footprint(PEXOD) + 0.1, abs=1e-6)


def brute_footprint(spec, n: int = 20001) -> float:
    """max over legs and yaws in +-pi/8 of |hip + (coxa + femur) u(rest + yaw)| + foot radius, on a fine grid."""
    best = 0.0
    for leg, (hx, hy) in enumerate(spec.hips):
        rest = math.pi / 2 + spec.splays[leg] if hy > 0 else -math.pi / 2 - spec.splays[leg]
        a = rest + np.linspace(-YAW_SCALE, YAW_SCALE, n)
        reach = spec.coxa_length + spec.femur_length
        best = max(best, np.hypot(hx + reach * np.cos(a), hy + reach * np.sin(a)).max())
    return best + spec.foot_radius


def test_footprint_radius_is_the_farthest_foot_edge():
    from dataclasses import replace

    from qdframe_hexapod.world import footprint_radius
    from qdframe_quadruped.robot import QUADRUPED

    assert footprint_radius(PEXOD) == pytest.approx(brute_footprint(PEXOD), abs=1e-6)
    assert footprint_radius(PEXOD) == pytest.approx(0.289, abs=5e-4)  # the documented value
    assert footprint_radius(QUADRUPED) == pytest.approx(brute_footprint(QUADRUPED), abs=1e-6)
    tiny = replace(PEXOD, coxa_length=0.001, femur_length=0.001, foot_radius=0.001)
    assert footprint_radius(tiny) == pytest.approx(math.hypot(0.12, 0.10))  # the body's corner is farther


def test_build_drops_the_robot_above_the_tallest_terrain_box():
    from qdframe_hexapod.world import HexapodRobot

    robot = HexapodRobot(engine="mujoco", spawn_clearance=0.02)
    robot.build(walls=[((3.0, 0.0, 0.5), (0.05, 1.0, 0.5))],
                obstacles=[((1.0, 0.0, 0.02), (0.02, 0.02, 0.02)), ((1.5, 0.0, 0.03), (0.02, 0.02, 0.03))])
    sim = robot.simulator
    try:
        assert sim.spawn_height == pytest.approx(PEXOD.standing_height + 0.02 + 0.06)  # walls do not count
        assert len(robot.obstacle_ids) == 2 and len(robot.wall_ids) == 1
        assert robot.obstacle_ids == sim.obstacle_ids and robot.wall_ids == sim.wall_ids
        m = sim.model
        np.testing.assert_allclose(sorted(m.geom_size[g][2] for g in robot.obstacle_ids), [0.02, 0.03])
        np.testing.assert_allclose(m.geom_pos[next(iter(robot.wall_ids))], [3.0, 0.0, 0.5])
    finally:
        robot.close()
    assert robot.simulator is None
    robot.close()


@pytest.mark.parametrize("damage, message", [
    ([{"leg": 1, "kind": "stuck", "factor": 0.5}],
     "damage[0]: unknown key 'factor' for kind stuck (keys: leg, kind, angles)"),
    ([{"leg": 1, "kind": "shortened", "angles": [0, 0, 0]}],
     "damage[0]: unknown key 'angles' for kind shortened (keys: leg, kind, factor)"),
    ([{"leg": 2, "kind": "removed", "x": 1, "a": 2}], "damage[0]: unknown key 'a' for kind removed (keys: leg, kind)"),
    (["leg 1"], "damage[0]: expected a mapping with leg and kind, got 'leg 1'"),
    ([{"kind": "removed"}], "damage[0]: expected a mapping with leg and kind, got {'kind': 'removed'}"),
    ([{"leg": True, "kind": "removed"}], "damage[0].leg: must be a leg index in [0, 6), got True"),
    ([{"leg": 1.0, "kind": "removed"}], "damage[0].leg: must be a leg index in [0, 6), got 1.0"),
    ([{"leg": -1, "kind": "removed"}], "damage[0].leg: must be a leg index in [0, 6), got -1"),
    ([{"leg": 0, "kind": "shortened"}, {"leg": 0, "kind": "removed"}], "damage[1].leg: leg 0 is damaged twice"),
    ([{"leg": 0, "kind": "stuck"}, {"leg": 0, "kind": "shortened"}], "damage[1].leg: leg 0 is damaged twice"),
    ([{"leg": 0, "kind": "shortened", "factor": True}], "damage[0].factor: must be a number in (0, 1), got True"),
    ([{"leg": 0, "kind": "shortened", "factor": 1}], "damage[0].factor: must be a number in (0, 1), got 1"),
    ([{"leg": 0, "kind": "shortened", "factor": 0}], "damage[0].factor: must be a number in (0, 1), got 0"),
    ([{"leg": 0, "kind": "shortened", "factor": "half"}], "damage[0].factor: must be a number in (0, 1), got 'half'"),
    ([{"leg": 0, "kind": "stuck", "angles": [0, 0]}],
     "damage[0].angles: must be [yaw, elevation, extension] rad within the joint limits [1.571, 0.785, 0.785], got [0, 0]"),
    ([{"leg": 0, "kind": "stuck", "angles": [1.6, 0, 0]}], "damage[0].angles: must be [yaw, elevation, extension] rad"),
    ([{"leg": 0, "kind": "stuck", "angles": [0, 0.8, 0]}], "damage[0].angles: must be [yaw, elevation, extension] rad"),
    ([{"leg": 0, "kind": "stuck", "angles": [0, 0, True]}], "damage[0].angles: must be [yaw, elevation, extension] rad"),
    ([{"leg": 0, "kind": "stuck", "angles": "0 0 0"}], "damage[0].angles: must be [yaw, elevation, extension] rad"),
    ([{"leg": i, "kind": "removed" if i % 2 else "stuck"} for i in range(6)],
     "damage: every one of the 6 legs is removed or stuck, so the robot cannot move; leave at least one leg that can"),
])
def test_bad_damage_is_refused_with_its_exact_message(damage, message):
    from qdframe.errors import UserError
    from qdframe_hexapod.world import damaged_spec

    with pytest.raises(UserError) as err:
        damaged_spec(PEXOD, damage)
    assert str(err.value).startswith(message), str(err.value)


def test_damage_at_the_edges_of_its_ranges_is_taken():
    from qdframe_hexapod.world import damaged_spec

    spec, stuck = damaged_spec(PEXOD, [{"leg": 0, "kind": "stuck", "angles": [-math.pi / 2, math.pi / 4, -math.pi / 4]},
                                       {"leg": 5, "kind": "shortened", "factor": 0.999},
                                       {"leg": 3, "kind": "removed"}, {"leg": 1, "kind": "removed"},
                                       {"leg": 2, "kind": "shortened"}])
    assert spec.removed_legs == (1, 3) and spec.tibia_scales == (1, 1, 0.5, 1, 1, 0.999)
    np.testing.assert_array_equal(stuck[0], [-math.pi / 2, math.pi / 4, -math.pi / 4])
    assert damaged_spec(PEXOD, []) == (PEXOD, {})
    five = [{"leg": i, "kind": "removed"} for i in range(5)]
    assert damaged_spec(PEXOD, five)[0].removed_legs == (0, 1, 2, 3, 4)  # one leg left: allowed


def test_the_planning_robot_refuses_bad_settings(tmp_path):
    import yaml

    from qdframe.errors import UserError
    from qdframe_hexapod.world import HexapodRobot, walks_settings

    for kw, message in ((dict(repertoires=["a"] * 5), "repertoires: expected 6 layer-1 run folders, got 5"),
                        (dict(cycles=0), "cycles: must be a whole number >= 1 (gait cycles a controller walks), got 0"),
                        (dict(cycles=True), "cycles: must be a whole number >= 1"),
                        (dict(cycles=2.0), "cycles: must be a whole number >= 1"),
                        (dict(transition=-0.01), "transition: must be >= 0 s, got -0.01")):
        with pytest.raises(UserError) as err:
            HexapodRobot(**kw)
        assert str(err.value).startswith(message), str(err.value)
    assert HexapodRobot(cycles=1, transition=0.0).transition_steps == 0
    run = tmp_path / "walks"
    run.mkdir()
    (run / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "hexapod_walk", "repertoires": ["r"] * 6}}))
    assert walks_settings(run) == {"repertoires": ["r"] * 6, "timestep": 1 / 240, "coupling": "swing_only",
                                   "engine": "pybullet", "cycles": 5}
    (run / "recipe.yaml").write_text(yaml.safe_dump({"task": {"type": "hexapod_walk", "repertoires": ["r"] * 5}}))
    with pytest.raises(UserError, match=r"task\.repertoires: expected the 6 layer-1 run folders, got \['r', 'r', 'r', 'r', 'r'\]"):
        walks_settings(run)
    (run / "recipe.yaml").write_text("just text\n")
    with pytest.raises(UserError, match=r"recipe.yaml: task: not a hexapod_walk run \(task None\)"):
        walks_settings(run)


# -- the robot's spec and its URDF ------------------------------------------------------------------


def test_legged_spec_numbers_and_refusals():
    from dataclasses import replace

    from qdframe_hexapod.robot import LeggedSpec, REMOVED_MASS_FRACTION

    assert REMOVED_MASS_FRACTION == 0.01
    assert PEXOD.n_legs == 6 and PEXOD.n_joints == 18 and PEXOD.standing_height == pytest.approx(0.16)
    assert [PEXOD.is_left(i) for i in range(6)] == [True] * 3 + [False] * 3
    assert [PEXOD.leg_direction(i) for i in range(6)] == pytest.approx(
        [math.pi / 2 - 0.3, math.pi / 2, math.pi / 2 + 0.3, -math.pi / 2 + 0.3, -math.pi / 2, -math.pi / 2 - 0.3])
    assert PEXOD.total_mass == pytest.approx(1.0 + 6 * 0.14)
    two = replace(PEXOD, removed_legs=(0, 4))
    assert two.total_mass == pytest.approx(1.0 + (4 + 2 * 0.01) * 0.14)
    short = replace(PEXOD, tibia_scales=(1, 1, 1, 1, 0.5, 1))
    assert short.tibia(4) == pytest.approx(0.07) and short.tibia(3) == 0.14 and PEXOD.tibia(0) == 0.14
    assert replace(PEXOD, tibia_scales=(1,) * 6).tibia(2) == 0.14
    for kw, message in ((dict(hips=()), "a LeggedSpec needs one splay per hip and at least one leg, got 0 hips and 6 splays"),
                        (dict(splays=(0.0,) * 5), "a LeggedSpec needs one splay per hip and at least one leg, got 6 hips and 5 splays"),
                        (dict(removed_legs=(6,)), "removed_legs must be leg indices in [0, 6), got (6,)"),
                        (dict(removed_legs=(-1,)), "removed_legs must be leg indices in [0, 6), got (-1,)"),
                        (dict(tibia_scales=(1.0,) * 5), "tibia_scales needs one factor in (0, 1] per leg, got (1.0, 1.0, 1.0, 1.0, 1.0)"),
                        (dict(tibia_scales=(1.0,) * 5 + (1.1,)), "tibia_scales needs one factor in (0, 1] per leg"),
                        (dict(tibia_scales=(1.0,) * 5 + (0.0,)), "tibia_scales needs one factor in (0, 1] per leg")):
        with pytest.raises(ValueError) as err:
            LeggedSpec(**kw)
        assert str(err.value).startswith(message), str(err.value)
    LeggedSpec(removed_legs=(0, 5), tibia_scales=(1.0,) * 6)  # the edges are legal


def test_the_urdf_numbers_are_the_specs_in_positional_notation(tmp_path):
    import xml.etree.ElementTree as ET
    from dataclasses import replace

    from qdframe_hexapod.robot import urdf_path, urdf_text

    spec = replace(PEXOD, coxa_mass=2e-6, segment_radius=0.003, removed_legs=(2,))
    root = ET.fromstring(urdf_text(spec))
    assert root.get("name") == "hexapod"
    links = {link.get("name"): link for link in root.iter("link")}
    inertia = links["leg0_coxa"].find("inertial/inertia")
    text = {k: inertia.get(k) for k in ("ixx", "iyy", "izz", "ixy")}
    assert not any("e" in v for v in text.values()) and text["ixy"] == "0"
    expected = cylinder_inertia(2e-6, 0.003, 0.06)
    assert [float(text[k]) for k in ("ixx", "iyy", "izz")] == pytest.approx(expected, rel=1e-6)
    assert float(links["leg2_coxa"].find("inertial/mass").get("value")) == pytest.approx(2e-8)
    assert links["leg0_coxa"].find("inertial/origin").get("xyz") == "0.03 0 0"
    assert links["leg0_tibia"].find("inertial/origin").get("xyz") == "0 0 -0.07"
    joints = {j.get("name"): j for j in root.iter("joint")}
    assert joints["leg0_yaw"].find("axis").get("xyz") == "0 0 -1" and joints["leg3_yaw"].find("axis").get("xyz") == "0 0 1"
    limit = joints["leg1_elevation"].find("limit")
    assert (float(limit.get("lower")), float(limit.get("upper")), float(limit.get("effort")), float(limit.get("velocity"))) == (
        -math.pi / 4, math.pi / 4, 2.5, 8.0)
    assert joints["leg1_extension"].find("origin").get("xyz") == "0.085 0 0"
    path = urdf_path(spec)
    assert path.read_text() == urdf_text(spec) and urdf_path(spec) == path
    assert urdf_path(PEXOD) != path and path.name.startswith("hexapod_") and path.suffix == ".urdf"
    assert not [p for p in path.parent.glob(f".{path.name}.*")]  # no half-written file left


# -- the run rules each engine keeps --------------------------------------------------------------


@pytest.mark.parametrize("engine", ENGINES)
def test_settling_and_the_spawn_height(engine):
    """Dropped from 1 m above its standing height with 0.1 s (24 steps) of settling: after the run's
    first step the body has fallen 25 steps, g dt^2 25 x 26 / 2 = 5.53 cm (semi-implicit Euler);
    airborne_time 0 is one step (the run's second, with contacts checked every step)."""
    heights = []
    with make_simulator(engine, spawn_clearance=1.0, settle_time=0.1, airborne_time=0.0, contact_check_every=1) as s:
        s.engine = engine
        r = s.run(np.zeros((50, 18)), on_step=lambda k: heights.append(body_z(s)))
    assert s.spawn_height == pytest.approx(PEXOD.standing_height + 1.0)
    assert heights[0] == pytest.approx(PEXOD.standing_height + 1.0 - 9.81 * DT**2 * 25 * 26 / 2, abs=1e-3)
    assert r.launched and r.steps == 2


def body_z(sim) -> float:
    if sim.engine == "mujoco":
        return float(sim.data.qpos[2])
    return sim.client.getBasePositionAndOrientation(sim.robot)[0][2]


def test_timestep_checks_and_the_tilt():
    from qdframe_hexapod.engines.contract import MAX_TIMESTEP, RunResult, check_timestep, tilt

    assert MAX_TIMESTEP == {"pybullet": 1 / 40, "mujoco": 1 / 80}
    assert check_timestep(1 / 80, "mujoco") == 1 / 80 and isinstance(check_timestep(1, "ode"), float)
    with pytest.raises(ValueError, match=r"^timestep 0\.0125001 s is above the 0\.0125 s \(80 Hz\) that mujoco integrates "
                                         r"stably \(at coarser steps its walks fall over or fly off\); use a smaller one, "
                                         r"such as 1/240 \(pybullet\) or 1/300 \(MuJoCo\)$"):
        check_timestep(0.0125001, "mujoco")
    with pytest.raises(ValueError, match=r"^timestep must be > 0 s, got -0\.5$"):
        check_timestep(-0.5, "pybullet")
    assert tilt(1.0) == 0.0 and tilt(1.5) == 0.0 and tilt(-3.0) == math.pi and tilt(0.5) == pytest.approx(math.pi / 3)
    r = result(0, 0, 0)
    assert r.valid and not result(0, 0, 0, flipped=True).valid and not result(0, 0, 0, launched=True).valid
    assert isinstance(r, RunResult)


def test_baseline_targets_are_the_layer1_functions_per_leg():
    """Leg-major genome [a1, a2, phi] per leg: yaw = -pi/8 (a1 (cos 2 pi t - 1) + phi) clipped to
    +-yaw_limit, elevation = pi/4 a2 sin 2 pi t, extension = -elevation; one genome (1-D) is one row."""
    from qdframe_hexapod.baseline import baseline_trajectories

    g = np.array([0.5, -1.0, 0.2, -0.3, 0.4, -0.8, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.5, -1.0, 0.7, -0.2, 0.1])
    traj = baseline_trajectories(g, 1 / 50, duration=1.0, yaw_limit=0.5)
    t = np.arange(50) / 50
    w = 2 * math.pi
    assert traj.shape == (1, 50, 18)
    for leg in range(6):
        a1, a2, phi = g[3 * leg: 3 * leg + 3]
        yaw = np.clip(-YAW_SCALE * (a1 * (np.cos(w * t) - 1) + phi), -0.5, 0.5)
        np.testing.assert_allclose(traj[0, :, 3 * leg], yaw, atol=1e-12)
        np.testing.assert_allclose(traj[0, :, 3 * leg + 1], LIFT_SCALE * a2 * np.sin(w * t), atol=1e-12)
        np.testing.assert_allclose(traj[0, :, 3 * leg + 2], -LIFT_SCALE * a2 * np.sin(w * t), atol=1e-12)
    np.testing.assert_array_equal(baseline_trajectories(np.stack([g, g]), 1 / 50, 1.0, 0.5)[1], traj[0])
    with pytest.raises(ValueError, match=r"^a single-layer genome has 3 genes per leg, got 17$"):
        baseline_trajectories(np.zeros(17), 1 / 50)


def test_the_layer1_figure_draws_the_study(tmp_path, monkeypatch):
    """Figure 4.2's panel, read from the matplotlib figure as it is saved: coverage curves in % per
    grid, the final population and random coverage as horizontal lines, archive size on a twin axis."""
    import matplotlib
    from matplotlib.figure import Figure

    from qdframe_hexapod.study import layer1 as L

    ids = np.arange(8)
    desc = np.random.default_rng(1).uniform(size=(8, 3))
    run = run_folder(tmp_path / "leg1", {"init_size": 4, "batch_size": 2, "budget": {"generations": None}},
                     container={"genome": np.zeros((8, 3)), "descriptor": desc, "id": ids},
                     population={"genome": np.zeros((4, 3)), "descriptor": desc[:4]})
    saved = {}
    original = Figure.savefig

    def keep(self, path, **kw):
        saved["figure"], saved["kw"] = self, kw
        return original(self, path, **kw)

    monkeypatch.setattr(Figure, "savefig", keep)
    paths = L.write_study(run, tmp_path / "out")
    assert paths == [tmp_path / "out" / "layer1_study.json", tmp_path / "out" / "layer1_evolution.png"]
    assert matplotlib.get_backend().lower() == "agg" and saved["kw"] == {"dpi": 120}
    s = L.study(run)
    assert s["generations"] == [0, 1, 2]  # no generation budget: the last member's generation
    ax, twin = saved["figure"].axes
    assert ax.get_xlabel() == "generation" and ax.get_ylabel() == "coverage (%)" and ax.get_ylim() == (0, 100)
    assert ax.get_title() == "Layer 1: repertoire evolution (thesis figure 4.2b)"
    assert twin.get_ylabel() == "archive size (primitives)" and twin.yaxis.label.get_color() == "tab:red"
    curves = ax.get_lines()
    assert [c.get_label() for c in curves] == ["archive coverage (5$^3$ grid)", "archive coverage (10$^3$ grid)",
                                               "archive coverage (20$^3$ grid)", "final population (4), 10$^3$ grid",
                                               "final random (4), 10$^3$ grid"]
    assert [c.get_color() for c in curves] == ["tab:cyan", "tab:blue", "navy", "tab:green", "tab:orange"]
    assert [c.get_linestyle() for c in curves[3:]] == ["--", ":"]
    for c, g in zip(curves, (5, 10, 20)):
        np.testing.assert_allclose(c.get_xdata(), [0, 1, 2])
        np.testing.assert_allclose(c.get_ydata(), [100 * cells_filled(desc[:k], g) for k in (4, 6, 8)])
    np.testing.assert_allclose(curves[3].get_ydata(), 100 * cells_filled(desc[:4], 10))
    np.testing.assert_allclose(curves[4].get_ydata(), 100 * cells_filled(L.random_collection(4, 0), 10))
    size = twin.get_lines()[0]
    assert size.get_label() == "archive size" and size.get_color() == "tab:red"
    np.testing.assert_allclose(size.get_ydata(), [4, 6, 8])
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [c.get_label() for c in curves] + ["archive size"]
    assert legend._loc == 4 and legend.get_texts()[0].get_fontsize() == 7  # lower right, small
    assert saved["figure"].get_size_inches().tolist() == [7, 4.2]


def test_a_robot_plugins_own_legs_and_bounds():
    """A plugin's walk task with five legs (an odd leg count) and whole-number descriptor bounds:
    the genome is 2 x 5 genes, the bounds floats; timesteps must divide the half cycle."""
    from dataclasses import replace

    from qdframe_hexapod.tasks import WalkTask

    class FiveLegs(WalkTask):
        spec = replace(PEXOD, hips=PEXOD.hips[:5], splays=PEXOD.splays[:5])
        swing_first = (0, 2, 4)
        walk_low, walk_high = np.array([-1, -1]), np.array([1, 1])

    task = FiveLegs()
    assert task.genome_dim == 10 and task.descriptor_low.dtype == float and task.descriptor_high.dtype == float
    np.testing.assert_array_equal(task.descriptor_low, [-1.0, -1.0])
    assert task.trajectories(np.full((1, 10), 0.5)).shape == (1, 1200, 15)
    with pytest.raises(ValueError, match=r"^timestep 0\.02459\d* s must divide 0\.5 s$"):
        FiveLegs(timestep=1.5 / 61)  # divides 1.5 s, not the half cycle


def test_layer1_study_edges_marks_and_the_command_line(tmp_path, capsys):
    from qdframe.cli import main
    from qdframe_hexapod.study import layer1 as L

    assert L.coverage(np.array([[0.3, 0.3, 0.3]]), 5) == 1 / 125
    assert L.coverage(np.array([[-0.1, 0.5, 1.2], [0.0, 0.5, 0.99]]), 2) == 1 / 8  # clipped into the edge cells
    # seed 0's first draw of 2 x 3 genotypes holds only 2 valid ones: a second draw of 6 follows
    rng = np.random.default_rng(0)
    kept = np.zeros((0, 3))
    while len(kept) < 3:
        g = rng.uniform(-1, 1, size=(6, 3))
        kept = np.vstack([kept, g[np.abs(g[:, 0] + (1 - g[:, 2]) / 2 - 0.5) <= 0.5]])
    np.testing.assert_allclose(L.random_collection(3, 0), np.column_stack(
        [(1 - kept[:3, 2]) / 2, (1 - kept[:3, 2]) / 2 + kept[:3, 0], (1 - kept[:3, 1]) / 2]))
    pop = np.random.default_rng(2).uniform(size=(300, 3))
    run = run_folder(tmp_path / "leg2", {"init_size": 2, "batch_size": 1, "budget": {"generations": 100}},
                     container={"genome": np.zeros((3, 3)), "descriptor": pop[:3], "id": np.array([0, 50, 101])},
                     population={"genome": np.zeros((300, 3)), "descriptor": pop})
    s = L.study(run)
    assert s["generations"] == [int(2.5 * i) for i in range(41)]  # 41 marks, rounded down
    assert s["archive_size"] == [1] + [1] * 19 + [2] * 20 + [3]  # born at generations 0, 49, 100
    # the random collection is seeded (default 0): 300 points fill a seed-dependent share of 5^3 cells
    assert s["final"]["random"]["coverage_5"] == cells_filled(L.random_collection(300, 0), 5)
    assert s["final"]["random"]["coverage_5"] != cells_filled(L.random_collection(300, 1), 5)
    assert L.study(run, seed=1)["final"]["random"]["coverage_5"] == cells_filled(L.random_collection(300, 1), 5)
    early = run_folder(tmp_path / "early", {"init_size": 4, "batch_size": 2, "budget": {"generations": None}},
                       container={"genome": np.zeros((2, 3)), "descriptor": pop[:2], "id": np.array([0, 1])},
                       population={"genome": np.zeros((2, 3)), "descriptor": pop[:2]})
    early_study = L.study(early)  # only initial members, no budget: generation 0 alone
    assert early_study["generations"] == [0] and early_study["archive_size"] == [2]
    paths = L.write_study(run, tmp_path / "a" / "b")  # the folder and its parents are made
    assert all(p.exists() for p in paths)
    with pytest.raises(SystemExit):
        main(["layer1-study", "--help"])
    assert "output folder (default RUN_DIR/layer1-study)" in " ".join(capsys.readouterr().out.split())
    (run / "run.json").write_text('{"status": "running"}')
    assert main(["layer1-study", str(run), "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"qdframe: error: layer1-study: {run} is not a complete run (status: running)"), err
    assert not (tmp_path / "c").exists()


@pytest.mark.parametrize("kw, message", [
    (dict(servo_tau=0.0), "servo_tau must be > 0 s (the servos' time constant), got 0.0"),
    (dict(servo_tau=-0.01), "servo_tau must be > 0 s (the servos' time constant), got -0.01"),
    (dict(min_distance=-0.1), "min_distance must be >= 0 m, got -0.1"),
])
def test_walk_parameters_that_cannot_walk_are_refused_when_the_task_is_made(kw, message):
    from qdframe_hexapod.tasks import SingleLayerTask, WalkTask

    for cls in (WalkTask, SingleLayerTask):
        with pytest.raises(ValueError) as err:
            cls(**kw)
        assert str(err.value) == message
