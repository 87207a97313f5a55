"""threads= of fk_batch and ik_batch: the same bits for 1, 2 and 7 threads, in input order, bad
rows included; a negative count is an error."""

import numpy as np
import pytest

import armkin
from conftest import random_configurations, rng

THREADS = (1, 2, 7)


def assert_same_for_every_thread_count(call):
    reference = call(1)
    for threads in THREADS[1:]:
        result = call(threads)
        for a, b in zip(reference if isinstance(reference, tuple) else (reference,),
                        result if isinstance(result, tuple) else (result,)):
            assert a.dtype == b.dtype and a.shape == b.shape
            assert a.tobytes() == b.tobytes(), f"{threads} threads differ from 1"
    return reference


def test_rrp_batches_are_identical_across_thread_counts(rrp):
    q = random_configurations(rrp, 50_003, rng(21))
    points = assert_same_for_every_thread_count(lambda t: rrp.fk_batch(q, threads=t))
    points[17] = np.nan
    points[40_000] = [5.0, 5.0, 5.0]
    q_ik, status = assert_same_for_every_thread_count(lambda t: rrp.ik_batch(points, threads=t))
    assert status[17] == armkin.IkStatus.invalid_input
    assert status[40_000] == armkin.IkStatus.unreachable
    assert (np.delete(status, [17, 40_000]) == armkin.IkStatus.solved).all()
    # Input order: row i answers point i.
    np.testing.assert_allclose(np.delete(q_ik, [17, 40_000], axis=0),
                               np.delete(q, [17, 40_000], axis=0), atol=1e-9)
    # Seeded: the per-row solver, threaded too.
    assert_same_for_every_thread_count(
        lambda t: rrp.ik_batch(points[:3000], seed=[0.1, 0.2, 0.0], threads=t))


def test_numeric_batches_are_identical_across_thread_counts(ur5):
    q = random_configurations(ur5, 2000, rng(22))
    poses = assert_same_for_every_thread_count(lambda t: ur5.fk_batch(q, pose=True, threads=t))
    positions = assert_same_for_every_thread_count(lambda t: ur5.fk_batch(q, threads=t))
    np.testing.assert_array_equal(poses[:, :3, 3], positions)
    targets = poses[:120].copy()
    targets[5, 0, 0] = 2.0  # not a rotation
    q_ik, status = assert_same_for_every_thread_count(lambda t: ur5.ik_batch(targets, threads=t))
    assert status[5] == armkin.IkStatus.invalid_input
    for i in (0, 60, 119):
        # The closed form's batch lanes round in another order than a single solve.
        np.testing.assert_allclose(q_ik[i], ur5.ik(targets[i]).solutions[0].q, rtol=0, atol=1e-12)
    assert_same_for_every_thread_count(lambda t: ur5.ik_batch(positions[:60], threads=t))


def test_default_uses_every_core_and_negative_counts_are_refused(rrp):
    points = rrp.fk_batch(random_configurations(rrp, 1000, rng(23)))
    q_default, _ = rrp.ik_batch(points)
    q_one, _ = rrp.ik_batch(points, threads=1)
    assert q_default.tobytes() == q_one.tobytes()
    with pytest.raises(ValueError, match="threads >= 0"):
        rrp.ik_batch(points, threads=-1)
    with pytest.raises(ValueError, match="threads >= 0"):
        rrp.fk_batch(points, threads=-2)
