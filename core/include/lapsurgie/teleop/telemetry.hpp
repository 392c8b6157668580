#pragma once
// One cycle's telemetry, as the loop writes it to the ring buffer for the
// GUI, plots and reports (teleop.md "Loop"). Plain data, trivially copyable.

#include <array>
#include <cstdint>

#include "lapsurgie/teleop/cycle_inputs.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::teleop {

struct ArmTelemetry {
  ArmState state = ArmState::disabled;
  bool published = false;
  bool fresh = false;
  bool speed_clamped = false;
  bool inverse_ran = false;
  kinematics::Status inverse_status = kinematics::Status::invalid;
  double theta1 = 0.0;  ///< rad, of the published command
  double theta2 = 0.0;
  double insertion = 0.0;             ///< m
  double position_residual = 0.0;     ///< m
  double orientation_residual = 0.0;  ///< rad
  double jaw = 0.0;                   ///< rad
  bool tracking_valid = false;        ///< a command and a measured pose exist
  double tracking_position_error = 0.0;     ///< m, measured − commanded wrist
  double tracking_orientation_error = 0.0;  ///< rad
  OrientationMode orientation_mode = OrientationMode::relative;
  bool master_fresh = false;
  bool robot_link_up = false;
  double master_age = -1.0;    ///< s since the newest accepted master sample; < 0: none yet
  double measured_age = -1.0;  ///< s since the newest measured robot state; < 0: none yet
  /// Source stamp (ns) of the master sample behind the published command (0: none).
  std::int64_t master_stamp_ns = 0;
  /// The published command (valid when `published`): wrist and tool tip in
  /// the robot base frame (arrays: the record is copied byte-wise).
  std::array<double, 3> command_ee_position{};
  std::array<double, 4> command_ee_quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
  std::array<double, 3> command_tt_position{};
  std::array<double, 4> command_tt_quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
};

struct TelemetryRecord {
  double t = 0.0;         ///< s, loop clock
  double lateness = 0.0;  ///< s
  double compute = 0.0;   ///< s, of the previous cycle (this one is still running when written)
  std::uint64_t cycle = 0;
  std::uint32_t events = 0;  ///< events this cycle (their text goes to the event queue)
  std::uint64_t missed_deadlines = 0;  ///< since the loop started
  double scale = 0.0;                  ///< motion scale in use
  Pedals pedals;                       ///< as this cycle saw them
  RobotOperatingState robot = RobotOperatingState::disabled;
  bool any_fault_latched = false;
  std::array<ArmTelemetry, 2> arms{};
  /// What the cycle took from other threads (replay: docs/recording.md).
  CycleInputs inputs;
};

/// A pose as the record's position and x, y, z, w quaternion arrays.
inline void store_pose(const Eigen::Isometry3d& a_T_b, std::array<double, 3>& position,
                       std::array<double, 4>& quaternion_xyzw) {
  const Eigen::Quaterniond q(a_T_b.linear());  // rigid: no polar decomposition in the loop
  position = {a_T_b.translation().x(), a_T_b.translation().y(), a_T_b.translation().z()};
  quaternion_xyzw = {q.x(), q.y(), q.z(), q.w()};
}
/// The pose the arrays spell (the quaternion normalised).
inline Eigen::Isometry3d load_pose(const std::array<double, 3>& position,
                                   const std::array<double, 4>& quaternion_xyzw) {
  Eigen::Isometry3d a_T_b = Eigen::Isometry3d::Identity();
  a_T_b.translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  a_T_b.linear() = Eigen::Quaterniond(quaternion_xyzw[3], quaternion_xyzw[0], quaternion_xyzw[1],
                                      quaternion_xyzw[2]).normalized().toRotationMatrix();
  return a_T_b;
}

/// The telemetry of one cycle result.
inline TelemetryRecord make_telemetry(const CycleResult& result) {
  TelemetryRecord record;
  record.t = result.t;
  record.events = static_cast<std::uint32_t>(result.events.size());
  record.robot = result.console.robot;
  record.any_fault_latched = result.console.any_fault_latched;
  for (Arm arm : kArms) {
    const ArmCycle& in = result.arm(arm);
    ArmTelemetry& out = record.arms[index_of(arm)];
    out.state = in.state;
    out.published = in.published;
    out.fresh = in.fresh;
    out.speed_clamped = in.speed_clamped;
    out.inverse_ran = in.inverse_status.has_value();
    out.inverse_status = in.inverse_status.value_or(kinematics::Status::invalid);
    out.theta1 = in.theta1;
    out.theta2 = in.theta2;
    out.insertion = in.insertion;
    out.position_residual = in.position_residual;
    out.orientation_residual = in.orientation_residual;
    out.jaw = in.jaw;
    out.tracking_valid = in.tracking_position_error.has_value();
    out.tracking_position_error = in.tracking_position_error.value_or(0.0);
    out.tracking_orientation_error = in.tracking_orientation_error.value_or(0.0);
    out.orientation_mode = in.orientation_mode;
    out.master_fresh = in.master_fresh;
    out.robot_link_up = in.robot_link_up;
    out.master_age = in.master_age.value_or(-1.0);
    out.measured_age = in.measured_age.value_or(-1.0);
    out.master_stamp_ns = in.master_stamp_ns;
    if (in.published) {
      store_pose(in.base_T_ee, out.command_ee_position, out.command_ee_quaternion_xyzw);
      store_pose(in.base_T_tt, out.command_tt_position, out.command_tt_quaternion_xyzw);
    }
  }
  return record;
}

}  // namespace lapsurgie::teleop
