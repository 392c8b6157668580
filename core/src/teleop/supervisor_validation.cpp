// Validation at the supervisor's two edges: each master sample before the
// mapping may use it, and each inverse solution before it may be published.
#include "lapsurgie/teleop/supervisor.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "lapsurgie/math/validation.hpp"
#include "teleop/supervisor_internal.hpp"

namespace lapsurgie::teleop {

using detail::kMillimetresPerMetre;
using detail::kMillisecondsPerSecond;
using detail::kRotationTolerance;
using detail::printf_string;

// ---- master samples ---------------------------------------------------------

SampleCheck Supervisor::check_master_sample(Arm arm, const MasterSample& sample, double t) {
  ArmSupervision& a = arm_data(arm);
  // Time passing alone can make the master stale; settle that before this sample.
  if (a.last_accepted && !a.stale_reported && t - a.last_accepted->t > limits_.master_staleness) {
    report_stale(arm, printf_string("last sample %.1f ms old (limit %.1f ms)",
                                    (t - a.last_accepted->t) * kMillisecondsPerSecond,
                                    limits_.master_staleness * kMillisecondsPerSecond),
                 t);
  }
  const auto reject = [&](SampleRejection reason, const EventText& details,
                          std::optional<FaultCause> fault) {
    if (fault) latch_fault(arm, *fault, details, t);
    return SampleCheck{false, reason, fault_message_or_plain(arm, fault, details)};
  };
  const Eigen::Isometry3d& pose = sample.master_T_m;
  if (!std::isfinite(sample.t) || !pose.matrix().allFinite() ||
      (sample.gripper_valid && !std::isfinite(sample.gripper)) ||
      (sample.gripper_t && !std::isfinite(*sample.gripper_t))) {
    return reject(SampleRejection::invalid, "non-finite pose, gripper or time",
                  FaultCause::master_invalid_sample);
  }
  if (!math::is_valid_transform(pose, kRotationTolerance)) {
    const Eigen::Matrix3d& r = pose.linear();
    return reject(SampleRejection::invalid,
                  printf_string("rotation not unit (|RtR - I| = %.3g, det = %.6f, tolerance %.0e)",
                                (r.transpose() * r - Eigen::Matrix3d::Identity()).norm(),
                                r.determinant(), kRotationTolerance),
                  FaultCause::master_invalid_sample);
  }
  if (sample.t - t > limits_.master_staleness) {
    return reject(SampleRejection::invalid,
                  printf_string("sample time %.1f ms ahead of the loop clock",
                                (sample.t - t) * kMillisecondsPerSecond),
                  FaultCause::master_invalid_sample);
  }
  if (const std::optional<EventText> problem = stamp_problem(sample)) {
    return reject(SampleRejection::invalid, *problem, FaultCause::master_invalid_sample);
  }
  if (sample.gripper_valid && (sample.gripper < limits_.gripper_min || sample.gripper > limits_.gripper_max)) {
    return reject(SampleRejection::gripper_out_of_range,
                  printf_string("gripper %.3f rad outside [%.3f, %.3f] rad", sample.gripper,
                                limits_.gripper_min, limits_.gripper_max),
                  FaultCause::master_gripper_out_of_range);
  }
  if (a.last_consistent && sample.t <= a.last_consistent->t) {
    return SampleCheck{false, SampleRejection::out_of_order,
                       printf_string("%s master sample at %.6f s not newer than %.6f s: ignored",
                                     to_string(arm).data(), sample.t,
                                     a.last_consistent->t)};
  }
  if (sample.stamp_ns != 0 && a.last_stamp_ns && sample.stamp_ns < *a.last_stamp_ns) {
    // Arrived in order but stamped earlier than its predecessor: not used
    // (a master that keeps doing so goes stale and disengages).
    return SampleCheck{false, SampleRejection::out_of_order,
                       printf_string("%s master sample stamped %.3f ms before the previous one: ignored",
                                     to_string(arm).data(),
                                     1e-6 * static_cast<double>(*a.last_stamp_ns - sample.stamp_ns))};
  }
  if (sample.stamp_ns != 0 && a.last_stamp_ns && sample.stamp_ns == *a.last_stamp_ns) {
    // The source sent the same sample again: not news, so not fresh either.
    return SampleCheck{false, SampleRejection::repeated_stamp,
                       EventText(to_string(arm)).append(" master sample with a repeated header stamp: ignored")};
  }
  const std::optional<ReportedSample> previous = a.last_consistent;
  a.last_consistent = ReportedSample{sample.t, pose.translation()};
  if (sample.stamp_ns != 0) a.last_stamp_ns = sample.stamp_ns;

  const double age = t - sample.t;
  if (age > limits_.master_staleness) {
    const EventText details =
        printf_string("sample %.1f ms old (limit %.1f ms)", age * kMillisecondsPerSecond,
                      limits_.master_staleness * kMillisecondsPerSecond);
    report_stale(arm, details, t);
    return SampleCheck{false, SampleRejection::stale, fault_message(FaultCause::master_stale, arm,
                                                                    details)};
  }
  if (previous && sample.t - previous->t <= limits_.master_staleness) {
    const double step = (pose.translation() - previous->position).norm();
    if (step > limits_.master_jump) {
      return reject(SampleRejection::jump,
                    printf_string("moved %.1f mm in %.1f ms (limit %.1f mm)",
                                  step * kMillimetresPerMetre,
                                  (sample.t - previous->t) * kMillisecondsPerSecond,
                                  limits_.master_jump * kMillimetresPerMetre),
                    FaultCause::master_jump);
    }
  }
  a.last_accepted = ReportedSample{sample.t, pose.translation()};
  a.stale_reported = false;
  a.gripper_fresh = sample.gripper_valid;
  a.gripper_t = sample.gripper_t.value_or(sample.t);
  clear_cause(arm, FaultCause::master_invalid_sample, t);
  clear_cause(arm, FaultCause::master_gripper_out_of_range, t);
  clear_cause(arm, FaultCause::master_jump, t);
  return SampleCheck{true, SampleRejection::none, {}};
}

// ---- publishing -------------------------------------------------------------

PublishDecision Supervisor::decide(Arm arm, const kinematics::InverseResult& inverse,
                                   bool speed_clamped, double t) {
  ArmSupervision& a = arm_data(arm);
  PublishDecision hold;
  if (a.last_good) hold = *a.last_good;
  hold.fresh = false;
  hold.inverse_status = inverse.status;

  if (a.state != ArmState::engaged) {
    for (RateLimitedReport& report : a.reports) report.ongoing = false;
    if (a.state == ArmState::clutched) return hold;  // target frozen: the last good command
    return PublishDecision{false, false, Eigen::Isometry3d::Identity(),
                           Eigen::Isometry3d::Identity(), 0.0, 0.0, inverse.status};
  }

  const bool gripper_fresh_now = check_gripper(arm, t);
  hold.hold_jaw = !gripper_fresh_now;

  if (speed_clamped) {
    report_rate_limited(arm, FaultCause::tip_speed_clamped,
                        printf_string("limits %.3f m/s, %.2f rad/s", limits_.tip_speed,
                                      limits_.tip_angular_speed),
                        t);
  } else {
    end_rate_limited(arm, FaultCause::tip_speed_clamped);
  }

  using kinematics::Status;
  const bool solved = inverse.status == Status::ok || inverse.status == Status::limited;
  const bool pose_valid = inverse.base_T_ee && inverse.base_T_h1 &&
                          math::is_valid_transform(*inverse.base_T_ee, kRotationTolerance) &&
                          math::is_valid_transform(*inverse.base_T_h1, kRotationTolerance);
  if (solved && pose_valid) {
    end_rate_limited(arm, FaultCause::inverse_unreachable);
    end_rate_limited(arm, FaultCause::inverse_invalid);
    if (inverse.status == Status::limited) {
      report_rate_limited(arm, FaultCause::inverse_limited, inverse.error, t);
    } else {
      end_rate_limited(arm, FaultCause::inverse_limited);
    }
    PublishDecision fresh{true,           true,           *inverse.base_T_ee, *inverse.base_T_h1,
                          inverse.theta1, inverse.theta2, inverse.status};
    fresh.hold_jaw = !gripper_fresh_now;
    limit_step(arm, fresh, t);
    a.last_good = fresh;
    a.last_good->step_clamped = false;  // a hold re-publishes it unchanged
    return fresh;
  }

  const FaultCause cause = inverse.status == Status::unreachable ? FaultCause::inverse_unreachable
                                                                 : FaultCause::inverse_invalid;
  end_rate_limited(arm, FaultCause::inverse_limited);
  end_rate_limited(arm, FaultCause::command_step_clamped);  // a hold is no step
  end_rate_limited(arm, cause == FaultCause::inverse_unreachable ? FaultCause::inverse_invalid
                                                                  : FaultCause::inverse_unreachable);
  EventText details;
  if (solved) {
    details.append("status ").append(to_string(inverse.status)).append(" without a valid pose");
  } else {
    details.append(inverse.error);
  }
  if (!a.last_good) details.append(details.empty() ? "no last good command" : "; no last good command");
  report_rate_limited(arm, cause, details, t);
  return hold;
}

}  // namespace lapsurgie::teleop
