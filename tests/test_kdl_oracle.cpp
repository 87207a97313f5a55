// The independent oracle: KDL (kdl_parser + ChainFkSolverPos_recursive + ChainJntToJacSolver)
// against armkin's FK of every frame and tool Jacobian, on every URDF chain of data/robots and on
// the built-in DH arms (KDL chains built from Frame::DH / Frame::DH_Craig1989), 1,000 seeded
// random configurations each (ARMKIN_TEST_SEED, ARMKIN_TEST_COUNT), within 1e-10 m and rad.
#include <gtest/gtest.h>

#if defined(ARMKIN_HAVE_KDL)

#include <fmt/format.h>

#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <sstream>

#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/planar.hpp"
#include "armkin/robots/scara.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

constexpr double kTolerance = 1e-10;  // m, rad, and per unit joint speed for Jacobians

Eigen::Isometry3d to_eigen(const KDL::Frame& F) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      T.linear()(r, c) = F.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
    T.translation()[r] = F.p(r);
  }
  return T;
}

KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const auto& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

struct Errors {
  double position = 0.0;     // m, over every compared frame
  double orientation = 0.0;  // rad
  double jacobian = 0.0;     // max entry of |J_armkin - J_kdl| at the tip
};

// Compares FK of `frames` (KDL segment k ends at armkin frame frames[k]; -1: no armkin frame, not
// compared) and the Jacobian of the last frame (the tip).
Errors compare(const Model& model, const KDL::Chain& chain, const std::vector<int>& frames,
               int count, std::uint64_t seed) {
  EXPECT_EQ(static_cast<int>(chain.getNrOfJoints()), model.dof());
  EXPECT_EQ(chain.getNrOfSegments(), frames.size());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q_kdl(chain.getNrOfJoints());
  KDL::Jacobian J_kdl(chain.getNrOfJoints());
  KDL::Frame F;
  Data data(model);
  Errors e;
  std::mt19937_64 rng(seed);
  for (int n = 0; n < count; ++n) {
    const Eigen::VectorXd q = testing::random_configuration(model, rng);
    for (int i = 0; i < model.dof(); ++i) q_kdl(static_cast<unsigned>(i)) = q[i];
    forward_kinematics(model, data, q);
    for (size_t k = 0; k < frames.size(); ++k) {
      if (frames[k] < 0) continue;
      if (fk.JntToCart(q_kdl, F, static_cast<int>(k + 1)) < 0) ADD_FAILURE() << "KDL FK failed";
      const Eigen::Isometry3d T_kdl = to_eigen(F);
      const Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(frames[k])];
      e.position = std::max(e.position, (T.translation() - T_kdl.translation()).norm());
      e.orientation = std::max(e.orientation, rotation_distance(T.linear(), T_kdl.linear()));
    }
    if (jac.JntToJac(q_kdl, J_kdl) < 0) ADD_FAILURE() << "KDL Jacobian failed";
    const Jacobian J = frame_jacobian(model, data, frames.back());
    e.jacobian = std::max(e.jacobian, (J - J_kdl.data).cwiseAbs().maxCoeff());
  }
  return e;
}

void report(const std::string& what, int dof, int count, const Errors& e) {
  std::cout << fmt::format(
      "[kdl oracle] {:<62} dof {} n {:>4}  pos {:.1e} m  rot {:.1e} rad  "
      "J {:.1e}\n",
      what, dof, count, e.position, e.orientation, e.jacobian);
  EXPECT_LT(e.position, kTolerance) << what;
  EXPECT_LT(e.orientation, kTolerance) << what;
  EXPECT_LT(e.jacobian, kTolerance) << what;
}

// kdl_parser::treeFromString, with what ROS's console prints (root-inertia warnings, urdfdom
// errors) kept out of the test log.
bool kdl_tree(const std::string& xml, KDL::Tree& tree) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const bool ok = kdl_parser::treeFromString(xml, tree);
  (void)::testing::internal::GetCapturedStdout();
  (void)::testing::internal::GetCapturedStderr();
  return ok;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(KdlOracle, FkOfEveryFrameAndTipJacobianOfEveryUrdfChain) {
  const int count = testing::test_count(1000);
  for (const auto& c : testing::urdf_chain_cases()) {
    const std::string path = testing::robot_file(c.file);
    KDL::Tree tree;
    ASSERT_TRUE(kdl_tree(read(path), tree)) << c.file;
    KDL::Chain chain;
    ASSERT_TRUE(tree.getChain(c.base, c.tip, chain)) << c.file;
    const Model model = load_urdf_file(path, {c.base, c.tip});
    // KDL names each segment after its child link; armkin names each frame after its link.
    std::vector<int> frames;
    for (const auto& segment : chain.segments)
      frames.push_back(model.frame_index(segment.getName()));
    report(fmt::format("{} {} -> {}", c.file, c.base, c.tip), model.dof(), count,
           compare(model, chain, frames, count, testing::test_seed()));
  }
}

