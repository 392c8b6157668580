#pragma once
// The supervisor's fault table of teleop.md as data: for every cause an event
// name, the wording of its message and the action the arm takes. The
// supervisor (supervisor.hpp) applies the actions; this file only describes them.
// Header-only on purpose: nothing to add to core/CMakeLists.txt.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

enum class FaultCause {
  master_stale,                 ///< no master sample within the staleness limit
  master_invalid_sample,        ///< non-finite pose, gripper or time; non-unit rotation
  master_gripper_out_of_range,  ///< gripper outside [gripper_min, gripper_max]
  master_jump,                  ///< position step between consecutive samples above the limit
  tip_speed_clamped,            ///< the speed limiter clamped the commanded tip motion
  inverse_limited,              ///< the inverse map answered with a limit binding
  inverse_unreachable,          ///< the inverse map found no valid chain
  inverse_invalid,              ///< the inverse map refused its input, or answered without a valid pose
  robot_link_lost,              ///< no measured state within the robot link deadline
  robot_fault,                  ///< the robot reports FAULT
  robot_disabled,               ///< the robot reports DISABLED
  video_lost,                   ///< engaged, and no new endoscope frame presented in time
  tracking_error,               ///< the measured wrist stayed too far from its command
  command_step_clamped,         ///< the last stage clamped the step between published wrist poses
  master_gripper_stale,         ///< the master's gripper reading is stale or missing
  robot_not_ready,              ///< the robot reports not homed or busy (CRTK)
  internal_error,               ///< an exception or failure where none may be
  master_second_writer,         ///< a second writer on a master topic (another "dVRK" on the network)
};
inline constexpr std::size_t kFaultCauseCount = 18;

/// What the arm does when the cause occurs.
enum class FaultAction {
  hold_and_disengage,        ///< publish nothing new; engaged/clutched → ready
  reject_hold_and_fault,     ///< the sample is not used; → fault (latched)
  clamp_and_report,          ///< the clamped command is published; event only
  publish_limited_and_report,///< the limited solution is published; event only
  hold_last_good_and_report, ///< re-publish the last good command; event only
  disengage_and_fault,       ///< → fault (latched)
  disengage_to_disabled,     ///< → disabled until the robot is enabled again
  hold_jaw_and_report,       ///< the jaw keeps its last command; event only
};

struct FaultRow {
  FaultCause cause;
  std::string_view event_name;   ///< machine name, e.g. "master_stale"
  std::string_view subject;      ///< what happened, after the arm name: "master sample stale"
  std::string_view consequence;  ///< what the arm does: "holding, disengaged"
  FaultAction action;
  bool latches;                  ///< needs an acknowledge once the cause has cleared
  bool rate_limited;             ///< reported at the onset and then at most every kRepeatReportInterval
};

/// A sustained rate-limited condition is reported again at most this often, s.
inline constexpr double kRepeatReportInterval = 1.0;

