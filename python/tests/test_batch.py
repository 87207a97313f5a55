"""Batch FK/IK on numpy arrays: large batches checked against FK, agreement with the one-point
calls, per-row statuses, any memory layout and dtype, several threads at once."""

import threading

import numpy as np

import armkin
from conftest import ROBOTS_DIR, random_configurations, rng

N = 100_000


def test_ik_batch_of_1e5_points_reaches_every_point(rrp):
    q = random_configurations(rrp, N, rng(11))
    points = rrp.fk_batch(q)
    q_ik, status = rrp.ik_batch(points)
    assert q_ik.shape == (N, 3) and q_ik.dtype == np.float64
    assert status.shape == (N,) and status.dtype == np.int8
    assert (status == armkin.IkStatus.solved).all()
    np.testing.assert_allclose(rrp.fk_batch(q_ik), points, rtol=0, atol=1e-12)
    # The preferred branch (theta2 in [-90, 90] deg, d >= 0) is the configuration we started from.
    np.testing.assert_allclose(q_ik, q, rtol=0, atol=1e-9)


def test_ik_batch_equals_one_point_ik(rrp):
    generator = rng(12)
    points = generator.uniform(-0.7, 0.7, (500, 3))
    points[:5] = [0.0, 0.0, 0.76]  # on the base axis, within reach: singular
    points[5:10] = [0.0, 0.0, -0.1]
    q_batch, status = rrp.ik_batch(points)
    for i, p in enumerate(points):
        result = rrp.ik(p)
        assert status[i] == result.status
        expected = result.solutions[0].q if result.ok() else np.full(3, np.nan)
        # The batch's vectorised closed form agrees with the scalar one within 1e-12 relative
        # (docs/ik.md); statuses are equal.
        assert np.allclose(q_batch[i], expected, rtol=1e-12, atol=1e-12, equal_nan=True)
    assert set(np.unique(status)) >= {armkin.IkStatus.solved, armkin.IkStatus.singular,
                                      armkin.IkStatus.unreachable}


def test_bad_rows_get_their_own_status_and_failed_rows_are_nan(rrp):
    points = np.array([[0.0, 0.45, 0.31],
                       [np.nan, 0.1, 0.2],
                       [5.0, 5.0, 5.0],
                       [0.0, 0.0, 0.31 + 0.45],
                       [np.inf, 0.0, 0.0]])
    q, status = rrp.ik_batch(points)
    assert list(status) == [armkin.IkStatus.solved, armkin.IkStatus.invalid_input,
                            armkin.IkStatus.unreachable, armkin.IkStatus.singular,
                            armkin.IkStatus.invalid_input]
    # Rows whose status is not ok (solved, singular) are NaN: never mistaken for a solution.
    assert np.isfinite(q[[0, 3]]).all()
    assert np.isnan(q[[1, 2, 4]]).all()
    np.testing.assert_allclose(q[0], [0, 0, 0.15], atol=1e-15)


def test_layouts_and_dtypes_give_the_same_answer(rrp):
    points = rrp.fk_batch(random_configurations(rrp, 1000, rng(13)))
    q_ref, status_ref = rrp.ik_batch(points)
    wide = np.zeros((1000, 7))
    wide[:, ::3] = points  # a strided view: every third column
    variants = [(np.asfortranarray(points), slice(None)), (wide[:, ::3], slice(None)),
                (points[::-1], slice(None, None, -1)), (points.tolist(), slice(None))]
    for variant, order in variants:
        q, status = rrp.ik_batch(variant)
        assert q.flags.c_contiguous
        assert np.array_equal(q, q_ref[order], equal_nan=True)
        assert np.array_equal(status, status_ref[order])
    integers = np.array([[0, 1, 0], [1, 0, 1]])
    q_int, _ = rrp.ik_batch(integers)
    assert np.array_equal(q_int, rrp.ik_batch(integers.astype(float))[0], equal_nan=True)
    q32, status32 = rrp.ik_batch(points.astype(np.float32))
    assert (status32 == status_ref).all()
    np.testing.assert_allclose(rrp.fk_batch(q32), points, atol=1e-6)


def test_empty_batches(rrp, ur5):
    q, status = rrp.ik_batch(np.empty((0, 3)))
    assert q.shape == (0, 3) and status.shape == (0,)
    assert ur5.fk_batch(np.empty((0, 6)), pose=True).shape == (0, 4, 4)


