#pragma once
// Inertia: the mass distribution of one rigid body (a link), and how bodies combine.
#include <Eigen/Geometry>
#include <string_view>

namespace armkin {

/// Mass, centre of mass and rotational inertia of a rigid body, expressed in the frame of the
/// link that carries it (SI: kg, m, kg m^2).
struct Inertia {
  double mass = 0.0;                                ///< kg, >= 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();    ///< centre of mass in the link frame, m
  Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();  ///< about the centre, link axes, kg m^2

  /// A body of `mass` kg at `com` (link frame) with inertia tensor `I_frame` given in the axes of
  /// a frame F whose pose in the link frame is T_link_F (URDF's <inertial><origin>).
  static Inertia from_principal_frame(double mass, const Eigen::Isometry3d& T_link_F,
                                      const Eigen::Matrix3d& I_F);
  /// The rotational inertia about the link frame's origin (kg m^2, link axes).
  Eigen::Matrix3d I_origin() const;
  /// The same body expressed in a frame A, given T_A_link (the link frame's pose in A).
  Inertia expressed_in(const Eigen::Isometry3d& T_A_link) const;
  /// Throws Error unless the mass is finite and >= 0 and the tensor finite and symmetric
  /// (within 1e-9 relative); `where` prefixes the message.
  void validate(std::string_view where) const;
};

/// The rigid union of two bodies given in the same frame (a massless union has centre 0).
Inertia combined(const Inertia& a, const Inertia& b);

}  // namespace armkin