/// The table, indexed by FaultCause (header-only: no source file to list in CMake).
inline constexpr std::array<FaultRow, kFaultCauseCount> kFaultTable{{
    {FaultCause::master_stale, "master_stale", "master sample stale", "holding, disengaged",
     FaultAction::hold_and_disengage, false, false},
    {FaultCause::master_invalid_sample, "master_invalid_sample", "master sample invalid",
     "sample rejected, holding, fault (acknowledge after valid samples resume)",
     FaultAction::reject_hold_and_fault, true, false},
    {FaultCause::master_gripper_out_of_range, "master_gripper_out_of_range",
     "master gripper out of range",
     "sample rejected, holding, fault (acknowledge after valid samples resume)",
     FaultAction::reject_hold_and_fault, true, false},
    {FaultCause::master_jump, "master_jump", "master jump between samples",
     "sample rejected, holding, fault (acknowledge after consistent samples resume)",
     FaultAction::reject_hold_and_fault, true, false},
    {FaultCause::tip_speed_clamped, "tip_speed_clamped", "commanded tip speed clamped",
     "publishing the clamped command", FaultAction::clamp_and_report, false, true},
    {FaultCause::inverse_limited, "inverse_limited", "inverse mapping limited",
     "publishing the limited solution", FaultAction::publish_limited_and_report, false, true},
    {FaultCause::inverse_unreachable, "inverse_unreachable", "inverse mapping unreachable",
     "holding the last good command", FaultAction::hold_last_good_and_report, false, true},
    {FaultCause::inverse_invalid, "inverse_invalid", "inverse mapping invalid",
     "holding the last good command", FaultAction::hold_last_good_and_report, false, true},
    {FaultCause::robot_link_lost, "robot_link_lost", "robot link lost",
     "disengaged, fault (acknowledge after the link is back)", FaultAction::disengage_and_fault,
     true, false},
    {FaultCause::robot_fault, "robot_fault", "robot reports FAULT",
     "disengaged, disabled until the robot is enabled again",
     FaultAction::disengage_to_disabled, false, false},
    {FaultCause::robot_disabled, "robot_disabled", "robot reports DISABLED",
     "disengaged, disabled until the robot is enabled again",
     FaultAction::disengage_to_disabled, false, false},
    {FaultCause::video_lost, "video_lost", "video lost",
     "holding, disengaged, fault (acknowledge once the picture is back)",
     FaultAction::disengage_and_fault, true, false},
    {FaultCause::tracking_error, "tracking_error", "robot not tracking its command",
     "holding, disengaged, fault (acknowledge; engaging again waits for the robot to be back where it was sent)",
     FaultAction::disengage_and_fault, true, false},
    {FaultCause::command_step_clamped, "command_step_clamped", "published wrist step clamped",
     "publishing the clamped command", FaultAction::clamp_and_report, false, true},
    {FaultCause::master_gripper_stale, "master_gripper_stale", "master gripper stale",
     "jaw held at its last command", FaultAction::hold_jaw_and_report, false, true},
    {FaultCause::robot_not_ready, "robot_not_ready", "robot not ready",
     "disengaged, disabled until the robot is homed and not busy",
     FaultAction::disengage_to_disabled, false, false},
    {FaultCause::internal_error, "internal_error", "internal error",
     "nothing new published, fault (acknowledge to resume)", FaultAction::disengage_and_fault,
     true, false},
    {FaultCause::master_second_writer, "master_second_writer", "second writer on a master topic",
     "its samples dropped, holding, disengaged, fault (acknowledge to resume)", FaultAction::disengage_and_fault,
     true, false},
}};

namespace detail {
constexpr bool fault_table_is_indexed_by_cause() {
  for (std::size_t i = 0; i < kFaultTable.size(); ++i) {
    if (static_cast<std::size_t>(kFaultTable[i].cause) != i) return false;
  }
  return true;
}
}  // namespace detail
static_assert(detail::fault_table_is_indexed_by_cause(),
              "fault table rows must follow the FaultCause order");

constexpr const FaultRow& fault_row(FaultCause cause) {
  return kFaultTable[static_cast<std::size_t>(cause)];
}
constexpr std::string_view event_name(FaultCause cause) { return fault_row(cause).event_name; }

constexpr std::string_view to_string(FaultAction action) {
  switch (action) {
    case FaultAction::hold_and_disengage: return "hold, disengage";
    case FaultAction::reject_hold_and_fault: return "reject sample, hold, fault";
    case FaultAction::clamp_and_report: return "clamp, event";
    case FaultAction::publish_limited_and_report: return "publish the limited solution, event";
    case FaultAction::hold_last_good_and_report: return "hold last good command, event";
    case FaultAction::disengage_and_fault: return "disengage, fault";
    case FaultAction::disengage_to_disabled: return "disengage";
    case FaultAction::hold_jaw_and_report: return "hold the jaw, event";
  }
  return "disengage";
}

/// "<arm> <subject>: <details>; <consequence>", e.g.
/// "left master sample stale: last sample 32.0 ms old (limit 20.0 ms); holding, disengaged".
inline EventText fault_message(FaultCause cause, Arm arm, std::string_view details) {
  const FaultRow& row = fault_row(cause);
  EventText message;
  message.append(to_string(arm)).append(" ").append(row.subject);
  if (!details.empty()) message.append(": ").append(details);
  message.append("; ").append(row.consequence);
  return message;
}

/// An Event for a row of the table at time t.
inline Event fault_event(FaultCause cause, Arm arm, std::string_view details, double t) {
  const FaultRow& row = fault_row(cause);
  return Event{t, arm, EventName(row.event_name), fault_message(cause, arm, details), row.latches};
}

}  // namespace lapsurgie::teleop
