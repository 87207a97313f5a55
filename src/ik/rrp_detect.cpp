// Structural detection of a spherical RRP arm inside a general model.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

namespace {

constexpr double kGeometryTolerance = 1e-9;  // m and rad: how exact the structure must be

/// Moving joints on the path from the root to `frame`, root first.
std::vector<int> moving_joints_to(const Model& model, int frame) {
  std::vector<int> path;
  for (int f = frame; model.frames()[static_cast<size_t>(f)].parent_joint >= 0;
       f = model.frames()[static_cast<size_t>(f)].parent_frame) {
    const int j = model.frames()[static_cast<size_t>(f)].parent_joint;
    if (model.joints()[static_cast<size_t>(j)].moves()) path.insert(path.begin(), j);
  }
  return path;
}

}  // namespace

std::optional<RrpStructure> detect_rrp(const Model& model, int tip_frame) {
  if (tip_frame < 0 || tip_frame >= static_cast<int>(model.frames().size())) return std::nullopt;
  const std::vector<int> path = moving_joints_to(model, tip_frame);
  if (model.dof() != 3 || path.size() != 3) return std::nullopt;
  const Joint& j1 = model.joints()[static_cast<size_t>(path[0])];
  const Joint& j2 = model.joints()[static_cast<size_t>(path[1])];
  const Joint& j3 = model.joints()[static_cast<size_t>(path[2])];
  if (j1.type != JointType::revolute || j2.type != JointType::revolute ||
      j3.type != JointType::prismatic || j1.mimic || j2.mimic || j3.mimic || j1.q_index != 0 ||
      j2.q_index != 1 || j3.q_index != 2) {
    return std::nullopt;
  }

  Data data(model);
  forward_kinematics(model, data, Eigen::Vector3d::Zero());
  auto axis_of = [&](const Joint& j) {
    return Eigen::Vector3d(data.T_root_frame[static_cast<size_t>(j.child_frame)].linear() * j.axis);
  };
  auto point_of = [&](const Joint& j) {
    return Eigen::Vector3d(data.T_root_frame[static_cast<size_t>(j.child_frame)].translation());
  };
  const Eigen::Vector3d u1 = axis_of(j1), u2 = axis_of(j2), u3 = axis_of(j3);
  const Eigen::Vector3d p1 = point_of(j1), p2 = point_of(j2);
  const Eigen::Vector3d tip = data.T_root_frame[static_cast<size_t>(tip_frame)].translation();

  if (std::abs(u1.dot(u2)) > kGeometryTolerance || std::abs(u2.dot(u3)) > kGeometryTolerance) {
    return std::nullopt;
  }
  // Shoulder S: the foot of p2 on the base axis must be p2's own line's meeting point.
  const Eigen::Vector3d foot = p1 + u1 * u1.dot(p2 - p1);
  const Eigen::Vector3d offset = p2 - foot;  // must lie along u2 for the axes to meet
  if (offset.cross(u2).norm() > kGeometryTolerance) return std::nullopt;
  const Eigen::Vector3d shoulder = foot;
  const Eigen::Vector3d boom = tip - shoulder;
  if (boom.cross(u3).norm() > kGeometryTolerance) return std::nullopt;

  // Canonical frame: z along the base axis, origin at the base joint, y toward the boom.
  const Eigen::Vector3d z = u1;
  Eigen::Vector3d y = u3 - z * z.dot(u3);
  if (y.norm() < kGeometryTolerance) y = z.cross(u2);  // boom vertical at zero
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  const Eigen::Vector3d& base_origin = p1;

  RrpStructure s;
  s.T_root_base.linear().col(0) = x;
  s.T_root_base.linear().col(1) = y;
  s.T_root_base.linear().col(2) = z;
  s.T_root_base.translation() = base_origin;
  s.theta2_sign = u2.dot(x) > 0.0 ? 1.0 : -1.0;
  s.theta2_offset = std::atan2(u3.dot(z), u3.dot(y));

  RrpParameters& p = s.parameters;
  p.L1 = (shoulder - base_origin).dot(z);
  p.L2 = boom.dot(u3);
  p.theta1_lower = j1.lower;
  p.theta1_upper = j1.upper;
  const double a = s.theta2_offset + s.theta2_sign * j2.lower;
  const double b = s.theta2_offset + s.theta2_sign * j2.upper;
  p.theta2_lower = std::min(a, b);
  p.theta2_upper = std::max(a, b);
  p.d_lower = j3.lower;
  p.d_upper = j3.upper;
  if (p.L2 + p.d_upper <= 0.0) return std::nullopt;
  // The closed form works to RrpIk::kTolerance of the boom's reach; coordinates of the size of
  // the whole arm must resolve that (an arm 1e305 m tall with a 0.2 m boom does not), or the
  // numerical solver takes the chain.
  const double size = std::abs(p.L1) + std::abs(p.L2) +
                      std::max(std::abs(p.d_lower), std::abs(p.d_upper)) + base_origin.norm();
  const double reach = std::max({1.0, std::abs(p.L2 + p.d_lower), std::abs(p.L2 + p.d_upper)});
  if (!(size * std::numeric_limits<double>::epsilon() <= 0.1 * RrpIk::kTolerance * reach)) {
    return std::nullopt;
  }
  return s;
}

}  // namespace armkin
