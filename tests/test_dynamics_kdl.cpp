// The dynamics oracle: KDL's ChainIdSolver_RNE, ChainDynParam and ChainFdSolver_RNE against
// armkin's inverse dynamics, mass matrix, Coriolis and gravity terms and forward dynamics, on
// every URDF chain of data/robots with inertias, seeded random states (200 each by default,
// ARMKIN_TEST_COUNT to change, ARMKIN_LONG_TESTS=1 for 1,000), within 1e-10 relative.
//
// KDL's chain stops at the tip and counts only the links on it; armkin also counts the links
// fixed to a chain link off the chain (docs/dynamics.md). The oracle chain gets those links'
// inertias added with KDL's own arithmetic, and DynamicsKdl.OffChainFixedLinks tests the
// difference on its own.
#include <gtest/gtest.h>

#if defined(ARMKIN_HAVE_KDL)

#include <fmt/format.h>

#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <set>
#include <sstream>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

constexpr double kTolerance = 1e-10;  // relative to max(1, the largest entry of KDL's result)

bool kdl_tree(const std::string& path, KDL::Tree& tree) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const bool ok = kdl_parser::treeFromString(text.str(), tree);
  (void)::testing::internal::GetCapturedStdout();
  (void)::testing::internal::GetCapturedStderr();
  return ok;
}

// The chain base -> tip of `tree`, each segment's inertia with those of the tree's segments fixed
// to it off the chain added (KDL's Frame * RigidBodyInertia and +). `attached` counts them.
KDL::Chain chain_with_fixed_links(const KDL::Tree& tree, const std::string& base,
                                  const std::string& tip, int& attached) {
  KDL::Chain chain;
  EXPECT_TRUE(tree.getChain(base, tip, chain));
  std::set<std::string> on_chain = {base};
  for (const auto& segment : chain.segments) on_chain.insert(segment.getName());
  KDL::Chain out;
  for (const auto& segment : chain.segments) {
    KDL::RigidBodyInertia inertia = segment.getInertia();
    std::vector<std::pair<KDL::SegmentMap::const_iterator, KDL::Frame>> stack = {
        {tree.getSegment(segment.getName()), KDL::Frame::Identity()}};
    while (!stack.empty()) {
      const auto [element, F_seg_element] = stack.back();
      stack.pop_back();
      for (const auto& child : GetTreeElementChildren(element->second)) {
        const KDL::Segment& s = GetTreeElementSegment(child->second);
        if (on_chain.count(s.getName()) != 0 || s.getJoint().getType() != KDL::Joint::None) {
          continue;
        }
        const KDL::Frame F = F_seg_element * s.pose(0.0);
        inertia = inertia + F * s.getInertia();
        ++attached;
        stack.emplace_back(child, F);
      }
    }
    out.addSegment(
        KDL::Segment(segment.getName(), segment.getJoint(), segment.getFrameToTip(), inertia));
  }
  return out;
}

Eigen::VectorXd to_eigen(const KDL::JntArray& a) {
  return a.data;
}

double relative(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& kdl) {
  return (ours - kdl).cwiseAbs().maxCoeff() / std::max(1.0, kdl.cwiseAbs().maxCoeff());
}

struct Worst {
  double tau = 0, mass = 0, coriolis = 0, gravity = 0, fd = 0, wrench = 0;
};

Worst compare(const Model& model, const KDL::Chain& chain, int count, std::uint64_t seed) {
  const auto n = chain.getNrOfJoints();
  EXPECT_EQ(static_cast<int>(n), model.dof());
  const KDL::Vector g(0, 0, -9.81);
  KDL::ChainIdSolver_RNE id(chain, g);
  KDL::ChainDynParam dyn(chain, g);
  KDL::ChainFdSolver_RNE fd(chain, g);
  KDL::JntArray q(n), qd(n), qdd(n), out(n);
  KDL::JntSpaceInertiaMatrix H(n);
  KDL::Wrenches none(chain.getNrOfSegments(), KDL::Wrench::Zero());
  DynamicsData data(model);
  Data kin(model);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  Worst w;
  for (int k = 0; k < count; ++k) {
    const Eigen::VectorXd q_random = testing::random_configuration(model, rng);
    q.data = q_random;  // copied into KDL's storage: a move would hand KDL's buffer to our Eigen
    for (unsigned i = 0; i < n; ++i) {
      qd(i) = speed(rng);
      qdd(i) = 2 * speed(rng);
    }
    EXPECT_GE(id.CartToJnt(q, qd, qdd, none, out), 0);
    w.tau = std::max(
        w.tau, relative(inverse_dynamics(model, data, q.data, qd.data, qdd.data), to_eigen(out)));
    EXPECT_GE(dyn.JntToMass(q, H), 0);
    w.mass = std::max(w.mass, relative(mass_matrix(model, data, q.data), H.data));
    EXPECT_GE(dyn.JntToCoriolis(q, qd, out), 0);
    w.coriolis = std::max(w.coriolis,
                          relative(coriolis_torques(model, data, q.data, qd.data), to_eigen(out)));
    EXPECT_GE(dyn.JntToGravity(q, out), 0);
    w.gravity = std::max(w.gravity, relative(gravity_torques(model, data, q.data), to_eigen(out)));
    // Forward dynamics of the torques of qdd: KDL's and ours, against qdd itself.
    EXPECT_GE(id.CartToJnt(q, qd, qdd, none, out), 0);
    KDL::JntArray qdd_kdl(n);
    EXPECT_GE(fd.CartToJnt(q, qd, out, none, qdd_kdl), 0);
    w.fd = std::max(
        w.fd, relative(forward_dynamics(model, data, q.data, qd.data, out.data), qdd_kdl.data));
    // A wrench at the tool: ours in root axes, KDL's on the last segment in its own axes.
    Eigen::Matrix<double, 6, 1> wrench;
    for (int i = 0; i < 6; ++i) wrench[i] = 20 * speed(rng);
    forward_kinematics(model, kin, q.data);
    const Eigen::Matrix3d R = kin.T_root_frame[static_cast<size_t>(model.tool_frame())].linear();
    const Eigen::Vector3d f = R.transpose() * wrench.head<3>(),
                          m = R.transpose() * wrench.tail<3>();
    KDL::Wrenches ext = none;
    ext.back() = KDL::Wrench(KDL::Vector(f.x(), f.y(), f.z()), KDL::Vector(m.x(), m.y(), m.z()));
    EXPECT_GE(id.CartToJnt(q, qd, qdd, ext, out), 0);
    data.wrench_tool_root = wrench;
    w.wrench = std::max(w.wrench, relative(inverse_dynamics(model, data, q.data, qd.data, qdd.data),
                                           to_eigen(out)));
    data.wrench_tool_root.setZero();
  }
  return w;
}

