"""URDF loading from Python: chain selection, notes, the RRP solver found inside a URDF."""

import numpy as np

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng, urdf_chain_fk

RRP_URDF = """<robot name="crane">
  <link name="ground"/><link name="column"/><link name="jib"/><link name="hook"/>
  <joint name="slew" type="revolute"><parent link="ground"/><child link="column"/>
    <origin xyz="0.1 0.2 0.0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="luff" type="revolute"><parent link="column"/><child link="jib"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="reach" type="prismatic"><parent link="jib"/><child link="hook"/>
    <origin xyz="0.4 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
</robot>
"""


def test_default_and_explicit_chains():
    default = armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0")
    assert default.frame_names[0] == "world"
    explicit = armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", base="base_link", tip="tool0")
    assert explicit.frame_names[0] == "base_link" and explicit.tool == "tool0"
    assert explicit.dof == 6
    assert "tool0" in armkin.urdf_leaf_links(str(ROBOTS_DIR / "ur5.urdf"))


def test_urdf_with_mimic_joints_reports_notes():
    notes = []
    left = armkin.load_urdf(ROBOTS_DIR / "panda.urdf", tip="panda_leftfinger", notes=notes)
    assert left.dof == 8 and left.solver == "numeric" and notes == []
    right = armkin.load_urdf(ROBOTS_DIR / "panda.urdf", tip="panda_rightfinger", notes=notes)
    assert right.joint_names[-1] == "panda_finger_joint2"
    assert len(notes) == 1 and "'panda_finger_joint2' mimics 'panda_finger_joint1'" in notes[0]


def test_rrp_found_in_a_urdf(tmp_path):
    path = tmp_path / "crane.urdf"
    path.write_text(RRP_URDF)
    robot = armkin.load_urdf(path)
    assert robot.solver == "rrp" and not robot.rrp.canonical()
    q = random_configurations(robot, 2000, rng(31))
    points = robot.fk_batch(q)
    for i in range(0, 2000, 400):
        np.testing.assert_allclose(points[i], urdf_chain_fk(path, "ground", "hook", q[i])[:3, 3],
                                   atol=1e-14)
    q_ik, status = robot.ik_batch(points)
    assert np.isin(status, [armkin.IkStatus.solved, armkin.IkStatus.singular]).all()
    np.testing.assert_allclose(robot.fk_batch(q_ik), points, atol=1e-12)
    assert np.array_equal(q_ik[7], robot.ik(points[7]).q)
