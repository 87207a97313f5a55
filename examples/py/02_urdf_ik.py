"""A UR5 from its URDF: the tool pose at one configuration, every IK solution of that pose, and
a straight-line tool path solved as one batch, each pose seeded from the configuration we want
the arm to stay near."""

import pathlib
import sys

import numpy as np

import armkin

urdf = pathlib.Path(__file__).resolve().parents[2] / "data" / "robots" / "ur5.urdf"
robot = armkin.load_urdf(urdf, tip="tool0")
print(robot, robot.joint_names)

q = np.array([0.3, -1.2, 1.4, -1.8, -1.5, 0.2])  # rad
T_base_tool = robot.fk(q)
print("tool pose:", T_base_tool)

result = robot.ik(T_base_tool, all=True)
print(f"{result.status.name}: {len(result.solutions)} solutions")
for solution in result.solutions[:4]:
    print("  q =", np.round(solution.q, 4), f"error {solution.position_error:.1e} m")
if not result.ok():
    sys.exit(1)

# A 10 cm line along the base x axis, keeping the tool's orientation: (N, 4, 4) poses.
steps = np.linspace(0.0, 0.10, 21)
path = np.repeat(T_base_tool.matrix[None], steps.size, axis=0)
path[:, 0, 3] += steps
joints, status = robot.ik_batch(path, seed=q)
print("path:", np.bincount(status, minlength=len(armkin.IkStatus)), "statuses by code")
reached = robot.fk_batch(joints, pose=True)
error = np.abs(reached - path).max()
jump = np.abs(np.diff(joints, axis=0)).max()
print(f"largest pose error {error:.1e}, largest joint step {jump:.3f} rad")
if not (status == armkin.IkStatus.solved).all() or error > 1e-5 or jump > 0.1:
    sys.exit(1)
