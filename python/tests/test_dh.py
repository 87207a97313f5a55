"""DH tables from Python: files, tables built in code, and their FK against a numpy DH product."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng, urdf_chain_fk

# UR5 standard DH (data/robots/ur5.dh): a, alpha, d per row, theta = q.
UR5_DH = [(0, math.pi / 2, 0.089159), (-0.425, 0, 0), (-0.39225, 0, 0),
          (0, math.pi / 2, 0.10915), (0, -math.pi / 2, 0.09465), (0, 0, 0.0823)]


def standard_dh_fk(rows, q):
    T = np.eye(4)
    for (a, alpha, d), theta in zip(rows, q):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct],
                          [st, ct * ca, -ct * sa, a * st],
                          [0, sa, ca, d],
                          [0, 0, 0, 1]])
    return T


def test_dh_file_matches_the_dh_product_and_the_urdf():
    robot = armkin.load_dh(ROBOTS_DIR / "ur5.dh")
    assert robot.name == "ur5" and robot.dof == 6 and robot.tool == "tool"
    Rz_pi = np.diag([-1.0, -1.0, 1.0, 1.0])
    for q in random_configurations(robot, 10, rng(41)):
        T = robot.fk(q).matrix
        np.testing.assert_allclose(T, standard_dh_fk(UR5_DH, q), rtol=0, atol=1e-12)
        T_urdf = urdf_chain_fk(ROBOTS_DIR / "ur5.urdf", "base_link", "tool0", q)
        np.testing.assert_allclose(Rz_pi @ T, T_urdf, rtol=0, atol=1e-10)


def test_table_built_in_python_equals_the_file():
    rows = [armkin.DhRow(a=a, alpha=alpha, d=d, lower=-2 * math.pi, upper=2 * math.pi)
            for a, alpha, d in UR5_DH]
    rows[2].lower, rows[2].upper = -math.pi, math.pi
    table = armkin.DhTable(name="ur5", convention=armkin.DhConvention.standard, rows=rows)
    model = armkin.make_dh_model(table)
    from_file = armkin.load_dh_file(str(ROBOTS_DIR / "ur5.dh"))
    assert model.dof_names() == from_file.dof_names()
    np.testing.assert_allclose(model.lower_limits(), from_file.lower_limits(), atol=1e-15)
    q = random_configurations(armkin.Robot(model), 1, rng(42))[0]
    np.testing.assert_allclose(armkin.Robot(model).fk(q).matrix,
                               armkin.Robot(from_file).fk(q).matrix, rtol=0, atol=1e-15)
    A = armkin.dh_link_transform(armkin.DhConvention.standard, rows[1], 0.3).matrix
    np.testing.assert_allclose(A, standard_dh_fk([UR5_DH[1]], [0.3]), atol=1e-15)


def test_prismatic_rows_and_modified_tables():
    stanford = armkin.load_dh(ROBOTS_DIR / "stanford_arm.dh")
    assert stanford.model.joints[stanford.model.dof_joint(2)].type == armkin.JointType.prismatic
    np.testing.assert_allclose(stanford.lower_limits[2], 0.3048, atol=1e-12)
    planar = armkin.read_dh_file(str(ROBOTS_DIR / "planar3r_modified.dh"))
    assert planar.convention == armkin.DhConvention.modified and len(planar.rows) == 3
    robot = armkin.Robot(armkin.make_dh_model(planar))
    q = random_configurations(robot, 1, rng(43))[0]
    J = robot.jacobian(q)
    assert np.allclose(J[2], 0) and np.allclose(J[3:5], 0)  # a planar arm in the xy plane


def test_dh_errors_name_the_line_and_column():
    text = "convention, standard\nangle_unit, rad\ntype, a, alpha, d, theta\nR, 0, abc, 0, 0\n"
    with pytest.raises(armkin.Error, match=r"arm.dh:4: column 'alpha'"):
        armkin.load_dh_string(text, "arm.dh")
    with pytest.raises(armkin.Error, match="unknown field 'alph'"):
        armkin.DhRow(alph=1.0)
