"""The seed homework's tables (Question 1 FK, Question 2 IK) through the Python API."""

import numpy as np
import pytest

import armkin

# Question 1: (theta1 deg, theta2 deg, d mm) -> tool position (mm) as the seed prints it.
FK_TABLE = [
    ((130, 10, 20), (-241.4101, -202.5671, 365.5674)),
    ((30, 50, 80), (-122.1296, 211.5347, 601.0969)),
    ((90, 20, 250), (-516.8309, 0.0, 498.1111)),
]

# Question 2: tool position (mm) -> (theta1 deg, theta2 deg, d mm), printed to three decimals.
IK_TABLE = [
    ((68.4, 12.0, 703.9), (-80.049, 80.001, 99.975)),
    ((298.5, -250.5, 535.0), (-130.003, 30.002, 149.975)),
    ((184.9, 139.3, 86.3), (-53.006, -44.018, 21.923)),
]


def to_q(theta1_deg, theta2_deg, d_mm):
    return np.array([armkin.rad(theta1_deg), armkin.rad(theta2_deg), d_mm * 1e-3])


@pytest.mark.parametrize("joints, expected_mm", FK_TABLE)
def test_question1_fk(rrp, joints, expected_mm):
    p_mm = rrp.fk(to_q(*joints)).position * 1e3
    np.testing.assert_allclose(p_mm, expected_mm, rtol=0, atol=1e-4)


@pytest.mark.parametrize("target_mm, expected", IK_TABLE)
def test_question2_ik(rrp, target_mm, expected):
    result = rrp.ik(np.array(target_mm) * 1e-3)
    assert result.status == armkin.IkStatus.solved
    assert result.ok()
    assert len(result.solutions) == 1
    q = result.solutions[0].q
    got = (armkin.deg(q[0]), armkin.deg(q[1]), q[2] * 1e3)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-3)
    assert result.solutions[0].valid
    assert result.solutions[0].position_error < 1e-12


def test_question1_round_trip_batch(rrp):
    q = np.array([to_q(*joints) for joints, _ in FK_TABLE])
    points = rrp.fk_batch(q)
    np.testing.assert_allclose(points * 1e3, [p for _, p in FK_TABLE], rtol=0, atol=1e-4)
    q_back, status = rrp.ik_batch(points)
    assert (status == armkin.IkStatus.solved).all()
    np.testing.assert_allclose(q_back, q, rtol=0, atol=1e-12)


def test_low_level_api_reads_like_the_cpp_example():
    # examples/01_rrp_homework.cpp, line for line.
    parameters = armkin.RrpParameters()
    model = armkin.make_rrp_model(parameters)
    data = armkin.Data(model)
    ik = armkin.RrpIk(parameters)
    for joints, expected_mm in FK_TABLE:
        q = to_q(*joints)
        armkin.forward_kinematics(model, data, q)
        p_base_tool = data.T_root_frame[model.tool_frame()].position
        np.testing.assert_allclose(p_base_tool * 1e3, expected_mm, rtol=0, atol=1e-4)
        result = ik.solve(p_base_tool)
        assert result.ok()
        np.testing.assert_allclose(result.solutions[0].q, q, rtol=0, atol=1e-12)
