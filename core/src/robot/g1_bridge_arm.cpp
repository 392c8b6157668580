// The per-arm decision of one active cycle: follow servo_cp through the IK,
// or hold (weight 1, the last safe q) with the first cause that applies, in
// the order of docs/g1.md "Holds": robot state, joint limits, the command,
// its distance from the commanded wrist, the IK's answer.
#include <chrono>

#include "bridge_text.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"

namespace lapsurgie::robot {
namespace {

using teleop::Arm;

using detail::fixed;
using detail::side_name;

}  // namespace

bool G1BridgeController::hold(Arm arm, HoldCause cause) {
  ArmState& state = arms_[teleop::index_of(arm)];
  BridgeArmStatistics& stats = statistics_.arms[teleop::index_of(arm)];
  ++stats.hold_cycles[static_cast<std::size_t>(cause)];
  if (state.cause == cause) return false;
  ++stats.hold_episodes[static_cast<std::size_t>(cause)];
  state.cause = cause;
  return true;
}

template <typename Describe>
void G1BridgeController::hold(Arm arm, HoldCause cause, const Describe& describe, double t) {
  // The message is made when the hold begins (its numbers are of that moment): no
  // formatting every cycle while an arm holds.
  if (!hold(arm, cause)) return;
  ArmState& state = arms_[teleop::index_of(arm)];
  state.message = describe();
  if (cause != HoldCause::not_active) {
    event(t, arm, std::string("hold_") + to_string(cause), side_name(arm) + " arm holds: " + state.message);
  }
}

void G1BridgeController::follow(Arm arm, const ArmVector& q, double t) {
  ArmState& state = arms_[teleop::index_of(arm)];
  BridgeArmStatistics& stats = statistics_.arms[teleop::index_of(arm)];
  stats.max_joint_step = std::max(stats.max_joint_step, (q - state.q_command).cwiseAbs().maxCoeff());
  stats.q_min = stats.q_min.cwiseMin(q);
  stats.q_max = stats.q_max.cwiseMax(q);
  ++stats.follow_cycles;
  if (state.cause != HoldCause::none) {
    event(t, arm, "following", side_name(arm) + " arm follows servo_cp (was holding: " +
                                   to_string(state.cause) + ")");
  }
  state.cause = HoldCause::none;
  state.message.clear();
  state.q_command = q;
}

void G1BridgeController::step_arm(Arm arm, double t) {
  const std::size_t i = teleop::index_of(arm);
  ArmState& state = arms_[i];
  BridgeArmStatus& status = output_.arms[i];
  status.ik_solved = false;
  status.speed_limited = false;
  if (phase_ != BridgePhase::active) {
    hold(arm, HoldCause::not_active, [&] { return std::string("phase ") + to_string(phase_); }, t);
    return;
  }
  if (!lowstate_usable(t)) {
    if (newest_problem_) {
      hold(arm, HoldCause::lowstate_invalid, [&] { return "rt/lowstate refused: " + *newest_problem_; }, t);
    } else {
      hold(arm, HoldCause::lowstate_stale, [&] {
        return "no valid rt/lowstate for " + fixed((t - lowstate_t_) * 1e3, 1) + " ms (limit " +
               fixed(config_.lowstate_timeout * 1e3, 1) + " ms)";
      }, t);
    }
    return;
  }
  const G1ArmChain& chain = model_.arm(arm);
  const ArmVector q_measured = measured_arm(arm);
  for (std::size_t j = 0; j < 7; ++j) {
    const JointLimit& limit = chain.limits()[j];
    const double q = q_measured[static_cast<Eigen::Index>(j)];
    if (q < limit.lower + config_.joint_at_limit || q > limit.upper - config_.joint_at_limit) {
      hold(arm, HoldCause::joint_at_limit, [&] {
        return chain.joint_names()[j] + " measured at " + fixed(math::rad_to_deg(q), 2) + "°, within " +
               fixed(math::rad_to_deg(config_.joint_at_limit), 2) + "° of its limit [" +
               fixed(math::rad_to_deg(limit.lower), 2) + "°, " + fixed(math::rad_to_deg(limit.upper), 2) + "°]";
      }, t);
      return;
    }
  }
  if (!state.target) {
    hold(arm, HoldCause::no_command, [] { return std::string("no servo_cp received yet"); }, t);
    return;
  }
  const ServoTarget& target = *state.target;
  if (t - target.t > config_.servo_timeout) {
    hold(arm, HoldCause::stale_command, [&] {
      return "no servo_cp for " + fixed((t - target.t) * 1e3, 1) + " ms (limit " +
             fixed(config_.servo_timeout * 1e3, 1) + " ms)";
    }, t);
    return;
  }
  auto base_T_ee_target = math::make_pose(target.base_p_ee, target.q_xyzw);
  const std::string& base_frame = config_.base_frame;
  if (target.frame_id != base_frame || !base_T_ee_target) {
    hold(arm, HoldCause::invalid_command, [&] {
      return target.frame_id != base_frame
                 ? "servo_cp in frame \"" + target.frame_id + "\", not \"" + base_frame + "\""
                 : "servo_cp refused: " + base_T_ee_target.error().message;
    }, t);
    return;
  }
  const Eigen::Isometry3d target_wrist = pelvis_T_wrist(arm, base_T_ee_target.value());
  const Eigen::Isometry3d commanded_wrist = chain.pelvis_T_wrist(waist_hold_, state.q_command);
  const double offset = (target_wrist.translation() - commanded_wrist.translation()).norm();
  const double turn = math::rotation_distance(commanded_wrist.linear(), target_wrist.linear());
  if (offset > config_.max_target_offset || turn > config_.max_target_rotation) {
    hold(arm, HoldCause::target_jump, [&] {
      return "servo_cp " + fixed(offset * 1e3, 1) + " mm / " + fixed(math::rad_to_deg(turn), 1) +
             "° from the commanded wrist (limit " + fixed(config_.max_target_offset * 1e3, 1) + " mm / " +
             fixed(math::rad_to_deg(config_.max_target_rotation), 1) + "°): re-anchor at the measured pose";
    }, t);
    return;
  }
  const auto started = std::chrono::steady_clock::now();
  const IkResult ik = ik_[i].solve(target_wrist, waist_hold_, state.q_command, 1.0 / config_.rate_hz);
  BridgeArmStatistics& stats = statistics_.arms[i];
  stats.solve_time.add(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  ++stats.ik_status[static_cast<std::size_t>(ik.status)];
  status.ik_solved = true;
  status.ik_status = ik.status;
  status.position_error = ik.position_error;
  status.rotation_error = ik.rotation_error;
  status.speed_limited = ik.speed_limited;
  // Near a singularity or a limit the answer is not exact; it is followed
  // while the solution stays close to the target (the arm never leaves its
  // limits nor outruns its speed: a speed-limited step catches up over the
  // next cycles, bounded by max_target_offset), and held beyond.
  const bool close = ik.solution_position_error <= config_.max_ik_position_error &&
                     ik.solution_rotation_error <= config_.max_ik_rotation_error;
  if (ik.status != IkStatus::ok && !close) {
    hold(arm, ik.status == IkStatus::limited ? HoldCause::ik_limited : HoldCause::ik_unreachable, [&] {
      return std::string("IK ") + to_string(ik.status) + ": residual " + fixed(ik.solution_position_error * 1e3, 2) +
             " mm / " + fixed(math::rad_to_deg(ik.solution_rotation_error), 2) + "° (limit " +
             fixed(config_.max_ik_position_error * 1e3, 2) + " mm / " +
             fixed(math::rad_to_deg(config_.max_ik_rotation_error), 2) + "°)";
    }, t);
    return;
  }
  if (ik.status != IkStatus::ok) ++stats.inexact_cycles;
  if (ik.speed_limited) ++stats.speed_limited_cycles;
  stats.max_tracking_position = std::max(stats.max_tracking_position, ik.position_error);
  follow(arm, ik.q, t);
}

}  // namespace lapsurgie::robot
