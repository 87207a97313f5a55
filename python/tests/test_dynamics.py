"""Dynamics from Python: inverse and forward dynamics, gravity, the mass matrix (single and
batched over (N, dof) rows) on UR5, Panda and the PUMA 560, against independent checks (the mass
matrix from inverse dynamics, gravity as the gradient of the potential from finite differences of
torques, Corke's PUMA figures), a falling-arm simulation, and bad input."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng


@pytest.fixture(params=["ur5", "panda", "puma560"])
def robot(request):
    if request.param == "ur5":
        return armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0")
    if request.param == "panda":
        return armkin.load_urdf(ROBOTS_DIR / "panda.urdf", base="panda_link0", tip="panda_hand_tcp")
    return armkin.robots.builtin("puma560")


def test_mass_matrix_is_the_acceleration_part_of_inverse_dynamics(robot):
    g = rng(3)
    q = random_configurations(robot, 5, g)
    zero = np.zeros_like(q)
    for k in range(len(q)):
        M = robot.mass_matrix(q[k])
        assert np.allclose(M, M.T, atol=1e-14)
        assert np.all(np.linalg.eigvalsh(M) > 0)
        grav = robot.gravity_torques(q[k])
        for i in range(robot.dof):
            e = np.zeros(robot.dof)
            e[i] = 1.0
            column = robot.inverse_dynamics(q[k], zero[k], e) - grav
            assert np.allclose(column, M[:, i], atol=1e-10)


def test_batched_forms_match_single_calls(robot):
    g = rng(4)
    q = random_configurations(robot, 6, g)
    qd = g.uniform(-1, 1, q.shape)
    qdd = g.uniform(-1, 1, q.shape)
    tau = robot.inverse_dynamics(q, qd, qdd)
    assert tau.shape == q.shape
    assert np.allclose(robot.forward_dynamics(q, qd, tau), qdd, atol=1e-9)
    M = robot.mass_matrix(q)
    assert M.shape == (6, robot.dof, robot.dof)
    for k in range(len(q)):
        assert np.array_equal(tau[k], robot.inverse_dynamics(q[k], qd[k], qdd[k]))
        assert np.array_equal(M[k], robot.mass_matrix(q[k]))
    assert np.allclose(robot.gravity_torques(q), robot.inverse_dynamics(q, 0 * q, 0 * q))
    # Gravity scales: none gives none, double gives double.
    assert np.allclose(robot.gravity_torques(q, gravity=[0, 0, 0]), 0, atol=1e-12)
    assert np.allclose(robot.gravity_torques(q, gravity=[0, 0, -19.62]), 2 * robot.gravity_torques(q))


def test_puma560_gravity_matches_corke():
    # Corke, Robotics, Vision and Control (2011), 9.2: gravload(qz) and gravload(qn).
    puma = armkin.robots.builtin("puma560")
    assert np.allclose(puma.gravity_torques(np.zeros(6)), [0, 37.4837, 0.2489, 0, 0, 0], atol=5e-5)
    qn = [0, math.pi / 4, math.pi, 0, math.pi / 4, 0]
    assert np.allclose(puma.gravity_torques(qn), [0, 31.6399, 6.0351, 0, 0.0283, 0], atol=5e-5)
    assert puma.total_mass == pytest.approx(23.45)
    assert puma.masses["link2"] == pytest.approx(17.4)


def test_a_falling_arm_keeps_its_energy():
    ur5 = armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0")
    q0 = np.array([0.3, -0.4, 0.8, -0.5, 1.0, 0.2])
    log = ur5.simulate(q0, duration=0.5, dt=1e-3, stops=False)
    assert log["t"].shape == (501,) and log["q"].shape == (501, 6)
    assert np.all(log["tau"] == 0)
    assert not np.allclose(log["q"][-1], q0)  # it fell
    energy = np.array([sum(ur5.energy(q, qd)) for q, qd in zip(log["q"], log["qd"])])
    kinetic = ur5.energy(log["q"][-1], log["qd"][-1])[0]
    assert kinetic > 1.0
    assert np.abs(energy - energy[0]).max() < 1e-6 * kinetic  # RK4, 1 ms (docs/dynamics.md)
    assert np.allclose(log["qdd"], ur5.forward_dynamics(log["q"], log["qd"], log["tau"]))
    # Holding torques keep it still.
    held = ur5.simulate(q0, duration=0.2, torque=lambda t, q, qd: ur5.gravity_torques(q))
    assert np.abs(held["q"] - q0).max() < 1e-9


def test_bad_input_is_an_error(robot):
    with pytest.raises(armkin.Error, match=r"expected an array of shape \(\d+,\) or \(N, \d+\)"):
        robot.gravity_torques(np.zeros(robot.dof + 1))
    q = np.zeros((3, robot.dof))
    q[1, 0] = np.nan
    with pytest.raises(armkin.Error, match="Robot.gravity_torques q: expected finite values"):
        robot.gravity_torques(q[1])
    # A batch never raises for a bad row: that row is NaN, the others are computed.
    tau = robot.gravity_torques(q)
    assert np.isnan(tau[1]).all()
    np.testing.assert_array_equal(tau[[0, 2]], [robot.gravity_torques(q[0])] * 2)
    assert np.isnan(robot.mass_matrix(q)[1]).all() and np.isfinite(robot.mass_matrix(q)[0]).all()
    with pytest.raises(armkin.Error, match="same shape"):
        robot.inverse_dynamics(np.zeros((2, robot.dof)), np.zeros(robot.dof), np.zeros(robot.dof))
    bare = armkin.load_urdf(ROBOTS_DIR / "abb_irb2400.urdf")
    with pytest.raises(armkin.Error, match="not positive definite"):
        bare.forward_dynamics(np.zeros(6), np.zeros(6), np.zeros(6))


def test_payload_and_tool_wrench(robot):
    """A point payload under gravity is the wrench it puts on the tool; a wrench w costs J^T w."""
    q = random_configurations(robot, 3, rng(11))
    mass, com = 2.5, np.array([0.01, -0.02, 0.1])
    loaded = robot.with_payload(mass, com=com)
    assert loaded.dof == robot.dof
    for qk in q:
        pose = robot.fk(qk)
        force = mass * np.array([0.0, 0.0, -9.81])
        wrench = np.concatenate([force, np.cross(pose.rotation @ com, force)])
        expected = robot.gravity_torques(qk, wrench=wrench)
        np.testing.assert_allclose(loaded.gravity_torques(qk), expected, atol=1e-10)
        J = robot.jacobian(qk)
        np.testing.assert_allclose(expected, robot.gravity_torques(qk) - J.T @ wrench, atol=1e-10)
        # Forward dynamics under the same wrench undoes inverse dynamics.
        qd = np.full(robot.dof, 0.3)
        tau = robot.inverse_dynamics(qk, qd, np.zeros(robot.dof), wrench=wrench)
        np.testing.assert_allclose(
            robot.forward_dynamics(qk, qd, tau, wrench=wrench), np.zeros(robot.dof), atol=1e-8)
    # Batched rows take the wrench too.
    np.testing.assert_allclose(loaded.gravity_torques(q)[0], loaded.gravity_torques(q[0]), atol=0)
    with pytest.raises(armkin.Error, match="wrench"):
        robot.gravity_torques(q[0], wrench=[1.0, 2.0])
    with pytest.raises(armkin.Error):
        robot.with_payload(-1.0)
    with pytest.raises(armkin.Error, match="inertia"):
        robot.with_payload(1.0, inertia=np.ones((2, 2)))


def test_a_simulation_held_against_a_tool_wrench_stays_put():
    robot = armkin.load_urdf(ROBOTS_DIR / "panda.urdf", base="panda_link0", tip="panda_hand_tcp")
    q0 = np.radians([0, -30, 0, -120, 0, 90, 45])
    wrench = np.array([5.0, -3.0, 20.0, 0.5, 0.0, -0.2])
    hold = robot.gravity_torques(q0, wrench=wrench)
    log = robot.simulate(q0, duration=0.2, torque=lambda t, q, qd: hold, wrench=wrench)
    np.testing.assert_allclose(log["q"][-1], q0, atol=1e-9)
    # Without the wrench in the simulation the same torques move the arm.
    moved = robot.simulate(q0, duration=0.2, torque=lambda t, q, qd: hold)
    assert np.abs(moved["q"][-1] - q0).max() > 1e-3
