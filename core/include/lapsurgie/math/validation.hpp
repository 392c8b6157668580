#pragma once
// Checks applied to every number that enters from outside (files, CLI, DDS).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::math {

/// How far |q| may be from 1 and still be taken (then normalised) as a unit quaternion.
inline constexpr double kUnitQuaternionTolerance = 1e-6;

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

/// A pose from a position and an x, y, z, w quaternion, refusing non-finite
/// values and quaternions that are not unit within kUnitQuaternionTolerance.
Expected<Eigen::Isometry3d> make_pose(const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw);

/// Whether a transform is finite with an orthonormal, right-handed rotation.
bool is_valid_transform(const Eigen::Isometry3d& a_T_b, double tolerance = 1e-9);

}  // namespace lapsurgie::math
