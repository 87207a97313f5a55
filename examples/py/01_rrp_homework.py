"""The seed homework in a few lines: FK of Question 1's configurations, then IK back, then
Question 2's targets, one point at a time and as one numpy batch. Mirrors 01_rrp_homework.cpp."""

import sys

import numpy as np

import armkin

robot = armkin.robots.rrp()  # L1 = 0.31 m, L2 = 0.30 m, limits as documented

configurations = [(130, 10, 20), (30, 50, 80), (90, 20, 250)]  # theta1 deg, theta2 deg, d mm
for theta1, theta2, d in configurations:
    q = np.array([armkin.rad(theta1), armkin.rad(theta2), d * 1e-3])  # rad, rad, m
    p_base_tool = robot.fk(q).position

    result = robot.ik(p_base_tool)
    if not result.ok():
        print(f"IK failed: {result.message}")
        sys.exit(1)
    back = result.solutions[0].q
    print(f"q = ({theta1:.3f} deg, {theta2:.3f} deg, {d:.3f} mm) -> "
          f"p = ({p_base_tool[0] * 1e3:.4f}, {p_base_tool[1] * 1e3:.4f}, "
          f"{p_base_tool[2] * 1e3:.4f}) mm -> q = ({armkin.deg(back[0]):.3f} deg, "
          f"{armkin.deg(back[1]):.3f} deg, {back[2] * 1e3:.3f} mm), "
          f"residual {result.solutions[0].position_error * 1e3:.1e} mm")
    if np.linalg.norm(back - q) > 1e-9:
        sys.exit(1)

# Question 2 as one batch: (N, 3) targets in m -> (N, 3) joints and (N,) statuses.
targets_mm = np.array([[68.4, 12.0, 703.9], [298.5, -250.5, 535.0], [184.9, 139.3, 86.3]])
q, status = robot.ik_batch(targets_mm * 1e-3)
for target, joints, code in zip(targets_mm, q, status):
    print(f"p = {target} mm -> {armkin.IkStatus(code).name}: theta1 = "
          f"{armkin.deg(joints[0]):.3f} deg, theta2 = {armkin.deg(joints[1]):.3f} deg, "
          f"d = {joints[2] * 1e3:.3f} mm")
expected = [(-80.049, 80.001, 99.975), (-130.003, 30.002, 149.975), (-53.006, -44.018, 21.923)]
got = np.column_stack([armkin.deg(q[:, 0]), armkin.deg(q[:, 1]), q[:, 2] * 1e3])
if not (status == armkin.IkStatus.solved).all() or np.abs(got - expected).max() > 1e-3:
    sys.exit(1)
