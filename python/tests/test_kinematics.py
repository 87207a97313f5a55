"""FK, frames, poses and Jacobians against independent oracles (closed form, ElementTree URDF FK,
finite differences)."""

import math

import numpy as np
import pytest

import armkin
from conftest import (ROBOTS_DIR, finite_difference_jacobian, random_configurations, rng,
                      urdf_chain_fk)

# (file, base, tip) chains without mimic joints, for the ElementTree oracle.
URDF_CHAINS = [
    ("ur5.urdf", "base_link", "tool0"),
    ("panda.urdf", "panda_link0", "panda_link8"),
    ("kuka_kr210.urdf", None, None),
    ("iiwa14.urdf", None, "iiwa_link_ee"),
]


def load_chain(name, base, tip):
    robot = armkin.load_urdf(ROBOTS_DIR / name, base=base, tip=tip)
    return robot, robot.frame_names[0], robot.tool


def test_rrp_fk_matches_the_closed_form(rrp):
    L1, L2 = 0.31, 0.30
    q = random_configurations(rrp, 50, rng(1))
    positions = rrp.fk_batch(q)
    for i, (t1, t2, d) in enumerate(q):
        reach = L2 + d
        expected = [reach * math.cos(t2) * math.cos(t1 + math.pi / 2),
                    reach * math.cos(t2) * math.sin(t1 + math.pi / 2),
                    L1 + reach * math.sin(t2)]
        np.testing.assert_allclose(rrp.fk([t1, t2, d]).position, expected, rtol=0, atol=1e-14)
        np.testing.assert_allclose(positions[i], expected, rtol=0, atol=1e-14)
        T_frame = rrp.fk_batch(q[i:i + 1], frame="shoulder", pose=True)[0]
        assert np.array_equal(T_frame, rrp.fk(q[i], frame="shoulder").matrix)


def test_rrp_parameters_change_the_geometry():
    robot = armkin.robots.rrp(L1=0.5, L2=0.2, d_max=0.6)
    assert robot.parameters["L1"] == 0.5
    assert robot.upper_limits[2] == 0.6
    np.testing.assert_allclose(robot.fk([0, 0, 0.1]).position, [0, 0.3, 0.5], atol=1e-15)


@pytest.mark.parametrize("name, base, tip", URDF_CHAINS)
def test_urdf_fk_matches_elementtree_oracle(name, base, tip):
    robot, base_link, tip_link = load_chain(name, base, tip)
    for q in random_configurations(robot, 20, rng(2)):
        expected = urdf_chain_fk(ROBOTS_DIR / name, base_link, tip_link, q)
        np.testing.assert_allclose(robot.fk(q).matrix, expected, rtol=0, atol=1e-12)


def test_fk_frames_and_relative_poses(ur5):
    q = random_configurations(ur5, 1, rng(3))[0]
    T_root_tool = ur5.fk(q).matrix
    assert np.array_equal(ur5.fk(q, frame="tool0").matrix, T_root_tool)
    assert np.array_equal(ur5.fk(q, frame=ur5.tool_frame).matrix, T_root_tool)
    T_root_elbow = ur5.fk(q, frame="forearm_link").matrix
    T_elbow_tool = ur5.fk(q, frame="tool0", relative_to="forearm_link").matrix
    np.testing.assert_allclose(T_root_elbow @ T_elbow_tool, T_root_tool, rtol=0, atol=1e-14)
    np.testing.assert_allclose(ur5.fk(q, frame=0).matrix, np.eye(4), atol=0)


def test_pose_representations_agree():
    generator = rng(4)
    for _ in range(20):
        rpy = generator.uniform(-3, 3, 3) * [1, 0.5, 1]
        pose = armkin.Pose(position=[0.1, -0.2, 0.3], rpy=rpy)
        R = pose.rotation
        np.testing.assert_allclose(pose.rpy, rpy, atol=1e-12)
        x, y, z, w = pose.quaternion
        assert w >= 0
        from_quaternion = armkin.Pose(quaternion=[x, y, z, w]).rotation
        np.testing.assert_allclose(from_quaternion, R, atol=1e-12)
        np.testing.assert_allclose(armkin.rotation_from_rpy(rpy), R, atol=1e-15)
        np.testing.assert_allclose(armkin.quaternion_from_rotation(R), pose.quaternion, atol=0)
        assert np.array_equal(np.asarray(pose), pose.matrix)
        assert np.asarray(pose, dtype=np.float32).dtype == np.float32
        np.testing.assert_allclose((pose.inverse() @ pose).matrix, np.eye(4), atol=1e-15)
        assert np.array_equal(armkin.Pose(pose.matrix).matrix, pose.matrix)
    assert armkin.rotation_distance(np.eye(3), armkin.rotation_from_rpy([0, 0, 0.5])) == \
        pytest.approx(0.5, abs=1e-15)