def test_low_level_rrp_batches_match_robot():
    parameters = armkin.RrpParameters(L1=0.4, d_max=0.5)
    robot = armkin.robots.rrp(L1=0.4, d_max=0.5)
    q = random_configurations(robot, 2000, rng(14))
    points = armkin.rrp_fk_batch(parameters, q)
    np.testing.assert_allclose(points, robot.fk_batch(q), rtol=0, atol=1e-15)
    q_ik, status = armkin.rrp_ik_batch(armkin.RrpIk(parameters), points)
    q_robot, status_robot = robot.ik_batch(points)
    assert np.array_equal(q_ik, q_robot) and np.array_equal(status, status_robot)


def test_ik_batch_with_seeds_picks_the_nearest_branch():
    # With the boom allowed to reverse, every point has more than one valid solution.
    robot = armkin.robots.rrp(d_min=-0.6, theta2_min=-np.pi, theta2_max=np.pi)
    points = robot.fk_batch(random_configurations(robot, 200, rng(15)) * [1, 1, 0] + [0, 0, 0.1])
    first, _ = robot.ik_batch(points)
    mirrored = np.column_stack([first[:, 0] + np.pi, np.pi - first[:, 1], first[:, 2]])
    mirrored[:, :2] = np.arctan2(np.sin(mirrored[:, :2]), np.cos(mirrored[:, :2]))
    q, status = robot.ik_batch(points, seed=mirrored)
    assert (status == armkin.IkStatus.solved).all()
    np.testing.assert_allclose(robot.fk_batch(q), points, atol=1e-12)
    np.testing.assert_allclose(q, mirrored, atol=1e-9)
    q_one_seed, _ = robot.ik_batch(points[:1], seed=mirrored[0])
    np.testing.assert_allclose(q_one_seed[0], mirrored[0], atol=1e-9)


def test_closed_form_batch_gives_the_preferred_solution_of_each_pose(ur5):
    """The batch lanes of both families (UR5: three parallel axes; KR210: spherical wrist), with
    and without seeds: each row is ik()'s first solution, its status the same."""
    kr210 = armkin.load_urdf(ROBOTS_DIR / "kuka_kr210.urdf", tip="tool0")
    for robot in (ur5, kr210):
        q = random_configurations(robot, 200, rng(31))
        poses = robot.fk_batch(q, pose=True)
        seeds = q + rng(32).normal(0.0, 0.05, q.shape)
        for seed in (None, seeds):
            q_ik, status = robot.ik_batch(poses, seed=seed)
            for i in range(len(q)):
                one = robot.ik(poses[i], seed=None if seed is None else seed[i])
                assert status[i] == one.status
                np.testing.assert_allclose(q_ik[i], one.solutions[0].q, rtol=0, atol=1e-9)
            ok = status == armkin.IkStatus.solved
            assert ok.mean() > 0.9
            np.testing.assert_allclose(robot.fk_batch(q_ik[ok], pose=True), poses[ok], atol=1e-9)


def test_numeric_ik_batch_of_poses(ur5):
    q = random_configurations(ur5, 40, rng(16))
    poses = ur5.fk_batch(q, pose=True)
    q_ik, status = ur5.ik_batch(poses)
    assert np.isin(status, [armkin.IkStatus.solved, armkin.IkStatus.singular]).all()
    np.testing.assert_allclose(ur5.fk_batch(q_ik, pose=True), poses, rtol=0, atol=1e-5)
    for i in range(0, 40, 10):
        # The closed form's batch lanes round in another order than a single solve.
        np.testing.assert_allclose(q_ik[i], ur5.ik(poses[i]).solutions[0].q, rtol=0, atol=1e-12)
    bad = poses[:3].copy()
    bad[1, 0, 0] = 2.0  # not a rotation
    q_bad, status_bad = ur5.ik_batch(bad)
    assert status_bad[1] == armkin.IkStatus.invalid_input and np.isnan(q_bad[1]).all()
    assert status_bad[0] == armkin.IkStatus.solved


def test_batches_from_several_threads(rrp, ur5):
    points = rrp.fk_batch(random_configurations(rrp, 20000, rng(17)))
    q_ref, status_ref = rrp.ik_batch(points)
    poses = ur5.fk_batch(random_configurations(ur5, 8, rng(18)), pose=True)
    pose_ref = ur5.ik_batch(poses)
    failures = []

    def work():
        for _ in range(3):
            q, status = rrp.ik_batch(points)
            q6, status6 = ur5.ik_batch(poses)
            if not (np.array_equal(q, q_ref) and np.array_equal(status, status_ref) and
                    np.array_equal(q6, pose_ref[0]) and np.array_equal(status6, pose_ref[1])):
                failures.append(threading.current_thread().name)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []
