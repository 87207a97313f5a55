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


def test_every_class_prints_its_fields():
    rrp = armkin.robots.rrp()
    objects = [
        armkin.NumericIkOptions(),
        rrp.manipulability([0.3, 0.2, 0.1]),
        armkin.ChainSelection("base_link", "tool0"),
        armkin.RrpParameters(),
        armkin.IkTarget.position([0.1, 0.2, 0.3]),
        armkin.Data(rrp.model),
    ]
    for value in objects:
        text = repr(value)
        assert " object at 0x" not in text, text
        assert text.startswith(type(value).__name__ + "("), text
    text = repr(armkin.NumericIkOptions())
    assert "max_iterations=" in text, text
    assert "ChainSelection(" in repr(armkin.ChainSelection("base_link", "tool0"))
    assert "'tool0'" in repr(armkin.ChainSelection("base_link", "tool0"))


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
