// The supervisor's checks of what surrounds the master and the inverse map
// (docs/teleop.md "Supervisor"): the picture the surgeon sees (video_lost),
// where the robot really is (engage agreement, tracking_error), the master's
// header stamps and gripper, failures outside the cycle (internal_error) and
// the last stage before publishing (the wrist step limit).
#include "lapsurgie/teleop/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "lapsurgie/math/rotations.hpp"
#include "teleop/supervisor_internal.hpp"

namespace lapsurgie::teleop {

using detail::index_of;
using detail::is_engaged_or_clutched;
using detail::kMillimetresPerMetre;
using detail::kMillisecondsPerSecond;
using detail::printf_string;

namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;
/// s: the step allowance of the first command of an engagement (docs/teleop.md).
constexpr double kFirstStepInterval = 0.002;

}  // namespace

void Supervisor::set_engage_geometry_problem(Arm arm, std::string_view problem) {
  arm_data(arm).engage_geometry_problem = EventText(problem);
}

void Supervisor::set_video_supervision(std::optional<double> hold_after) {
  video_hold_after_ = hold_after && std::isfinite(*hold_after) && *hold_after > 0.0 ? hold_after
                                                                                    : std::nullopt;
}

void Supervisor::note_frame_presented(double t) {
  if (std::isfinite(t) && (!last_frame_t_ || t > *last_frame_t_)) last_frame_t_ = t;
}

bool Supervisor::video_fresh(double t) const {
  return video_hold_after_ && last_frame_t_ && t - *last_frame_t_ <= *video_hold_after_;
}

void Supervisor::report_internal_error(std::string_view what, double t) {
  for (Arm arm : kArms) {
    if (what.empty()) {  // a repeat the caller already worded: latched, not reported again
      ArmSupervision& a = arm_data(arm);
      a.latched.set(index_of(FaultCause::internal_error));
      leave_engagement(arm, ArmState::fault);
      continue;
    }
    latch_fault(arm, FaultCause::internal_error, what, t);
    // Nothing persists to wait for: the operator may acknowledge at once,
    // having read the message; until then nothing new is published.
    clear_cause(arm, FaultCause::internal_error, t);
  }
}

void Supervisor::report_master_second_writer(std::optional<Arm> arm, std::string_view what, double t) {
  for (Arm each : kArms) {
    if (arm && *arm != each) continue;
    latch_fault(each, FaultCause::master_second_writer, what, t);
    clear_cause(each, FaultCause::master_second_writer, t);
  }
}

EventText Supervisor::engage_pose_problem(Arm arm) const {
  const ArmSupervision& a = arms_[index_of(arm)];
  // A robot side that reports no wrist pose at all (the offline replay, a
  // bare link in tests) cannot be checked here; the console's robot link
  // always carries one (measured_cp is its heartbeat), docs/teleop.md.
  if (!a.measured_base_T_ee) return {};
  if (a.last_commanded_base_T_ee) {
    const double distance =
        (a.measured_base_T_ee->translation() - a.last_commanded_base_T_ee->translation()).norm();
    const double angle =
        math::rotation_distance(a.measured_base_T_ee->linear(), a.last_commanded_base_T_ee->linear());
    if (distance > limits_.engage_agreement_position || angle > limits_.engage_agreement_orientation) {
      return printf_string(
          "measured wrist %.1f mm / %.1f deg from the last command (limits %.1f mm / %.1f deg): "
          "the robot is not where it was sent",
          distance * kMillimetresPerMetre, angle * kDegreesPerRadian,
          limits_.engage_agreement_position * kMillimetresPerMetre,
          limits_.engage_agreement_orientation * kDegreesPerRadian);
    }
    return {};
  }
  return a.engage_geometry_problem;
}

void Supervisor::check_video(Arm arm, double t) {
  ArmSupervision& a = arm_data(arm);
  if (!video_supervised() || video_fresh(t)) {
    clear_cause(arm, FaultCause::video_lost, t);
    return;
  }
  if (!is_engaged_or_clutched(a.state)) return;
  latch_fault(arm, FaultCause::video_lost,
              last_frame_t_ ? printf_string("no new frame presented for %.0f ms (limit %.0f ms)",
                                            (t - *last_frame_t_) * kMillisecondsPerSecond,
                                            *video_hold_after_ * kMillisecondsPerSecond)
                            : EventText("no frame presented yet"),
              t);
}

