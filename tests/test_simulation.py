"""Tests of vmwbc.sim.world: the PyBullet iCub agrees with its Pinocchio model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from vmwbc.errors import VmwbcInputError
from vmwbc.frames import GRAVITY, SOLES
from vmwbc.model.robot import Robot, load_robot
from vmwbc.sim.world import World

RANDOM_CONFIGURATIONS = 20


@pytest.fixture(scope="module")
def robot(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("VMWBC_CACHE_DIR", str(tmp_path_factory.mktemp("vmwbc-cache")))
        return load_robot()


@pytest.fixture(scope="module")
def world(robot: Robot) -> World:
    with World(robot) as world:
        yield world


@pytest.fixture(scope="module")
def fixed_world(robot: Robot) -> World:
    with World(robot, fixed_base=True) as world:
        yield world


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(2015)


def random_configuration(robot: Robot, rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
    """A random base pose within 1 m of the origin and joints within their limits.

    ``margin`` keeps that fraction of each joint's range away from both limits.
    """
    span = robot.position_upper - robot.position_lower
    q = np.empty(robot.nq)
    q[:3] = rng.uniform(-1.0, 1.0, 3)
    q[3:7] = pin.Quaternion(pin.exp3(rng.uniform(-np.pi, np.pi, 3))).coeffs()
    q[7:] = robot.position_lower + span * rng.uniform(margin, 1.0 - margin, robot.na)
    return q


def bullet_joint_indices(world: World) -> dict[str, int]:
    """PyBullet index of each joint, by name (link ``i`` is the child of joint ``i``)."""
    return {
        p.getJointInfo(world.body, index, physicsClientId=world.client)[1].decode(): index
        for index in range(p.getNumJoints(world.body, physicsClientId=world.client))
    }


def bullet_link_placements(world: World) -> dict[int, pin.SE3]:
    """World placement of each PyBullet link frame, keyed by the Pinocchio joint moving it.

    The base (Pinocchio joint 1) from its inertial-frame pose and PyBullet's own transforms,
    the other links from PyBullet's forward kinematics.
    """
    robot, body, client = world.robot, world.body, world.client
    com_position, com_orientation = p.getBasePositionAndOrientation(body, physicsClientId=client)
    inertial = p.getDynamicsInfo(body, -1, physicsClientId=client)
    inverse = p.invertTransform(inertial[3], inertial[4])
    base = p.multiplyTransforms(com_position, com_orientation, *inverse)
    placements = {1: pin.XYZQUATToSE3(np.concatenate(base))}
    for name, index in bullet_joint_indices(world).items():
        state = p.getLinkState(body, index, computeForwardKinematics=True, physicsClientId=client)
        placements[robot.model.getJointId(name)] = pin.XYZQUATToSE3(np.concatenate(state[4:6]))
    return placements


def bullet_center_of_mass(world: World) -> np.ndarray:
    """Mass-weighted mean of the link centres of mass PyBullet reports."""
    body, client = world.body, world.client
    masses = [p.getDynamicsInfo(body, -1, physicsClientId=client)[0]]
    centres = [p.getBasePositionAndOrientation(body, physicsClientId=client)[0]]
    for index in bullet_joint_indices(world).values():
        masses.append(p.getDynamicsInfo(body, index, physicsClientId=client)[0])
        state = p.getLinkState(body, index, computeForwardKinematics=True, physicsClientId=client)
        centres.append(state[0])
    return np.average(np.array(centres), axis=0, weights=masses)


def standing_torques(
    robot: Robot, q: np.ndarray, v: np.ndarray, q_standing: np.ndarray
) -> np.ndarray:
    """Torques that hold the robot still on both feet: gravity carried by the soles, plus a PD.

    At rest (v = 0, v̇ = 0) the equation of motion reduces to g(q) = Sᵀτ + J_cᵀ f, with J_c
    the two sole Jacobians (12 × 38, LOCAL) and f the two sole wrenches. Its 6 base rows
    g_b = J_c,bᵀ f do not contain τ: their least-norm solution f shares the weight between the
    feet. The 32 joint rows then give τ = g_j − J_c,jᵀ f. A stiff joint PD about the standing
    posture, τ += K_p (θ* − θ) − K_d θ̇, absorbs what this static balance leaves out.
    """
    model, data = robot.model, robot.data
    pin.computeGeneralizedGravity(model, data, q)
    contact_jacobian = np.vstack(
        [
            pin.computeFrameJacobian(model, data, q, robot.frame_ids[sole], pin.LOCAL)
            for sole in SOLES
        ]
    )
    wrenches = np.linalg.lstsq(contact_jacobian[:, :6].T, data.g[:6], rcond=None)[0]
    gravity = data.g[6:] - contact_jacobian[:, 6:].T @ wrenches
    return gravity + 50.0 * (q_standing[7:] - q[7:]) - 2.0 * v[6:]


def hold_standing(world: World, steps: int, push: np.ndarray | None = None) -> None:
    """Run ``steps`` steps under :func:`standing_torques`, the waist pushed by ``push`` (N)."""
    for _ in range(steps):
        q, v = world.state()
        world.apply_torques(standing_torques(world.robot, q, v, world.standing_configuration))
        if push is not None:
            world.apply_external_force("waist", push)
        world.step()


def test_pybullet_body_has_the_models_joints_and_mass(world: World, robot: Robot) -> None:
    body, client = world.body, world.client
    indices = bullet_joint_indices(world)
    assert sorted(indices) == sorted(robot.joint_names)
    joint_types = {p.getJointInfo(body, i, physicsClientId=client)[2] for i in indices.values()}
    assert joint_types == {p.JOINT_REVOLUTE}
    links = [-1, *indices.values()]
    mass = sum(p.getDynamicsInfo(body, link, physicsClientId=client)[0] for link in links)
    assert mass == pytest.approx(robot.total_mass, rel=1e-6)
    assert mass == pytest.approx(33.06, abs=0.005)


def test_frames_center_of_mass_and_mass_matrix_match_pinocchio(
    world: World, robot: Robot, rng: np.random.Generator
) -> None:
    model, data = robot.model, robot.data
    for _ in range(RANDOM_CONFIGURATIONS):
        q = random_configuration(robot, rng)
        world.set_state(q, np.zeros(robot.nv))
        pin.framesForwardKinematics(model, data, q)
        links = bullet_link_placements(world)
        for frame_id in robot.frame_ids.values():
            frame = model.frames[frame_id]
            in_bullet = links[frame.parentJoint] * frame.placement
            assert in_bullet.translation == pytest.approx(data.oMf[frame_id].translation, abs=1e-6)

        assert bullet_center_of_mass(world) == pytest.approx(
            pin.centerOfMass(model, data, q), abs=1e-6
        )

        # PyBullet's free-base mass matrix: 6 base rows, then joints in PyBullet's index order.
        bullet_index = bullet_joint_indices(world)
        joint_positions = np.zeros(robot.na)
        joint_positions[[bullet_index[name] for name in robot.joint_names]] = q[7:]
        bullet_mass_matrix = np.array(
            p.calculateMassMatrix(world.body, list(joint_positions), physicsClientId=world.client)
        )
        order = [6 + bullet_index[name] for name in robot.joint_names]
        joint_block = bullet_mass_matrix[np.ix_(order, order)]
        mass_matrix = pin.crba(model, data, q)
        mass_matrix = np.triu(mass_matrix) + np.triu(mass_matrix, 1).T
        assert (
            np.abs(joint_block - mass_matrix[6:, 6:]).max()
            <= 1e-6 * np.abs(mass_matrix[6:, 6:]).max()
        )


def test_state_round_trip_gives_the_hand_velocities_pybullet_reports(
    world: World, robot: Robot, rng: np.random.Generator
) -> None:
    model, data = robot.model, robot.data
    bullet_index = bullet_joint_indices(world)
    for _ in range(5):
        q = random_configuration(robot, rng)
        v = rng.normal(size=robot.nv)
        world.set_state(q, v)
        q_read, v_read = world.state()
        assert q_read[:3] == pytest.approx(q[:3], abs=1e-12)
        assert abs(q_read[3:7] @ q[3:7]) == pytest.approx(1.0, abs=1e-12)
        assert q_read[7:] == pytest.approx(q[7:], abs=1e-12)
        assert v_read == pytest.approx(v, abs=1e-12)

        pin.forwardKinematics(model, data, q_read, v_read)
        pin.updateFramePlacements(model, data)
        for hand in ("left_hand", "right_hand"):
            frame_id = robot.frame_ids[hand]
            link_index = bullet_index[model.names[model.frames[frame_id].parentJoint]]
            link = p.getLinkState(
                world.body,
                link_index,
                computeLinkVelocity=True,
                computeForwardKinematics=True,
                physicsClientId=world.client,
            )
            point = data.oMf[frame_id].translation
            # PyBullet gives the velocity of the link's centre of mass: move it to the point.
            bullet_velocity = np.array(link[6]) + np.cross(link[7], point - np.array(link[0]))
            velocity = pin.getFrameVelocity(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)
            assert velocity.linear == pytest.approx(bullet_velocity, abs=1e-6)


def test_gravity_torques_hold_a_fixed_base_posture(
    fixed_world: World, robot: Robot, rng: np.random.Generator
) -> None:
    """Pinocchio's g(q) joint part holds any posture of the welded robot for 1 s."""
    q = random_configuration(robot, rng, margin=0.2)
    q[:3] = [0.0, 0.0, 1.5]  # high enough for no limb to reach the ground
    fixed_world.set_state(q, np.zeros(robot.nv))
    for _ in range(1000):
        q_now, _ = fixed_world.state()
        gravity = pin.computeGeneralizedGravity(robot.model, robot.data, q_now)
        fixed_world.apply_torques(gravity[6:])
        fixed_world.step()
    q_end, _ = fixed_world.state()
    assert np.abs(q_end[7:] - q[7:]).max() <= 1e-3


