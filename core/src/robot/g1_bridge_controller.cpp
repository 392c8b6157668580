#include "lapsurgie/robot/g1_bridge_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bridge_text.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::robot {
namespace {

using teleop::Arm;

using detail::fixed;
using detail::side_name;

IkOptions ik_options(const G1BridgeConfig& config, const ArmVector& posture) {
  IkOptions options;
  options.limit_margin = config.joint_limit_margin;
  options.max_joint_speed = config.max_joint_speed;
  options.posture_gain = config.posture_gain;
  options.posture = posture;
  for (int j = 0; j < 7; ++j) {
    options.soft_lower(j) = config.soft_lower[static_cast<std::size_t>(j)];
    options.soft_upper(j) = config.soft_upper[static_cast<std::size_t>(j)];
  }
  return options;
}

const JointGains& arm_gains(const G1BridgeGains& gains, std::size_t joint) {
  if (joint < 3) return gains.shoulder;
  if (joint == 3) return gains.elbow;
  return gains.wrist;
}

}  // namespace

Expected<G1BridgeController> G1BridgeController::create(const G1BridgeConfig& config, const G1Model& model) {
  const auto mode_machine = g1::mode_machine_of_variant(model.robot_name());
  if (!mode_machine) {
    return Error{model.source() + ": the URDF's robot \"" + model.robot_name() +
                 "\" is no G1 variant with a known mode_machine (known: g1_29dof_rev_1_0 = 5)"};
  }
  if (auto violation = find_ik_option_violation(ik_options(config, ArmVector::Zero()))) {
    return Error{config.source + ": " + *violation};
  }
  if (!(config.rate_hz > 0.0) || !(config.release_ramp >= 2.0) || !(config.takeover_ramp > 0.0)) {
    return Error{config.source + ": rate_hz must be > 0, takeover_ramp_s > 0 and release_ramp_s >= 2"};
  }
  try {
    return G1BridgeController(config, model, *mode_machine);
  } catch (const std::invalid_argument& error) {  // the IK refuses limits that leave a joint no range
    return Error{config.source + ": " + error.what()};
  }
}

G1BridgeController::G1BridgeController(const G1BridgeConfig& config, const G1Model& model,
                                       std::uint8_t mode_machine)
    : config_(config),
      model_(model),
      ik_{G1ArmIk(model.arm(Arm::left), ik_options(config, ArmVector::Zero())),
          G1ArmIk(model.arm(Arm::right), ik_options(config, ArmVector::Zero()))},
      mode_machine_(mode_machine),
      pelvis_T_base_(config.base_T_pelvis.inverse()) {}

Eigen::Isometry3d G1BridgeController::pelvis_T_wrist(Arm arm, const Eigen::Isometry3d& base_T_ee) const {
  return pelvis_T_base_ * base_T_ee * config_.mount(arm).inverse();
}

Eigen::Isometry3d G1BridgeController::base_T_ee(Arm arm, const Eigen::Isometry3d& pelvis_T_wrist) const {
  return config_.base_T_pelvis * pelvis_T_wrist * config_.mount(arm);
}

void G1BridgeController::on_lowstate(const g1::LowState& msg, double t) {
  ++statistics_.lowstate_received;
  if (auto problem = g1::lowstate_problem(msg, mode_machine_, model_.robot_name())) {
    ++statistics_.lowstate_rejected;
    if (g1::compute_crc(msg) != msg.crc) ++statistics_.lowstate_crc_failures;
    statistics_.last_lowstate_problem = *problem;
    if (!problem_reported_) {
      event(t, std::nullopt, "lowstate_rejected", "rt/lowstate refused, both arms hold: " + *problem);
      problem_reported_ = true;
    }
    newest_problem_ = std::move(problem);
    return;
  }
  ++statistics_.lowstate_valid;
  if (newest_problem_ || stale_reported_) {
    event(t, std::nullopt, "lowstate_ok", "rt/lowstate valid and fresh again");
  }
  newest_problem_.reset();
  problem_reported_ = false;
  stale_reported_ = false;
  lowstate_ = msg;
  lowstate_t_ = t;
}

void G1BridgeController::on_servo_cp(Arm arm, const ServoTarget& target) {
  ++statistics_.arms[teleop::index_of(arm)].servo_received;
  arms_[teleop::index_of(arm)].target = target;
}

