"""One rule for bad values and shapes (docs/python.md, "NaN and shapes"):
- a single call raises armkin.Error (a ValueError) naming the argument and what was expected;
- a batch never raises for a bad row: that output row is NaN (and its status invalid_input where
  the batch returns statuses); rows whose IK status is not solved or singular are NaN too;
- a wrong overall shape or dtype raises in both.
Checked on the built-in RRP arm, UR5 from URDF and PUMA 560 from a DH table."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng

NAN = math.nan


@pytest.fixture(params=["rrp", "ur5_urdf", "puma560_dh"])
def robot(request):
    options = armkin.NumericIkOptions(max_time_s=2.0)
    if request.param == "rrp":
        return armkin.robots.rrp()
    if request.param == "ur5_urdf":
        return armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0", ik_options=options)
    return armkin.load_dh(ROBOTS_DIR / "puma560.dh", ik_options=options)


def nan_in(values, index=0):
    values = np.array(values, dtype=float)
    values.flat[index] = NAN
    return values


def test_single_calls_raise_naming_the_argument(robot):
    q = random_configurations(robot, 1, rng(31))[0]
    bad = nan_in(q, 1)
    calls = {
        "Robot.fk q": lambda: robot.fk(bad),
        "Robot.jacobian q": lambda: robot.jacobian(bad),
        "Robot.manipulability q": lambda: robot.manipulability(bad),
        "Robot.within_limits q": lambda: robot.within_limits(bad),
        "Robot.ik target": lambda: robot.ik(nan_in(robot.fk(q).position)),
        "Robot.ik seed": lambda: robot.ik(robot.fk(q).position, seed=bad),
        "forward_kinematics q": lambda: armkin.forward_kinematics(
            robot.model, armkin.Data(robot.model), bad),
        "Robot.inverse_dynamics qd": lambda: robot.inverse_dynamics(q, bad, q),
        "Robot.gravity_torques q": lambda: robot.gravity_torques(bad),
        "Robot.gravity_torques gravity": lambda: robot.gravity_torques(q, gravity=[0, NAN, 0]),
        "Robot.mass_matrix q": lambda: robot.mass_matrix(bad),
        "Robot.energy qd": lambda: robot.energy(q, bad),
    }
    for name, call in calls.items():
        with pytest.raises(armkin.Error, match=name + r": expected finite values, got \[") as info:
            call()
        assert isinstance(info.value, ValueError) and "nan" in str(info.value), name
    pose = robot.fk(q).matrix
    pose[0, 3] = NAN
    with pytest.raises(armkin.Error, match=r"Robot.ik target: expected a rigid transform \(finite"):
        robot.ik(pose)
    with pytest.raises(armkin.Error, match="IkTarget.position: expected finite values"):
        armkin.IkTarget.position([NAN, 0, 0])
    with pytest.raises(armkin.Error, match="manipulability J: expected finite values"):
        armkin.manipulability(nan_in(robot.jacobian(q)))
    with pytest.raises(armkin.Error, match=r"dh_link_transform q: expected finite values, got \[nan\]"):
        armkin.dh_link_transform(armkin.DhConvention.standard, armkin.DhRow(a=0.1), NAN)


def test_batches_give_nan_rows_and_go_on(robot):
    q = random_configurations(robot, 6, rng(32))
    q[2, 0] = NAN
    q[4, -1] = math.inf
    for pose in (False, True):
        out = robot.fk_batch(q, pose=pose)
        assert np.isnan(out[[2, 4]]).all()
        good = [0, 1, 3, 5]
        expected = [robot.fk(q[i]).matrix if pose else robot.fk(q[i]).position for i in good]
        np.testing.assert_allclose(out[good], expected, rtol=0, atol=1e-12)
    tau = robot.gravity_torques(q)
    assert np.isnan(tau[[2, 4]]).all() and np.isfinite(tau[[0, 1, 3, 5]]).all()
    assert np.isnan(robot.inverse_dynamics(q, np.zeros_like(q), np.zeros_like(q))[2]).all()


def test_ik_batch_marks_bad_and_failed_rows(robot):
    q = random_configurations(robot, 4, rng(33))
    positions = robot.fk_batch(q)
    positions[1] = [NAN, 0, 0]
    positions[3] = [50.0, 0, 0]  # far out of reach
    poses = robot.fk_batch(q, pose=True)
    poses[1, 0, 0] = NAN
    for targets in (positions, poses) if robot.dof == 6 else (positions,):
        q_ik, status = robot.ik_batch(targets)
        assert status[1] == armkin.IkStatus.invalid_input
        ok = np.isin(status, [armkin.IkStatus.solved, armkin.IkStatus.singular])
        # Rows whose status is not ok are NaN; the others are solutions.
        assert np.isnan(q_ik[~ok]).all() and np.isfinite(q_ik[ok]).all()
        assert ok[0] and ok[2]
    assert status.dtype == np.int8


def test_rrp_batches_and_samples():
    rrp = armkin.robots.rrp()
    points = np.array([[0.0, 0.45, 0.31], [NAN, 0, 0], [5.0, 5.0, 5.0]])
    q, status = armkin.rrp_ik_batch(rrp.rrp, points)
    assert list(status) == [armkin.IkStatus.solved, armkin.IkStatus.invalid_input,
                            armkin.IkStatus.unreachable]
    assert np.isfinite(q[0]).all() and np.isnan(q[1:]).all()
    p = armkin.rrp_fk_batch(armkin.RrpParameters(), [[0, 0, 0.1], [0, 0, math.inf]])
    assert np.isfinite(p[0]).all() and np.isnan(p[1]).all()
    traj = armkin.JointTrajectory([[0.0, 0.0], [1.0, 0.5]], velocity=1.0, acceleration=2.0)
    q_t, qd_t, qdd_t = traj.sample_many([0.0, NAN, traj.duration])
    assert all(np.isnan(a[1]).all() and np.isfinite(a[[0, 2]]).all() for a in (q_t, qd_t, qdd_t))
    with pytest.raises(armkin.Error, match="RrpIk.solve p_root_tool: expected finite values"):
        rrp.rrp.solve([NAN, 0, 0])


def test_wrong_overall_shapes_raise_in_single_and_batch_calls(robot):
    dof = robot.dof
    cases = [
        (lambda: robot.fk(np.zeros(dof + 1)), rf"Robot.fk q: expected an array of shape \({dof},\)"),
        (lambda: robot.fk_batch(np.zeros((3, dof + 1))), rf"shape \(N, {dof}\), got shape \(3, "),
        (lambda: robot.ik_batch(np.zeros((3, 2))), r"\(N, 3\) \(positions\) or \(N, 4, 4\)"),
        (lambda: robot.ik(np.zeros(2)), r"a position of shape \(3,\), a pose of shape \(4, 4\)"),
        (lambda: robot.gravity_torques(np.zeros((2, dof + 1))),
         rf"Robot.gravity_torques q: expected an array of shape \({dof},\) or \(N, {dof}\)"),
        (lambda: robot.jacobian(np.zeros((1, dof))), rf"got shape \(1, {dof}\)"),
    ]
    for call, message in cases:
        with pytest.raises(armkin.Error, match=message):
            call()
