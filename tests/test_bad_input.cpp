// One test per row of docs/bad-input.md: every class of bad input and what armkin answers
// (message, status, exit code). The test names are the table's row names.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/rrp.hpp"
#include "cli_run.hpp"
#include "robot_options.hpp"

namespace armkin {
namespace {

using testing::CliRun;
using testing::run_cli;
using testing::TempDir;

#define EXPECT_HAS(text, part)                               \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "expected \"" << (part) << "\" in:\n"               \
      << (text)

/// Runs armkin and checks the exit code and that stderr holds `message`; stdout never says nan.
CliRun expect_cli(const std::vector<std::string>& args, int code, const std::string& message,
                  const std::string& stdin_text = "") {
  CliRun r = run_cli(args, stdin_text);
  std::string line = "armkin";
  for (const auto& a : args) line += " " + a;
  EXPECT_EQ(r.code, code) << line << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err;
  if (!message.empty()) {
    EXPECT_HAS(r.err, message);
  }
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << line << ":\n" << r.out;
  return r;
}

// ---- Command line ------------------------------------------------------------------------

TEST(BadInput, UnknownFlag) {
  expect_cli({"ik", "--bogus", "0", "450", "310"}, 2,
             "ik: unknown option '--bogus' (`armkin ik --help` lists the options)");
}

TEST(BadInput, BadOptionValue) {
  expect_cli({"ik", "--length", "km", "0", "450", "310"}, 2, "--length: km not in {mm,m}");
}

TEST(BadInput, MissingSubcommand) {
  expect_cli({}, 2, "A subcommand is required");
}

TEST(BadInput, ConflictingOptions) {
  expect_cli({"ik", "0", "450", "310", "--csv", "-"}, 2, "excludes");
}

TEST(BadInput, WrongJointCount) {
  expect_cli({"fk", "1", "2"}, 2,
             "fk: expected 3 joint values for model 'rrp' (theta1 [deg], theta2 [deg], d [mm]), "
             "got 2");
  expect_cli({"ik", "0", "450", "310", "--seed", "1", "2"}, 2, "--seed: expected 3 joint values");
}

TEST(BadInput, WrongTargetCount) {
  expect_cli({"ik", "0", "450"}, 2, "ik: expected a target X Y Z (mm)");
}

TEST(BadInput, NotANumber) {
  expect_cli({"ik", "0", "abc", "310"}, 2, "ik: target y: expected a number, got 'abc'");
  expect_cli({"fk", "0", "", "0"}, 2, "fk: joint 'theta2': expected a number, got an empty cell");
}

TEST(BadInput, NonFiniteNumber) {
  expect_cli({"ik", "nan", "0", "0"}, 2, "ik: target x: expected a finite number, got 'nan'");
  expect_cli({"fk", "0", "0", "inf"}, 2, "fk: joint 'd': expected a finite number, got 'inf'");
  // CLI11 reads "-inf" as an option: a usage error all the same.
  expect_cli({"fk", "0", "0", "-inf"}, 2, "The following argument was not expected: -inf");
  expect_cli({"ik", "--param", "L1=nan", "0", "450", "310"}, 2,
             "--param L1: expected a finite number, got 'nan'");
}

TEST(BadInput, NumberOutOfRange) {
  expect_cli({"ik", "1e400", "0", "0"}, 2,
             "ik: target x: expected a number within double range, got '1e400'");
}

TEST(BadInput, UnknownRobotOrParameter) {
  expect_cli({"ik", "--robot", "nope", "0", "450", "310"}, 2,
             "--robot: unknown robot 'nope': expected one of rrp,");
  expect_cli({"ik", "--param", "L9=3", "0", "450", "310"}, 2,
             "--param: robot 'rrp' has no parameter 'L9': expected one of L1, L2,");
  expect_cli({"ik", "--param", "L1", "0", "450", "310"}, 2, "--param: expected NAME=VALUE");
}

TEST(BadInput, AbsurdParameters) {
  expect_cli({"ik", "--param", "d_min=500", "0", "450", "310"}, 2,
             "rrp parameters: d limits [0.5, 0.3] must satisfy min <= max");
  expect_cli({"ik", "--param", "L2=-1000", "0", "450", "310"}, 2,
             "rrp parameters: the boom never reaches out");
  expect_cli(
      {"fk", "--length", "m", "--param", "L2=1e308", "--param", "d_max=1e308", "0", "0", "0"}, 2,
      "rrp parameters: the arm's size overflows");
  // Limits so wide that they mean "unlimited" are fine, and the answer stays near 0.
  const CliRun wide = expect_cli({"ik", "--param", "theta1_min=-1e300", "--param",
                                  "theta1_max=1e300", "--json", "100", "400", "310"},
                                 0, "");
  const auto json = nlohmann::json::parse(wide.out);
  EXPECT_EQ(json["status"], "solved");
  EXPECT_LE(std::abs(json["solutions"][0]["q"][0].get<double>()), 180.0);
}

TEST(BadInput, UnknownFrameOrLink) {
  expect_cli({"fk", "--from", "nope", "0", "0", "0"}, 2,
             "--from: unknown frame 'nope' in model 'rrp': expected one of base, turret");
  const std::string ur5 = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/ur5.urdf";
  expect_cli({"info", "--urdf", ur5, "--tip", "nope"}, 2,
             "ur5.urdf: unknown tip link 'nope': expected a link below 'world', e.g. one of the "
             "leaves: base, ee_link, tool0");
  expect_cli({"info", "--urdf", ur5, "--base", "nope"}, 2,
             "ur5.urdf: unknown base link 'nope': expected one of the 11 links: world,");
}

// ---- Values -----------------------------------------------------------------------------

TEST(BadInput, JointOutsideLimits) {
  const CliRun r = expect_cli({"fk", "0", "0", "1000"}, 0,
                              "warning: joint 'd' = 1000.0000 mm is outside its limits [0.0000, "
                              "300.0000] mm; computed anyway");
  EXPECT_HAS(r.out, "(outside limits)");
  const CliRun csv = expect_cli({"fk", "--csv", "-"}, 0, "1 outside_limits", "0,0,1000\n");
  EXPECT_HAS(csv.out, ",outside_limits");
}

TEST(BadInput, TargetOnlyOutsideLimits) {
  const CliRun r = expect_cli({"ik", "--param", "theta2_min=10", "0", "400", "100"}, 1, "");
  EXPECT_HAS(r.out, "status: reachable only with joints outside their limits");
  EXPECT_HAS(r.out, "limits theta1 [-180, 180] deg, theta2 [10, 90] deg, d [0, 300] mm");
  EXPECT_HAS(r.out, "closest: theta1 = 0 deg");  // never "-0"
}

TEST(BadInput, TargetOutsideTheWorkspace) {
  const CliRun outer = expect_cli({"ik", "0", "900", "310"}, 1, "");
  EXPECT_HAS(outer.out, "status: unreachable: the target lies 300.0000 mm outside the workspace");
  EXPECT_HAS(outer.out, "beyond the outer sphere");
  const CliRun inner = expect_cli({"ik", "0", "0", "310"}, 1, "");
  EXPECT_HAS(inner.out, "inside the inner sphere");
  const CliRun far = expect_cli({"ik", "1e300", "-1e300", "1e300"}, 1, "");
  EXPECT_HAS(far.out, "status: unreachable");
  // A numerical solver says the same, with the closest approach.
  const CliRun ur5 = expect_cli({"ik", "--robot", "ur5", "5000", "0", "0"}, 1, "");
  EXPECT_HAS(ur5.out, "status: unreachable: the target lies");
  EXPECT_HAS(ur5.out, "beyond the chain's reach");
}

TEST(BadInput, SingularTarget) {
  const CliRun r = expect_cli({"ik", "0", "0", "900"}, 0, "");
  EXPECT_HAS(r.out, "status: solved at a singular configuration (a joint is free)");
  EXPECT_HAS(r.out, "theta1 is free and takes the seed value (or 0)");
}

TEST(BadInput, NumericalSolverDoesNotConverge) {
  // A planar arm cannot leave its plane: the target lies inside the reach sphere, out of reach.
  const CliRun r = expect_cli({"ik", "--robot", "planar2r", "100", "0", "100"}, 1, "");
  EXPECT_HAS(r.out, "status: the numerical solver did not converge");
  EXPECT_HAS(r.out, "best approach: position error 0.1 m");
}

// ---- Files --------------------------------------------------------------------------------

TEST(BadInput, UnreadableFile) {
  const TempDir dir;
  const std::string missing = dir.path("missing.urdf");
  expect_cli({"info", "--urdf", missing}, 2,
             "cannot read URDF file '" + missing + "': No such file or directory");
  expect_cli({"info", "--dh", dir.path("")}, 2, "it is a directory, expected a file");
  expect_cli({"ik", "--csv", dir.path("missing.csv")}, 2,
             "--csv: cannot open '" + dir.path("missing.csv") +
                 "' for reading: No such file or directory");
  expect_cli({"ik", "--csv", dir.path("")}, 2, "is a directory, expected a CSV file");
  // A path through a file: not a directory.
  const std::string file = dir.write("plain.txt", "x");
  expect_cli({"info", "--urdf", file + "/robot.urdf"}, 2, "Not a directory");
}

TEST(BadInput, EmptyFile) {
  const TempDir dir;
  expect_cli({"info", "--urdf", dir.write("empty.urdf", "")}, 2,
             "empty.urdf: not a URDF: expected an XML document (<robot name=...>), got an "
             "empty file");
  expect_cli({"info", "--dh", dir.write("empty.dh", "")}, 2,
             "empty.dh:1: missing directive 'convention' (standard or modified)");
  // An empty CSV is no rows: the header alone, and success.
  const CliRun csv = expect_cli({"ik", "--csv", "-"}, 0, "");
  EXPECT_EQ(csv.out, "status,theta1,theta2,d\n");
}

TEST(BadInput, MalformedUrdf) {
  const TempDir dir;
  const std::string links = R"(<robot name="x"><link name="a"/><link name="b"/>)";
  auto joint = [&](const std::string& type, const std::string& inner) {
    return links + R"(<joint name="j" type=")" + type + R"("><parent link="a"/><child link="b"/>)" +
           inner + "</joint></robot>";
  };
  const std::string limit = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)";
  expect_cli({"info", "--urdf", dir.write("text.urdf", "not xml at all")}, 2,
             "text.urdf: not a URDF: expected an XML document starting with '<' (<robot "
             "name=...>), got text starting with 'not xml at all'");
  expect_cli({"info", "--urdf", dir.write("nolimit.urdf", joint("revolute", ""))}, 2,
             "nolimit.urdf: not a valid URDF, urdfdom says: Joint [j] is of type REVOLUTE but it "
             "does not specify limits");
  expect_cli({"info", "--urdf",
              dir.write("nan.urdf", joint("revolute", R"(<origin xyz="nan 0 0"/>)" + limit))},
             2, "nan.urdf: not a valid URDF, urdfdom says: Unable to parse component [nan]");
  expect_cli(
      {"info", "--urdf",
       dir.write("order.urdf",
                 joint("revolute", R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)"))},
      2, "order.urdf: joint 'j' of model 'x': limits [1, -1] must satisfy lower <= upper");
  expect_cli({"info", "--urdf", dir.write("planar.urdf", joint("planar", ""))}, 2,
             "planar.urdf: joint 'j' on the chain a -> b is planar: expected revolute, "
             "continuous, prismatic or fixed joints");
  expect_cli({"info", "--urdf",
              dir.write("zero.urdf", joint("revolute", R"(<axis xyz="0 0 0"/>)" + limit))},
             2,
             "zero.urdf: joint 'j' of model 'x': axis (0, 0, 0) must be a finite non-zero vector");
  // Unknown and duplicate links, a truncated file.
  expect_cli(
      {"info", "--urdf",
       dir.write(
           "unknown.urdf",
           links +
               R"(<joint name="j" type="fixed"><parent link="a"/><child link="c"/></joint></robot>)")},
      2,
      "unknown.urdf: not a valid URDF, urdfdom says: Failed to build tree: child link [c] of joint "
      "[j] not found");
  expect_cli({"info", "--urdf",
              dir.write("dup.urdf", R"(<robot name="x"><link name="a"/><link name="a"/></robot>)")},
             2, "dup.urdf: not a valid URDF, urdfdom says: link 'a' is not unique.");
  expect_cli({"info", "--urdf", dir.write("cut.urdf", joint("revolute", limit).substr(0, 120))}, 2,
             "cut.urdf: not a valid URDF, urdfdom says:");
}

TEST(BadInput, MalformedDhFile) {
  const TempDir dir;
  const std::string head =
      "convention,standard\nangle_unit,deg\ntype,a,alpha,d,theta,lower,upper\n";
  expect_cli(
      {"info", "--dh", dir.write("cell.dh", head + "R,0.1,0,0,0,-90,90\nR,abc,0,0,0,-90,90\n")}, 2,
      "cell.dh:5: column 'a': expected a finite number, got 'abc'");
  expect_cli({"info", "--dh", dir.write("order.dh", head + "R,0.1,0,0,0,90,-90\n")}, 2,
             "order.dh:4: limits: expected lower <= upper, got 90 > -90");
  expect_cli({"info", "--dh", dir.write("count.dh", head + "R,0.1,0,0\n")}, 2,
             "count.dh:4: expected 7 fields as in the header on line 3, got 4");
  expect_cli({"info", "--dh", dir.write("rows.dh", head)}, 2, "rows.dh:3: the table has no rows");
  expect_cli({"info", "--dh", dir.write("nan.dh", head + "R,nan,0,0,0,-90,90\n")}, 2,
             "nan.dh:4: column 'a': expected a finite number, got 'nan'");
  const std::string rad = "convention,standard\nangle_unit,rad\ntype,a,alpha,d,theta,lower,upper\n";
  expect_cli({"info", "--dh", dir.write("pi.dh", rad + "R,0.1,1e308*pi,0,0,-1,1\n")}, 2,
             "pi.dh:4: column 'alpha': '1e308*pi' overflows: expected a finite number");
}

TEST(BadInput, CsvBadCellsKeepEveryGoodRow) {
  const CliRun r = expect_cli({"ik", "--csv", "-"}, 2,
                              "<stdin>: line 2, column 'y': expected a number, got 'abc'",
                              "0,450,310\n0,abc,310\n0,nan,0\n1e400,0,0\n0,900,310\n0,460,310\n");
  EXPECT_EQ(r.out,
            "status,theta1,theta2,d\nsolved,0,0,150.00000000000003\ninvalid_input,,,\n"
            "invalid_input,,,\ninvalid_input,,,\nunreachable,,,\nsolved,0,0,160.00000000000003\n");
  EXPECT_HAS(r.err, "<stdin>: line 3, column 'y': expected a finite number, got 'nan'");
  EXPECT_HAS(r.err,
             "<stdin>: line 4, column 'x': expected a number within double range, got '1e400'");
  EXPECT_HAS(r.err, "<stdin>: 6 rows: 3 invalid_input, 2 solved, 1 unreachable");
}

TEST(BadInput, CsvStrayHeader) {
  const CliRun r =
      expect_cli({"ik", "--csv", "-"}, 2, "<stdin>: line 3, column 'x': expected a number, got 'x'",
                 "x,y,z\n0,450,310\nx,y,z\n0,460,310\n");
  EXPECT_EQ(r.out,
            "status,theta1,theta2,d\nsolved,0,0,150.00000000000003\ninvalid_input,,,\n"
            "solved,0,0,160.00000000000003\n");
}

TEST(BadInput, CsvBadHeader) {
  const CliRun r = expect_cli({"ik", "--csv", "-"}, 2,
                              "error: <stdin>: line 1: unknown column 'w': expected the columns x, "
                              "y, z",
                              "x,y,w\n0,450,310\n");
  EXPECT_EQ(r.out, "");  // nothing is written before the header is known good
  expect_cli({"ik", "--csv", "-"}, 2, "line 1: column 'x' appears twice in the header",
             "x,x,y,z\n");
}

TEST(BadInput, CsvWrongCellCount) {
  expect_cli({"ik", "--csv", "-"}, 2, "<stdin>: line 2: expected 3 or 7 cells", "0,450,310\n1,2\n");
}

TEST(BadInput, CsvBadQuoting) {
  expect_cli({"ik", "--csv", "-"}, 2, "<stdin>: line 1, cell 1: unterminated quoted cell",
             "\"0,450,310\n");
  expect_cli({"ik", "--csv", "-"}, 2, "line 1, cell 1: unexpected 'x' after a closing quote",
             "\"0\"x,450,310\n");
}

// ---- JSON API of armkin serve -------------------------------------------------------------

cli::ViewerApi rrp_api() {
  const cli::Units units;
  return cli::ViewerApi(cli::make_robot_setup(cli::RobotOptions{}, units), units);
}

/// The error sentence of a response that must be an error with `status`.
std::string api_error_of(const cli::ApiResponse& r, int status) {
  EXPECT_EQ(r.status, status) << r.body;
  const auto body = nlohmann::json::parse(r.body);
  EXPECT_EQ(body.value("status", 0), status) << r.body;
  return body.value("error", std::string());
}

TEST(BadInput, ApiMalformedJson) {
  const cli::ViewerApi api = rrp_api();
  EXPECT_HAS(api_error_of(api.ik("{\"target\": [1, 2"), 400),
             "ik: the request body is not valid JSON:");
  EXPECT_HAS(api_error_of(api.fk(""), 400),
             "fk: the request body is empty; expected a JSON object");
  EXPECT_HAS(api_error_of(api.fk("[1, 2, 3]"), 400), "fk: expected a JSON object");
  EXPECT_HAS(api_error_of(api.fk(std::string(100, '[') + std::string(100, ']')), 400),
             "nests arrays and objects 100 deep");
  EXPECT_HAS(api_error_of(api.fk(std::string(cli::kApiMaxBodyBytes + 1, ' ')), 400),
             "the request body has 65537 bytes");
  EXPECT_HAS(api_error_of(api.ik(R"({"target": [0, 450, 310], "speed": 1})"), 400),
             "ik: unknown key 'speed'");
}

TEST(BadInput, ApiBadNumbers) {
  const cli::ViewerApi api = rrp_api();
  EXPECT_HAS(api_error_of(api.ik(R"({"target": [1e400, 0, 0]})"), 400),
             "ik: the request body is not valid JSON: number overflow parsing '1e400'");
  EXPECT_HAS(api_error_of(api.ik(R"({"target": [0, "450", 310]})"), 400),
             "ik: target[1] (y [mm]): expected a number, got string \"450\"");
  EXPECT_HAS(api_error_of(api.fk(R"({"q": [1, 2]})"), 400),
             "fk: 'q' must be an array of 3 numbers (theta1 [deg], theta2 [deg], d [mm]), got 2 "
             "values");
  EXPECT_HAS(api_error_of(api.workspace({{"samples", "0"}}), 400),
             "workspace: samples must be a whole number from 1 to 20000, got '0'");
}

TEST(BadInput, ApiUnknownPathOrMethod) {
  const cli::ViewerApi api = rrp_api();
  EXPECT_HAS(api_error_of(api.handle("GET", "/api/nope", "", {}), 404),
             "no API endpoint /api/nope");
  EXPECT_HAS(api_error_of(api.handle("GET", "/api/ik", "", {}), 405),
             "/api/ik takes POST, not GET");
}

TEST(BadInput, ApiUnreachableIsAnAnswerNotAnError) {
  const cli::ViewerApi api = rrp_api();
  const cli::ApiResponse r = api.ik(R"({"target": [0, 900, 310]})");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto body = nlohmann::json::parse(r.body);
  EXPECT_EQ(body["status"], "unreachable");
  EXPECT_EQ(body["ok"], false);
  EXPECT_NEAR(body["distance_outside"].get<double>(), 300.0, 1e-9);
}

// ---- Library entry points -----------------------------------------------------------------

TEST(BadInput, LibraryNonFiniteTarget) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const IkResult rrp = RrpIk(RrpParameters{}).solve(Eigen::Vector3d(nan, 0, 0));
  EXPECT_EQ(rrp.status, IkStatus::invalid_input);
  EXPECT_HAS(rrp.message, "is not finite");
  const Model model = make_rrp_model();
  NumericIk ik(model, model.tool_frame());
  const IkResult numeric = ik.solve(IkTarget::position(Eigen::Vector3d(0, nan, 0)));
  EXPECT_EQ(numeric.status, IkStatus::invalid_input);
  EXPECT_HAS(numeric.message, "IK target: the pose is not finite");
  Eigen::VectorXd seed = Eigen::Vector3d(0, 0, std::numeric_limits<double>::infinity());
  const IkResult bad_seed = ik.solve(IkTarget::position(Eigen::Vector3d(0, 0.45, 0.31)), &seed);
  EXPECT_EQ(bad_seed.status, IkStatus::invalid_input);
  EXPECT_HAS(bad_seed.message, "IK seed: joint 'd' value inf is not a finite number");
  IkTarget skew = IkTarget::pose(Eigen::Isometry3d::Identity());
  skew.T_root_tip.linear()(0, 1) = 0.5;
  EXPECT_HAS(ik.solve(skew).message, "IK target: the rotation is not a rotation");
  // The closed form of a 6R arm checks the same.
  const Model ur5 = make_dh_model(ur5_dh_table());
  const AnalyticIk analytic(ur5, *detect_analytic(ur5, ur5.tool_frame()).structure);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation().x() = nan;
  const IkResult not_finite = analytic.solve(far, nullptr);
  EXPECT_EQ(not_finite.status, IkStatus::invalid_input);
  EXPECT_HAS(not_finite.message, "IK target: the pose or the seed is not finite");
  const IkResult skewed = analytic.solve(skew.T_root_tip, nullptr);
  EXPECT_EQ(skewed.status, IkStatus::invalid_input);
  EXPECT_TRUE(skewed.solutions.empty());
  EXPECT_HAS(skewed.message, "IK target: the rotation is not a rotation");
}

TEST(BadInput, LibraryPreconditions) {
  const Model model = make_rrp_model();
  NumericIkOptions options;
  options.max_iterations = 0;
  try {
    NumericIk bad(model, model.tool_frame(), options);
    ADD_FAILURE() << "bad options accepted";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "NumericIkOptions: expected max_iterations >= 1, got 0");
  }
  NumericIk ik(model, model.tool_frame());
  const Eigen::VectorXd short_seed = Eigen::Vector2d(0, 0);
  try {
    (void)ik.solve(IkTarget::position(Eigen::Vector3d(0, 0.45, 0.31)), &short_seed);
    ADD_FAILURE() << "a seed of the wrong size accepted";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "expected a seed of 3 joint values for model 'rrp', got 2");
  }
  RrpParameters p;
  p.L1 = std::numeric_limits<double>::infinity();
  EXPECT_THROW(RrpIk{p}, Error);
  EXPECT_THROW(load_urdf_string("<robot/>"), Error);
  EXPECT_THROW(load_dh_string("convention,standard\n"), Error);
}

}  // namespace
}  // namespace armkin
