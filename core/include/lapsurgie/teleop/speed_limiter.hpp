#pragma once
// Tip speed limit between consecutive published targets (teleop.md,
// supervisor table: "commanded tip speed > 0.15 m/s, > 3 rad/s → clamp to the
// limit (never a step), event"). Pure and deterministic: time is passed in.

#include <Eigen/Geometry>

#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::teleop {

enum class SpeedLimitStatus {
  passed,   ///< the requested target was within the limits and is published unchanged
  clamped,  ///< the step was scaled down to the limit (the supervisor's "speed clamped" event)
  held,     ///< non-finite request or time that does not advance: the last target is repeated
};

/// Moves from the last published target towards the requested one by at most
/// tip_speed · dt in position and tip_angular_speed · dt in rotation. Both
/// parts are scaled by one common fraction s ∈ (0, 1] — position along the
/// straight line, orientation by slerp about the same axis — so the tip stays
/// on the requested path rather than translation and rotation drifting apart.
/// A clamped target keeps converging on later cycles when the request stays.
class SpeedLimiter {
 public:
  /// Throws std::invalid_argument for non-finite or non-positive limits.
  SpeedLimiter(double tip_speed, double tip_angular_speed);
  explicit SpeedLimiter(const LimitsConfig& limits);

  /// Restarts from base_T_tt at time t (engage, re-anchoring): the next step is measured from it.
  void reset(const Eigen::Isometry3d& base_T_tt, double t);

  /// The target to publish at time t. Before the first reset() the request is
  /// taken as the start (published unchanged): the caller resets on engage.
  Eigen::Isometry3d limit(const Eigen::Isometry3d& base_T_tt_requested, double t);

  [[nodiscard]] SpeedLimitStatus status() const { return status_; }
  /// Whether the last limit() clamped the step.
  [[nodiscard]] bool clamped() const { return status_ == SpeedLimitStatus::clamped; }
  [[nodiscard]] bool initialized() const { return initialized_; }
  /// The last published (or reset) target.
  [[nodiscard]] const Eigen::Isometry3d& last() const { return last_; }
  [[nodiscard]] double tip_speed() const { return tip_speed_; }
  [[nodiscard]] double tip_angular_speed() const { return tip_angular_speed_; }

 private:
  double tip_speed_;
  double tip_angular_speed_;
  bool initialized_ = false;
  double t_last_ = 0.0;
  Eigen::Isometry3d last_ = Eigen::Isometry3d::Identity();
  SpeedLimitStatus status_ = SpeedLimitStatus::passed;
};

}  // namespace lapsurgie::teleop
