#include "lapsurgie/teleop/speed_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lapsurgie::teleop {
namespace {

bool positive_finite(double value) { return std::isfinite(value) && value > 0.0; }

bool finite_pose(const Eigen::Isometry3d& pose) { return pose.matrix().allFinite(); }

}  // namespace

SpeedLimiter::SpeedLimiter(double tip_speed, double tip_angular_speed)
    : tip_speed_(tip_speed), tip_angular_speed_(tip_angular_speed) {
  if (!positive_finite(tip_speed) || !positive_finite(tip_angular_speed)) {
    throw std::invalid_argument("SpeedLimiter: tip speed limits must be finite and > 0");
  }
}

SpeedLimiter::SpeedLimiter(const LimitsConfig& limits)
    : SpeedLimiter(limits.tip_speed, limits.tip_angular_speed) {}

void SpeedLimiter::reset(const Eigen::Isometry3d& base_T_tt, double t) {
  last_ = base_T_tt;
  t_last_ = t;
  initialized_ = true;
  status_ = SpeedLimitStatus::passed;
}

Eigen::Isometry3d SpeedLimiter::limit(const Eigen::Isometry3d& base_T_tt_requested, double t) {
  if (!finite_pose(base_T_tt_requested) || !std::isfinite(t)) {
    // The held pose is what gets published this cycle: advance the clock so the
    // next step is still measured over one cycle, not over the held one too.
    if (initialized_ && std::isfinite(t) && t > t_last_) t_last_ = t;
    status_ = SpeedLimitStatus::held;
    return last_;
  }
  if (!initialized_) {
    reset(base_T_tt_requested, t);
    return last_;
  }
  const Eigen::Vector3d p0 = last_.translation();
  const Eigen::Vector3d p1 = base_T_tt_requested.translation();
  const Eigen::Quaterniond q0 = Eigen::Quaterniond(last_.linear()).normalized();
  const Eigen::Quaterniond q1 = Eigen::Quaterniond(base_T_tt_requested.linear()).normalized();
  const double distance = (p1 - p0).norm();
  const double angle = q0.angularDistance(q1);  // [0, π], the shortest rotation slerp takes

  const double dt = t - t_last_;
  if (!(dt > 0.0)) {
    // No time has passed: only a zero step is within the limits.
    status_ = (distance == 0.0 && angle == 0.0) ? SpeedLimitStatus::passed : SpeedLimitStatus::held;
    return last_;
  }
  t_last_ = t;

  const double max_distance = tip_speed_ * dt;
  const double max_angle = tip_angular_speed_ * dt;
  if (distance <= max_distance && angle <= max_angle) {
    last_ = base_T_tt_requested;
    status_ = SpeedLimitStatus::passed;
    return last_;
  }
  // One common fraction for both parts keeps the tip on the requested path.
  double fraction = 1.0;
  if (distance > max_distance) fraction = std::min(fraction, max_distance / distance);
  if (angle > max_angle) fraction = std::min(fraction, max_angle / angle);

  Eigen::Isometry3d next = Eigen::Isometry3d::Identity();
  next.translation() = p0 + fraction * (p1 - p0);
  next.linear() = q0.slerp(fraction, q1).normalized().toRotationMatrix();
  last_ = next;
  status_ = SpeedLimitStatus::clamped;
  return last_;
}

}  // namespace lapsurgie::teleop
