// The solver choice (`--solver auto|analytic|numeric`, IkSolverOptions::choice) through the CLI's
// ik and info and the viewer's API, on a URDF arm (UR5), a DH table (PUMA 560) and the built-in
// RRP arm: each choice gives that solver, `info` says which and why, a forced closed form on an
// arm without one and an unknown choice are errors naming the option.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api.hpp"
#include "cli_run.hpp"
#include "robot_options.hpp"
#include "units.hpp"

namespace armkin::cli {
namespace {

using nlohmann::json;
using testing::run_cli;

std::string data_file(const std::string& name) {
  return std::string(ARMKIN_SOURCE_DIR) + "/data/robots/" + name;
}

struct Arm {
  std::vector<std::string> model;   ///< CLI model options
  RobotOptions options;             ///< the same for the API
  std::vector<std::string> target;  ///< ik target arguments (mm, deg)
  std::string closed_form;          ///< the solver auto picks
};

std::vector<Arm> arms() {
  RobotOptions ur5;
  ur5.urdf = data_file("ur5.urdf");
  ur5.tip = "tool0";
  RobotOptions puma;
  puma.dh = data_file("puma560.dh");
  RobotOptions rrp;
  return {
      {{"--urdf", ur5.urdf, "--tip", "tool0"},
       ur5,
       {"400", "100", "300", "--rpy", "0", "180", "0"},
       "analytic (three parallel axes)"},
      {{"--dh", puma.dh},
       puma,
       {"400", "100", "300", "--rpy", "0", "180", "0"},
       "analytic (spherical wrist)"},
      {{}, rrp, {"68.4", "12", "703.9"}, "closed form (spherical RRP arm)"},
  };
}

std::vector<std::string> join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(CliSolverChoice, EachChoiceGivesItsSolverThroughIkInfoAndTheApi) {
  for (const Arm& arm : arms()) {
    for (const std::string choice : {"auto", "analytic", "numeric"}) {
      const std::string expected =
          choice == "numeric" ? "numerical (Levenberg-Marquardt with joint limits and restarts)"
                              : arm.closed_form;
      const auto ik =
          run_cli(join(join({"ik", "--json", "--solver", choice}, arm.model), arm.target));
      ASSERT_EQ(ik.code, 0) << choice << " " << arm.closed_form << ": " << ik.err;
      const json answer = json::parse(ik.out);
      EXPECT_EQ(answer["solver"], expected) << choice;
      EXPECT_TRUE(answer["status"] == "solved" || answer["status"] == "outside_limits")
          << answer.dump();
      const auto info = run_cli(join({"info", "--json", "--solver", choice}, arm.model));
      ASSERT_EQ(info.code, 0) << info.err;
      const json described = json::parse(info.out);
      EXPECT_EQ(described["ik_solver"], expected) << choice;
      // Asked for the numerical solver, info says the closed form was not used.
      const auto text = run_cli(join({"info", "--solver", choice}, arm.model));
      const std::string note =
          "the numerical solver was asked for, although the chain has a closed form: " +
          arm.closed_form;
      EXPECT_EQ(text.out.find(note) != std::string::npos, choice == "numeric") << text.out;
      RobotOptions options = arm.options;
      options.solver = choice;
      const ViewerApi api(make_robot_setup(options, Units{}), Units{});
      EXPECT_EQ(json::parse(api.model().body)["ik"]["solver"], expected) << choice;
    }
  }
}

TEST(CliSolverChoice, AForcedClosedFormWithoutOneAndAnUnknownChoiceAreErrors) {
  const auto panda = run_cli(
      {"ik", "--urdf", data_file("panda.urdf"), "--solver", "analytic", "400", "100", "300"});
  EXPECT_EQ(panda.code, 2);
  EXPECT_NE(panda.err.find("--solver analytic: model 'panda' (tip frame 'panda_hand_tcp') has no "
                           "closed-form IK: not a six-joint chain (7 moving joints"),
            std::string::npos)
      << panda.err;
  const auto bogus = run_cli({"info", "--solver", "fast"});
  EXPECT_EQ(bogus.code, 2);
  EXPECT_NE(bogus.err.find("--solver: expected auto, analytic or numeric, got 'fast'"),
            std::string::npos)
      << bogus.err;
}

}  // namespace
}  // namespace armkin::cli
