// The same IK targets through every front end (the CLI, the viewer's API handler, Python) give
// the same solutions: all of them call IkSolver. Python runs when its module is built
// (ARMKIN_BUILD_PYTHON=ON), else that part is skipped.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api.hpp"
#include "cli_run.hpp"
#include "robot_catalog.hpp"
#include "robot_options.hpp"

namespace armkin::cli {
namespace {

using nlohmann::json;
using testing::robot_file;
using testing::run_cli;

struct Case {
  std::vector<std::string> model;  ///< CLI model options
  RobotOptions options;            ///< the same for the API
  std::string python;              ///< Python expression of the robot
  std::vector<double> target;      ///< x y z [qx qy qz qw], m
  std::string lock;                ///< a joint held during IK ("": none), at lock_value
  double lock_value = 0.0;         ///< rad or m
  int lock_q = 2;                  ///< its q index
  std::string solver = "analytic (spherical wrist, intersecting shoulder)";  ///< with the lock
};

std::vector<Case> cases() {
  const std::string ur5 = robot_file("ur5.urdf");
  RobotOptions ur5_options;
  ur5_options.urdf = ur5;
  ur5_options.tip = "tool0";
  const std::string ur5_py = "armkin.load_urdf('" + ur5 + "', tip='tool0')";
  const std::string iiwa = robot_file("iiwa14.urdf");
  RobotOptions iiwa_options;
  iiwa_options.urdf = iiwa;
  const std::string iiwa_py = "armkin.load_urdf('" + iiwa + "')";
  const std::string panda = robot_file("panda.urdf");
  RobotOptions panda_options;
  panda_options.urdf = panda;
  panda_options.tip = "panda_hand_tcp";
  const std::string panda_py = "armkin.load_urdf('" + panda + "', tip='panda_hand_tcp')";
  return {
      // UR5 pose: the analytic family; UR5 position: the numerical solver's distinct solutions.
      {{"--urdf", ur5, "--tip", "tool0"},
       ur5_options,
       ur5_py,
       {0.4, 0.1, 0.3, 0.0, 1.0, 0.0, 0.0},
       ""},
      {{"--urdf", ur5, "--tip", "tool0"}, ur5_options, ur5_py, {0.3, -0.2, 0.4}, ""},
      // The RRP arm: its closed form, for a position and for a pose.
      {{}, RobotOptions{}, "armkin.robots.rrp()", {0.0684, 0.012, 0.7039}, ""},
      // The iiwa with joint 3 locked: the closed form of the intersecting-shoulder family (the
      // pose of q = 10, 30, 20, -60, 15, 40, 5 deg).
      {{"--urdf", iiwa},
       iiwa_options,
       iiwa_py,
       {0.6342628468868746, 0.29476173808990484, 0.6632294470487233, 0.1579269500811154,
        0.3726756170747652, 0.27515702987278373, 0.8720439047362282},
       "iiwa_joint_3",
       20.0 * 3.14159265358979323846 / 180.0},
      // The Panda with joint 7 locked: that family read from the tip (the pose of q = 20, -40,
      // 30, -100, 25, 80, 0 deg).
      {{"--urdf", panda, "--tip", "panda_hand_tcp"},
       panda_options,
       panda_py,
       {0.08521727584749173, 0.37804581258355904, 0.669625615157172, -0.6434220448787504,
        -0.7541521652169034, -0.12365668571321012, 0.04440279204203401},
       "panda_joint7",
       0.0,
       6,
       "analytic (spherical wrist, intersecting shoulder, read from the tip)"},
  };
}

/// q of every solution, from a JSON list of solutions.
std::vector<std::vector<double>> q_of(const json& solutions) {
  std::vector<std::vector<double>> out;
  for (const json& s : solutions) out.push_back(s["q"].get<std::vector<double>>());
  return out;
}

std::string numbers(const std::vector<double>& v, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += sep;
    out += fmt::format("{:.17g}", v[i]);
  }
  return out;
}

void expect_same(const std::vector<std::vector<double>>& a,
                 const std::vector<std::vector<double>>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size()) << what;
    for (std::size_t j = 0; j < a[i].size(); ++j) {
      EXPECT_NEAR(a[i][j], b[i][j], 1e-9) << what << " solution " << i << " joint " << j;
    }
  }
}

