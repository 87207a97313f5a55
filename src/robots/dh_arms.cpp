#include "armkin/robots/dh_arms.hpp"

#include <numbers>
#include <string>

#include "armkin/dynamics/inertia.hpp"

namespace armkin {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

DhRow revolute(double a, double alpha, double d, double theta, double lower, double upper) {
  DhRow row;
  row.type = JointType::revolute;
  row.a = a;
  row.alpha = alpha;
  row.d = d;
  row.theta = theta;
  row.lower = lower;
  row.upper = upper;
  return row;
}

// UR tables: theta_i = q_i, alpha = [pi/2, 0, 0, pi/2, -pi/2, 0], limits +-2pi (elbow +-pi).
DhTable ur_table(const char* name, double d1, double a2, double a3, double d4, double d5,
                 double d6) {
  DhTable t;
  t.name = name;
  t.convention = DhConvention::standard;
  t.rows = {revolute(0, pi / 2, d1, 0, -2 * pi, 2 * pi),
            revolute(a2, 0, 0, 0, -2 * pi, 2 * pi),
            revolute(a3, 0, 0, 0, -pi, pi),
            revolute(0, pi / 2, d4, 0, -2 * pi, 2 * pi),
            revolute(0, -pi / 2, d5, 0, -2 * pi, 2 * pi),
            revolute(0, 0, d6, 0, -2 * pi, 2 * pi)};
  return t;
}

}  // namespace

DhTable puma560_dh_table() {
  DhTable t;
  t.name = "puma560";
  t.convention = DhConvention::standard;
  t.rows = {revolute(0, pi / 2, 0, 0, -160 * deg, 160 * deg),
            revolute(0.4318, 0, 0, 0, -45 * deg, 225 * deg),
            revolute(0.0203, -pi / 2, 0.15005, 0, -225 * deg, 45 * deg),
            revolute(0, pi / 2, 0.4318, 0, -110 * deg, 170 * deg),
            revolute(0, -pi / 2, 0, 0, -100 * deg, 100 * deg),
            revolute(0, 0, 0, 0, -266 * deg, 266 * deg)};
  return t;
}

DhTable stanford_arm_dh_table() {
  DhTable t;
  t.name = "stanford_arm";
  t.convention = DhConvention::standard;
  DhRow boom;
  boom.type = JointType::prismatic;
  boom.theta = -pi / 2;
  boom.lower = 0.3048;  // 12 in
  boom.upper = 1.27;    // 50 in
  t.rows = {revolute(0, -pi / 2, 0.412, 0, -170 * deg, 170 * deg),
            revolute(0, pi / 2, 0.154, 0, -170 * deg, 170 * deg),
            boom,
            revolute(0, -pi / 2, 0, 0, -170 * deg, 170 * deg),
            revolute(0, pi / 2, 0, 0, -90 * deg, 90 * deg),
            revolute(0, 0, 0.263, 0, -170 * deg, 170 * deg)};
  return t;
}

DhTable ur5_dh_table() {
  return ur_table("ur5", 0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823);
}

DhTable ur5e_dh_table() {
  return ur_table("ur5e", 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996);
}

Model make_puma560_model() {
  // Corke, Robotics Toolbox for MATLAB, mdl_puma560.m (after Armstrong, Khatib & Burdick, "The
  // explicit dynamic model and inertial parameters of the PUMA 560 arm", ICRA 1986): mass (kg),
  // centre of mass in DH frame {i} (m), principal moments Ixx, Iyy, Izz about it (kg m^2).
  struct LinkInertia {
    double mass;
    Eigen::Vector3d com;
    Eigen::Vector3d moments;
  };
  const LinkInertia links[6] = {
      {0.0, {0, 0, 0}, {0, 0.35, 0}},
      {17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}},
      {4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125}},
      {0.82, {0, 0.019, 0}, {1.8e-3, 1.3e-3, 1.8e-3}},
      {0.34, {0, 0, 0}, {0.3e-3, 0.4e-3, 0.3e-3}},
      {0.09, {0, 0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3}},
  };
  ModelBuilder builder(make_dh_model(puma560_dh_table()));
  for (int i = 0; i < 6; ++i) {
    Inertia inertia;
    inertia.mass = links[i].mass;
    inertia.com = links[i].com;
    inertia.I_com = links[i].moments.asDiagonal();
    builder.add_inertia("link" + std::to_string(i + 1), inertia);
  }
  return std::move(builder).build();
}

}  // namespace armkin
