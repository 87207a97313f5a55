"""Locked joints: Robot.ik(lock=...) and Robot.ik_batch(lock=...) hold joints at their values; a
7-DoF SRS arm (iiwa) with one joint locked is solved in closed form (every branch), a Panda with
joint 7 locked too (the family read from the tip), a Panda with its elbow locked numerically;
every solution keeps the locked value. 30 configurations (raise N_CONFIGS)."""

import math

import numpy as np
import pytest

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng

N_CONFIGS = 30


@pytest.fixture
def iiwa():
    return armkin.load_urdf(ROBOTS_DIR / "iiwa14.urdf")


@pytest.mark.filterwarnings("ignore:Robot.fk:UserWarning")  # FK of the out-of-limit solutions
@pytest.mark.parametrize("q3", [-1.0, 0.3, 2.0])
def test_locked_iiwa_gives_every_branch_with_the_lock_in_place(iiwa, q3):
    lock = {"iiwa_joint_3": q3}
    for q in random_configurations(iiwa, N_CONFIGS, rng(5)):
        q = np.array(q)
        q[2] = q3
        T = iiwa.fk(q)
        result = iiwa.ik(T, all=True, lock=lock)
        assert result.ok, result.message
        assert result.iterations == 0  # the closed form
        solutions = np.array([s.q for s in result.solutions])
        assert np.all(solutions[:, 2] == q3)
        assert np.min(np.max(np.abs(solutions - q), axis=1)) < 1e-7
        for s in solutions:
            F = iiwa.fk(s)
            assert np.linalg.norm(F.position - T.position) < 1e-10
            assert np.linalg.norm(F.rotation - T.rotation) < 1e-10


def test_ik_batch_with_a_lock_matches_ik(iiwa):
    lock = {"iiwa_joint_3": 0.4}
    qs = np.array(random_configurations(iiwa, 10, rng(9)))
    qs[:, 2] = 0.4
    poses = np.array([iiwa.fk(q).matrix for q in qs])
    q_out, status = iiwa.ik_batch(poses, lock=lock, threads=2)
    assert np.all(status == int(armkin.IkStatus.solved))
    for pose, row in zip(poses, q_out):
        assert np.array_equal(row, iiwa.ik(pose, lock=lock).solutions[0].q)
    assert np.all(q_out[:, 2] == 0.4)
    # Without the lock the same robot still solves every joint numerically.
    assert iiwa.ik(poses[0]).ok


@pytest.fixture
def panda():
    return armkin.load_urdf(ROBOTS_DIR / "panda.urdf", tip="panda_hand_tcp")


def test_locked_panda_elbow_stays_numerical_and_keeps_the_value(panda):
    q = np.array([0.3, -0.4, 0.2, -2.0, 0.1, 1.7, 0.6])
    result = panda.ik(panda.fk(q), lock={"panda_joint4": -2.0}, seed=q)
    assert result.ok, result.message
    assert result.iterations > 0  # numerical
    assert result.solutions[0].q[3] == -2.0


@pytest.mark.filterwarnings("ignore:Robot.fk:UserWarning")  # FK of the out-of-limit solutions
@pytest.mark.parametrize("q7", [0.0, 0.7, 2.85])
def test_locked_panda_joint7_is_a_closed_form_read_from_the_tip(panda, q7):
    lock = {"panda_joint7": q7}
    lower, upper = np.array(panda.lower_limits), np.array(panda.upper_limits)
    for q in random_configurations(panda, N_CONFIGS, rng(11)):
        q = np.array(q)
        q[6] = q7
        T = panda.fk(q)
        result = panda.ik(T, all=True, lock=lock)
        assert result.ok, result.message
        assert result.iterations == 0  # the closed form
        solutions = np.array([s.q for s in result.solutions])
        assert np.all(solutions[:, 6] == q7)
        assert np.min(np.max(np.abs(solutions - q), axis=1)) < 1e-6
        for s in result.solutions:
            F = panda.fk(s.q)
            assert np.linalg.norm(F.position - T.position) < 1e-10
            assert np.linalg.norm(F.rotation - T.rotation) < 1e-10
            inside = bool(np.all(s.q >= lower) and np.all(s.q <= upper))
            assert s.valid == inside
        # The preferred solution alone (no all=True) is the first of the full set.
        assert np.array_equal(panda.ik(T, lock=lock).solutions[0].q, solutions[0])


@pytest.mark.parametrize(
    "lock, message",
    [
        ({"iiwa_jiont_3": 0.1}, "lock: unknown joint 'iiwa_jiont_3' in model 'iiwa14': expected one of iiwa_joint_1"),
        ({"iiwa_joint_3": "x"}, "Robot.ik lock: joint 'iiwa_joint_3': expected a number (rad or m), got 'x'"),
        ([0.1], "Robot.ik lock: expected a dict {joint name: value (rad or m)}, got list"),
        ({"iiwa_joint_3": math.nan}, "lock iiwa_joint_3: expected a finite value (rad), got nan"),
        ({"iiwa_joint_3": 3.0}, "lock iiwa_joint_3: value 3 rad lies outside its limits [-2.96705972839, 2.96705972839] rad"),
    ],
)
def test_a_bad_lock_raises_naming_the_joint(iiwa, lock, message):
    with pytest.raises(armkin.Error) as error:
        iiwa.ik(iiwa.fk(np.zeros(7)), lock=lock)
    assert message in str(error.value)
