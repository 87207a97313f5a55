// Joint speed limits from a URDF, for the models loaded from it.
#include "armkin/io/urdf_limits.hpp"

#include <fmt/format.h>

#include <limits>

#include "armkin/error.hpp"
#include "text_file.hpp"
#include "urdf_parse.hpp"

namespace armkin {

Eigen::VectorXd urdf_velocity_limits_string(const std::string& xml, const Model& model,
                                            const std::string& source_name) {
  const auto urdf = detail::parse_urdf(xml, source_name, nullptr);
  Eigen::VectorXd v(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const std::string& name = model.joints()[static_cast<size_t>(model.dof_joint(i))].name;
    const auto joint = urdf->getJoint(name);
    if (!joint) {
      throw Error(fmt::format("{}: no joint '{}' (of model '{}') for its velocity limit",
                              source_name, name, model.name()));
    }
    const double velocity = joint->limits ? joint->limits->velocity : 0.0;
    v[i] = velocity > 0.0 ? velocity : std::numeric_limits<double>::infinity();
  }
  return v;
}

Eigen::VectorXd urdf_velocity_limits_file(const std::string& path, const Model& model) {
  return urdf_velocity_limits_string(detail::read_text_file(path, "URDF file"), model, path);
}

}  // namespace armkin
