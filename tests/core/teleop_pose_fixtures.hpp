#pragma once
// Shared by the mapping, grasper and speed limiter tests: random vectors,
// directions and poses from a seeded engine, axis-angle rotations, and pose
// equality within a tolerance.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "chain_fixtures.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::test {

inline Eigen::Vector3d random_vector(std::mt19937_64& engine, double half_width) {
  std::uniform_real_distribution<double> u(-half_width, half_width);
  return {u(engine), u(engine), u(engine)};
}

inline Eigen::Vector3d random_unit(std::mt19937_64& engine) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(engine), n(engine), n(engine)).normalized();
}

inline Eigen::Isometry3d random_pose(std::mt19937_64& engine, double half_width) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = random_rotation(engine);
  pose.translation() = random_vector(engine, half_width);
  return pose;
}

inline Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// Pose equality: translation and rotation both within tol.
inline ::testing::AssertionResult same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                            double tol) {
  const double dp = (a.translation() - b.translation()).norm();
  const double dr = math::rotation_distance(a.linear(), b.linear());
  if (dp <= tol && dr <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ: " << dp << " m, " << dr << " rad";
}

}  // namespace lapsurgie::test
