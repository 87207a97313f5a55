// Data remembers the model it was made for; every frame index is checked. A Data of one model
// given with another is an Error naming both (it used to write past the Data's buffers), and a
// bad frame index is an Error wherever it is given (relative_pose used to throw out_of_range).
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/manipulability.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

/// The message of the Error that `f` throws; fails the test when it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected armkin::Error";
  return "";
}

Model ur5() {
  return load_urdf_file(testing::robot_file("ur5.urdf"), {.base = "", .tip = "tool0"});
}

TEST(DataModel, MismatchIsAnErrorNamingBothModels) {
  const Model rrp = make_rrp_model();
  const Model puma = make_builtin_robot("puma560");
  const Model arm = ur5();
  Data rrp_data(rrp);
  // A smaller model's Data with a larger model (the write past the end it used to be), and the
  // other way round.
  std::string message =
      error_of([&] { forward_kinematics(arm, rrp_data, Eigen::VectorXd::Zero(arm.dof())); });
  EXPECT_NE(message.find("forward_kinematics: this Data was made for model 'rrp'"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("not for model '" + arm.name() + "'"), std::string::npos) << message;
  Data arm_data(arm);
  message = error_of([&] { forward_kinematics(puma, arm_data, Eigen::VectorXd::Zero(6)); });
  EXPECT_NE(message.find("'" + arm.name() + "'"), std::string::npos) << message;
  EXPECT_NE(message.find("not for model 'puma560'"), std::string::npos) << message;
  message = error_of([&] { frame_jacobian(puma, arm_data, 1); });
  EXPECT_NE(message.find("frame_jacobian: this Data was made for"), std::string::npos) << message;
  message = error_of([&] { manipulability(rrp, arm_data, 1); });
  EXPECT_NE(message.find("this Data was made for"), std::string::npos) << message;
  message = error_of([&] {
    (void)rrp_pose_ik(RrpIk(RrpParameters{}), rrp, arm_data, rrp.tool_frame(),
                      Eigen::Isometry3d::Identity(), std::nullopt, 1e-6);
  });
  EXPECT_NE(message.find("rrp_pose_ik: this Data was made for"), std::string::npos) << message;
}

TEST(DataModel, SameNameOtherModelIsAMismatchACopyIsNot) {
  const Model first = ur5();
  const Model second = ur5();  // the same file loaded again: another model
  Data data(first);
  const std::string message =
      error_of([&] { forward_kinematics(second, data, Eigen::VectorXd::Zero(6)); });
  EXPECT_NE(message.find("another model named '" + first.name() + "'"), std::string::npos)
      << message;
  const Model copy = first;  // copies share the identity
  Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.2);
  forward_kinematics(copy, data, q);
  Data fresh(first);
  forward_kinematics(first, fresh, q);
  EXPECT_TRUE(data.T_root_frame.back().isApprox(fresh.T_root_frame.back(), 0.0));
  EXPECT_EQ(data.model_name(), first.name());
}

TEST(DataModel, EveryBadFrameIndexIsAnError) {
  for (const Model& model : {make_rrp_model(), make_builtin_robot("puma560"), ur5()}) {
    Data data(model);
    forward_kinematics(model, data, Eigen::VectorXd::Zero(model.dof()));
    const int frames = static_cast<int>(model.frames().size());
    for (const int bad : {-1, frames, frames + 100}) {
      const std::string range =
          "model '" + model.name() + "' has frames 0 to " + std::to_string(frames - 1);
      std::string message = error_of([&] { relative_pose(data, 0, bad); });
      EXPECT_NE(message.find("relative_pose: frame index " + std::to_string(bad)),
                std::string::npos)
          << message;
      EXPECT_NE(message.find(range), std::string::npos) << message;
      message = error_of([&] { relative_pose(data, bad, 0); });
      EXPECT_NE(message.find(range), std::string::npos) << message;
      message = error_of([&] { frame_jacobian(model, data, bad); });
      EXPECT_NE(message.find("frame_jacobian: frame index"), std::string::npos) << message;
      EXPECT_NE(message.find(range), std::string::npos) << message;
      message = error_of([&] { manipulability(model, data, bad); });
      EXPECT_NE(message.find(range), std::string::npos) << message;
    }
    const std::string message = error_of([&] { model.frame_index("no_such_frame"); });
    EXPECT_NE(message.find("unknown frame 'no_such_frame'"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace armkin