int state_count() {
  const char* text = std::getenv("ARMKIN_LONG_TESTS");
  return testing::test_count(text != nullptr && std::string(text) == "1" ? 1000 : 200);
}

TEST(DynamicsKdl, EveryUrdfChainWithInertias) {
  const int count = state_count();
  int compared = 0;
  for (const auto& c : testing::urdf_chain_cases()) {
    const std::string path = testing::robot_file(c.file);
    const Model model = load_urdf_file(path, {c.base, c.tip});
    if (!model.has_inertias()) continue;
    KDL::Tree tree;
    ASSERT_TRUE(kdl_tree(path, tree)) << c.file;
    int attached = 0;
    const KDL::Chain chain = chain_with_fixed_links(tree, c.base, c.tip, attached);
    const Worst w = compare(model, chain, count, testing::test_seed());
    const std::string what = fmt::format("{} {} -> {}", c.file, c.base, c.tip);
    std::cout << fmt::format(
        "[kdl dynamics] {:<58} dof {} n {} fixed+{}  tau {:.0e} M {:.0e} C {:.0e} g {:.0e} "
        "fd {:.0e} wrench {:.0e}\n",
        what, model.dof(), count, attached, w.tau, w.mass, w.coriolis, w.gravity, w.fd, w.wrench);
    EXPECT_LT(w.tau, kTolerance) << what;
    EXPECT_LT(w.mass, kTolerance) << what;
    EXPECT_LT(w.coriolis, kTolerance) << what;
    EXPECT_LT(w.gravity, kTolerance) << what;
    EXPECT_LT(w.fd, kTolerance) << what;
    EXPECT_LT(w.wrench, kTolerance) << what;
    ++compared;
  }
  EXPECT_GE(compared, 15);
}

// The difference on its own: the Panda's hand is fixed to link 8 off the chain link0 -> link8.
// armkin counts it; KDL's chain to link 8 does not, its chain to the hand does (the fingers
// are behind prismatic joints: neither counts them).
TEST(DynamicsKdl, OffChainFixedLinks) {
  const std::string path = testing::robot_file("panda.urdf");
  const Model to_link8 = load_urdf_file(path, {"panda_link0", "panda_link8"});
  KDL::Tree tree;
  ASSERT_TRUE(kdl_tree(path, tree));
  KDL::Chain plain, to_hand;
  ASSERT_TRUE(tree.getChain("panda_link0", "panda_link8", plain));
  ASSERT_TRUE(tree.getChain("panda_link0", "panda_hand", to_hand));
  const Worst agree = compare(to_link8, to_hand, 20, testing::test_seed());
  EXPECT_LT(agree.tau, kTolerance);
  EXPECT_LT(agree.mass, kTolerance);
  const Worst differ = compare(to_link8, plain, 20, testing::test_seed());
  EXPECT_GT(differ.gravity, 1e-3);  // the hand's weight, about 0.7 kg
  // The chain's own tip hand (no links fixed below it but the fingers) agrees with KDL as is.
  const Model to_tcp = load_urdf_file(path, {"panda_link0", "panda_hand_tcp"});
  KDL::Chain to_tcp_chain;
  ASSERT_TRUE(tree.getChain("panda_link0", "panda_hand_tcp", to_tcp_chain));
  EXPECT_LT(compare(to_tcp, to_tcp_chain, 20, testing::test_seed()).tau, kTolerance);
  EXPECT_NEAR(moving_mass(to_link8), moving_mass(to_tcp), 1e-12);
}

}  // namespace
}  // namespace armkin

#endif
