#pragma once
// How a simulated robot wrist follows servo_cp: a first-order lag toward the
// target (τ), each step then clamped to the linear and angular speed limits;
// without a fresh command for the command timeout it holds where it is
// (target := current pose) and says so once, and says so again when
// commands resume (interfaces.md: "The robot side holds position when no
// fresh servo_cp arrived for its command timeout, and reports it").
//
// The follower proposes each step; the caller (SimulatedArm) decides whether
// the arm may take it (the instrument chain must stay valid) and settles the
// pose actually reached.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim {

struct FollowerLimits {
  double tau = 0.030;                ///< s, first-order lag time constant (0: none)
  double max_linear_speed = 0.25;    ///< m/s of the wrist
  double max_angular_speed = 4.0;    ///< rad/s of the wrist
  double command_timeout = 0.050;    ///< s without servo_cp before the arm holds
};

/// The first limit that is out of range, as "<name>: rule (got value)", or nothing.
std::optional<std::string> find_follower_violation(const FollowerLimits& limits);

/// Names of the events a follower reports (teleop::Event::name).
namespace follower_events {
inline constexpr const char* following = "following";              ///< first command
inline constexpr const char* command_timeout = "command_timeout";  ///< hold episode starts
inline constexpr const char* command_resumed = "command_resumed";  ///< hold episode ends
}  // namespace follower_events

class ArmFollower {
 public:
  /// Starts at rest at `base_T_ee`, holding (no command yet) at time `t`.
  /// Throws std::invalid_argument for limits find_follower_violation refuses.
  ArmFollower(teleop::Arm arm, const Eigen::Isometry3d& base_T_ee, FollowerLimits limits,
              double t);

  /// A validated target wrist pose received at `t`; ends a hold.
  void set_target(const Eigen::Isometry3d& base_T_ee_target, double t,
                  std::vector<teleop::Event>& events);

  /// Holds at the current pose from `t` until the next command (no event):
  /// e.g. the robot was disabled.
  void hold(double t);

  /// The wrist pose one step later, at `t`: the hold check, then lag, then
  /// speed clamp. Does not move the arm: settle() does.
  [[nodiscard]] Eigen::Isometry3d propose(double t, std::vector<teleop::Event>& events);

  /// The pose the arm reached at `t` (the proposal, or the last pose when
  /// the proposal was not physically possible).
  void settle(const Eigen::Isometry3d& base_T_ee, double t);

  [[nodiscard]] const Eigen::Isometry3d& pose() const { return base_T_ee_; }
  [[nodiscard]] const Eigen::Isometry3d& target() const { return base_T_ee_target_; }
  /// The last command received (not the held target), if any.
  [[nodiscard]] const std::optional<Eigen::Isometry3d>& last_command() const {
    return last_command_;
  }
  [[nodiscard]] bool holding() const { return holding_; }
  [[nodiscard]] std::uint64_t hold_episodes() const { return hold_episodes_; }
  [[nodiscard]] const FollowerLimits& limits() const { return limits_; }

 private:
  teleop::Event event(double t, const char* name, std::string message) const;

  teleop::Arm arm_;
  FollowerLimits limits_;
  Eigen::Isometry3d base_T_ee_;
  Eigen::Isometry3d base_T_ee_target_;
  std::optional<Eigen::Isometry3d> last_command_;
  double t_pose_;                  ///< time of base_T_ee_
  double t_command_ = 0.0;         ///< reception time of the last command
  bool holding_ = true;
  bool timed_out_ = false;         ///< holding because of a timeout (not yet resumed)
  std::uint64_t hold_episodes_ = 0;
};

}  // namespace lapsurgie::sim
