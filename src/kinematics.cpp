#include "armkin/kinematics.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cmath>

#include "armkin/error.hpp"
#include "detail/axis_rotation.hpp"
#include "detail/kinematic_plan.hpp"
#include "detail/lanes.hpp"
#include "detail/sincos.hpp"

namespace armkin {

void check_configuration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                         std::string_view where) {
  if (q.size() != model.dof()) {
    throw Error(fmt::format("{}: expected {} joint values for model '{}', got {}", where,
                            model.dof(), model.name(), q.size()));
  }
  for (int i = 0; i < model.dof(); ++i) {
    if (!std::isfinite(q[i])) {
      throw Error(fmt::format("{}: joint '{}' value {} is not a finite number", where,
                              model.joints()[static_cast<size_t>(model.dof_joint(i))].name, q[i]));
    }
  }
}

namespace {

using detail::Lane4;
using detail::load4;
using detail::store4;

/// A 4 x 4 homogeneous transform as its four columns (the last row is 0 0 0 1).
struct Columns {
  Lane4 c[4];
};

[[gnu::always_inline]] inline Columns load_columns(const double* M) {
  return {{load4(M), load4(M + 4), load4(M + 8), load4(M + 12)}};
}

[[gnu::always_inline]] inline void store_columns(const Columns& T, double* M) {
  for (int k = 0; k < 4; ++k) store4(M + 4 * k, T.c[k]);
}

/// P * O for transforms with last row (0 0 0 1), O column-major in memory: 12 column products
/// (3 when O is a translation); the last row stays exactly (0 0 0 1).
[[gnu::always_inline]] inline Columns compose(const Columns& P, const double* O,
                                              bool translation_only = false) {
  Columns T = P;
  if (!translation_only) {
    for (int j = 0; j < 3; ++j) {
      T.c[j] = P.c[0] * O[4 * j] + P.c[1] * O[4 * j + 1] + P.c[2] * O[4 * j + 2];
    }
  }
  T.c[3] = P.c[0] * O[12] + P.c[1] * O[13] + P.c[2] * O[14] + P.c[3];
  return T;
}

/// P * L with L in registers: as compose, for a placement computed just before.
[[gnu::always_inline]] inline Columns compose(const Columns& P, const Columns& L) {
  Columns T;
  for (int j = 0; j < 4; ++j) T.c[j] = P.c[0] * L.c[j][0] + P.c[1] * L.c[j][1] + P.c[2] * L.c[j][2];
  T.c[3] += P.c[3];
  return T;
}

using detail::JointStep;
using detail::StepKind;

/// The two columns that a rotation about coordinate axis kAxis mixes: Rot(axis, angle) turns
/// column A into c A + s B and column B into c B - s A.
template <int kAxis>
struct Mixed {
  static constexpr int a = (kAxis + 1) % 3, b = (kAxis + 2) % 3;
};

/// P * Trans(p) * Rot(axis): one product for p, then two columns of P mixed.
template <int kAxis>
[[gnu::always_inline]] inline Columns turn_translated(const Columns& P, const JointStep& step,
                                                      double s, double c) {
  constexpr int a = Mixed<kAxis>::a, b = Mixed<kAxis>::b;
  s *= step.axis_sign;
  Columns T = compose(P, step.origin, true);
  T.c[a] = c * P.c[a] + s * P.c[b];
  T.c[b] = c * P.c[b] - s * P.c[a];
  return T;
}

/// P * (origin * Rot(axis)): the rotation is applied to the origin first, in scalars off the
/// chain of products from the root to the tip, which then holds one product per joint.
template <int kAxis>
[[gnu::always_inline]] inline Columns turn_placed(const Columns& P, const JointStep& step, double s,
                                                  double c) {
  constexpr int a = Mixed<kAxis>::a, b = Mixed<kAxis>::b;
  s *= step.axis_sign;
  const double* O = step.origin;
  double L[12];  // the first three columns of origin * Rot, the last row left out
  for (int k = 0; k < 3; ++k) {
    L[3 * kAxis + k] = O[4 * kAxis + k];
    L[3 * a + k] = c * O[4 * a + k] + s * O[4 * b + k];
    L[3 * b + k] = c * O[4 * b + k] - s * O[4 * a + k];
  }
  Columns T;
  for (int j = 0; j < 3; ++j) {
    T.c[j] = P.c[0] * L[3 * j] + P.c[1] * L[3 * j + 1] + P.c[2] * L[3 * j + 2];
  }
  T.c[3] = P.c[0] * O[12] + P.c[1] * O[13] + P.c[2] * O[14] + P.c[3];
  return T;
}

/// Pose of a joint's child frame from the pose P of its parent: P * origin * motion(value).
[[gnu::always_inline]] inline Columns child_pose(const Columns& P, const JointStep& step,
                                                 double value, double s, double c) {
  switch (step.kind) {
    case StepKind::turn_translated_x:
      return turn_translated<0>(P, step, s, c);
    case StepKind::turn_translated_y:
      return turn_translated<1>(P, step, s, c);
    case StepKind::turn_translated_z:
      return turn_translated<2>(P, step, s, c);
    case StepKind::turn_placed_x:
      return turn_placed<0>(P, step, s, c);
    case StepKind::turn_placed_y:
      return turn_placed<1>(P, step, s, c);
    case StepKind::turn_placed_z:
      return turn_placed<2>(P, step, s, c);
    case StepKind::turn_general: {
      alignas(32) double L[16];
      Eigen::Map<Eigen::Matrix4d> local(L);
      const Eigen::Map<const Eigen::Matrix4d> origin(step.origin);
      const Eigen::Vector3d axis(step.axis[0], step.axis[1], step.axis[2]);
      local.topLeftCorner<3, 3>() =
          origin.topLeftCorner<3, 3>() * detail::axis_rotation(axis, s, c);
      local.col(3) = origin.col(3);
      return compose(P, L);
    }
    case StepKind::slide: {
      Columns L = load_columns(step.origin);
      L.c[3] += L.c[0] * (step.axis[0] * value) + L.c[1] * (step.axis[1] * value) +
                L.c[2] * (step.axis[2] * value);
      return compose(P, L);
    }
    case StepKind::fixed:
      break;
  }
  return compose(P, step.origin);
}

/// The poses of every joint's child frame, root first, from the joint values and their sines
/// and cosines. The pose just computed stays in registers for the next joint of a chain.
[[gnu::always_inline]] inline void propagate(const std::vector<JointStep>& steps,
                                             const double* values, const double* sin,
                                             const double* cos, Data& data) {
  const int n = static_cast<int>(steps.size());
  int in_registers = -1;  // the frame whose pose P holds
  Columns P;
  for (int j = 0; j < n; ++j) {
    const JointStep& step = steps[static_cast<size_t>(j)];
    if (step.parent_frame != in_registers) {
      P = load_columns(data.T_root_frame[static_cast<size_t>(step.parent_frame)].matrix().data());
    }
    P = child_pose(P, step, values[j], sin[j], cos[j]);
    store_columns(P, data.T_root_frame[static_cast<size_t>(step.child_frame)].matrix().data());
    in_registers = step.child_frame;
  }
}

}  // namespace

