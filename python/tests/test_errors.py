"""Bad input raises armkin.Error (a ValueError) naming what was expected and what came."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR


def test_error_is_a_value_error():
    assert issubclass(armkin.Error, ValueError)
    assert armkin.Error.__module__ == "armkin"


@pytest.mark.parametrize("q, message", [
    ([0.1, 0.2], r"Robot.fk q: expected an array of shape \(3,\), got shape \(2,\)"),
    ([[0.1, 0.2, 0.3]], r"expected an array of shape \(3,\), got shape \(1, 3\)"),
    (0.5, r"got shape \(\)"),
    (["a", "b", "c"], r"expected real numbers .* got dtype <U1"),
    (np.array([1 + 1j, 0, 0]), r"got dtype complex128"),
    (np.array([True, False, True]), r"got dtype bool"),
    ([[1, 2], [3]], r"expected an array of real numbers"),
])
def test_bad_configuration_shapes_and_dtypes(rrp, q, message):
    with pytest.raises(armkin.Error, match=message):
        rrp.fk(q)


def test_non_finite_configuration(rrp):
    with pytest.raises(armkin.Error, match=r"Robot.fk q: expected finite values, got \[nan, 0, 0\]"):
        rrp.fk([math.nan, 0, 0])
    # A batch marks the bad row (NaN) and goes on.
    p = rrp.fk_batch([[0, 0, 0], [0, math.inf, 0]])
    assert np.isnan(p[1]).all() and np.array_equal(p[0], rrp.fk([0, 0, 0]).position)


def test_bad_batch_shapes(rrp, ur5):
    with pytest.raises(armkin.Error, match=r"\(N, 3\) \(positions\) or \(N, 4, 4\) \(poses\), "
                                           r"got shape \(5, 2\)"):
        rrp.ik_batch(np.zeros((5, 2)))
    with pytest.raises(armkin.Error, match=r"got shape \(3,\)"):
        rrp.ik_batch(np.zeros(3))
    with pytest.raises(armkin.Error, match=r"Robot.fk_batch q: expected an array of shape "
                                           r"\(N, 6\), got shape \(4, 3\)"):
        ur5.fk_batch(np.zeros((4, 3)))
    with pytest.raises(armkin.Error, match=r"seed: expected an array of shape \(3,\) or \(4, 3\)"):
        rrp.ik_batch(np.zeros((4, 3)), seed=np.zeros((2, 3)))
    with pytest.raises(armkin.Error, match=r"rrp_ik_batch points: .* got shape \(2, 4\)"):
        armkin.rrp_ik_batch(rrp.rrp, np.zeros((2, 4)))


def test_bad_ik_targets(rrp, ur5):
    with pytest.raises(armkin.Error, match=r"a position of shape \(3,\), a pose of shape \(4, 4\)"):
        rrp.ik([0.1, 0.2])
    not_rigid = np.eye(4)
    not_rigid[0, 0] = 2
    with pytest.raises(armkin.Error, match="rigid transform"):
        ur5.ik(not_rigid)
    with pytest.raises(armkin.Error, match=r"Robot.ik seed: expected an array of shape \(6,\)"):
        ur5.ik(np.eye(4), seed=[0, 0, 0])


def test_unknown_frames(ur5):
    with pytest.raises(armkin.Error, match="nowhere") as info:
        ur5.fk(np.zeros(6), frame="nowhere")
    assert "tool0" in str(info.value)  # the message lists the known frames
    with pytest.raises(armkin.Error, match=r"frame index 99 is out of range \(expected 0 to"):
        ur5.jacobian(np.zeros(6), frame=99)
    with pytest.raises(armkin.Error, match="expected a frame name or index, got a float"):
        ur5.fk(np.zeros(6), relative_to=1.5)


def test_unknown_robots_and_parameters():
    with pytest.raises(armkin.Error, match="unknown robot 'r2d2': expected one of rrp"):
        armkin.robots.builtin("r2d2")
    with pytest.raises(armkin.Error, match="unknown rrp parameter 'L3'"):
        armkin.robots.rrp(L3=0.1)
    with pytest.raises(armkin.Error, match="parameter L1: expected a number"):
        armkin.robots.rrp(L1="long")
    with pytest.raises(armkin.Error, match="min <= max"):
        armkin.robots.rrp(d_min=0.5, d_max=0.1)
    with pytest.raises(armkin.Error, match="unknown field 'max_iteration'"):
        armkin.NumericIkOptions(max_iteration=3)


def test_bad_urdf_files(tmp_path):
    with pytest.raises(armkin.Error, match="no_such.urdf"):
        armkin.load_urdf(tmp_path / "no_such.urdf")
    with pytest.raises(armkin.Error, match="not_a_link"):
        armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="not_a_link")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'/><joint name='j'/></robot>")
    with pytest.raises(armkin.Error, match="broken.urdf"):
        armkin.load_urdf(broken)


def test_mismatched_data(rrp, ur5):
    with pytest.raises(armkin.Error, match="this Data was made for model .rrp."):
        armkin.forward_kinematics(ur5.model, armkin.Data(rrp.model), np.zeros(6))


def test_bad_poses():
    with pytest.raises(armkin.Error, match="at most one of rotation, rpy and quaternion"):
        armkin.Pose(rpy=[0, 0, 0], quaternion=[0, 0, 0, 1])
    with pytest.raises(armkin.Error, match="unit quaternion"):
        armkin.Pose(quaternion=[0, 0, 0, 2])
    with pytest.raises(armkin.Error, match=r"Pose matrix: expected an array of shape \(4, 4\)"):
        armkin.Pose(np.eye(3))


def test_a_frame_without_moving_joints_has_no_solver(rrp):
    base = armkin.Robot(rrp.model, tool="base")
    assert base.solver == "none"
    with pytest.raises(armkin.Error, match="robot 'rrp' has no IK solver for its tool frame 'base'"):
        base.ik([0, 0, 0])
    with pytest.raises(armkin.Error, match="no IK solver"):
        base.ik_batch(np.zeros((2, 3)))
