// The drawn skeleton (cli/skeleton.hpp), shared by `armkin render` and the viewer: on every
// built-in robot, DH file and URDF chain it joins every frame to its parent, whatever joint
// carries the offset; render draws exactly its segments. Also the URDF visuals and the mesh
// search path the viewer uses (armkin/io/urdf_visuals.hpp, armkin/io/mesh_path.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/mesh_path.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/io/urdf_visuals.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/registry.hpp"
#include "robot_catalog.hpp"
#include "skeleton.hpp"
#include "svg.hpp"
#include "viewer_meshes.hpp"

namespace armkin::cli {
namespace {

namespace fs = std::filesystem;
using armkin::testing::robot_file;

/// Every model the viewer tests draw: the built-ins, the DH files and every URDF chain.
std::vector<std::pair<std::string, Model>> every_model() {
  std::vector<std::pair<std::string, Model>> out;
  for (const BuiltinRobot& robot : builtin_robots()) out.emplace_back(robot.name, robot.build({}));
  for (const char* dh : {"puma560.dh", "stanford_arm.dh", "ur5.dh", "planar3r_modified.dh"}) {
    out.emplace_back(dh, load_dh_file(robot_file(dh)));
  }
  for (const auto& c : armkin::testing::urdf_chain_cases()) {
    out.emplace_back(c.file + " " + c.tip, load_urdf_file(robot_file(c.file), {c.base, c.tip}));
  }
  return out;
}

/// True when the segments join frame `f`'s origin to its parent's: a chain of segments end to
/// end, or the two origins at one point.
bool joined_to_parent(const Model& model, const Data& data, const Skeleton& skeleton, int f) {
  const int parent = model.frames()[static_cast<size_t>(f)].parent_frame;
  Eigen::Vector3d at = data.T_root_frame[static_cast<size_t>(parent)].translation();
  const Eigen::Vector3d goal = data.T_root_frame[static_cast<size_t>(f)].translation();
  const int joint = model.frames()[static_cast<size_t>(f)].parent_joint;
  for (const SkeletonSegment& s : skeleton.segments) {
    if (s.joint != joint) continue;
    if ((s.from - at).norm() > 1e-9) return false;  // each piece starts where the last ended
    at = s.to;
  }
  return (at - goal).norm() < 1e-9;
}

TEST(Skeleton, JoinsEveryFrameToItsParentOnEveryModel) {
  std::mt19937_64 rng(armkin::testing::test_seed());
  int models = 0;
  for (const auto& [name, model] : every_model()) {
    Data data(model);
    for (int k = 0; k < 5; ++k) {  // the home pose and 4 random ones
      const Eigen::VectorXd q = k == 0 ? Eigen::VectorXd::Zero(model.dof())
                                       : armkin::testing::random_configuration(model, rng);
      forward_kinematics(model, data, q);
      const Skeleton skeleton = skeleton_at(model, data);
      for (int f = 1; f < static_cast<int>(model.frames().size()); ++f) {
        EXPECT_TRUE(joined_to_parent(model, data, skeleton, f))
            << name << ": frame " << model.frames()[static_cast<size_t>(f)].name << " at pose "
            << k;
      }
      // The list of segments is the same at every pose.
      EXPECT_EQ(skeleton.segments.size(), skeleton_at(model, Data(model)).segments.size()) << name;
    }
    ++models;
  }
  EXPECT_GE(models, 40);
}

TEST(Skeleton, FixedJointOffsetsAreLinks) {
  // DH files put the link length a and offset d on helper frames joined by fixed joints: those
  // offsets are links too (the viewer once drew none of them).
  const Model puma = load_dh_file(robot_file("puma560.dh"));
  const Skeleton skeleton = skeleton_at(puma, Data(puma));
  int fixed = 0;
  for (const SkeletonSegment& s : skeleton.segments) {
    fixed += puma.joints()[static_cast<size_t>(s.joint)].type == JointType::fixed ? 1 : 0;
  }
  EXPECT_GT(fixed, 0);
  // The SCARA's 400 mm column and 345 mm offset.
  const Model scara = load_urdf_file(robot_file("scara_dtu.urdf"));
  Data data(scara);
  forward_kinematics(scara, data, Eigen::VectorXd::Zero(scara.dof()));
  double drawn = 0.0;
  for (const SkeletonSegment& s : skeleton_at(scara, data).segments)
    drawn += (s.to - s.from).norm();
  double offsets = 0.0;
  for (const Joint& j : scara.joints()) offsets += j.origin.translation().norm();
  EXPECT_NEAR(drawn, offsets, 1e-9);
}

TEST(Skeleton, RenderDrawsExactlyItsSegmentsAndJoints) {
  for (const auto& [name, model] : every_model()) {
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
    Data data(model);
    forward_kinematics(model, data, q);
    const Skeleton skeleton = skeleton_at(model, data);
    size_t visible = 0;
    for (const SkeletonSegment& s : skeleton.segments)
      visible += (s.to - s.from).norm() > kSkeletonMinLinkLength;
    const std::string svg = render_pose_svg(model, q, model.tool_frame(), Units{}, SvgOptions{});
    const auto count = [&](const std::string& pattern) {
      const std::regex re(pattern);
      return static_cast<size_t>(
          std::distance(std::sregex_iterator(svg.begin(), svg.end(), re), std::sregex_iterator()));
    };
    EXPECT_EQ(count("<g class=\"link\""), visible) << name;
    EXPECT_EQ(count("<g class=\"joint\""), skeleton.joints.size()) << name;
  }
}

TEST(UrdfVisuals, ShapesOriginsColoursAndFixedChildren) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="v">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base"><visual><origin xyz="0 0 0.05"/><geometry><box size="0.3 0.2 0.1"/></geometry>
    <material name="red"/></visual></link>
  <link name="arm"><visual><origin xyz="0 0 0.2" rpy="1.5707963267948966 0 0"/>
    <geometry><cylinder radius="0.04" length="0.4"/></geometry></visual></link>
  <link name="hand"><visual><geometry><mesh filename="package://p/m.stl" scale="2 2 2"/></geometry>
    <material name="g"><color rgba="0 1 0 0.5"/></material></visual></link>
  <link name="off"><visual><geometry><sphere radius="0.1"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.4"/></joint>
  <joint name="g" type="fixed"><parent link="base"/><child link="off"/><origin xyz="1 0 0"/></joint>
</robot>)";
  // The chain base -> arm: "hand" hangs from arm by a fixed joint, "off" from base.
  const Model model = load_urdf_string(urdf, {"base", "arm"});
  const std::vector<UrdfVisual> visuals = load_urdf_visuals_string(urdf, model);
  ASSERT_EQ(visuals.size(), 4u);
  EXPECT_EQ(visuals[0].frame, "base");
  EXPECT_EQ(visuals[0].shape, VisualShape::box);
  EXPECT_TRUE(visuals[0].size.isApprox(Eigen::Vector3d(0.3, 0.2, 0.1)));
  EXPECT_NEAR(visuals[0].T_frame_visual.translation().z(), 0.05, 1e-12);
  ASSERT_TRUE(visuals[0].rgba);
  EXPECT_TRUE(visuals[0].rgba->isApprox(Eigen::Vector4d(1, 0, 0, 1)));
  EXPECT_EQ(visuals[1].frame, "base");  // the sphere of "off", 1 m along x
  EXPECT_EQ(visuals[1].link, "off");
  EXPECT_EQ(visuals[1].shape, VisualShape::sphere);
  EXPECT_NEAR(visuals[1].T_frame_visual.translation().x(), 1.0, 1e-12);
  EXPECT_EQ(visuals[2].frame, "arm");
  EXPECT_EQ(visuals[2].shape, VisualShape::cylinder);
  EXPECT_TRUE(visuals[2].size.isApprox(Eigen::Vector3d(0.04, 0.04, 0.4)));
  EXPECT_NEAR((visuals[2].T_frame_visual.linear() * Eigen::Vector3d::UnitZ()).y(), -1.0, 1e-9);
  EXPECT_FALSE(visuals[2].rgba);
  EXPECT_EQ(visuals[3].frame, "arm");  // the mesh of "hand", at the fixed joint's origin
  EXPECT_EQ(visuals[3].link, "hand");
  EXPECT_EQ(visuals[3].mesh, "package://p/m.stl");
  EXPECT_TRUE(visuals[3].mesh_scale.isApprox(Eigen::Vector3d(2, 2, 2)));
  EXPECT_NEAR(visuals[3].T_frame_visual.translation().z(), 0.4, 1e-12);
  EXPECT_NEAR(visuals[3].rgba->w(), 0.5, 1e-6);
}