def test_standing_still_on_flat_soles_carrying_the_weight(world: World, robot: Robot) -> None:
    world.reset()
    hold_standing(world, 500)
    assert world.time == pytest.approx(0.5)
    q, _ = world.state()
    for sole in SOLES:
        tilt = np.degrees(np.arccos(robot.frame_placement(q, sole).rotation[2, 2]))
        assert tilt <= 1.0
    contacts = world.foot_contacts()
    normal_force = sum(contact.normal_forces.sum() for contact in contacts.values())
    assert normal_force == pytest.approx(robot.total_mass * GRAVITY, rel=0.02)

    polygon = world.support_polygon()
    edges = np.roll(polygon, -1, axis=0) - polygon
    to_cop = world.center_of_pressure()[:2] - polygon
    assert np.all(edges[:, 0] * to_cop[:, 1] - edges[:, 1] * to_cop[:, 0] > 0), (
        "the centre of pressure lies inside the counter-clockwise polygon of support"
    )
    for sole, contact in contacts.items():
        foot = robot.frame_placement(q, sole)
        assert foot.actInv(contact.center_of_pressure)[:2] == pytest.approx(
            robot.sole_corners[sole][:, :2].mean(axis=0), abs=0.08
        )


def test_contact_wrenches_account_for_the_momentum_rate(world: World, robot: Robot) -> None:
    """Newton–Euler over one step: ground wrench + push + gravity = rate of change of momentum.

    With h = (m ċ, L_O) the linear momentum and the angular momentum about the world origin,
    m (ċ⁺ − ċ)/Δt = Σ f + F − m g ẑ and (L_O⁺ − L_O)/Δt = Σ (o × f + m_o) + r × F + c × (−m g ẑ),
    the feet's wrenches (f, m_o) being taken about their sole origins o, the push F at r.
    """
    model, data = robot.model, robot.data
    push = np.array([12.0, -8.0, 0.0])

    def momentum(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        centroidal = pin.computeCentroidalMomentum(model, data, q, v)
        center = data.com[0]
        return centroidal.linear.copy(), centroidal.angular + np.cross(center, centroidal.linear)

    world.reset()
    hold_standing(world, 200, push)
    q, v = world.state()
    linear, angular = momentum(q, v)
    pushed_at = robot.frame_position(q, "waist")
    center = robot.center_of_mass(q)
    hold_standing(world, 1, push)
    q_after, v_after = world.state()
    linear_after, angular_after = momentum(q_after, v_after)
    weight = np.array([0.0, 0.0, -robot.total_mass * GRAVITY])
    contacts = world.foot_contacts()
    force = sum(contact.force for contact in contacts.values())
    moment = sum(
        np.cross(robot.frame_position(q_after, sole), contact.force) + contact.moment
        for sole, contact in contacts.items()
    )
    assert (linear_after - linear) / world.time_step == pytest.approx(
        force + push + weight, abs=0.01
    )
    assert (angular_after - angular) / world.time_step == pytest.approx(
        moment + np.cross(pushed_at, push) + np.cross(center, weight), abs=0.01
    )


def test_torques_are_clipped_to_the_effort_limits(world: World, robot: Robot) -> None:
    world.reset()
    signs = np.where(np.arange(robot.na) % 2 == 0, 1.0, -1.0)
    applied = world.apply_torques(2.0 * signs * robot.effort_limit)
    assert applied.tau == pytest.approx(signs * robot.effort_limit)
    assert applied.clipped == robot.joint_names
    assert world.apply_torques(np.zeros(robot.na)).clipped == ()


def test_a_torque_command_is_held_until_the_next_one(robot: Robot) -> None:
    tau = np.linspace(-2.0, 2.0, robot.na)
    with World(robot) as held, World(robot) as repeated:
        held.apply_torques(tau)
        for _ in range(3):
            held.step()
            repeated.apply_torques(tau)
            repeated.step()
        for a, b in zip(held.state(), repeated.state(), strict=True):
            assert a == pytest.approx(b, abs=1e-12)
        held.reset()  # and a reset commands no torque
        held.step()
        repeated.reset()
        repeated.apply_torques(np.zeros(robot.na))
        repeated.step()
        for a, b in zip(held.state(), repeated.state(), strict=True):
            assert a == pytest.approx(b, abs=1e-12)


def test_only_the_feet_can_touch_the_ground_by_default(robot: Robot) -> None:
    def links_with_collisions(world: World) -> set[int]:
        links = range(-1, p.getNumJoints(world.body, physicsClientId=world.client))
        return {link for link in links
                if p.getCollisionShapeData(world.body, link, physicsClientId=world.client)}

    with World(robot) as feet_only, World(robot, feet_only_contact=False) as every_link:
        assert links_with_collisions(feet_only) == feet_only._feet_links
        assert len(links_with_collisions(every_link)) > 10


def test_reset_returns_to_rest_in_the_standing_configuration(world: World, robot: Robot) -> None:
    world.set_state(world.standing_configuration + 0.01, np.ones(robot.nv))
    world.step()
    world.reset()
    q, v = world.state()
    assert world.time == 0.0
    assert q == pytest.approx(world.standing_configuration, abs=1e-12)
    assert v == pytest.approx(np.zeros(robot.nv), abs=1e-12)


@pytest.mark.parametrize(
    ("tau", "message"),
    [
        (np.zeros(31), r"tau: got an array of shape \(31,\), expected shape \(32,\).*joint"),
        (np.r_[np.nan, np.zeros(31)], r"tau: got \[nan .*expected finite numbers"),
    ],
)
def test_bad_torques_are_refused(world: World, tau: np.ndarray, message: str) -> None:
    with pytest.raises(VmwbcInputError, match=message) as error:
        world.apply_torques(tau)
    assert "\n" not in str(error.value)
