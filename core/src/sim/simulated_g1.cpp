#include "lapsurgie/sim/simulated_g1.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lapsurgie::sim {
namespace {

namespace g1 = robot::g1;

std::string hex(std::uint32_t value) {
  std::ostringstream out;
  out << "0x" << std::hex << value;
  return out.str();
}

bool finite(const g1::MotorCmd& motor) {
  return std::isfinite(motor.q) && std::isfinite(motor.dq) && std::isfinite(motor.tau) &&
         std::isfinite(motor.kp) && std::isfinite(motor.kd);
}

}  // namespace

Expected<SimulatedG1> SimulatedG1::create(const robot::G1Model& model, const MotorPositions& hold,
                                          SimulatedG1Options options, double t) {
  const auto mode_machine = g1::mode_machine_of_variant(model.robot_name());
  if (!mode_machine) {
    return Error{"simulated G1: the URDF's robot \"" + model.robot_name() + "\" has no known mode_machine"};
  }
  if (!(std::isfinite(options.tau) && options.tau > 0.0)) {
    return Error{"simulated G1: tau must be a finite number > 0 s"};
  }
  SimulatedG1 robot(model, hold, options, *mode_machine, t);
  for (std::size_t m = kFirstUpperBodyMotor; m <= kLastUpperBodyMotor; ++m) {
    const robot::JointLimit& l = robot.limit(m);
    if (!(std::isfinite(hold[m]) && hold[m] >= l.lower && hold[m] <= l.upper)) {
      return Error{"simulated G1: hold posture of motor " + std::to_string(m) + " (" + std::to_string(hold[m]) +
                   " rad) is outside its URDF limits"};
    }
  }
  return robot;
}

SimulatedG1::SimulatedG1(const robot::G1Model& model, const MotorPositions& hold, SimulatedG1Options options,
                         std::uint8_t mode_machine, double t)
    : model_(model),
      hold_(hold),
      options_(options),
      mode_machine_(mode_machine),
      q_(hold),
      previous_q_(hold),
      t_(t),
      t0_(t) {}

const robot::JointLimit& SimulatedG1::limit(std::size_t motor) const {
  using teleop::Arm;
  if (motor < g1::kLeftArmFirstMotor) return model_.arm(Arm::left).waist_limits()[motor - g1::kWaistFirstMotor];
  if (motor < g1::kRightArmFirstMotor) return model_.arm(Arm::left).limits()[motor - g1::kLeftArmFirstMotor];
  return model_.arm(Arm::right).limits()[motor - g1::kRightArmFirstMotor];
}

std::optional<std::string> SimulatedG1::command(const g1::LowCmd& command, double t) {
  (void)t;
  ++statistics_.commands_received;
  const std::uint32_t expected = g1::compute_crc(command);
  if (expected != command.crc) {
    // The robot drops such a sample without a word; we count it.
    ++statistics_.commands_crc_failed;
    statistics_.last_refusal = "rt/arm_sdk CRC " + hex(command.crc) + " does not match " + hex(expected);
    return statistics_.last_refusal;
  }
  const float weight = command.motor_cmd[g1::kWeightMotor].q;
  std::optional<std::string> problem;
  if (!(std::isfinite(weight) && weight >= 0.0F && weight <= 1.0F)) {
    problem = "rt/arm_sdk weight (motor_cmd[29].q) " + std::to_string(weight) + " is not in [0, 1]";
  }
  for (std::size_t m = kFirstUpperBodyMotor; m <= kLastUpperBodyMotor && !problem; ++m) {
    if (!finite(command.motor_cmd[m])) problem = "rt/arm_sdk motor " + std::to_string(m) + " is not finite";
  }
  if (problem) {
    ++statistics_.commands_refused;
    statistics_.last_refusal = *problem;
    return problem;
  }
  ++statistics_.commands_taken;
  command_ = command;
  weight_ = weight;
  statistics_.max_weight = std::max(statistics_.max_weight, weight_);
  return std::nullopt;
}

void SimulatedG1::step(double t) {
  const double dt = t - t_;
  if (!(dt > 0.0)) return;
  t_ = t;
  previous_q_ = q_;
  const double alpha = std::min(1.0, dt / options_.tau);
  for (std::size_t m = kFirstUpperBodyMotor; m <= kLastUpperBodyMotor; ++m) {
    double target = hold_[m];
    if (command_ && command_->motor_cmd[m].mode == g1::kMotorEnabled) {
      target = weight_ * command_->motor_cmd[m].q + (1.0 - weight_) * hold_[m];
    }
    const robot::JointLimit& l = limit(m);
    double step = (target - q_[m]) * alpha;
    const double max_step = l.velocity * dt;
    if (std::abs(step) > max_step) {
      step = std::copysign(max_step, step);
      ++statistics_.speed_clamped;
    }
    double next = q_[m] + step;
    if (next < l.lower || next > l.upper) {
      next = std::clamp(next, l.lower, l.upper);
      ++statistics_.position_clamped;
    }
    dq_[m] = (next - q_[m]) / dt;
    q_[m] = next;
  }
}

void SimulatedG1::refuse_step(teleop::Arm arm) {
  ++statistics_.steps_refused[teleop::index_of(arm)];
  for (std::size_t j = 0; j < g1::kArmJointCount; ++j) {
    const std::size_t m = g1::arm_motor(arm, j);
    q_[m] = previous_q_[m];
    dq_[m] = 0.0;
  }
}

g1::LowState SimulatedG1::lowstate() const {
  g1::LowState state;
  state.mode_machine = mode_machine_;
  state.tick = static_cast<std::uint32_t>(std::llround((t_ - t0_) * 1e3));
  for (std::size_t m = 0; m < g1::kMotorCount; ++m) {
    g1::MotorState& motor = state.motor_state[m];
    motor.mode = g1::kMotorEnabled;
    motor.q = static_cast<float>(q_[m]);
    motor.dq = static_cast<float>(dq_[m]);
  }
  g1::seal(state);
  return state;
}

robot::ArmVector SimulatedG1::arm(teleop::Arm arm) const {
  robot::ArmVector q;
  for (std::size_t j = 0; j < g1::kArmJointCount; ++j) {
    q[static_cast<Eigen::Index>(j)] = q_[g1::arm_motor(arm, j)];
  }
  return q;
}

robot::WaistVector SimulatedG1::waist() const {
  return {q_[g1::kWaistFirstMotor], q_[g1::kWaistFirstMotor + 1], q_[g1::kWaistFirstMotor + 2]};
}

Eigen::Isometry3d SimulatedG1::pelvis_T_wrist(teleop::Arm arm) const {
  return model_.arm(arm).pelvis_T_wrist(waist(), this->arm(arm));
}

}  // namespace lapsurgie::sim
