#include "lapsurgie/sim/arm_follower.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "arm_event.hpp"

namespace lapsurgie::sim {
namespace {

std::string milliseconds(double seconds) {
  std::ostringstream out;
  out << std::round(seconds * 1e4) / 10.0 << " ms";
  return out.str();
}

std::optional<std::string> rule(const char* name, double value, bool allow_zero,
                                const char* unit) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (ok) return std::nullopt;
  std::ostringstream out;
  out << name << ": must be a finite number " << (allow_zero ? ">= 0" : "> 0") << " " << unit
      << " (got " << value << ")";
  return out.str();
}

Eigen::Quaterniond rotation_of(const Eigen::Isometry3d& pose) {
  return Eigen::Quaterniond(pose.linear()).normalized();
}

}  // namespace

std::optional<std::string> find_follower_violation(const FollowerLimits& limits) {
  if (auto v = rule("tau", limits.tau, true, "s")) return v;
  if (auto v = rule("max_linear_speed", limits.max_linear_speed, false, "m/s")) return v;
  if (auto v = rule("max_angular_speed", limits.max_angular_speed, false, "rad/s")) return v;
  if (auto v = rule("command_timeout", limits.command_timeout, false, "s")) return v;
  return std::nullopt;
}

ArmFollower::ArmFollower(teleop::Arm arm, const Eigen::Isometry3d& base_T_ee,
                         FollowerLimits limits, double t)
    : arm_(arm), limits_(limits), base_T_ee_(base_T_ee), base_T_ee_target_(base_T_ee), t_pose_(t) {
  if (auto violation = find_follower_violation(limits)) {
    throw std::invalid_argument("ArmFollower: " + *violation);
  }
}

teleop::Event ArmFollower::event(double t, const char* name, std::string message) const {
  return detail::arm_event(t, arm_, name, std::move(message));
}

void ArmFollower::set_target(const Eigen::Isometry3d& base_T_ee_target, double t,
                             std::vector<teleop::Event>& events) {
  const std::string arm_name(teleop::to_string(arm_));
  if (!last_command_) {
    events.push_back(event(t, follower_events::following, arm_name + " arm following servo_cp"));
  } else if (timed_out_) {
    events.push_back(event(t, follower_events::command_resumed,
                           arm_name + " arm following servo_cp again after " +
                               milliseconds(t - t_command_) + " without"));
  }
  base_T_ee_target_ = base_T_ee_target;
  last_command_ = base_T_ee_target;
  t_command_ = t;
  holding_ = false;
  timed_out_ = false;
}

void ArmFollower::hold(double t) {
  base_T_ee_target_ = base_T_ee_;
  holding_ = true;
  // Measured from here, so a command right after the hold is not "resumed".
  t_command_ = t;
}

Eigen::Isometry3d ArmFollower::propose(double t, std::vector<teleop::Event>& events) {
  if (!holding_ && t - t_command_ > limits_.command_timeout) {
    // The robot's behaviour on a silent link: stop where it is, now.
    holding_ = true;
    timed_out_ = true;
    base_T_ee_target_ = base_T_ee_;
    ++hold_episodes_;
    events.push_back(event(t, follower_events::command_timeout,
                           std::string(teleop::to_string(arm_)) + " arm holding, no servo_cp for " +
                               milliseconds(limits_.command_timeout)));
  }
  const double dt = t - t_pose_;
  // Held exactly: no rounding from re-deriving the same pose every cycle.
  if (!(dt > 0.0) || holding_) return base_T_ee_;

  // The first-order lag over dt: the fraction of the remaining error closed.
  const double fraction = limits_.tau > 0.0 ? 1.0 - std::exp(-dt / limits_.tau) : 1.0;

  const Eigen::Vector3d p0 = base_T_ee_.translation();
  Eigen::Vector3d step = fraction * (base_T_ee_target_.translation() - p0);
  const double max_distance = limits_.max_linear_speed * dt;
  if (step.norm() > max_distance) step *= max_distance / step.norm();

  const Eigen::Quaterniond q0 = rotation_of(base_T_ee_);
  const Eigen::Quaterniond q1 = rotation_of(base_T_ee_target_);
  const double angle = q0.angularDistance(q1);  // [0, π]: the rotation slerp takes
  double turn = fraction;
  if (angle * turn > limits_.max_angular_speed * dt) turn = limits_.max_angular_speed * dt / angle;

  Eigen::Isometry3d next = base_T_ee_;
  next.translation() = p0 + step;
  // Normalised every step, so no drift accumulates in the rotation matrix.
  if (angle > 0.0) next.linear() = q0.slerp(turn, q1).normalized().toRotationMatrix();
  return next;
}

void ArmFollower::settle(const Eigen::Isometry3d& base_T_ee, double t) {
  base_T_ee_ = base_T_ee;
  t_pose_ = t;
  if (holding_) base_T_ee_target_ = base_T_ee_;
}

}  // namespace lapsurgie::sim