void Supervisor::check_tracking(Arm arm, double t) {
  ArmSupervision& a = arm_data(arm);
  if (a.state != ArmState::engaged && a.state != ArmState::clutched) {
    a.tracking_exceeded_since.reset();
    clear_cause(arm, FaultCause::tracking_error, t);
    return;
  }
  if (!a.last_published || !a.measured_base_T_ee) return;
  const Eigen::Isometry3d& commanded = a.last_published->second;
  const double distance = (a.measured_base_T_ee->translation() - commanded.translation()).norm();
  const double angle = math::rotation_distance(a.measured_base_T_ee->linear(), commanded.linear());
  if (distance <= limits_.tracking_error_position && angle <= limits_.tracking_error_orientation) {
    a.tracking_exceeded_since.reset();
    return;
  }
  if (!a.tracking_exceeded_since) a.tracking_exceeded_since = t;
  if (t - *a.tracking_exceeded_since <= limits_.tracking_error_window) return;
  latch_fault(arm, FaultCause::tracking_error,
              printf_string("measured wrist %.1f mm / %.1f deg from its command for %.0f ms "
                            "(limits %.1f mm / %.1f deg for %.0f ms)",
                            distance * kMillimetresPerMetre, angle * kDegreesPerRadian,
                            (t - *a.tracking_exceeded_since) * kMillisecondsPerSecond,
                            limits_.tracking_error_position * kMillimetresPerMetre,
                            limits_.tracking_error_orientation * kDegreesPerRadian,
                            limits_.tracking_error_window * kMillisecondsPerSecond),
              t);
  // Disengaged, nothing is commanded any more: the cause is over, the
  // operator may acknowledge (the next engage still needs the robot back).
  clear_cause(arm, FaultCause::tracking_error, t);
}

bool Supervisor::check_gripper(Arm arm, double t) {
  ArmSupervision& a = arm_data(arm);
  const bool fresh = a.gripper_fresh && a.gripper_t && t - *a.gripper_t <= limits_.master_staleness;
  if (fresh) {
    end_rate_limited(arm, FaultCause::master_gripper_stale);
    return true;
  }
  report_rate_limited(arm, FaultCause::master_gripper_stale,
                      !a.gripper_fresh ? EventText("no gripper reading")
                      : a.gripper_t    ? printf_string("last reading %.1f ms old (limit %.1f ms)",
                                                       (t - *a.gripper_t) * kMillisecondsPerSecond,
                                                       limits_.master_staleness * kMillisecondsPerSecond)
                                       : EventText("no gripper reading"),
                      t);
  return false;
}

std::optional<EventText> Supervisor::stamp_problem(const MasterSample& sample) const {
  if (sample.stamp_ns == 0) return std::nullopt;  // the source gives none: nothing to check
  constexpr double kSecondsPerNanosecond = 1e-9;
  if (sample.receive_wall_ns != 0) {
    const double ahead = static_cast<double>(sample.stamp_ns - sample.receive_wall_ns) * kSecondsPerNanosecond;
    if (ahead > limits_.master_stamp_future) {
      return printf_string("header stamp %.1f ms ahead of its arrival (tolerance %.1f ms)",
                           ahead * kMillisecondsPerSecond, limits_.master_stamp_future * kMillisecondsPerSecond);
    }
  }
  return std::nullopt;
}

void Supervisor::limit_step(Arm arm, PublishDecision& decision, double t) {
  ArmSupervision& a = arm_data(arm);
  if (a.last_published) {
    const auto& [previous_t, previous] = *a.last_published;
    // The engage cycle's reference is the measured pose at that same t: its
    // first command may differ from it by one step of a 500 Hz cycle.
    const double dt = t > previous_t ? t - previous_t : kFirstStepInterval;
    const double max_step = limits_.wrist_step_speed * dt;
    const double max_angle = limits_.wrist_step_angular_speed * dt;
    const Eigen::Vector3d step = decision.base_T_ee.translation() - previous.translation();
    const Eigen::Quaterniond from(previous.linear());
    const Eigen::Quaterniond to(decision.base_T_ee.linear());
    const double angle = from.angularDistance(to);
    if (step.norm() > max_step || angle > max_angle) {
      Eigen::Isometry3d clamped = Eigen::Isometry3d::Identity();
      clamped.translation() = previous.translation() + (step.norm() > max_step ? step * (max_step / step.norm()) : step);
      clamped.linear() = (angle > max_angle ? from.slerp(max_angle / angle, to) : to).normalized().toRotationMatrix();
      report_rate_limited(arm, FaultCause::command_step_clamped,
                          printf_string("step %.2f mm / %.2f deg in %.1f ms (limits %.2f m/s, %.1f rad/s)",
                                        step.norm() * kMillimetresPerMetre, angle * kDegreesPerRadian,
                                        dt * kMillisecondsPerSecond, limits_.wrist_step_speed,
                                        limits_.wrist_step_angular_speed),
                          t);
      decision.base_T_ee = clamped;
      decision.step_clamped = true;
    } else {
      end_rate_limited(arm, FaultCause::command_step_clamped);
    }
  }
  a.last_published = std::make_pair(t, decision.base_T_ee);
  a.last_commanded_base_T_ee = decision.base_T_ee;
}

}  // namespace lapsurgie::teleop
