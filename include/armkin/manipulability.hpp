#pragma once
// Manipulability and singularity measures of a geometric Jacobian (any number of joints).
#include <Eigen/Core>

#include "armkin/data.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// A Jacobian counts as singular when its smallest singular value is at most this fraction of
/// its largest (condition number >= 1e6). Relative, so that the arm's size and the choice of m
/// or mm do not move the threshold; 1e6 sits far above rounding noise (~1e-16 relative) and
/// flags configurations within about 1e-6 rad of an exact singularity.
inline constexpr double kSingularRelativeTolerance = 1e-6;

/// Singular values and the measures built on them, for the full 6 x N Jacobian [v; w] (m/s and
/// rad/s per joint unit, so its measures mix units) and for its 3 x N position block v.
struct Manipulability {
  Eigen::VectorXd singular_values;           ///< of J, descending; min(6, N) of them
  Eigen::VectorXd position_singular_values;  ///< of the position block, descending; min(3, N)
  /// Yoshikawa's measure: the product of singular_values, = sqrt(det(J J^T)) when N >= 6
  /// (sqrt(det(J^T J)) when N < 6: the volume in the directions the arm can move). 0 when N = 0.
  double yoshikawa = 0.0;
  double position_yoshikawa = 0.0;  ///< the same for the position block
  /// Largest over smallest singular value, >= 1; +inf when the smallest is 0 or N = 0.
  double condition = 0.0;
  double position_condition = 0.0;  ///< the same for the position block
  int rank = 0;                     ///< singular values above kSingularRelativeTolerance * largest
  int position_rank = 0;            ///< the same for the position block
  bool singular = false;  ///< rank < min(6, N): some achievable tool motion is lost (N = 0: true)
  bool position_singular = false;  ///< position_rank < min(3, N) (always true for planar arms)
};

/// The measures of a 6 x N Jacobian (rows [v; w]). Throws Error when J holds a non-finite value.
/// Singular values do not depend on the axes J is expressed in (root or local).
Manipulability manipulability(const Eigen::Ref<const Jacobian>& J);

/// The measures of the Jacobian of `frame`, after forward_kinematics(model, data, q).
Manipulability manipulability(const Model& model, const Data& data, int frame);

}  // namespace armkin
