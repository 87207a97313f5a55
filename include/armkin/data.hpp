#pragma once
// Data: the per-thread workspace of one Model, with every placement preallocated.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// Workspace for the algorithms on one model. Build one per thread; algorithms fill it in place.
/// It remembers the model it was made for (or a copy of it): every algorithm that takes a Model
/// and a Data throws Error when they do not belong together.
struct Data {
  explicit Data(const Model& model);

  /// Pose of every frame in the root frame (T_root_frame), filled by forward_kinematics.
  std::vector<Eigen::Isometry3d> T_root_frame;
  /// Value of every joint (rad or m), mimic joints included, fixed joints 0.
  Eigen::VectorXd joint_values;
  /// Scratch of forward_kinematics for models of more than 16 joints (smaller ones keep theirs
  /// on the stack): sin and cos of every joint value.
  Eigen::VectorXd joint_sin, joint_cos;

  /// Throws Error, naming both models, unless this Data was made for `model` or a copy of it;
  /// `where` starts the message. One comparison.
  void check_model(const Model& model, std::string_view where) const {
    if (model.id() != model_id_) [[unlikely]] {
      throw_model_mismatch(model, where);
    }
  }
  /// Name of the model this Data was made for.
  const std::string& model_name() const { return model_name_; }

 private:
  [[noreturn]] void throw_model_mismatch(const Model& model, std::string_view where) const;
  std::uint64_t model_id_ = 0;
  std::string model_name_;
};

}  // namespace armkin