void G1BridgeController::request_release(double t, bool force) {
  if (phase_ == BridgePhase::releasing || phase_ == BridgePhase::released) return;
  if (phase_ == BridgePhase::waiting_for_robot) {
    set_phase(BridgePhase::released, t, "release requested before the takeover: nothing was sent");
    return;
  }
  if (!force) {
    for (Arm arm : teleop::kArms) {
      if (arms_[teleop::index_of(arm)].cause == HoldCause::none) {
        ++statistics_.release_refused;
        event(t, arm, "release_refused",
              "release refused: the " + side_name(arm) + " arm is following servo_cp (disengage it first)");
        return;
      }
    }
  }
  // The ramp continues from the current weight (a takeover may be half way).
  phase_t_ = t - (1.0 - weight_) * config_.release_ramp;
  statistics_.release_started = t;
  set_phase(BridgePhase::releasing, t,
            std::string(force ? "shutdown" : "release requested") + ": the weight goes to 0 over " +
                fixed(config_.release_ramp, 1) + " s, the robot's own controller takes the arms");
}

void G1BridgeController::request_takeover(double t) {
  if (phase_ != BridgePhase::released) return;
  set_phase(BridgePhase::waiting_for_robot, t, "takeover requested: waiting for a fresh rt/lowstate");
}

bool G1BridgeController::lowstate_usable(double t) const {
  return lowstate_ && !newest_problem_ && t - lowstate_t_ <= config_.lowstate_timeout;
}

ArmVector G1BridgeController::measured_arm(Arm arm) const {
  ArmVector q = ArmVector::Zero();
  if (!lowstate_) return q;
  for (std::size_t j = 0; j < g1::kArmJointCount; ++j) {
    q[static_cast<Eigen::Index>(j)] = lowstate_->motor_state[g1::arm_motor(arm, j)].q;
  }
  return q;
}

WaistVector G1BridgeController::measured_waist() const {
  WaistVector q = WaistVector::Zero();
  if (!lowstate_) return q;
  for (std::size_t j = 0; j < g1::kWaistJointCount; ++j) {
    q[static_cast<Eigen::Index>(j)] = lowstate_->motor_state[g1::kWaistFirstMotor + j].q;
  }
  return q;
}

void G1BridgeController::update_phase(double t) {
  const bool usable = lowstate_usable(t);
  const double dt = t - last_step_;
  switch (phase_) {
    case BridgePhase::waiting_for_robot:
      if (!usable) return;
      for (std::size_t i = 0; i < upper_body_takeover_.size(); ++i) {
        upper_body_takeover_[i] = lowstate_->motor_state[g1::kWaistFirstMotor + i].q;
      }
      waist_hold_ = measured_waist();
      for (Arm arm : teleop::kArms) {
        const ArmVector q = measured_arm(arm);
        arms_[teleop::index_of(arm)].q_command = q;
        // The takeover posture is the null-space target: the IK keeps the elbow where it was.
        ik_[teleop::index_of(arm)] = G1ArmIk(model_.arm(arm), ik_options(config_, q));
      }
      weight_ = 0.0;
      phase_t_ = t;
      statistics_.takeover_started = t;
      set_phase(BridgePhase::taking_over, t,
                "rt/lowstate is fresh: taking the arms over, weight 0 → 1 over " +
                    fixed(config_.takeover_ramp, 1) + " s at the measured q");
      return;
    case BridgePhase::taking_over:
      if (!usable) {
        if (stepped_ && dt > 0.0) phase_t_ += dt;  // pause the ramp: the weight stays
        return;
      }
      weight_ = std::min(1.0, (t - phase_t_) / config_.takeover_ramp);
      if (weight_ >= 1.0) {
        statistics_.takeover_done = t;
        set_phase(BridgePhase::active, t, "arms taken over (weight 1): following servo_cp");
      }
      return;
    case BridgePhase::releasing:
      weight_ = std::max(0.0, 1.0 - (t - phase_t_) / config_.release_ramp);
      return;
    case BridgePhase::active:
    case BridgePhase::released:
      return;
  }
}

