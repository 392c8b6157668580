#pragma once
// Plain C++ views of the DDS messages the devices exchange, SI units. Times
// are header stamps: seconds since the Unix epoch (system clock), so that
// two processes on one machine can measure latency between them.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices::dds {

/// The system clock in seconds since the epoch (header stamps).
double wall_clock_now();
/// The same in integer nanoseconds (exact header stamps).
std::int64_t wall_clock_now_ns();

/// A pose as received: the quaternion is kept as sent (not normalised), so
/// that validation downstream sees exactly what came in.
struct ReceivedPose {
  std::int64_t stamp_ns = 0;          ///< header.stamp, exact ns
  std::string frame_id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< m
  Eigen::Vector4d quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
  /// The rotation the quaternion spells without normalising it: a
  /// non-unit quaternion gives a non-orthonormal matrix.
  [[nodiscard]] Eigen::Isometry3d raw_transform() const;
  /// header.stamp in seconds since the epoch.
  [[nodiscard]] double stamp() const;
  /// Empty when finite, unit within 1e-6 and, if `frame` is non-empty, in that frame.
  [[nodiscard]] std::optional<std::string> problem(const std::string& frame = "") const;
};

/// One arm's measured state from the patient side.
struct MeasuredArm {
  double stamp = 0.0;
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();  ///< validated
};

/// One arm's measured joints (sensor_msgs/JointState): names and positions.
struct MeasuredJoints {
  double stamp = 0.0;
  std::vector<std::string> names;
  std::vector<double> positions;
};

/// /lapsurgie/robot/operating_state
struct RobotOperatingReport {
  double stamp = 0.0;
  teleop::RobotOperatingState state = teleop::RobotOperatingState::disabled;
  std::string state_text;  ///< as sent ("ENABLED", "PAUSED", …)
  bool is_homed = false;
  bool is_busy = false;
};

/// One arm's command, as the patient side receives it.
struct ServoCommand {
  double received = 0.0;  ///< wall clock at reception
  /// Not yet validated: the patient side checks it. Its stamp is the master
  /// sample the command realises (end-to-end latency).
  ReceivedPose pose;
};

/// The console's published view of one arm (lapsurgie_msgs/ArmStatus).
struct ArmStatusView {
  teleop::ArmState state = teleop::ArmState::disabled;
  double theta1 = 0.0, theta2 = 0.0, insertion = 0.0;
  std::string ik_status;
};
/// lapsurgie_msgs/ConsoleState
struct ConsoleStateView {
  double stamp = 0.0;
  std::array<ArmStatusView, 2> arms;
  bool operator_present = false;
  bool clutch = false;
  std::string robot_state;
  std::string status_text;
};

/// One G1 arm as the robot bridge drives it (lapsurgie_msgs/BridgeArmState).
struct BridgeArmView {
  std::string mode;        ///< "following" | "holding"
  std::string hold_cause;  ///< "none", "stale_command", … (docs/g1.md "Holds")
  std::string message;
  std::string ik_status;   ///< ok | limited | unreachable | "" (no solve)
  double position_error = 0.0;  ///< m
  double rotation_error = 0.0;  ///< rad
  bool speed_limited = false;
  std::vector<std::string> joint_names;  ///< URDF arm joints
  std::vector<double> q_commanded, q_measured, lower, upper;  ///< rad, same length as joint_names
};
/// /lapsurgie/robot/bridge_state (lapsurgie_msgs/BridgeState).
struct BridgeStateView {
  double stamp = 0.0;
  std::string phase;           ///< waiting_for_robot | taking_over | active | releasing | released
  double weight = 0.0;         ///< rt/arm_sdk weight
  double lowstate_age = -1.0;  ///< s; -1: no valid rt/lowstate yet
  std::uint64_t lowstate_received = 0, lowstate_rejected = 0, lowstate_crc_failures = 0, commands = 0;
  std::string robot_variant;
  std::array<BridgeArmView, 2> arms;  ///< by teleop::index_of(arm)
};

/// What the patient side publishes for one arm each measurement cycle.
struct MeasuredArmOutput {
  double stamp = 0.0;
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();  ///< wrist
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();  ///< simulated tool tip
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
  double jaw = 0.0;  ///< rad
};

}  // namespace lapsurgie::devices::dds
