#pragma once
// A closed loop for the bridge's tests: G1BridgeController ↔ SimulatedG1 on
// one clock, no DDS, stepped at the bridge's rate. The robot's own hold
// posture is the shipped placement's neutral posture (instruments at the
// trainer box's neutral tips).

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "lapsurgie/robot/g1_bridge_controller.hpp"
#include "lapsurgie/sim/g1_patient_simulator.hpp"
#include "lapsurgie/sim/simulated_g1.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"

namespace lapsurgie::test {

inline sim::MotorPositions neutral_posture() {
  static const sim::MotorPositions posture = [] {
    auto created = sim::G1PatientSimulator::create(sim::shipped_trainer_box(), kinematics::shipped_profile(),
                                                   robot::G1Model::shipped(), robot::default_bridge_config(), {},
                                                   {}, 0.0);
    EXPECT_TRUE(created) << created.error().message;
    return created.value().hold_posture();
  }();
  return posture;
}

/// One arm's joints of the neutral posture.
inline robot::ArmVector neutral_posture_arm(teleop::Arm arm) {
  robot::ArmVector q;
  for (std::size_t j = 0; j < 7; ++j) q[static_cast<Eigen::Index>(j)] = neutral_posture()[robot::g1::arm_motor(arm, j)];
  return q;
}

/// The console's ee target that puts an arm's wrist where joints `q` put it.
inline Eigen::Isometry3d ee_target(const robot::G1BridgeController& bridge, teleop::Arm arm,
                                   const robot::ArmVector& q) {
  const Eigen::Isometry3d pelvis_T_wrist =
      robot::G1Model::shipped().arm(arm).pelvis_T_wrist(robot::WaistVector::Zero(), q);
  return bridge.base_T_ee(arm, pelvis_T_wrist);
}

inline robot::ServoTarget servo(const Eigen::Isometry3d& base_T_ee, double t) {
  robot::ServoTarget target;
  target.t = t;
  target.frame_id = "base";
  target.base_p_ee = base_T_ee.translation();
  target.q_xyzw = Eigen::Quaterniond(base_T_ee.linear()).coeffs();
  return target;
}

class BridgeRig {
 public:
  explicit BridgeRig(robot::G1BridgeConfig config = robot::default_bridge_config())
      : bridge_(make_bridge(config)), robot_(make_robot()) {}

  static robot::G1BridgeController make_bridge(const robot::G1BridgeConfig& config) {
    auto created = robot::G1BridgeController::create(config, robot::G1Model::shipped());
    EXPECT_TRUE(created) << created.error().message;
    return std::move(created).value();
  }
  static sim::SimulatedG1 make_robot() {
    auto created = sim::SimulatedG1::create(robot::G1Model::shipped(), neutral_posture(), {}, 0.0);
    EXPECT_TRUE(created) << created.error().message;
    return std::move(created).value();
  }

  /// One cycle: the robot's state reaches the bridge (unless `deliver_state`
  /// is false, or `corrupt` flips its CRC), the bridge decides, its command
  /// reaches the robot, the robot moves.
  const robot::BridgeOutput& cycle(bool deliver_state = true, bool corrupt = false) {
    t_ += period();
    robot_.step(t_);
    if (deliver_state) {
      robot::g1::LowState state = robot_.lowstate();
      if (corrupt) state.crc ^= 1U;
      bridge_.on_lowstate(state, t_);
    }
    const robot::BridgeOutput& out = bridge_.step(t_);
    if (out.command) {
      commands_.push_back(*out.command);
      robot_.command(*out.command, t_);
    }
    return out;
  }
  /// Cycles until the arms are taken over (or a limit); returns the cycles run.
  int take_over(int max_cycles = 5000) {
    for (int k = 0; k < max_cycles; ++k) {
      if (cycle().phase == robot::BridgePhase::active) return k + 1;
    }
    ADD_FAILURE() << "no takeover in " << max_cycles << " cycles";
    return max_cycles;
  }
  void send(teleop::Arm arm, const Eigen::Isometry3d& base_T_ee) { bridge_.on_servo_cp(arm, servo(base_T_ee, t_)); }

  [[nodiscard]] double period() const { return 1.0 / bridge_.config().rate_hz; }
  [[nodiscard]] double t() const { return t_; }
  robot::G1BridgeController& bridge() { return bridge_; }
  sim::SimulatedG1& robot() { return robot_; }
  std::vector<robot::g1::LowCmd>& commands() { return commands_; }

 private:
  robot::G1BridgeController bridge_;
  sim::SimulatedG1 robot_;
  std::vector<robot::g1::LowCmd> commands_;
  double t_ = 0.0;
};

/// The arm's joints as a command carries them.
inline robot::ArmVector commanded(const robot::g1::LowCmd& command, teleop::Arm arm) {
  robot::ArmVector q;
  for (std::size_t j = 0; j < 7; ++j) q[static_cast<Eigen::Index>(j)] = command.motor_cmd[robot::g1::arm_motor(arm, j)].q;
  return q;
}

}  // namespace lapsurgie::test
