// armkin info: what the selected model is made of, in display units.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/pose.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct InfoOptions {
  CommonOptions common;
};

std::string frame_name(const Model& model, int frame) {
  return frame < 0 ? std::string("-") : model.frames()[static_cast<size_t>(frame)].name;
}

std::string vector_text(const Eigen::Vector3d& v, int decimals) {
  return fmt::format("({}, {}, {})", fixed(v.x(), decimals), fixed(v.y(), decimals),
                     fixed(v.z(), decimals));
}

std::string mimic_text(const Model& model, const Joint& joint) {
  if (!joint.mimic) return "";
  const Joint& source = model.joints()[static_cast<size_t>(joint.mimic->source_joint)];
  return fmt::format("mimics {} (x {} + {} SI)", source.name, joint.mimic->multiplier,
                     joint.mimic->offset);
}

Json mimic_json(const Model& model, const Joint& joint, const Units& units) {
  if (!joint.mimic) return nullptr;
  const Joint& source = model.joints()[static_cast<size_t>(joint.mimic->source_joint)];
  // q_this = multiplier * q_source + offset: the offset is in this joint's unit.
  return {{"joint", source.name},
          {"multiplier", json_number(joint.mimic->multiplier)},
          {"offset", json_number(units.joint_from_si(joint, joint.mimic->offset))}};
}

// Each link's mass (kg) with what it moves with: "joint NAME" or "the root".
std::vector<std::pair<std::string, double>> link_masses(const Model& model) {
  std::vector<std::pair<std::string, double>> masses;
  for (size_t f = 0; f < model.frames().size(); ++f) {
    if (const auto& inertia = model.inertia(static_cast<int>(f))) {
      masses.emplace_back(model.frames()[f].name, inertia->mass);
    }
  }
  return masses;
}