TEST(MeshPath, PackageFileAndRelativeNames) {
  const fs::path dir =
      fs::temp_directory_path() / ("armkin_mesh_path_" + std::to_string(::getpid()));
  fs::create_directories(dir / "share" / "pkg" / "meshes");
  fs::create_directories(dir / "robot");
  std::ofstream(dir / "share" / "pkg" / "meshes" / "a.stl") << "solid a\nendsolid a\n";
  std::ofstream(dir / "robot" / "b.obj") << "v 0 0 0\n";
  const std::vector<fs::path> search = {dir / "empty", dir / "share"};
  EXPECT_EQ(resolve_mesh_path("package://pkg/meshes/a.stl", dir / "robot", search),
            dir / "share" / "pkg" / "meshes" / "a.stl");
  // A search folder that is the package itself.
  EXPECT_EQ(resolve_mesh_path("package://pkg/meshes/a.stl", dir, {dir / "share" / "pkg"}),
            dir / "share" / "pkg" / "meshes" / "a.stl");
  EXPECT_EQ(resolve_mesh_path("b.obj", dir / "robot", {}), dir / "robot" / "b.obj");
  EXPECT_EQ(resolve_mesh_path("file://" + (dir / "robot" / "b.obj").string(), "/", {}),
            dir / "robot" / "b.obj");
  std::vector<std::string> tried;
  EXPECT_FALSE(resolve_mesh_path("package://pkg/missing.stl", dir, search, &tried));
  EXPECT_EQ(tried.size(), 2u);
  EXPECT_FALSE(resolve_mesh_path("package://", dir, search));
  EXPECT_FALSE(resolve_mesh_path("", dir, search));
  EXPECT_EQ(split_package_path("/a::/b:"), (std::vector<fs::path>{"/a", "/b"}));
  EXPECT_EQ(mesh_search_path({"/x"}, "/a:/b", "/r/robot.urdf"),
            (std::vector<fs::path>{"/x", "/a", "/b", "/r/meshes"}));
  fs::remove_all(dir);
}

