#include "lapsurgie/math/validation.hpp"

#include <cmath>
#include <sstream>

namespace lapsurgie::math {

Expected<Eigen::Isometry3d> make_pose(const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw) {
  if (!p.allFinite()) return Error{"position is not finite"};
  if (!q_xyzw.allFinite()) return Error{"quaternion is not finite"};
  const double norm = q_xyzw.norm();
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
    std::ostringstream message;
    message << "quaternion is not unit (|q| = " << norm << ", allowed 1 ± "
            << kUnitQuaternionTolerance << ")";
    return Error{message.str()};
  }
  const Eigen::Quaterniond q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = p;
  return pose;
}

bool is_valid_transform(const Eigen::Isometry3d& a_T_b, double tolerance) {
  const Eigen::Matrix3d& rotation = a_T_b.linear();
  return a_T_b.matrix().allFinite() &&
         (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() <= tolerance &&
         std::abs(rotation.determinant() - 1.0) <= tolerance;
}

}  // namespace lapsurgie::math
