"""IK through Robot.ik and the low-level solvers: statuses, every solution, seeds, numerical IK."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng


def test_ik_status_mirrors_cpp():
    assert [s.name for s in armkin.IkStatus] == [
        "solved", "singular", "unreachable", "outside_limits", "not_converged", "invalid_input"]
    assert [int(s) for s in armkin.IkStatus] == list(range(6))
    assert isinstance(armkin.robots.rrp().ik([0, 0.45, 0.31]).status, armkin.IkStatus)


def test_unreachable_reports_the_distance(rrp):
    result = rrp.ik([0.0, 1.0, 0.31])  # 1 m from the shoulder, the boom reaches 0.6 m
    assert result.status == armkin.IkStatus.unreachable
    assert not result.ok()
    assert result.solutions == [] and result.q is None
    assert result.distance_outside == pytest.approx(0.4, abs=1e-12)
    assert "beyond the outer sphere" in result.message


def test_singular_on_the_base_axis_takes_theta1_from_the_seed(rrp):
    target = [0.0, 0.0, 0.31 + 0.5]
    result = rrp.ik(target, seed=[0.7, 0.0, 0.0])
    assert result.status == armkin.IkStatus.singular and result.ok()
    assert "base axis" in result.message
    np.testing.assert_allclose(result.q, [0.7, math.pi / 2, 0.2], atol=1e-12)
    assert rrp.ik(target).q[0] == 0.0


def test_a_nan_target_raises_naming_the_argument(rrp):
    # Single calls raise for bad values (docs/python.md, "NaN and shapes"); ik_batch marks the row.
    with pytest.raises(armkin.Error, match=r"Robot.ik target: expected finite values"):
        rrp.ik([math.nan, 0.0, 0.0])


def test_all_solutions_lists_every_branch(rrp):
    target = rrp.fk([0.4, 0.3, 0.1]).position
    preferred = rrp.ik(target)
    every = rrp.ik(target, all=True)
    assert len(preferred.solutions) == 1 and len(every.solutions) >= 2
    assert np.array_equal(every.solutions[0].q, preferred.solutions[0].q)
    for solution in every.solutions:
        np.testing.assert_allclose(rrp.fk(solution.q).position, target, atol=1e-12)
        assert solution.position_error < 1e-12 and solution.orientation_error == 0
    assert [s.valid for s in every.solutions] == sorted((s.valid for s in every.solutions),
                                                        reverse=True)


def test_outside_limits():
    robot = armkin.robots.rrp(theta1_min=0.0, theta1_max=0.5, theta2_min=0.0, theta2_max=0.5)
    result = robot.ik(armkin.robots.rrp().fk([-1.0, -0.3, 0.1]).position)
    assert result.status == armkin.IkStatus.outside_limits
    assert not result.solutions[0].valid and "outside the joint limits" in result.message
    # Which joint lies outside, and by how much: theta1 = -1 rad against [0, 0.5] is 1 rad out.
    worst = result.solutions[0]
    assert worst.limit_joint in (0, 1) and worst.limit_excess > 0.29
    assert "limit_joint=" in repr(worst)
    within = armkin.robots.rrp().ik(armkin.robots.rrp().fk([-1.0, -0.3, 0.1]).position)
    assert within.solutions[0].limit_joint == -1 and within.solutions[0].limit_excess == 0


def test_singular_solutions_say_so():
    result = armkin.robots.rrp().ik([0.0, 0.0, 0.8])  # on the base axis: theta1 is free
    assert result.status == armkin.IkStatus.singular
    assert all(s.singular for s in result.solutions)
    ur5 = armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0")
    pose = ur5.fk(np.radians([10, -70, 80, 20, 0, 30]))  # wrist straight: q4, q6 share an axis
    assert any(s.singular for s in ur5.ik(pose, all=True).solutions)


def test_numeric_ik_of_poses_on_every_builtin():
    options = armkin.NumericIkOptions(max_time_s=2.0)
    for name in armkin.robots.names():
        robot = armkin.robots.builtin(name, ik_options=options)
        for q in random_configurations(robot, 5, rng(21)):
            pose = robot.fk(q)
            result = robot.ik(pose) if robot.solver != "rrp" else robot.ik(pose.position)
            assert result.ok(), f"{name}: {result.status.name} {result.message}"
            solution = result.solutions[0]
            np.testing.assert_allclose(robot.fk(solution.q).position, pose.position, atol=1e-5)
            assert robot.within_limits(solution.q, 1e-9)
            if robot.solver != "rrp":
                assert armkin.rotation_distance(robot.fk(solution.q).rotation,
                                                pose.rotation) < 1e-5


def test_numeric_ik_position_target_and_seed(ur5):
    q = random_configurations(ur5, 1, rng(22))[0]
    target = ur5.fk(q).position
    result = ur5.ik(target)
    assert result.ok() and result.solutions[0].orientation_error == 0
    np.testing.assert_allclose(ur5.fk(result.q).position, target, atol=1e-5)
    seeded = ur5.ik(ur5.fk(q), seed=q + 1e-3)
    assert seeded.ok() and seeded.iterations < 20
    np.testing.assert_allclose(seeded.q, q, atol=1e-6)


def test_numeric_all_solutions_are_distinct(ur5):
    pose = ur5.fk(random_configurations(ur5, 1, rng(23))[0])
    result = ur5.ik(pose, all=True)
    assert result.ok() and len(result.solutions) > 1
    for solution in result.solutions:
        assert solution.position_error < 1e-5 and solution.orientation_error < 1e-5


def test_low_level_numeric_solver(ur5):
    model = ur5.model
    ik = armkin.NumericIk(model, model.frame_index("tool0"),
                          armkin.NumericIkOptions(max_time_s=2.0))
    q = random_configurations(ur5, 1, rng(24))[0]
    T = ur5.fk(q)
    target = armkin.IkTarget.pose(T)
    result = ik.solve(target)
    assert result.ok()
    np.testing.assert_allclose(ur5.fk(result.q).matrix, T.matrix, atol=1e-5)
    # Robot.ik answers poses in closed form on the UR5; the numerical answer is one of its solutions.
    assert ur5.solver == "analytic"
    assert any(np.allclose(s.q, result.q, atol=1e-6) for s in ur5.ik(T, all=True).solutions)
    np.testing.assert_allclose(ik.default_seed(), (model.lower_limits() + model.upper_limits()) / 2)
    free_yaw = armkin.IkTarget.pose(T)
    free_yaw.weights = [1, 1, 1, 1, 1, 0]
    assert ik.solve(free_yaw).ok()


def test_closed_form_solves_a_rotation_rounded_by_hand(ur5):
    # A pose accepts a rotation within 1e-6 of orthonormal; the closed form solves the nearest
    # rotation (it used to refuse every branch of it as unreachable).
    q = random_configurations(ur5, 1, rng(31))[0]
    T = ur5.fk(q).matrix.copy()
    T[0, 1] += 1e-8
    result = ur5.ik(T, all=True)
    assert result.ok() and result.iterations == 0, result.message
    assert any(np.allclose(s.q, q, atol=1e-6) for s in result.solutions)
    skewed = ur5.fk(q).matrix.copy()
    skewed[0, 1] += 1e-3
    with pytest.raises(armkin.Error, match="expected a rigid transform"):
        ur5.ik(skewed)


def test_rrp_detected_inside_a_general_model(rrp):
    structure = armkin.detect_rrp(rrp.model)
    assert structure is not None and structure.parameters.L1 == pytest.approx(0.31)
    assert armkin.detect_rrp(armkin.robots.builtin("ur5").model) is None
    ik = armkin.RrpIk(structure)
    np.testing.assert_allclose(ik.solve([0, 0.45, 0.31]).q, [0, 0, 0.15], atol=1e-15)


def test_weighted_position_targets_go_to_the_numeric_solver(rrp):
    p = rrp.fk([0.4, 0.3, 0.1]).position
    target = armkin.IkTarget.position(p)
    assert rrp.ik(target).iterations == 0  # the closed form
    target.weights = [1, 1, 0, 0, 0, 0]  # z free
    result = rrp.ik(target)
    assert result.ok() and result.iterations > 0
    np.testing.assert_allclose(rrp.fk(result.q).position[:2], p[:2], atol=1e-5)
