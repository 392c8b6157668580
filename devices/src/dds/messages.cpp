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

std::int64_t wall_clock_now_ns() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch).count();
}

Eigen::Isometry3d ReceivedPose::raw_transform() const {
  const Eigen::Quaterniond q(quaternion_xyzw[3], quaternion_xyzw[0], quaternion_xyzw[1],
                             quaternion_xyzw[2]);
  Eigen::Isometry3d a_T_b = Eigen::Isometry3d::Identity();
  a_T_b.translation() = position;
  const double norm = q.norm();
  if (std::abs(norm - 1.0) <= math::kUnitQuaternionTolerance) {
    a_T_b.linear() = q.normalized().toRotationMatrix();
  } else {
    // Not unit by the project's rule: v ↦ q v q* is |q|² times a rotation,
    // a matrix the supervisor refuses (Eigen's toRotationMatrix() assumes a
    // unit quaternion: (0, 0, 0, 2) would come out as the identity). A
    // non-finite quaternion stays non-finite, a zero one becomes zero.
    a_T_b.linear() = norm > 0.0 ? Eigen::Matrix3d(norm * norm * q.normalized().toRotationMatrix())
                                : Eigen::Matrix3d(q.toRotationMatrix() * 0.0);
  }
  return a_T_b;
}

double ReceivedPose::stamp() const {
  constexpr std::int64_t kPerSecond = 1'000'000'000;
  return static_cast<double>(stamp_ns / kPerSecond) + static_cast<double>(stamp_ns % kPerSecond) * 1e-9;
}

std::optional<std::string> ReceivedPose::problem(const std::string& frame) const {
  if (auto pose = math::make_pose(position, quaternion_xyzw); !pose) return pose.error().message;
  if (!frame.empty() && frame_id != frame) {
    return "frame_id is \"" + frame_id + "\", expected \"" + frame + "\"";
  }
  return std::nullopt;
}

}  // namespace lapsurgie::devices::dds
