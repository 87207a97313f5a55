"""The package's habits: its version, and a Data of one model refused with another."""

import re

import numpy as np
import pytest

import armkin
from conftest import REPO_ROOT, ROBOTS_DIR


def test_version_is_the_projects():
    text = (REPO_ROOT / "CMakeLists.txt").read_text()
    expected = re.search(r"project\(armkin VERSION (\d+\.\d+\.\d+)", text).group(1)
    assert armkin.__version__ == expected


def test_data_of_another_model_is_an_error_naming_both():
    rrp = armkin.make_rrp_model()
    ur5 = armkin.load_urdf_file(str(ROBOTS_DIR / "ur5.urdf"), armkin.ChainSelection("", "tool0"))
    data = armkin.Data(rrp)
    with pytest.raises(armkin.Error, match=r"this Data was made for model 'rrp'.*not for model"):
        armkin.forward_kinematics(ur5, data, np.zeros(6))
    with pytest.raises(armkin.Error, match="frame_jacobian: this Data was made for"):
        armkin.frame_jacobian(ur5, data, 1)
    # Its own model still works, and a bad frame index is an Error, not an IndexError.
    armkin.forward_kinematics(rrp, data, np.zeros(3))
    with pytest.raises(armkin.Error, match="relative_pose: frame index 99 is out of range"):
        armkin.relative_pose(data, 0, 99)


def example_of_every_class():
    """One object of every class the module binds, by class name."""
    rrp = armkin.robots.rrp()
    ur5 = armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0")
    data = armkin.Data(rrp.model)
    table = armkin.read_dh_file(str(ROBOTS_DIR / "ur5.dh"))
    traj = armkin.JointTrajectory([[0.0, 0.0], [1.0, 0.5]], velocity=1.0, acceleration=2.0)
    path = armkin.plan_cartesian_path(ur5.model, ur5.tool_frame, np.full(6, 0.3),
                                      [ur5.fk(np.full(6, 0.3))])
    objects = [
        armkin.NumericIkOptions(), rrp.manipulability([0.3, 0.2, 0.1]),
        armkin.ChainSelection("base_link", "tool0"), armkin.RrpParameters(),
        armkin.IkTarget.position([0.1, 0.2, 0.3]), data, rrp, rrp.model, rrp.model.joints[1],
        rrp.model.frames[1], rrp.model.parameters[0], armkin.builtin_robots()[0],
        armkin.detect_rrp(rrp.model), rrp.rrp, armkin.NumericIk(ur5.model), table,
        table.rows[0], table.convention, armkin.JointType.revolute, armkin.JacobianFrame.root,
        rrp.ik([0.0, 0.45, 0.31]), rrp.ik([0.0, 0.45, 0.31]).solutions[0], armkin.Pose(),
        armkin.IkStatus.solved, traj, path,
        armkin.load_urdf_string(
            "<robot name='m'><link name='a'/><link name='b'/><link name='c'/>"
            "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
            "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
            "<joint name='k' type='revolute'><parent link='b'/><child link='c'/>"
            "<mimic joint='j' multiplier='2'/><limit lower='-2' upper='2' effort='1' "
            "velocity='1'/></joint></robot>").joints[1].mimic,
    ]
    return {type(value).__name__: value for value in objects}


def test_every_class_prints_its_fields():
    examples = example_of_every_class()
    bound = {n for n, v in vars(armkin._armkin).items()
             if isinstance(v, type) and not n.startswith("_") and not issubclass(v, Exception)}
    assert bound - set(examples) == set(), "add an example of each new class here"
    for name, value in examples.items():
        text = repr(value)
        assert " object at 0x" not in text, text
        assert text.startswith((name + "(", name + ".", "<" + name + ".")), text
    text = repr(armkin.NumericIkOptions())
    assert "max_iterations=" in text, text
    assert "'tool0'" in repr(armkin.ChainSelection("base_link", "tool0"))
    assert "L1=0.31" in repr(examples["RrpIk"]) and "dof=6" in repr(examples["NumericIk"])


def test_fk_outside_the_limits_warns_and_computes():
    rrp = armkin.robots.rrp()
    # Worded as the CLI's warning; the limits come from the library's limit_violations.
    with pytest.warns(UserWarning, match=r"Robot.fk: joint 'd' = 1 m is outside its limits "
                                         r"\[0, 0.3\] m; computed anyway"):
        pose = rrp.fk([0.0, 0.0, 1.0])  # d = 1 m, beyond d_max = 0.3 m
    assert np.isclose(pose.position[2], 0.31)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rrp.fk([0.0, 0.0, 0.1])  # within the limits: no warning