// One clone per vector unit (ARMKIN_CLONES), with the sines and cosines and the products inlined.
ARMKIN_CLONES void forward_kinematics(const Model& model, Data& data,
                                      const Eigen::Ref<const Eigen::VectorXd>& q) {
  data.check_model(model, "forward_kinematics");
  const std::vector<JointStep>& steps = model.plan().steps;
  const int n = static_cast<int>(steps.size());
  assert(data.T_root_frame.size() == model.frames().size());
  assert(data.joint_values.size() == static_cast<Eigen::Index>(model.joints().size()));
  if (q.size() != model.dof()) check_configuration(model, q);  // throws
  // Joint values, with a test for non-finite entries of q on the way (the message comes from
  // check_configuration). Chains of up to kStack joints keep the angles, sines and cosines on
  // the stack, zero-padded to whole vectors: of 4 for up to 4 joints, else of 8.
  constexpr int kStack = 16;
  alignas(32) double stack_angles[kStack], stack_sin[kStack], stack_cos[kStack];
  const bool on_stack = n <= kStack;
  const int lanes = n <= 4 ? 4 : 8;
  const int padded = on_stack ? (n + lanes - 1) / lanes * lanes : n;
  double* values = data.joint_values.data();
  double* angles = on_stack ? stack_angles : values;
  double* sin = on_stack ? stack_sin : data.joint_sin.data();
  double* cos = on_stack ? stack_cos : data.joint_cos.data();
  double nan_probe = 0.0;  // becomes NaN when a value of q is not finite
  // One loop for the values and the padding: zeros stored before the values would stall the
  // vector loads of sincos_batch (store forwarding fails), and a padding loop of its own
  // becomes a call to memset (each cost a 7-joint arm 9 to 28 ns).
  for (int j = 0; j < padded; ++j) {
    double value = 0.0;
    if (j < n) {
      const JointStep& step = steps[static_cast<size_t>(j)];
      if (step.q_index >= 0) {
        value = q[step.q_index];
        nan_probe += value * 0.0;
        if (step.mimic) value = step.gain * value + step.offset;
      }
      values[j] = value;
    }
    angles[j] = value;
  }
  if (nan_probe != 0.0) check_configuration(model, q);  // throws
  if (!on_stack) {
    detail::sincos_batch(angles, sin, cos, n);
  } else if (lanes == 4) {
    if (n > 0) detail::sincos_batch(angles, sin, cos, 4);
  } else {
    for (int j = 0; j < padded; j += 8) detail::sincos_batch(angles + j, sin + j, cos + j, 8);
  }
  propagate(steps, values, sin, cos, data);
}

Eigen::Isometry3d relative_pose(const Data& data, int from, int to) {
  const int frames = static_cast<int>(data.T_root_frame.size());
  for (const int frame : {from, to}) {
    if (frame < 0 || frame >= frames) {
      throw Error(
          fmt::format("relative_pose: frame index {} is out of range: model '{}' has "
                      "frames 0 to {}",
                      frame, data.model_name(), frames - 1));
    }
  }
  const auto& T_root_from = data.T_root_frame[static_cast<size_t>(from)];
  const auto& T_root_to = data.T_root_frame[static_cast<size_t>(to)];
  return T_root_from.inverse(Eigen::Isometry) * T_root_to;
}

std::vector<LimitViolation> limit_violations(const Model& model,
                                             const Eigen::Ref<const Eigen::VectorXd>& q,
                                             double tolerance) {
  check_configuration(model, q);
  std::vector<LimitViolation> out;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = model.joints()[static_cast<size_t>(model.dof_joint(i))];
    if (q[i] < joint.lower - tolerance || q[i] > joint.upper + tolerance) {
      out.push_back(LimitViolation{i, q[i], joint.lower, joint.upper});
    }
  }
  return out;
}

bool within_limits(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                   double tolerance) {
  return limit_violations(model, q, tolerance).empty();
}

}  // namespace armkin