def builtin_and_urdf_robots():
    robots = [armkin.robots.builtin(name) for name in armkin.robots.names()]
    robots += [load_chain(*chain)[0] for chain in URDF_CHAINS]
    return robots


@pytest.mark.parametrize("robot", builtin_and_urdf_robots(), ids=lambda r: r.name)
def test_jacobian_matches_finite_differences(robot):
    for q in random_configurations(robot, 5, rng(5), margin=1e-2):
        J = robot.jacobian(q)
        assert J.shape == (6, robot.dof)
        expected = finite_difference_jacobian(lambda x: robot.fk(x).matrix, q)
        np.testing.assert_allclose(J, expected, rtol=0, atol=1e-7)
        R = robot.fk(q).rotation
        local = np.vstack([R.T @ J[:3], R.T @ J[3:]])
        np.testing.assert_allclose(robot.jacobian(q, local=True), local, rtol=0, atol=1e-14)


def test_jacobian_of_an_inner_frame(ur5):
    q = random_configurations(ur5, 1, rng(6))[0]
    J = ur5.jacobian(q, frame="forearm_link")
    expected = finite_difference_jacobian(lambda x: ur5.fk(x, frame="forearm_link").matrix, q)
    np.testing.assert_allclose(J, expected, rtol=0, atol=1e-7)
    assert np.all(J[:, 3:] == 0)  # the wrist does not move the forearm


def test_low_level_jacobian_and_data(ur5):
    model = ur5.model
    data = armkin.Data(model)
    q = random_configurations(ur5, 1, rng(8))[0]
    armkin.forward_kinematics(model, data, q)
    assert len(data.T_root_frame) == len(model.frames)
    np.testing.assert_allclose(data.T_root_frame[model.tool_frame()].matrix, ur5.fk(q).matrix,
                               atol=0)
    J = armkin.frame_jacobian(model, data, model.tool_frame(), armkin.JacobianFrame.root)
    assert np.array_equal(J, ur5.jacobian(q))
    assert armkin.within_limits(model, q)
    assert ur5.within_limits(q)
    assert not ur5.within_limits(ur5.upper_limits + 0.1)


def test_fk_batch_matches_fk(ur5):
    q = random_configurations(ur5, 64, rng(9))
    positions = ur5.fk_batch(q)
    poses = ur5.fk_batch(q, frame="wrist_2_link", pose=True)
    assert positions.shape == (64, 3) and poses.shape == (64, 4, 4)
    for i in range(64):
        assert np.array_equal(positions[i], ur5.fk(q[i]).position)
        assert np.array_equal(poses[i], ur5.fk(q[i], frame="wrist_2_link").matrix)


def test_robot_properties(ur5, rrp):
    assert ur5.dof == 6 and ur5.tool == "tool0" and ur5.solver == "analytic"
    assert ur5.joint_names[0] == "shoulder_pan_joint"
    assert ur5.frame_names[ur5.tool_frame] == "tool0"
    assert ur5.rrp is None
    assert rrp.solver == "rrp" and rrp.rrp is not None and rrp.rrp.canonical()
    assert rrp.joint_names == ["theta1", "theta2", "d"]
    np.testing.assert_allclose(rrp.lower_limits, [-math.pi, -math.pi / 2, 0])
    np.testing.assert_allclose(rrp.upper_limits, [math.pi, math.pi / 2, 0.3])
    assert armkin.robots.names()[0] == "rrp"
    assert armkin.robots.defaults("rrp")["L2"] == pytest.approx(0.3)
    assert armkin.rad(180) == pytest.approx(math.pi) and armkin.deg(math.pi) == pytest.approx(180)
    np.testing.assert_allclose(armkin.deg(armkin.rad([10, 20])), [10, 20])


def test_manipulability_of_the_rrp_arm(rrp):
    # The position columns are orthogonal: |dp/dtheta1| = (L2 + d) cos theta2,
    # |dp/dtheta2| = L2 + d, |dp/dd| = 1.
    for t1, t2, d in random_configurations(rrp, 10, rng(10)):
        reach = 0.30 + d
        m = rrp.manipulability([t1, t2, d])
        expected = sorted([reach * abs(math.cos(t2)), reach, 1.0], reverse=True)
        np.testing.assert_allclose(m.position_singular_values, expected, atol=1e-12)
        assert m.position_yoshikawa == pytest.approx(np.prod(expected), rel=1e-12)
        assert m.position_rank == 3 and not m.position_singular
        J = rrp.jacobian([t1, t2, d])
        assert np.array_equal(armkin.manipulability(J).singular_values, m.singular_values)
    straight_up = rrp.manipulability([0.3, math.pi / 2, 0.1])
    assert straight_up.position_singular and straight_up.position_rank == 2