int run_info(const InfoOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  const Model& model = setup.model;
  const auto L = [&](double m) { return units.length_from_si(m); };
  const auto A = [&](double r) { return units.angle_from_si(r); };
  const std::string tool = frame_name(model, setup.tool_frame);

  if (o.common.json) {
    Json out = Json::object();
    out["name"] = model.name();
    out["description"] = setup.description;
    Json frames = Json::array();
    for (const Frame& f : model.frames()) {
      frames.push_back(
          {{"name", f.name},
           {"parent", f.parent_frame < 0 ? Json(nullptr) : Json(frame_name(model, f.parent_frame))},
           {"parent_joint", f.parent_joint < 0
                                ? Json(nullptr)
                                : Json(model.joints()[static_cast<size_t>(f.parent_joint)].name)}});
    }
    out["frames"] = std::move(frames);
    Json joints = Json::array();
    for (const Joint& j : model.joints()) {
      const Eigen::Vector3d xyz = j.origin.translation();
      const Eigen::Vector3d rpy = rpy_from_rotation(j.origin.linear());
      Json entry = {
          {"name", j.name},
          {"type", std::string(to_string(j.type))},
          {"parent", frame_name(model, j.parent_frame)},
          {"child", frame_name(model, j.child_frame)},
          {"axis", {json_number(j.axis.x()), json_number(j.axis.y()), json_number(j.axis.z())}},
          {"origin_xyz",
           {json_number(L(xyz.x())), json_number(L(xyz.y())), json_number(L(xyz.z()))}},
          {"origin_rpy",
           {json_number(A(rpy.x())), json_number(A(rpy.y())), json_number(A(rpy.z()))}}};
      entry["limits"] = j.moves() ? limits_json(j, units) : Json(nullptr);
      entry["unit"] = j.moves() ? Json(std::string(units.joint_unit(j))) : Json(nullptr);
      entry["mimic"] = mimic_json(model, j, units);
      joints.push_back(std::move(entry));
    }
    out["joints"] = std::move(joints);
    out["dof"] = model.dof_names();
    Json parameters = Json::array();
    for (const Parameter& p : model.parameters()) {
      parameters.push_back({{"name", p.name},
                            {"value", json_number(units.parameter_from_si(p, p.value))},
                            {"unit", std::string(units.parameter_unit(p))}});
    }
    out["parameters"] = std::move(parameters);
    Json masses = Json::array();
    for (const auto& [link, mass] : link_masses(model)) {
      masses.push_back({{"link", link}, {"mass_kg", json_number(mass)}});
    }
    out["masses"] = std::move(masses);
    out["total_mass_kg"] = json_number(total_mass(model));
    out["moving_mass_kg"] = json_number(moving_mass(model));
    out["tool_frame"] = tool;
    out["closed_form_ik"] = setup.ik && (setup.ik->rrp() || setup.ik->analytic());
    out["ik_solver"] = setup.ik_solver_name();
    out["ik_method"] = setup.ik ? std::string(to_string(setup.ik->method())) : "none";
    out["ik_closed_form_reason"] = setup.ik ? setup.ik->analytic_reason() : "";
    Json locks = Json::object();
    for (const JointLock& lock : setup.ik ? setup.ik->options().locks : std::vector<JointLock>{}) {
      const Joint& j = model.joints()[static_cast<size_t>(lock.joint)];
      locks[j.name] = json_number(units.joint_from_si(j, lock.value));
    }
    out["ik_locks"] = std::move(locks);
    out["units"] = units.to_json();
    print_line(out.dump(2));
    return kExitOk;
  }

  const int ld = units.length_decimals(4);
  const int ad = units.angle_decimals(4);
  print_line(fmt::format("model: {} ({})", model.name(), setup.description));
  print_line("");
  print_line(fmt::format("frames ({}):", model.frames().size()));
  TextTable frames;
  frames.align_left(1);
  frames.align_left(2);
  frames.add_row({"  name", "parent", "via joint"});
  for (const Frame& f : model.frames()) {
    frames.add_row(
        {"  " + f.name, frame_name(model, f.parent_frame),
         f.parent_joint < 0 ? "(root)" : model.joints()[static_cast<size_t>(f.parent_joint)].name});
  }
  fmt::print("{}", frames.render());
  print_line("");
  print_line(fmt::format("joints ({}):", model.joints().size()));
  for (const Joint& j : model.joints()) {
    print_line(fmt::format("  {}: {}, {} -> {}", j.name, to_string(j.type),
                           frame_name(model, j.parent_frame), frame_name(model, j.child_frame)));
    print_line(fmt::format("      origin xyz {} {}, rpy {} {}",
                           vector_text(L(1.0) * j.origin.translation(), ld), units.length_name(),
                           vector_text(A(1.0) * rpy_from_rotation(j.origin.linear()), ad),
                           units.angle_name()));
    if (j.moves()) {
      print_line(
          fmt::format("      axis {}, limits {}", vector_text(j.axis, 6), limits_text(j, units)));
    }
    if (j.mimic) print_line("      " + mimic_text(model, j));
  }
  print_line("");
  print_line(fmt::format("dof ({}): {}", model.dof(), joint_list_text(model, units)));
  print_line("");
  print_line(model.parameters().empty() ? "parameters: none" : "parameters:");
  TextTable parameters;
  parameters.align_left(3);
  for (const Parameter& p : model.parameters()) {
    const int d = p.unit == "m" ? ld : (p.unit == "rad" ? ad : 6);
    parameters.add_row({"  " + p.name, "=", fixed(units.parameter_from_si(p, p.value), d),
                        std::string(units.parameter_unit(p))});
  }
  fmt::print("{}", parameters.render(1));
  print_line("");
  const auto masses = link_masses(model);
  if (masses.empty()) {
    print_line("masses: none (no link has an inertia: the dynamics commands need <inertial>)");
  } else {
    print_line("masses (kg; links fixed to a link off the chain are included in it):");
    TextTable table;
    for (const auto& [link, mass] : masses) table.add_row({"  " + link, fixed(mass, 4)});
    fmt::print("{}", table.render(1));
    print_line(fmt::format("  total {} kg, moved by the joints {} kg", fixed(total_mass(model), 4),
                           fixed(moving_mass(model), 4)));
  }
  print_line("");
  print_line(fmt::format("tool frame: {}", tool));
  if (setup.ik && !setup.ik->options().locks.empty()) {
    std::vector<std::string> locks;
    for (const JointLock& lock : setup.ik->options().locks) {
      const Joint& j = model.joints()[static_cast<size_t>(lock.joint)];
      const double value = units.joint_from_si(j, lock.value);
      locks.push_back(fmt::format("{} = {} {}", j.name, fixed(value, units.joint_decimals(j, 4)),
                                  units.joint_unit(j)));
    }
    print_line(fmt::format("locked joints (IK): {}", fmt::join(locks, ", ")));
  }
  const bool closed_form = setup.ik && (setup.ik->rrp() || setup.ik->analytic());
  print_line(fmt::format("closed-form IK: {}",
                         closed_form ? fmt::format("yes ({})", setup.ik_solver_name()) : "no"));
  const bool explain = setup.ik && !closed_form && !setup.ik->analytic_reason().empty() &&
                       setup.ik->method() == IkMethod::numeric;
  const bool asked = setup.ik && setup.ik->options().choice == IkSolverChoice::numeric;
  print_line(fmt::format("IK solver: {}{}", setup.ik_solver_name(),
                         !explain ? ""
                         : asked  ? "; " + setup.ik->analytic_reason()
                                  : "; no closed form: " + setup.ik->analytic_reason()));
  return kExitOk;
}

}  // namespace

Subcommand add_info_command(CLI::App& parent) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* app = parent.add_subcommand(
      "info", "Describe the model: frames, joints, degrees of freedom, parameters, IK solver");
  add_common_options(*app, o->common);
  add_lock_option(*app, o->common.robot);
  app->footer(robot_help_text() + "\n" + help_footer());
  return {app, [o] { return run_info(*o); }};
}

}  // namespace armkin::cli