/// The interpreter that imports the built module: $ARMKIN_PYTHON, python3 on PATH or Debian's
/// (python/CMakeLists.txt prefers Debian's); "" when none does.
std::string python_interpreter(const std::string& python_dir) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("ARMKIN_PYTHON")) candidates.emplace_back(env);
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  for (const std::string& python : candidates) {
    const std::string probe =
        "PYTHONPATH=" + python_dir + " " + python + " -c 'import armkin' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return "";
}

TEST(IkFrontDoors, CliApiAndPythonGiveTheSameSolutions) {
  const std::string python_dir = ARMKIN_PYTHON_BUILD_DIR;
  const std::string python = std::filesystem::exists(python_dir + "/armkin")
                                 ? python_interpreter(python_dir)
                                 : std::string();
  const bool have_python = !python.empty();
  for (const Case& c : cases()) {
    const bool pose = c.target.size() == 7;
    const std::string what = numbers(c.target, " ") + " on " + c.python;
    // The CLI, SI units, every solution.
    std::vector<std::string> args = {"ik", "--json", "--all", "--length", "m", "--angle", "rad"};
    args.insert(args.end(), c.model.begin(), c.model.end());
    for (double v : c.target) args.push_back(fmt::format("{:.17g}", v));
    if (!c.lock.empty()) args.push_back(fmt::format("--lock={}={:.17g}", c.lock, c.lock_value));
    const testing::CliRun run = run_cli(args);
    ASSERT_TRUE(run.code == 0 || run.code == 1) << run.err;
    const json cli = json::parse(run.out);
    const auto cli_q = q_of(cli["solutions"]);
    ASSERT_FALSE(cli_q.empty()) << what;
    if (!c.lock.empty()) {
      EXPECT_EQ(cli["solver"], c.solver);
      EXPECT_EQ(cli_q.size(), 8u) << what;
      for (const auto& q : cli_q) EXPECT_NEAR(q[c.lock_q], c.lock_value, 1e-15) << what;
    }

    // The viewer's API handler, in process.
    const Units si{LengthUnit::m, AngleUnit::rad};
    const ViewerApi api(make_robot_setup(c.options, si), si);
    json request = {{"target", {c.target[0], c.target[1], c.target[2]}}, {"all", true}};
    if (pose) request["quaternion"] = {c.target[3], c.target[4], c.target[5], c.target[6]};
    if (!c.lock.empty()) request["lock"] = {{c.lock, c.lock_value}};
    const ApiResponse r = api.ik(request.dump());
    ASSERT_EQ(r.status, 200) << r.body;
    const json answer = json::parse(r.body);
    EXPECT_EQ(answer["solver"], cli["solver"]) << what;
    EXPECT_EQ(answer["status"], cli["status"]) << what;
    expect_same(q_of(answer["solutions"]), cli_q, what + " (API)");

    if (!have_python) continue;
    const std::string target =
        pose ? fmt::format("armkin.Pose(position=[{}], quaternion=[{}])",
                           numbers({c.target[0], c.target[1], c.target[2]}, ", "),
                           numbers({c.target[3], c.target[4], c.target[5], c.target[6]}, ", "))
             : "[" + numbers(c.target, ", ") + "]";
    const std::string lock =
        c.lock.empty() ? "" : fmt::format(", lock={{'{}': {:.17g}}}", c.lock, c.lock_value);
    const std::string script = "import armkin, json; r = " + c.python + ".ik(" + target +
                               ", all=True" + lock +
                               "); print(json.dumps([list(map(float, s.q)) for s in "
                               "r.solutions]))";
    const std::string command =
        "PYTHONPATH=" + python_dir + " " + python + " -c \"" + script + "\" 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string out;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    ASSERT_EQ(::pclose(pipe), 0) << out;
    expect_same(json::parse(out).get<std::vector<std::vector<double>>>(), cli_q,
                what + " (Python)");
  }
}

}  // namespace
}  // namespace armkin::cli
