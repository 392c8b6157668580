// The supervisor's wording and reporting: messages of transitions and
// rejections, the stale report, rate-limited repeats of sustained conditions,
// and why an engage request is still pending.
#include "lapsurgie/teleop/supervisor.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <utility>

#include "teleop/supervisor_internal.hpp"

namespace lapsurgie::teleop {

namespace detail {

EventText printf_string(const char* format, ...) {
  EventText text;
  va_list arguments;
  va_start(arguments, format);
  text.append_vformat(format, arguments);
  va_end(arguments);
  return text;
}

EventText list_subjects(const std::bitset<kFaultCauseCount>& causes) {
  EventText text;
  for (const FaultRow& row : kFaultTable) {
    if (!causes.test(index_of(row.cause))) continue;
    if (!text.empty()) text.append(", ");
    text.append(row.subject);
  }
  return text;
}

}  // namespace detail

using detail::index_of;
using detail::is_engaged_or_clutched;
using detail::printf_string;

namespace {

void append_reason(EventText& reasons, std::string_view reason) {
  if (!reasons.empty()) reasons.append(", ");
  reasons.append(reason);
}

}  // namespace

std::string_view to_string(SampleRejection reason) {
  switch (reason) {
    case SampleRejection::none: return "none";
    case SampleRejection::invalid: return "invalid";
    case SampleRejection::gripper_out_of_range: return "gripper_out_of_range";
    case SampleRejection::jump: return "jump";
    case SampleRejection::stale: return "stale";
    case SampleRejection::out_of_order: return "out_of_order";
    case SampleRejection::repeated_stamp: return "repeated_stamp";
  }
  return "invalid";
}

EventText Supervisor::fault_message_or_plain(Arm arm, std::optional<FaultCause> cause,
                                             std::string_view details) {
  if (cause) return fault_message(*cause, arm, details);
  EventText text(to_string(arm));
  text.append(" ").append(details);
  return text;
}

void Supervisor::report_stale(Arm arm, std::string_view details, double t) {
  ArmSupervision& a = arm_data(arm);
  if (!a.stale_reported) push_event(fault_event(FaultCause::master_stale, arm, details, t));
  a.stale_reported = true;
  if (is_engaged_or_clutched(a.state)) leave_engagement(arm, ArmState::ready);
}

void Supervisor::emit_transition(std::string_view name, std::optional<Arm> arm,
                                 const EventText& message, double t) {
  push_event(Event{t, arm, EventName(name), message, false});
}

void Supervisor::push_event(const Event& event) {
  // Bounded (reserved at construction): a cycle that would report more
  // drops the rest, counted, rather than allocate in the loop.
  if (events_.size() == kMaxEventsPerCycle) {
    ++dropped_events_;
    return;
  }
  events_.push_back(event);
}

void Supervisor::report_rate_limited(Arm arm, FaultCause cause, std::string_view details,
                                     double t) {
  RateLimitedReport& report = arm_data(arm).reports[index_of(cause)];
  if (!report.ongoing || t - report.last_reported_t >= kRepeatReportInterval) {
    EventText text(details);
    if (report.ongoing && report.suppressed > 0) {
      text.append_format(" (%ld more cycles since the last report)", report.suppressed);
    }
    push_event(fault_event(cause, arm, text, t));
    report.last_reported_t = t;
    report.suppressed = 0;
  } else {
    ++report.suppressed;
  }
  report.ongoing = true;
}

void Supervisor::end_rate_limited(Arm arm, FaultCause cause) {
  arm_data(arm).reports[index_of(cause)].ongoing = false;
}

EventText Supervisor::why_not_engaging(Arm arm, double t) const {
  EventText reasons;
  if (!robot_link_up(arm, t)) append_reason(reasons, "robot link down");
  if (robot_ != RobotOperatingState::enabled) {
    append_reason(reasons, EventText("robot ").append(to_string(robot_)));
  }
  const ArmSupervision& a = arms_[index_of(arm)];
  if (!a.calibration_valid) append_reason(reasons, a.calibration_reason);
  if (!robot_homed_) append_reason(reasons, "robot not homed");
  if (robot_busy_) append_reason(reasons, "robot busy");
  if (!pedals_.operator_present) append_reason(reasons, "operator not present");
  if (!master_fresh(arm, t)) append_reason(reasons, "master not fresh");
  if (video_supervised() && !video_fresh(t)) {
    append_reason(reasons, last_frame_t_ ? "no picture (video stalled)" : "no picture yet");
  }
  if (const EventText pose = engage_pose_problem(arm); !pose.empty()) append_reason(reasons, pose);
  return reasons;
}

}  // namespace lapsurgie::teleop
