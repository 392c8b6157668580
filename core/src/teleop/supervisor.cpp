// The supervisor's state machine: inputs, latching and clearing faults,
// acknowledge, the per-arm transitions of update(), and the outputs.
// Sample and command validation: supervisor_validation.cpp; wording and
// rate-limited reporting: supervisor_reports.cpp.
#include "lapsurgie/teleop/supervisor.hpp"

#include <cmath>
#include <utility>

#include "teleop/supervisor_internal.hpp"

namespace lapsurgie::teleop {

using detail::index_of;
using detail::is_engaged_or_clutched;
using detail::kMillisecondsPerSecond;
using detail::list_subjects;
using detail::printf_string;

namespace {

int severity(ArmState state) {
  switch (state) {
    case ArmState::engaged: return 0;
    case ArmState::clutched: return 1;
    case ArmState::ready: return 2;
    case ArmState::disabled: return 3;
    case ArmState::fault: return 4;
  }
  return 4;
}

}  // namespace

Supervisor::Supervisor(LimitsConfig limits) : limits_(limits) { events_.reserve(kMaxEventsPerCycle); }

// ---- inputs -----------------------------------------------------------------

void Supervisor::set_pedals(const Pedals& pedals) {
  if (pedals.clutch_taps != pedals_.clutch_taps) clutch_tapped_ = true;
  pedals_ = pedals;
}

void Supervisor::note_measured_state(Arm arm, double measured_t,
                                     const std::optional<Eigen::Isometry3d>& base_T_ee) {
  if (!std::isfinite(measured_t)) return;
  ArmSupervision& a = arm_data(arm);
  a.last_measured_t = measured_t;
  if (base_T_ee) a.measured_base_T_ee = *base_T_ee;
}

void Supervisor::note_link_lost(Arm arm, double t) {
  if (std::isfinite(t)) arm_data(arm).link_lost_at = t;
}

void Supervisor::set_robot_operating_state(RobotOperatingState state) { robot_ = state; }

void Supervisor::set_robot_readiness(bool is_homed, bool is_busy) {
  robot_homed_ = is_homed;
  robot_busy_ = is_busy;
}

void Supervisor::set_calibration_valid(Arm arm, bool valid) {
  set_calibration(arm, valid, valid ? std::string_view() : std::string_view("calibration invalid"));
}

void Supervisor::set_calibration(Arm arm, bool valid, std::string_view reason, bool expired) {
  ArmSupervision& a = arm_data(arm);
  a.calibration_valid = valid;
  a.calibration_expired = !valid && expired;
  a.calibration_reason = valid ? EventText() : EventText(reason);
}

void Supervisor::request_engage(Arm arm, bool engage) {
  ArmSupervision& a = arm_data(arm);
  a.engage_requested = engage;
  a.engage_request_new = engage;
  a.engage_requested_at.reset();  // stamped by the next update
}

void Supervisor::acknowledge() { acknowledge_pending_ = true; }

// ---- faults and transitions -------------------------------------------------

void Supervisor::latch_fault(Arm arm, FaultCause cause, std::string_view details, double t) {
  ArmSupervision& a = arm_data(arm);
  const bool newly_active = !a.active.test(index_of(cause));
  a.latched.set(index_of(cause));
  a.active.set(index_of(cause));
  leave_engagement(arm, ArmState::fault);
  if (newly_active) push_event(fault_event(cause, arm, details, t));
}

void Supervisor::clear_cause(Arm arm, FaultCause cause, double t) {
  ArmSupervision& a = arm_data(arm);
  if (!a.active.test(index_of(cause))) return;
  a.active.reset(index_of(cause));
  if (a.state == ArmState::fault && a.active.none()) {
    EventText message(to_string(arm));
    message.append(" fault cleared (").append(list_subjects(a.latched)).append("): acknowledge to resume");
    emit_transition(transition_events::fault_cause_cleared, arm, message, t);
  }
}

void Supervisor::leave_engagement(Arm arm, ArmState next) {
  ArmSupervision& a = arm_data(arm);
  if (is_engaged_or_clutched(a.state)) {
    a.pending_edges.disengaged = true;
    a.last_good.reset();
  }
  for (RateLimitedReport& report : a.reports) report.ongoing = false;
  a.state = next;
  a.engage_requested = false;
  a.engage_request_new = false;
  a.engage_requested_at.reset();
  a.last_published.reset();
  a.tracking_exceeded_since.reset();
}

bool Supervisor::master_fresh(Arm arm, double t) const {
  const ArmSupervision& a = arms_[index_of(arm)];
  return a.last_accepted && !a.stale_reported &&
         t - a.last_accepted->t <= limits_.master_staleness;
}

std::optional<double> Supervisor::master_sample_age(Arm arm, double t) const {
  const ArmSupervision& a = arms_[index_of(arm)];
  if (!a.last_accepted) return std::nullopt;
  return t - a.last_accepted->t;
}

std::optional<double> Supervisor::measured_state_age(Arm arm, double t) const {
  const ArmSupervision& a = arms_[index_of(arm)];
  if (!a.last_measured_t) return std::nullopt;
  return t - *a.last_measured_t;
}

bool Supervisor::robot_link_up(Arm arm, double t) const {
  const ArmSupervision& a = arms_[index_of(arm)];
  if (a.last_measured_t && a.link_lost_at && *a.last_measured_t <= *a.link_lost_at) return false;
  return a.last_measured_t && t - *a.last_measured_t <= limits_.robot_link_deadline;
}

bool Supervisor::ready_conditions_hold(Arm arm, double t) const {
  return robot_link_up(arm, t) && robot_ == RobotOperatingState::enabled && robot_homed_ &&
         !robot_busy_ && arms_[index_of(arm)].calibration_valid;
}

bool Supervisor::engage_conditions_hold(Arm arm, double t) const {
  return pedals_.operator_present && master_fresh(arm, t) &&
         (!video_supervised() || video_fresh(t)) && engage_pose_problem(arm).empty();
}

void Supervisor::process_acknowledge(Arm arm, double t) {
  ArmSupervision& a = arm_data(arm);
  if (a.state != ArmState::fault) return;
  const std::string_view arm_name = to_string(arm);
  if (a.active.any()) {
    EventText message(arm_name);
    message.append(" acknowledge refused: ").append(list_subjects(a.active)).append(" persists");
    emit_transition(transition_events::acknowledge_refused, arm, message, t);
    return;
  }
  const EventText cleared = list_subjects(a.latched);
  a.latched.reset();
  a.state = ready_conditions_hold(arm, t) ? ArmState::ready : ArmState::disabled;
  EventText message(arm_name);
  message.append(" fault acknowledged (").append(cleared).append("); now ").append(to_string(a.state));
  emit_transition(transition_events::fault_acknowledged, arm, message, t);
}

CycleEdges Supervisor::update(double t) {
  CycleEdges edges;
  for (Arm arm : kArms) {
    update_arm(arm, t);
    ArmSupervision& a = arm_data(arm);
    edges.arms[index_of(arm)] = std::exchange(a.pending_edges, ArmEdges{});
  }
  acknowledge_pending_ = false;
  clutch_tapped_ = false;
  return edges;
}

void Supervisor::update_arm(Arm arm, double t) {
  ArmSupervision& a = arm_data(arm);
  const std::string_view arm_name = to_string(arm);
  // "<arm> <text>", the form of every transition message.
  const auto worded = [arm_name](std::string_view text) {
    EventText message(arm_name);
    message.append(" ").append(text);
    return message;
  };

  const bool link_up = robot_link_up(arm, t);
  if (link_up) {
    clear_cause(arm, FaultCause::robot_link_lost, t);
  } else if (a.link_was_up && a.state != ArmState::disabled) {
    latch_fault(arm, FaultCause::robot_link_lost,
                printf_string("no measured state for %.1f ms (deadline %.1f ms)",
                              (t - a.last_measured_t.value_or(t)) * kMillisecondsPerSecond,
                              limits_.robot_link_deadline * kMillisecondsPerSecond),
                t);
  }
  // A robot side that went away may come back as another session (a
  // restarted simulator or bridge): its pose is judged as on a first engage.
  // So may one that faulted, was disabled or busy: it may have refused the
  // last command (a bridge holding on a target jump), so it is not evidence.
  if (!link_up || robot_ != RobotOperatingState::enabled || !robot_homed_ || robot_busy_) {
    a.last_commanded_base_T_ee.reset();
  }
  a.link_was_up = link_up;
  // After the link check, so that a link lost in this cycle cannot be acknowledged unseen.
  if (acknowledge_pending_) process_acknowledge(arm, t);

  const bool active_state = a.state != ArmState::disabled && a.state != ArmState::fault;
  // Mid-procedure an expired calibration warns once and keeps the arm; the
  // next engage is refused (the arm goes disabled once it disengages).
  const bool expired_while_engaged = a.calibration_expired && is_engaged_or_clutched(a.state);
  if (active_state && robot_ != RobotOperatingState::enabled) {
    leave_engagement(arm, ArmState::disabled);
    const FaultCause cause = robot_ == RobotOperatingState::fault ? FaultCause::robot_fault
                                                                  : FaultCause::robot_disabled;
    push_event(fault_event(cause, arm, EventText("robot operating state ").append(to_string(robot_)), t));
  } else if (active_state && (!robot_homed_ || robot_busy_)) {
    leave_engagement(arm, ArmState::disabled);
    push_event(fault_event(FaultCause::robot_not_ready, arm,
                           printf_string("is_homed %s, is_busy %s", robot_homed_ ? "true" : "false",
                                         robot_busy_ ? "true" : "false"),
                           t));
  } else if (active_state && !a.calibration_valid && !expired_while_engaged) {
    leave_engagement(arm, ArmState::disabled);
    emit_transition(transition_events::calibration_invalid, arm,
                    worded(a.calibration_reason).append("; disengaged, disabled"), t);
  } else if (expired_while_engaged && !a.calibration_expiry_warned) {
    emit_transition(transition_events::calibration_expired, arm,
                    worded(a.calibration_reason)
                        .append("; staying engaged for this procedure, the next engage is refused"),
                    t);
  }
  a.calibration_expiry_warned = expired_while_engaged;
  check_video(arm, t);
  check_tracking(arm, t);

  if (a.last_accepted && !a.stale_reported && t - a.last_accepted->t > limits_.master_staleness) {
    report_stale(arm, printf_string("last sample %.1f ms old (limit %.1f ms)",
                                    (t - a.last_accepted->t) * kMillisecondsPerSecond,
                                    limits_.master_staleness * kMillisecondsPerSecond),
                 t);
  }
  if (is_engaged_or_clutched(a.state) && !master_fresh(arm, t)) {
    // Engaged without ever being fresh cannot happen; kept as a guard.
    report_stale(arm, "no fresh master sample", t);
  }
  if (is_engaged_or_clutched(a.state) && !pedals_.operator_present) {
    leave_engagement(arm, ArmState::ready);
    emit_transition(transition_events::operator_left, arm, worded("operator not present; disengaged"), t);
  } else if (is_engaged_or_clutched(a.state) && !a.engage_requested) {
    leave_engagement(arm, ArmState::ready);
    emit_transition(transition_events::disengaged, arm, worded("disengaged on request"), t);
  }

  if (a.state == ArmState::disabled && ready_conditions_hold(arm, t)) {
    a.state = ArmState::ready;
    emit_transition(transition_events::arm_ready, arm,
                    worded("ready (robot link up, robot ENABLED, calibration valid)"), t);
  }

  if (a.engage_request_new) {
    a.engage_request_new = false;
    a.engage_requested_at = t;
    if (a.state == ArmState::fault) {
      a.engage_requested = false;
      emit_transition(transition_events::engage_refused, arm,
                      worded("engage refused: latched fault (")
                          .append(list_subjects(a.latched))
                          .append("); acknowledge first"),
                      t);
    } else if (!is_engaged_or_clutched(a.state)) {
      const EventText missing = why_not_engaging(arm, t);
      if (!missing.empty()) {
        emit_transition(transition_events::engage_waiting, arm, worded("engage pending: ").append(missing), t);
      }
    }
  }
  if (a.state == ArmState::ready && a.engage_requested && engage_conditions_hold(arm, t)) {
    a.state = ArmState::engaged;
    a.engage_requested_at.reset();
    a.last_good.reset();
    a.last_published.reset();
    if (a.measured_base_T_ee) a.last_published = std::make_pair(t, *a.measured_base_T_ee);
    for (RateLimitedReport& report : a.reports) report.ongoing = false;
    a.pending_edges.entered_engaged = true;
    emit_transition(transition_events::engaged, arm, worded("engaged"), t);
  }

  if (!is_engaged_or_clutched(a.state) && a.engage_requested && a.engage_requested_at &&
      t - *a.engage_requested_at > limits_.engage_request_timeout) {
    // A request that could not be met in time is dropped: nothing engages
    // long after the operator asked (the robot or the picture came back later).
    const EventText missing = why_not_engaging(arm, t);
    a.engage_requested = false;
    a.engage_requested_at.reset();
    EventText message(arm_name);
    message.append_format(" engage request expired after %.1f s", limits_.engage_request_timeout);
    if (!missing.empty()) message.append(": ").append(missing);
    emit_transition(transition_events::engage_expired, arm, message.append("; ask again"), t);
  }

  if (a.state == ArmState::engaged && pedals_.clutch) {
    a.state = ArmState::clutched;
    a.pending_edges.clutch_pressed = true;
    emit_transition(transition_events::clutch_pressed, arm, worded("clutch pressed: target frozen"), t);
  } else if (a.state == ArmState::clutched && !pedals_.clutch) {
    a.state = ArmState::engaged;
    a.pending_edges.clutch_released = true;
    emit_transition(transition_events::clutch_released, arm, worded("clutch released: re-anchored"), t);
  } else if (a.state == ArmState::engaged && clutch_tapped_) {
    // A momentary press: clutched and released within one cycle, so the
    // target does not move and the master re-anchors (docs/dvrk.md).
    a.pending_edges.clutch_released = true;
    emit_transition(transition_events::clutch_tapped, arm, worded("clutch tapped: re-anchored"), t);
  }
}

// ---- outputs ----------------------------------------------------------------

ConsoleState Supervisor::console_state() const {
  ConsoleState console;
  console.operator_present = pedals_.operator_present;
  console.clutch = pedals_.clutch;
  console.robot = robot_;
  console.worst = ArmState::engaged;
  for (Arm arm : kArms) {
    const ArmSupervision& a = arms_[index_of(arm)];
    console.arms[index_of(arm)] = a.state;
    if (severity(a.state) > severity(console.worst)) console.worst = a.state;
    console.any_fault_latched = console.any_fault_latched || a.latched.any();
  }
  return console;
}

std::vector<FaultCause> Supervisor::latched_faults(Arm arm) const {
  std::vector<FaultCause> causes;
  for (const FaultRow& row : kFaultTable) {
    if (arms_[index_of(arm)].latched.test(index_of(row.cause))) causes.push_back(row.cause);
  }
  return causes;
}

std::vector<FaultCause> Supervisor::active_latched_faults(Arm arm) const {
  std::vector<FaultCause> causes;
  for (const FaultRow& row : kFaultTable) {
    if (arms_[index_of(arm)].active.test(index_of(row.cause))) causes.push_back(row.cause);
  }
  return causes;
}

std::vector<Event> Supervisor::drain_events() {
  std::vector<Event> drained(events_);
  events_.clear();
  return drained;
}

void Supervisor::drain_events_into(std::vector<Event>& out) {
  out.assign(events_.begin(), events_.end());
  events_.clear();
}

}  // namespace lapsurgie::teleop
