"""Shared fixtures and independent oracles for the armkin Python tests.

The oracles here do not call armkin: a URDF forward kinematics written with ElementTree and
numpy, and finite-difference Jacobians of any pose function.
"""

import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import armkin

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
ROBOTS_DIR = REPO_ROOT / "data" / "robots"


@pytest.fixture
def rrp():
    return armkin.robots.rrp()


@pytest.fixture
def ur5():
    # A generous time cap: the iteration and restart budgets alone decide, so results repeat
    # bit for bit however loaded the machine is.
    options = armkin.NumericIkOptions(max_time_s=2.0)
    return armkin.load_urdf(ROBOTS_DIR / "ur5.urdf", tip="tool0", ik_options=options)


def rng(seed=7):
    return np.random.default_rng(seed)


def random_configurations(robot, n, generator, margin=1e-3):
    """n configurations strictly inside the limits (continuous joints in [-pi, pi])."""
    lower = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -math.pi) + margin
    upper = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, math.pi) - margin
    return lower + (upper - lower) * generator.random((n, robot.dof))


def _rpy_matrix(rpy):
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _axis_angle(axis, angle):
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def _floats(text, default):
    return np.array([float(v) for v in text.split()]) if text else np.array(default, dtype=float)


def urdf_chain_fk(path, base, tip, q):
    """T_base_tip (4x4) of a URDF chain without mimic joints, q in chain order (rad, m)."""
    root = ET.parse(path).getroot()
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    chain = []
    link = tip
    while link != base:
        joint = by_child[link]
        chain.insert(0, joint)
        link = joint.find("parent").get("link")
    T = np.eye(4)
    k = 0
    for joint in chain:
        origin = joint.find("origin")
        xyz = _floats(origin.get("xyz") if origin is not None else None, [0, 0, 0])
        rpy = _floats(origin.get("rpy") if origin is not None else None, [0, 0, 0])
        step = np.eye(4)
        step[:3, :3] = _rpy_matrix(rpy)
        step[:3, 3] = xyz
        kind = joint.get("type")
        if kind != "fixed":
            axis_node = joint.find("axis")
            axis = _floats(axis_node.get("xyz") if axis_node is not None else None, [1, 0, 0])
            motion = np.eye(4)
            if kind == "prismatic":
                motion[:3, 3] = axis / np.linalg.norm(axis) * q[k]
            else:
                motion[:3, :3] = _axis_angle(axis, q[k])
            step = step @ motion
            k += 1
        T = T @ step
    assert k == len(q), f"chain {base} -> {tip} has {k} moving joints, q has {len(q)}"
    return T


def finite_difference_jacobian(pose_of, q, h=1e-6):
    """(6, n) Jacobian [v; w] in the root axes of a function q -> 4x4 pose, central differences."""
    q = np.asarray(q, dtype=float)
    J = np.zeros((6, q.size))
    for i in range(q.size):
        dq = np.zeros_like(q)
        dq[i] = h
        plus, minus = pose_of(q + dq), pose_of(q - dq)
        J[:3, i] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        W = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ pose_of(q)[:3, :3].T
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J
