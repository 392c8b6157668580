#pragma once
// What lapsurgie-g1-bridge's controller decides each cycle and counts
// (docs/g1.md "The bridge"): the phase of the takeover, each arm's mode and,
// when it holds, why; the rt/arm_sdk command; the measured state for the
// console; statistics for the report.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "lapsurgie/common/duration_histogram.hpp"
#include "lapsurgie/robot/g1_arm_ik.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"
#include "lapsurgie/teleop/supervisor.hpp"

namespace lapsurgie::robot {

/// The robot-wide phase: nothing is sent before `taking_over`, the weight is
/// 1 only in `active`, and it goes down only in `releasing`.
enum class BridgePhase {
  waiting_for_robot,  ///< no fresh valid rt/lowstate yet: nothing is sent
  taking_over,        ///< weight ramping 0 → 1, commanding the q measured at takeover
  active,             ///< weight 1: following servo_cp or holding
  releasing,          ///< explicit release: weight ramping 1 → 0, holding q
  released            ///< the robot's own controller has the arms: nothing is sent
};
const char* to_string(BridgePhase phase);

/// Why an arm holds (weight 1, its last safe q), or `none` while it follows.
enum class HoldCause {
  none,
  not_active,        ///< the phase is not `active`
  no_command,        ///< no servo_cp received yet
  stale_command,     ///< no servo_cp within servo_timeout (the console is not sending)
  invalid_command,   ///< servo_cp not finite, not a unit quaternion, or not in the base frame (config base_frame)
  target_jump,       ///< servo_cp farther than max_target_offset from the commanded wrist
  ik_limited,        ///< the IK's answer is limited by a joint limit
  ik_unreachable,    ///< the target is out of the arm's reach (or singular)
  joint_at_limit,    ///< a measured joint is within joint_at_limit of its URDF limit
  lowstate_stale,    ///< no valid rt/lowstate within lowstate_timeout
  lowstate_invalid,  ///< the newest rt/lowstate failed its checks (CRC, values, mode_machine)
};
const char* to_string(HoldCause cause);
/// Causes that are faults (the operating state is FAULT while one holds an
/// arm and commands keep arriving); no_command / stale_command / not_active are not.
bool is_fault(HoldCause cause);
inline constexpr std::size_t kHoldCauseCount = 11;

struct BridgeArmStatus {
  bool following = false;
  HoldCause cause = HoldCause::not_active;
  std::string message;       ///< for people: why it holds, with the numbers
  bool ik_solved = false;    ///< an IK ran this cycle
  IkStatus ik_status = IkStatus::ok;
  double position_error = 0.0;  ///< m, of the last solve
  double rotation_error = 0.0;  ///< rad
  bool speed_limited = false;
  ArmVector q_command = ArmVector::Zero();   ///< rad, what rt/arm_sdk carries
  ArmVector q_measured = ArmVector::Zero();  ///< rad, from rt/lowstate
};

/// The console-side operating state (crtk: ENABLED, DISABLED, FAULT).
struct BridgeOperatingState {
  teleop::RobotOperatingState state = teleop::RobotOperatingState::disabled;
  bool is_homed = false;  ///< the arms are taken over (weight 1)
  bool is_busy = false;   ///< the weight is ramping
};

struct BridgeOutput {
  BridgePhase phase = BridgePhase::waiting_for_robot;
  double weight = 0.0;
  /// rt/arm_sdk to write this cycle (sealed), or none (before takeover, after release).
  std::optional<g1::LowCmd> command;
  /// The measured wrist poses (base_T_ee) for the console, when the newest
  /// rt/lowstate is fresh and valid and the arms are taken over.
  bool measured_valid = false;
  std::array<Eigen::Isometry3d, 2> base_T_ee_measured{Eigen::Isometry3d::Identity(),
                                                      Eigen::Isometry3d::Identity()};
  BridgeOperatingState operating;
  std::array<BridgeArmStatus, 2> arms;
  double lowstate_age = 0.0;  ///< s since the newest valid rt/lowstate (infinity: none)
};

using SolveTimeHistogram = DurationHistogram<1'000, 5'000>;  // 1 µs bins up to 5 ms
using AgeHistogram = DurationHistogram<100'000, 10'000>;     // 0.1 ms bins up to 1 s

struct BridgeArmStatistics {
  std::uint64_t servo_received = 0;
  std::uint64_t servo_invalid = 0;
  std::uint64_t follow_cycles = 0;
  std::uint64_t speed_limited_cycles = 0;
  std::uint64_t inexact_cycles = 0;  ///< followed an IK answer that was not ok, within the residual limits
  std::array<std::uint64_t, 3> ik_status{};  ///< by IkStatus
  SolveTimeHistogram solve_time;
  std::array<std::uint64_t, kHoldCauseCount> hold_episodes{};  ///< by HoldCause
  std::array<std::uint64_t, kHoldCauseCount> hold_cycles{};
  double max_joint_step = 0.0;  ///< rad, largest |Δq| of one joint between two commands
  /// rad: the range each joint was commanded over while following (empty before).
  ArmVector q_min = ArmVector::Constant(std::numeric_limits<double>::infinity());
  ArmVector q_max = ArmVector::Constant(-std::numeric_limits<double>::infinity());
  double max_tracking_position = 0.0;  ///< m, |p(q_command) − p(servo_cp)| while following
};

struct BridgeStatistics {
  std::uint64_t cycles = 0;
  std::uint64_t commands = 0;  ///< rt/arm_sdk samples decided
  std::uint64_t lowstate_received = 0;
  std::uint64_t lowstate_valid = 0;
  std::uint64_t lowstate_crc_failures = 0;
  std::uint64_t lowstate_rejected = 0;  ///< every failure, CRC included
  std::string last_lowstate_problem;
  AgeHistogram lowstate_age;  ///< at each cycle, of the newest valid sample
  std::optional<double> takeover_started, takeover_done, release_started, release_done;  ///< s
  std::uint64_t release_refused = 0;
  std::array<BridgeArmStatistics, 2> arms;
};

}  // namespace lapsurgie::robot
