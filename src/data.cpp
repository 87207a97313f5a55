#include "armkin/data.hpp"

#include <fmt/format.h>

#include "armkin/error.hpp"

namespace armkin {

Data::Data(const Model& model)
    : T_root_frame(model.frames().size(), Eigen::Isometry3d::Identity()),
      joint_values(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()))),
      joint_sin(joint_values),
      joint_cos(joint_values),
      model_id_(model.id()),
      model_name_(model.name()) {}

void Data::throw_model_mismatch(const Model& model, std::string_view where) const {
  const std::string made_for =
      model_name_ == model.name()
          ? fmt::format("another model named '{}' ({} frames)", model_name_, T_root_frame.size())
          : fmt::format("model '{}' ({} frames)", model_name_, T_root_frame.size());
  throw Error(
      fmt::format("{}: this Data was made for {}, not for model '{}' ({} frames): make a "
                  "Data(model) for each model",
                  where, made_for, model.name(), model.frames().size()));
}

}  // namespace armkin