TEST(KdlOracle, KdlRejectsWhatArmkinRejects) {
  KDL::Tree tree;
  const std::string xml = read(testing::robot_file("loader_joint_types_drake.urdf"));
  ASSERT_FALSE(xml.empty());
  EXPECT_FALSE(kdl_tree(xml, tree));
  EXPECT_THROW((void)load_urdf_string(xml), Error);
}

// A KDL chain of a DH table from KDL's own DH frames. Standard: segment i = joint about z_{i-1}
// then Frame::DH(a, alpha, d, theta). Modified: a fixed Frame::DH_Craig1989 of row 1, then
// segment i = joint i then DH_Craig1989 of row i + 1 (the tool after the last joint).
KDL::Chain dh_chain(const DhTable& t, std::vector<int>& frames, const Model& model) {
  KDL::Chain chain;
  const auto joint = [](const DhRow& row) {
    return KDL::Joint(row.type == JointType::prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ);
  };
  const size_t n = t.rows.size();
  if (t.convention == DhConvention::standard) {
    for (size_t i = 0; i < n; ++i) {
      const DhRow& r = t.rows[i];
      chain.addSegment(KDL::Segment(joint(r), KDL::Frame::DH(r.a, r.alpha, r.d, r.theta)));
      frames.push_back(model.frame_index("link" + std::to_string(i + 1)));
    }
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_kdl(t.T_last_tool)));
  } else {
    const auto craig = [](const DhRow& r) {
      return KDL::Frame::DH_Craig1989(r.a, r.alpha, r.d, r.theta);
    };
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), craig(t.rows[0])));
    frames.push_back(-1);  // DH frame {1} before joint 1 moves: no armkin frame
    for (size_t i = 0; i + 1 < n; ++i) {
      chain.addSegment(KDL::Segment(joint(t.rows[i]), craig(t.rows[i + 1])));
      frames.push_back(-1);
    }
    chain.addSegment(KDL::Segment(joint(t.rows[n - 1]), to_kdl(t.T_last_tool)));
  }
  frames.push_back(model.tool_frame());
  return chain;
}

TEST(KdlOracle, BuiltinDhArmsAgainstKdlDhFrames) {
  const int count = testing::test_count(1000);
  std::vector<DhTable> tables = {puma560_dh_table(), stanford_arm_dh_table(),
                                 ur5_dh_table(),     ur5e_dh_table(),
                                 scara_dh_table(),   planar_dh_table("planar3r", {0.5, 0.4, 0.2})};
  // Modified tables with offsets, a prismatic row and a tool: the Stanford arm's numbers read
  // as a modified table, and the modified-DH planar arm of data/robots.
  DhTable modified = stanford_arm_dh_table();
  modified.name = "stanford_numbers_as_modified";
  modified.convention = DhConvention::modified;
  modified.rows[3].theta = 0.3;
  modified.rows[2].d = 0.05;
  modified.T_last_tool.translation() = Eigen::Vector3d(0.01, 0.02, 0.1);
  tables.push_back(modified);
  tables.push_back(read_dh_file(testing::robot_file("planar3r_modified.dh")));
  for (const DhTable& t : tables) {
    const Model model = make_dh_model(t);
    std::vector<int> frames;
    const KDL::Chain chain = dh_chain(t, frames, model);
    const Errors e = compare(model, chain, frames, count, testing::test_seed());
    report(fmt::format("DH {} ({})", t.name, to_string(t.convention)), model.dof(), count, e);
  }
}

}  // namespace
}  // namespace armkin

#else

TEST(KdlOracle, Disabled) {
  GTEST_SKIP() << "built without KDL (ARMKIN_WITH_KDL=OFF, or liborocos-kdl-dev and "
                  "libkdl-parser-dev not found): the KDL oracle tests are not built";
}

#endif
