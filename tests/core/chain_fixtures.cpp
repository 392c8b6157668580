#include "chain_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::test {

using math::rot_y;
using math::rot_z;

std::mt19937_64 seeded_engine(const char* test_name, std::uint64_t default_seed) {
  std::uint64_t seed = default_seed;
  if (const char* text = std::getenv("LAPSURGIE_TEST_SEED")) seed = std::stoull(text);
  std::cout << "[ seed     ] " << test_name << ": seed = " << seed
            << " (set LAPSURGIE_TEST_SEED to replay)\n";
  return std::mt19937_64(seed);
}

Eigen::Matrix3d random_rotation(std::mt19937_64& engine) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(engine), normal(engine), normal(engine), normal(engine));
  return q.normalized().toRotationMatrix();
}

Configuration configuration_from_angles(const kinematics::InstrumentProfile& profile,
                                        const Eigen::Matrix3d& base_R_h1,
                                        const Eigen::Vector3d& base_p_rcm, double theta1,
                                        double theta2, double l0) {
  // In the handle-1 frame: n1 = e_z, v at θ2 from e_x about n1, s at θ1 from v about n1 × v.
  const Eigen::Vector3d v(std::cos(theta2), std::sin(theta2), 0.0);
  const Eigen::Vector3d s = std::cos(theta1) * v - std::sin(theta1) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d h1_p_h2 = -profile.l12 * v;
  const Eigen::Vector3d h1_p_rcm = h1_p_h2 + l0 * s;
  Configuration c;
  c.base_T_h1 = Eigen::Isometry3d::Identity();
  c.base_T_h1.linear() = base_R_h1;
  c.base_T_h1.translation() = base_p_rcm - base_R_h1 * h1_p_rcm;
  c.base_p_rcm = base_p_rcm;
  c.theta1 = theta1;
  c.theta2 = theta2;
  c.l0 = l0;
  return c;
}

Configuration random_configuration(const kinematics::InstrumentProfile& profile,
                                   std::mt19937_64& engine, double max_angle) {
  std::uniform_real_distribution<double> angle(-max_angle, max_angle);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> coordinate(-0.2, 0.2);
  const double theta1 = angle(engine);
  const double theta2 = angle(engine);
  const double l0_min = profile.l12 / std::cos(theta1) + 0.01;
  const double l0_max = profile.l1 - 0.01;
  const double l0 = l0_min + unit(engine) * (l0_max - l0_min);
  const Eigen::Vector3d rcm(coordinate(engine), coordinate(engine), coordinate(engine));
  return configuration_from_angles(profile, random_rotation(engine), rcm, theta1, theta2, l0);
}

Eigen::Isometry3d tip_of(const kinematics::InstrumentProfile& profile, const Configuration& c) {
  const Eigen::Matrix3d& R_h1 = c.base_T_h1.linear();
  const Eigen::Vector3d v = R_h1 * Eigen::Vector3d(std::cos(c.theta2), std::sin(c.theta2), 0.0);
  const Eigen::Vector3d x_h2 = c.base_T_h1.translation() - profile.l12 * v;
  const Eigen::Vector3d s = (c.base_p_rcm - x_h2).normalized();
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  tip.linear() = R_h1 * rot_z(c.theta2) * rot_y(c.theta1) * rot_y(-profile.k * c.theta1) *
                 rot_z(-profile.k * c.theta2);
  tip.translation() = x_h2 + profile.l1 * s;
  return tip;
}

double paper_cost(const kinematics::InstrumentProfile& profile, const Eigen::Isometry3d& base_T_h1,
                  const Eigen::Vector3d& base_p_rcm, const Eigen::Isometry3d& base_T_tt_target) {
  // Recover θ1, θ2 from the definitions (v ⊥ n1 toward the port; s through it).
  const Eigen::Vector3d n1 = base_T_h1.linear().col(2);
  const Eigen::Vector3d n2 = base_p_rcm - base_T_h1.translation();
  const Eigen::Vector3d v = (n2 - n1.dot(n2) * n1).normalized();
  const Eigen::Vector3d x_h2 = base_T_h1.translation() - profile.l12 * v;
  const Eigen::Vector3d s = (base_p_rcm - x_h2).normalized();
  const Eigen::Vector3d handle_x = base_T_h1.linear().col(0);
  Configuration c;
  c.base_T_h1 = base_T_h1;
  c.base_p_rcm = base_p_rcm;
  c.theta2 = std::atan2(handle_x.cross(v).dot(n1), handle_x.dot(v));
  c.theta1 = std::atan2(-n1.dot(s), v.dot(s));
  const Eigen::Isometry3d tip = tip_of(profile, c);
  const Eigen::AngleAxisd error(tip.linear().transpose() * base_T_tt_target.linear());
  const double position = profile.w_t * (tip.translation() - base_T_tt_target.translation()).norm();
  const double excess1 = profile.w_a * std::max(0.0, std::abs(c.theta1) - profile.theta_max);
  const double excess2 = profile.w_a * std::max(0.0, std::abs(c.theta2) - profile.theta_max);
  return 0.5 * (position * position + error.angle() * error.angle() + excess1 * excess1 +
                excess2 * excess2);
}

Configuration clipped(const kinematics::InstrumentProfile& profile, const Configuration& c) {
  // Same shaft line, same handle 2 and the same roll of the shaft: rotate the
  // handle about the shaft frame by the angle changes only.
  const Eigen::Vector3d v =
      c.base_T_h1.linear() * Eigen::Vector3d(std::cos(c.theta2), std::sin(c.theta2), 0.0);
  const Eigen::Vector3d x_h2 = c.base_T_h1.translation() - profile.l12 * v;
  const Eigen::Matrix3d base_R_shaft = c.base_T_h1.linear() * rot_z(c.theta2) * rot_y(c.theta1);
  const double theta1 = std::clamp(c.theta1, -profile.theta_max, profile.theta_max);
  const double theta2 = std::clamp(c.theta2, -profile.theta_max, profile.theta_max);
  Configuration out = c;
  out.theta1 = theta1;
  out.theta2 = theta2;
  const Eigen::Matrix3d base_R_v = base_R_shaft * rot_y(-theta1);
  out.base_T_h1.linear() = base_R_v * rot_z(-theta2);
  out.base_T_h1.translation() = x_h2 + profile.l12 * base_R_v.col(0);
  return out;
}

}  // namespace lapsurgie::test
