"""Motion over time from Python: joint trajectories sampled at one or many times (numpy out),
within their limits and through their waypoints; Cartesian lines on the UR5 and the RRP arm, arcs
through a via point (vias=) and blended corners (blend_radius=)."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR


def test_joint_trajectory_through_waypoints_within_limits(rrp):
    waypoints = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, 0.1], [1.0, 0.5, 0.1], [-0.5, 0.2, 0.05]])
    v, a, j = armkin.default_motion_limits(rrp.model)
    np.testing.assert_array_equal(v, [1.0, 1.0, 0.5])
    traj = armkin.JointTrajectory(waypoints, v, a, j, profile="jerk", model=rrp.model)
    assert traj.dof == 3
    times = traj.waypoint_times
    assert times.shape == (4,) and times[0] == 0.0 and times[-1] == traj.duration
    assert times[1] == times[2]  # a zero-length segment takes no time
    for k, t in enumerate(times):
        q, qd, qdd, jerk = traj.sample(t)
        np.testing.assert_array_equal(q, waypoints[k])
        assert np.abs(qd).max() < 1e-12
    t = traj.sample_times(200.0)
    q, qd, qdd = traj.sample_many(t)
    assert q.shape == qd.shape == qdd.shape == (len(t), 3)
    assert np.all(np.abs(qd) <= v * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= a * (1 + 1e-9))
    # Consistent with each other: the speed is the derivative of the position.
    h = 1e-6
    mid = t[len(t) // 3]
    qp, _, _ = traj.sample_many(np.array([mid + h]))
    qm, _, _ = traj.sample_many(np.array([mid - h]))
    _, qd_mid, _, _ = traj.sample(mid)
    np.testing.assert_allclose((qp[0] - qm[0]) / (2 * h), qd_mid, atol=1e-5)


def test_trapezoid_and_quintic_durations():
    w = np.array([[0.0], [2.0]])
    trapezoid = armkin.JointTrajectory(w, 1.0, 2.0, profile="trapezoid")
    assert trapezoid.duration == pytest.approx(2.0 / 1.0 + 1.0 / 2.0, abs=1e-12)
    quintic = armkin.JointTrajectory(w, 1.0, 2.0, profile="quintic", duration=5.0)
    assert quintic.duration == 5.0
    q, _, _, _ = quintic.sample(2.5)
    assert q[0] == pytest.approx(1.0, abs=1e-15)


def test_bad_input_raises_armkin_error(rrp):
    with pytest.raises(armkin.Error, match="outside its limits"):
        armkin.JointTrajectory(np.array([[0.0, 0.0, 0.0], [0.0, 3.0, 0.0]]), 1.0, 2.0, 10.0,
                               model=rrp.model)
    with pytest.raises(armkin.Error, match="expected quintic, trapezoid or jerk"):
        armkin.JointTrajectory(np.array([[0.0], [1.0]]), 1.0, 1.0, profile="cubic")
    traj = armkin.JointTrajectory(np.array([[0.0], [1.0]]), 1.0, 1.0, 5.0)
    with pytest.raises(armkin.Error, match="NaN"):
        traj.sample(math.nan)


def test_cartesian_line_on_the_ur5(ur5):
    model = ur5.model
    speeds = armkin.urdf_velocity_limits(ROBOTS_DIR / "ur5.urdf", model)
    assert speeds[0] == 3.15
    q0 = np.array([0.2, -1.3, 1.6, -1.9, -1.5, 0.4])
    start = ur5.fk(q0).matrix
    goal = start.copy()
    goal[:3, 3] += [0.1, -0.05, -0.08]
    path = armkin.plan_cartesian_path(model, ur5.tool_frame, q0, [goal], velocity=speeds,
                                      max_speed=0.2, rate_hz=100)
    assert path.status == "ok", path.message
    assert path.q.shape == (len(path.t), 6)
    a, b = start[:3, 3], goal[:3, 3]
    for q in path.q[:: max(1, len(path.t) // 20)]:
        p = ur5.fk(q).matrix[:3, 3]
        s = np.dot(p - a, b - a) / np.dot(b - a, b - a)
        assert np.linalg.norm(a + s * (b - a) - p) < 1e-9
    assert np.all(np.abs(np.diff(path.q, axis=0)) <= speeds * np.diff(path.t)[:, None] * (1 + 1e-9))


def test_cartesian_stop_is_a_status_not_nan(rrp):
    far = np.eye(4)
    far[:3, 3] = [0.0, 3.0, 0.31]
    path = armkin.plan_cartesian_path(rrp.model, rrp.tool_frame, np.zeros(3), [far],
                                      position_only=True)
    assert path.status == "unreachable"
    assert "stopped at t = " in path.message and path.stop_sample == len(path.t)
    assert np.all(np.isfinite(path.q)) and np.all(np.isfinite(path.qd))


def circle_through(a, b, c):
    """Centre, unit normal and radius of the circle through three points."""
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n)
    m = np.array([2 * (b - a), 2 * (c - a), n])
    rhs = np.array([b @ b - a @ a, c @ c - a @ a, n @ a])
    center = np.linalg.solve(m, rhs)
    return center, n, np.linalg.norm(a - center)


def test_cartesian_arc_through_a_via_point_on_the_ur5(ur5):
    q0 = np.array([0.2, -1.3, 1.6, -1.9, -1.5, 0.4])
    start = ur5.fk(q0).matrix
    goal = start.copy()
    goal[:3, 3] += [0.1, 0.02, -0.05]
    via = start[:3, 3] + [0.04, 0.05, -0.01]
    path = armkin.plan_cartesian_path(ur5.model, ur5.tool_frame, q0, [goal], vias=[via])
    assert path.status == "ok", path.message
    center, n, r = circle_through(start[:3, 3], via, goal[:3, 3])
    p = np.array([ur5.fk(q).matrix[:3, 3] for q in path.q])
    np.testing.assert_allclose(np.linalg.norm(p - center, axis=1), r, atol=1e-9)
    np.testing.assert_allclose((p - center) @ n, 0.0, atol=1e-9)
    assert np.min(np.linalg.norm(p - via, axis=1)) < 0.25 / 100  # passes the via point
    np.testing.assert_allclose(p[-1], goal[:3, 3], atol=1e-9)
    # A line where vias[k] is None; one entry per pose; degenerate arcs name the waypoint.
    line = armkin.plan_cartesian_path(ur5.model, ur5.tool_frame, q0, [goal], vias=[None])
    assert line.status == "ok" and len(line.t) != len(path.t)
    with pytest.raises(armkin.Error, match="vias has 2 entries, expected one per pose"):
        armkin.plan_cartesian_path(ur5.model, ur5.tool_frame, q0, [goal], vias=[None, None])
    with pytest.raises(armkin.Error, match="waypoint 0 .*the via point lies on the line between"):
        armkin.plan_cartesian_path(ur5.model, ur5.tool_frame, q0, [goal],
                                   vias=[(start[:3, 3] + goal[:3, 3]) / 2])


def test_cartesian_blend_keeps_moving_within_the_radius(rrp):
    q0 = np.array([0.3, 0.2, 0.05])
    a = rrp.fk(q0).matrix[:3, 3]
    corners = [a, a + [-0.1, 0.05, 0.0], a + [-0.1, 0.05, 0.08]]
    poses = []
    for c in corners[1:]:
        T = np.eye(4)
        T[:3, 3] = c
        poses.append(T)
    radius = 0.02
    path = armkin.plan_cartesian_path(rrp.model, rrp.tool_frame, q0, poses, position_only=True,
                                      rate_hz=250, blend_radius=radius)
    rest = armkin.plan_cartesian_path(rrp.model, rrp.tool_frame, q0, poses, position_only=True,
                                      rate_hz=250)
    assert path.status == "ok" and rest.status == "ok", path.message
    assert path.t[-1] < rest.t[-1] - 0.1
    assert path.waypoint_times.shape == (3,) and path.waypoint_times[-1] == path.t[-1]
    corner_sample = np.searchsorted(rest.t, rest.waypoint_times[1])
    assert np.all(rest.qd[corner_sample] == 0.0)  # without a blend: at rest at the corner
    p = np.array([rrp.fk(q).matrix[:3, 3] for q in path.q])

    def to_segment(x, s, e):
        u = np.clip((x - s) @ (e - s) / ((e - s) @ (e - s)), 0.0, 1.0)
        return np.linalg.norm(s + u * (e - s) - x)

    near = 0
    for k, x in enumerate(p):
        assert min(to_segment(x, corners[0], corners[1]),
                   to_segment(x, corners[1], corners[2])) <= radius + 1e-12
        if np.linalg.norm(x - corners[1]) <= radius:
            near += 1
            assert np.any(path.qd[k] != 0.0), f"at rest in the blend, sample {k}"
            assert to_segment(x, corners[0], corners[1]) > 1e-9  # the corner is cut
    assert near > 10
    np.testing.assert_allclose(p[-1], corners[-1], atol=1e-9)
    with pytest.raises(armkin.Error, match="blend_radius_m is -1"):
        armkin.plan_cartesian_path(rrp.model, rrp.tool_frame, q0, poses, blend_radius=-1.0)
