#pragma once
// Shared by the model tests: the URDF chains of data/robots (from data/robots/SOURCES.md), the
// seeded random configurations, and the seed/count overrides ARMKIN_TEST_SEED/ARMKIN_TEST_COUNT.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/model.hpp"

namespace armkin::testing {

/// One chain of a URDF file in data/robots and its expected number of degrees of freedom.
struct UrdfChainCase {
  std::string file;
  std::string base;
  std::string tip;
  int dof = 0;
};

/// Every chain the tests load: the IK chains of SOURCES.md, plus the other arm of the two-armed
/// robots, PR2 with its prismatic torso, Panda to a finger and two chains with mimic joints
/// whose source is off the chain (those mimics become independent degrees of freedom).
inline const std::vector<UrdfChainCase>& urdf_chain_cases() {
  static const std::vector<UrdfChainCase> cases = {
      {"abb_irb2400.urdf", "base_link", "tool0", 6},
      {"abb_irb6640.urdf", "base_link", "tool0", 6},
      {"abb_yumi.urdf", "yumi_body", "yumi_link_7_r", 7},
      {"abb_yumi.urdf", "yumi_body", "yumi_link_7_l", 7},
      {"baxter.urdf", "base", "right_gripper", 7},
      {"baxter.urdf", "base", "left_gripper", 7},
      {"fanuc_lrmate200ic.urdf", "base_link", "tool0", 6},
      {"fanuc_m430ia2f.urdf", "base_link", "tool0", 5},
      {"iiwa14.urdf", "base", "iiwa_link_7", 7},
      {"iiwa7.urdf", "link_0", "link_ee", 7},
      {"jaco2_j2s6s200.urdf", "base", "j2s6s200_end_effector", 6},
      {"jaco2_j2s7s300.urdf", "base", "j2s7s300_link_7", 7},
      {"kinova_gen3.urdf", "base_link", "end_effector_link", 7},
      {"kuka_kr210.urdf", "base_link", "tool0", 6},
      {"panda.urdf", "panda_link0", "panda_hand_tcp", 7},
      {"panda.urdf", "panda_link0", "panda_leftfinger", 8},
      {"panda.urdf", "panda_link0", "panda_rightfinger", 8},
      {"pr2.urdf", "torso_lift_link", "r_gripper_tool_frame", 7},
      {"pr2.urdf", "torso_lift_link", "l_gripper_tool_frame", 7},
      {"pr2.urdf", "base_link", "r_gripper_tool_frame", 8},
      {"pr2.urdf", "r_gripper_palm_link", "r_gripper_r_finger_tip_link", 2},
      {"puma560.urdf", "link1", "link7", 6},
      {"puma560_dh.urdf", "base_link", "flange", 6},
      {"scara_dtu.urdf", "base_link", "link4", 4},
      {"stanford_arm_dh.urdf", "base_link", "flange", 6},
      {"ur10.urdf", "base_link", "tool0", 6},
      {"ur5.urdf", "base_link", "tool0", 6},
      {"ur5_dh.urdf", "base_link", "flange", 6},
      {"ur5e.urdf", "base_link", "tool0", 6},
      {"ur5e_dh.urdf", "base_link", "flange", 6},
  };
  return cases;
}

/// Path of a file in data/robots of this source tree.
inline std::string robot_file(const std::string& name) {
  return std::string(ARMKIN_SOURCE_DIR) + "/data/robots/" + name;
}

/// Seed of the random tests: ARMKIN_TEST_SEED when set, else a fixed default.
inline std::uint64_t test_seed() {
  const char* text = std::getenv("ARMKIN_TEST_SEED");
  return text != nullptr ? std::strtoull(text, nullptr, 10) : 20240611u;
}

/// Number of random configurations per robot: ARMKIN_TEST_COUNT when set, else `fallback`.
inline int test_count(int fallback) {
  const char* text = std::getenv("ARMKIN_TEST_COUNT");
  const int count = text != nullptr ? std::atoi(text) : fallback;
  return count > 0 ? count : fallback;
}

/// Configurations per arm of a closed-form proof: 100,000 with ARMKIN_LONG_TESTS=1, else
/// test_count(fallback).
inline int proof_count(int fallback) {
  const char* long_tests = std::getenv("ARMKIN_LONG_TESTS");
  return long_tests != nullptr && std::string(long_tests) == "1" ? 100000 : test_count(fallback);
}

/// A configuration drawn uniformly within the joint limits; unlimited (continuous) angles and
/// angle ranges wider than [-2 pi, 2 pi] are drawn from that range.
inline Eigen::VectorXd random_configuration(const Model& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = model.joints()[static_cast<size_t>(model.dof_joint(i))];
    double lower = joint.lower;
    double upper = joint.upper;
    if (joint.type != JointType::prismatic) {
      lower = std::max(lower, -2 * std::numbers::pi);
      upper = std::min(upper, 2 * std::numbers::pi);
    }
    q[i] = lower == upper ? lower : std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

/// The message of the Error that `f` throws ("" when it throws none).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// A 7-DoF SRS arm as a standard DH table (the iiwa's lengths, its limits in degrees): with
/// joint 1 or 3 locked it is a spherical-wrist, intersecting-shoulder chain.
inline constexpr const char* kSrsDh = R"(robot, srs7
convention, standard
angle_unit, deg
length_unit, m
joint,  type, a, alpha, d,     theta, lower, upper
joint1, R,    0, -90,   0.36,  0,     -170,  170
joint2, R,    0, 90,    0,     0,     -120,  120
joint3, R,    0, 90,    0.42,  0,     -170,  170
joint4, R,    0, -90,   0,     0,     -120,  120
joint5, R,    0, -90,   0.4,   0,     -170,  170
joint6, R,    0, 90,    0,     0,     -120,  120
joint7, R,    0, 0,     0.126, 0,     -175,  175
)";

}  // namespace armkin::testing

/// Expects `part` within the text `text`, printing the text when it is not there.
#define EXPECT_CONTAINS(text, part)                          \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "expected to find \"" << (part) << "\" in:\n"       \
      << (text)
