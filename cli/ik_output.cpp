#include "ik_output.hpp"

#include <fmt/format.h>

namespace armkin::cli {

namespace {

bool has_limit_joint(const Model& model, const IkSolution& s) {
  return !s.valid && s.limit_joint >= 0 && s.limit_joint < model.dof();
}

}  // namespace

std::string ik_solution_status(const Model& model, const IkSolution& s, const Units& units) {
  if (s.valid) return s.singular ? "valid, singular (a free joint took the seed's value)" : "valid";
  if (!has_limit_joint(model, s)) return "outside limits";
  const Joint& joint = dof_joint(model, s.limit_joint);
  return fmt::format(
      "outside limits: {} by {} {}", joint.name,
      fixed(units.joint_from_si(joint, s.limit_excess), units.joint_decimals(joint, 4)),
      units.joint_unit(joint));
}

Json ik_solution_json(const Model& model, const IkSolution& s, const Units& units) {
  Json out = Json::object();
  out["joints"] = joints_json(model, s.q, units);
  out["q"] = q_json(model, s.q, units);
  out["valid"] = s.valid;
  out["singular"] = s.singular;
  out["position_error"] = json_number(units.length_from_si(s.position_error));
  out["orientation_error"] = json_number(units.angle_from_si(s.orientation_error));
  if (has_limit_joint(model, s)) {
    const Joint& joint = dof_joint(model, s.limit_joint);
    out["outside_limits"] = Json{{"joint", joint.name},
                                 {"by", json_number(units.joint_from_si(joint, s.limit_excess))}};
  }
  return out;
}

}  // namespace armkin::cli