void G1BridgeController::write_command(double t) {
  (void)t;
  const bool sending = phase_ == BridgePhase::taking_over || phase_ == BridgePhase::active ||
                       phase_ == BridgePhase::releasing;
  if (!sending) {
    output_.command.reset();
    return;
  }
  g1::LowCmd command;
  command.mode_pr = 0;
  command.mode_machine = lowstate_ ? lowstate_->mode_machine : mode_machine_;
  // The motors that are not ours (legs, spare slots) stay disabled (mode 0, no
  // gains): the robot's controller keeps them. Their q is the measured one, so
  // nothing in the command names a pose the robot is not in.
  if (lowstate_) {
    for (std::size_t m = 0; m < g1::kMotorCount; ++m) command.motor_cmd[m].q = lowstate_->motor_state[m].q;
  }
  for (std::size_t j = 0; j < g1::kWaistJointCount; ++j) {
    g1::MotorCmd& motor = command.motor_cmd[g1::kWaistFirstMotor + j];
    motor.mode = g1::kMotorEnabled;
    motor.q = phase_ == BridgePhase::taking_over ? upper_body_takeover_[j]
                                                 : static_cast<float>(waist_hold_[static_cast<Eigen::Index>(j)]);
    motor.kp = static_cast<float>(config_.gains.waist.kp);
    motor.kd = static_cast<float>(config_.gains.waist.kd);
  }
  for (Arm arm : teleop::kArms) {
    const ArmVector& q = arms_[teleop::index_of(arm)].q_command;
    for (std::size_t j = 0; j < g1::kArmJointCount; ++j) {
      const std::size_t index = g1::arm_motor(arm, j);
      g1::MotorCmd& motor = command.motor_cmd[index];
      motor.mode = g1::kMotorEnabled;
      motor.q = phase_ == BridgePhase::taking_over ? upper_body_takeover_[index - g1::kWaistFirstMotor]
                                                   : static_cast<float>(q[static_cast<Eigen::Index>(j)]);
      motor.kp = static_cast<float>(arm_gains(config_.gains, j).kp);
      motor.kd = static_cast<float>(arm_gains(config_.gains, j).kd);
    }
  }
  command.motor_cmd[g1::kWeightMotor].q = static_cast<float>(weight_);
  g1::seal(command);
  output_.command = command;
  ++statistics_.commands;
}

void G1BridgeController::write_measured() {
  output_.measured_valid = lowstate_usable(last_step_) && phase_ != BridgePhase::waiting_for_robot &&
                           phase_ != BridgePhase::taking_over;
  if (!output_.measured_valid) return;
  const WaistVector waist = measured_waist();
  for (Arm arm : teleop::kArms) {
    output_.base_T_ee_measured[teleop::index_of(arm)] =
        base_T_ee(arm, model_.arm(arm).pelvis_T_wrist(waist, measured_arm(arm)));
  }
}

void G1BridgeController::write_operating_state() {
  BridgeOperatingState& op = output_.operating;
  op.is_busy = phase_ == BridgePhase::taking_over || phase_ == BridgePhase::releasing;
  op.is_homed = phase_ == BridgePhase::active || phase_ == BridgePhase::releasing;
  op.state = teleop::RobotOperatingState::disabled;
  if (phase_ != BridgePhase::active) return;
  op.state = teleop::RobotOperatingState::enabled;
  for (const ArmState& arm : arms_) {
    if (is_fault(arm.cause)) op.state = teleop::RobotOperatingState::fault;
  }
}

const BridgeOutput& G1BridgeController::step(double t) {
  ++statistics_.cycles;
  if (lowstate_) statistics_.lowstate_age.add(t - lowstate_t_);
  if (phase_ == BridgePhase::active && !lowstate_usable(t) && !newest_problem_ && !stale_reported_) {
    stale_reported_ = true;
    event(t, std::nullopt, "lowstate_stale",
          "no valid rt/lowstate for " + fixed((t - lowstate_t_) * 1e3, 1) + " ms: both arms hold");
  }
  update_phase(t);
  for (Arm arm : teleop::kArms) step_arm(arm, t);
  last_step_ = t;
  stepped_ = true;
  write_command(t);
  if (phase_ == BridgePhase::releasing && weight_ <= 0.0) {
    // This cycle's command carries weight 0; nothing is sent afterwards.
    statistics_.release_done = t;
    set_phase(BridgePhase::released, t, "released: the robot's own controller has the arms");
  }
  write_measured();
  write_operating_state();
  output_.phase = phase_;
  output_.weight = weight_;
  output_.lowstate_age = lowstate_ ? t - lowstate_t_ : std::numeric_limits<double>::infinity();
  for (Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    output_.arms[i].following = arms_[i].cause == HoldCause::none;
    output_.arms[i].cause = arms_[i].cause;
    output_.arms[i].message = arms_[i].message;
    output_.arms[i].q_command = arms_[i].q_command;
    output_.arms[i].q_measured = measured_arm(arm);
  }
  return output_;
}

void G1BridgeController::event(double t, std::optional<Arm> arm, std::string name, std::string message) {
  teleop::Event e;
  e.t = t;
  e.arm = arm;
  e.name = std::move(name);
  e.message = std::move(message);
  events_.push_back(std::move(e));
}

void G1BridgeController::set_phase(BridgePhase phase, double t, const std::string& why) {
  phase_ = phase;
  event(t, std::nullopt, std::string("phase_") + to_string(phase), why);
}

std::vector<teleop::Event> G1BridgeController::take_events() {
  std::vector<teleop::Event> taken;
  taken.swap(events_);
  return taken;
}

}  // namespace lapsurgie::robot
