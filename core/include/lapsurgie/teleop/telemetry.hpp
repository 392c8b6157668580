#pragma once
// One cycle's telemetry, as the loop writes it to the ring buffer for the
// GUI, plots and reports (teleop.md "Loop"). Plain data, trivially copyable.

#include <array>
#include <cstdint>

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
};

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
  }
  return record;
}

}  // namespace lapsurgie::teleop
