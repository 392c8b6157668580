// The simulated G1: rt/arm_sdk checked (a bad CRC is ignored), blended with
// its own posture by the weight, joints within the URDF's limits and speeds,
// rt/lowstate sealed; with the instruments, the hold posture puts the tips at
// the trainer box's neutral tips.
#include <gtest/gtest.h>

#include <cmath>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/g1_patient_simulator.hpp"
#include "lapsurgie/sim/simulated_g1.hpp"
#include "robot_bridge_fixtures.hpp"

namespace lapsurgie::sim {
namespace {

namespace g1 = robot::g1;
using teleop::Arm;

SimulatedG1 make_robot() {
  auto created = SimulatedG1::create(robot::G1Model::shipped(), test::neutral_posture(), {}, 0.0);
  EXPECT_TRUE(created) << created.error().message;
  return std::move(created).value();
}

g1::LowCmd command_to(const MotorPositions& q, float weight) {
  g1::LowCmd command;
  for (std::size_t m = 12; m <= 28; ++m) {
    command.motor_cmd[m].mode = g1::kMotorEnabled;
    command.motor_cmd[m].q = static_cast<float>(q[m]);
  }
  command.motor_cmd[g1::kWeightMotor].q = weight;
  g1::seal(command);
  return command;
}

TEST(SimG1, PublishesASealedLowStateOfItsVariant) {
  const SimulatedG1 robot = make_robot();
  const g1::LowState state = robot.lowstate();
  EXPECT_EQ(state.crc, g1::compute_crc(state));
  EXPECT_EQ(state.mode_machine, 5);
  EXPECT_FALSE(g1::lowstate_problem(state, 5, "g1_29dof_rev_1_0"));
  EXPECT_FLOAT_EQ(state.motor_state[g1::arm_motor(Arm::left, 3)].q,
                  static_cast<float>(test::neutral_posture()[g1::arm_motor(Arm::left, 3)]));
}

TEST(SimG1, IgnoresACommandWithABadCrcAndCountsIt) {
  SimulatedG1 robot = make_robot();
  MotorPositions target = test::neutral_posture();
  target[g1::arm_motor(Arm::left, 0)] += 0.3;
  g1::LowCmd command = command_to(target, 1.0F);
  command.crc ^= 0x80U;
  EXPECT_TRUE(robot.command(command, 0.0));
  for (int k = 1; k <= 100; ++k) robot.step(k * 0.002);
  EXPECT_EQ(robot.q(), test::neutral_posture());
  EXPECT_EQ(robot.statistics().commands_crc_failed, 1U);
}

TEST(SimG1, BlendsByTheWeightAndStaysWithinTheUrdfLimitsAndSpeeds) {
  SimulatedG1 robot = make_robot();
  const std::size_t m = g1::arm_motor(Arm::left, 3);  // elbow
  const robot::JointLimit& elbow = robot::G1Model::shipped().arm(Arm::left).limits()[3];
  MotorPositions target = test::neutral_posture();
  target[m] = elbow.upper + 1.0;  // beyond the limit
  ASSERT_FALSE(robot.command(command_to(target, 0.5F), 0.0));
  double previous = robot.q()[m];
  for (int k = 1; k <= 2000; ++k) {
    robot.step(k * 0.002);
    EXPECT_LE(std::abs(robot.q()[m] - previous), elbow.velocity * 0.002 + 1e-12);
    EXPECT_LE(robot.q()[m], elbow.upper);
    previous = robot.q()[m];
  }
  // Half way between its own posture and the command, at most the limit.
  const double blended = 0.5 * target[m] + 0.5 * test::neutral_posture()[m];
  EXPECT_NEAR(robot.q()[m], std::min(blended, elbow.upper), 1e-3);
}

TEST(SimG1, HoldsTheInstrumentsAtTheNeutralTipsUntilCommanded) {
  auto created = G1PatientSimulator::create(shipped_trainer_box(), kinematics::shipped_profile(),
                                            robot::G1Model::shipped(), robot::default_bridge_config(), {}, {}, 0.0);
  ASSERT_TRUE(created) << created.error().message;
  G1PatientSimulator sim = std::move(created).value();
  for (int k = 1; k <= 200; ++k) sim.step(k * 0.002);
  for (Arm arm : teleop::kArms) {
    const Eigen::Isometry3d& tip = sim.patient().output(arm).instrument.base_T_tt;
    EXPECT_LT((tip.translation() - shipped_trainer_box().neutral_tip(arm).translation()).norm(), 1e-4);
    EXPECT_NEAR(sim.patient().output(arm).instrument.theta1, 0.0, 1e-3);
  }
}

}  // namespace
}  // namespace lapsurgie::sim