TEST(ViewerVisuals, TheShippedUr5AndPandaMeshesAreFound) {
  for (const auto& [file, tip, count] :
       {std::tuple{"ur5.urdf", "tool0", 7}, {"panda.urdf", "panda_hand", 9}}) {
    const std::string path = robot_file(file);
    const Model model = load_urdf_file(path, {"", tip});
    const ViewerVisuals v = load_viewer_visuals(path, model, mesh_search_path({}, "", path));
    EXPECT_EQ(v.visuals.size(), static_cast<size_t>(count)) << file;
    EXPECT_TRUE(v.warnings.empty()) << file << ": " << (v.warnings.empty() ? "" : v.warnings[0]);
    for (size_t k = 0; k < v.visuals.size(); ++k) {
      ASSERT_FALSE(v.urls[k].empty()) << file << " " << v.visuals[k].mesh;
      const fs::path* found = v.find(v.urls[k]);
      ASSERT_NE(found, nullptr);
      EXPECT_TRUE(fs::is_regular_file(*found));
      EXPECT_EQ(mesh_format(v.urls[k]), "dae");
    }
  }
  // Without the package folder, each missing mesh gets one warning naming it.
  const std::string scara = robot_file("scara_dtu.urdf");
  const ViewerVisuals v = load_viewer_visuals(scara, load_urdf_file(scara), {});
  ASSERT_EQ(v.warnings.size(), 4u);
  EXPECT_CONTAINS(v.warnings[0], "package://simple_robots/scara/meshs/base.dae");
  EXPECT_TRUE(v.files.empty());
  EXPECT_EQ(v.find("/mesh/0/base.dae"), nullptr);
}

}  // namespace
}  // namespace armkin::cli
