#include "lapsurgie/devices/dds/messages.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::devices::dds {

double wall_clock_now() {
  // System clock on purpose: header stamps are compared across processes.
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(since_epoch).count();
}

Eigen::Isometry3d ReceivedPose::raw_transform() const {
  // Eigen's Quaternion::toRotationMatrix() does not normalise: a non-unit
  // quaternion scales the matrix, which the supervisor then refuses.
  const Eigen::Quaterniond q(quaternion_xyzw[3], quaternion_xyzw[0], quaternion_xyzw[1],
                             quaternion_xyzw[2]);
  Eigen::Isometry3d a_T_b = Eigen::Isometry3d::Identity();
  a_T_b.linear() = q.toRotationMatrix();
  a_T_b.translation() = position;
  return a_T_b;
}

std::optional<std::string> ReceivedPose::problem(const std::string& frame) const {
  if (!std::isfinite(stamp)) return std::string{"stamp is not finite"};
  if (auto pose = math::make_pose(position, quaternion_xyzw); !pose) return pose.error().message;
  if (!frame.empty() && frame_id != frame) {
    return "frame_id is \"" + frame_id + "\", expected \"" + frame + "\"";
  }
  return std::nullopt;
}

}  // namespace lapsurgie::devices::dds
