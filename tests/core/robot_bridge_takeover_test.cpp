// G1BridgeController: nothing before rt/lowstate, a takeover that moves
// nothing, following servo_cp within the speed limits, and the release.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lapsurgie/math/rotations.hpp"
#include "robot_bridge_fixtures.hpp"

namespace lapsurgie::robot {
namespace {

using teleop::Arm;
using teleop::RobotOperatingState;
using test::BridgeRig;

TEST(G1BridgeTakeover, SendsNothingAndStaysDisabledUntilTheRobotSpeaks) {
  BridgeRig rig;
  for (int k = 0; k < 100; ++k) {
    const BridgeOutput& out = rig.cycle(/*deliver_state=*/false);
    EXPECT_FALSE(out.command);
    EXPECT_FALSE(out.measured_valid);
    EXPECT_EQ(out.phase, BridgePhase::waiting_for_robot);
    EXPECT_EQ(out.operating.state, RobotOperatingState::disabled);
    EXPECT_FALSE(out.operating.is_homed);
  }
}

TEST(G1BridgeTakeover, RampsTheWeightAtTheMeasuredQSoNothingMoves) {
  BridgeRig rig;
  const sim::MotorPositions before = rig.robot().q();
  const int cycles = rig.take_over();
  // 2 s at 500 Hz, give or take the first cycles.
  EXPECT_NEAR(cycles, static_cast<int>(rig.bridge().config().takeover_ramp * rig.bridge().config().rate_hz), 3);
  double weight = -1.0;
  for (const g1::LowCmd& command : rig.commands()) {
    EXPECT_EQ(command.crc, g1::compute_crc(command));
    EXPECT_EQ(command.mode_machine, g1::kModeMachineG1_29DofRev10);
    const double w = command.motor_cmd[g1::kWeightMotor].q;
    EXPECT_GE(w, weight) << "the weight only rises during the takeover";
    weight = w;
    for (std::size_t m = 12; m <= 28; ++m) {
      EXPECT_EQ(command.motor_cmd[m].mode, g1::kMotorEnabled);
      EXPECT_EQ(command.motor_cmd[m].q, static_cast<float>(before[m])) << "motor " << m;
      EXPECT_EQ(command.motor_cmd[m].dq, 0.0F);
    }
    for (std::size_t m = 0; m < 12; ++m) {
      EXPECT_EQ(command.motor_cmd[m].mode, 0) << "legs are not ours";
      EXPECT_EQ(command.motor_cmd[m].kp, 0.0F) << "legs are not ours";
      EXPECT_EQ(command.motor_cmd[m].q, static_cast<float>(before[m])) << "legs: the measured q";
    }
  }
  EXPECT_EQ(weight, 1.0);
  for (std::size_t m = 12; m <= 28; ++m) EXPECT_NEAR(rig.robot().q()[m], before[m], 1e-6) << "motor " << m;
  const BridgeOutput& out = rig.cycle();
  EXPECT_EQ(out.phase, BridgePhase::active);
  EXPECT_EQ(out.operating.state, RobotOperatingState::enabled);
  EXPECT_TRUE(out.operating.is_homed);
  EXPECT_TRUE(out.measured_valid);
  EXPECT_EQ(out.arms[0].cause, HoldCause::no_command);
}

TEST(G1BridgeTakeover, AJointTakenOverInsideTheIkMarginIsNeverJumpedToIt) {
  // The robot may stand with a joint 1.5° from its limit, inside the 3° the IK keeps free.
  const G1ArmChain& chain = G1Model::shipped().arm(Arm::left);
  IkOptions options;
  options.limit_margin = default_bridge_config().joint_limit_margin;
  const G1ArmIk ik(chain, options);
  ArmVector q = test::neutral_posture_arm(Arm::left);
  q[3] = chain.limits()[3].upper - math::deg_to_rad(1.5);
  const double dt = 0.002;
  const double step = ik.speed_limit().maxCoeff() * dt + 1e-12;
  // Where it is: it stays.
  IkResult held = ik.solve(chain.pelvis_T_wrist(WaistVector::Zero(), q), WaistVector::Zero(), q, dt);
  EXPECT_LE((held.q - q).cwiseAbs().maxCoeff(), step);
  EXPECT_LE(held.q[3], chain.limits()[3].upper);
  EXPECT_GE(held.q[3], q[3] - step) << "not pulled to the margin in one step";
  // A target that needs the elbow further in is followed, never out.
  ArmVector inwards = q;
  inwards[3] -= 0.2;
  const Eigen::Isometry3d target = chain.pelvis_T_wrist(WaistVector::Zero(), inwards);
  ArmVector last = q;
  for (int k = 0; k < 200; ++k) {
    const IkResult r = ik.solve(target, WaistVector::Zero(), last, dt);
    EXPECT_LE((r.q - last).cwiseAbs().maxCoeff(), step) << "cycle " << k;
    EXPECT_LE(r.q[3], q[3] + 1e-12) << "cycle " << k;
    last = r.q;
  }
  EXPECT_LT((chain.pelvis_T_wrist(WaistVector::Zero(), last).translation() - target.translation()).norm(), 1e-4);
}

TEST(G1BridgeTakeover, UsesTheShippedGainsPerJointGroup) {
  BridgeRig rig;
  rig.take_over();
  const g1::LowCmd& command = rig.commands().back();
  for (Arm arm : teleop::kArms) {
    for (std::size_t j = 0; j < 7; ++j) {
      const g1::MotorCmd& motor = command.motor_cmd[g1::arm_motor(arm, j)];
      EXPECT_EQ(motor.kp, j < 4 ? 80.0F : 40.0F) << "joint " << j;
      EXPECT_EQ(motor.kd, j < 4 ? 3.0F : 1.5F) << "joint " << j;
    }
  }
  EXPECT_EQ(command.motor_cmd[12].kp, 300.0F);
}

TEST(G1BridgeFollowing, ReachesAServoCpTargetWithoutExceedingTheJointSpeed) {
  BridgeRig rig;
  rig.take_over();
  const ArmVector start = rig.robot().arm(Arm::left);
  ArmVector goal = start;
  goal[3] += 0.15;  // elbow
  goal[0] -= 0.10;  // shoulder pitch
  const double step_limit = rig.bridge().ik(Arm::left).speed_limit().maxCoeff() * rig.period() + 1e-6;
  ArmVector previous = test::commanded(rig.commands().back(), Arm::left);
  // A smooth move of the target over 1 s, as a console sends it.
  const int n = 500;
  for (int k = 1; k <= n + 200; ++k) {
    const double s = std::min(1.0, static_cast<double>(k) / n);
    const ArmVector q = start + (goal - start) * (3 * s * s - 2 * s * s * s);
    rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, q));
    const BridgeOutput& out = rig.cycle();
    ASSERT_TRUE(out.arms[0].following) << "cycle " << k << ": " << out.arms[0].message;
    const ArmVector now = test::commanded(*out.command, Arm::left);
    EXPECT_LE((now - previous).cwiseAbs().maxCoeff(), step_limit) << "cycle " << k;
    previous = now;
  }
  const Eigen::Isometry3d reached = G1Model::shipped().arm(Arm::left).pelvis_T_wrist(WaistVector::Zero(), previous);
  const Eigen::Isometry3d wanted = G1Model::shipped().arm(Arm::left).pelvis_T_wrist(WaistVector::Zero(), goal);
  EXPECT_LT((reached.translation() - wanted.translation()).norm(), 1e-4);
  EXPECT_LT(math::rotation_distance(reached.linear(), wanted.linear()), 1e-3);
  // The right arm had no command: it held its takeover q all along.
  EXPECT_EQ(rig.bridge().output().arms[1].cause, HoldCause::no_command);
}

TEST(G1BridgeFollowing, ReportsTheMeasuredWristThroughTheMount) {
  BridgeRig rig;
  rig.take_over();
  const BridgeOutput& out = rig.cycle();
  ASSERT_TRUE(out.measured_valid);
  for (Arm arm : teleop::kArms) {
    const Eigen::Isometry3d expected = test::ee_target(rig.bridge(), arm, rig.robot().arm(arm));
    EXPECT_LT((out.base_T_ee_measured[teleop::index_of(arm)].translation() - expected.translation()).norm(), 1e-6);
  }
}

TEST(G1BridgeRelease, IsRefusedWhileAnArmFollowsAndRampsDownOverTwoSecondsOtherwise) {
  BridgeRig rig;
  rig.take_over();
  const Eigen::Isometry3d here = test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left));
  rig.send(Arm::left, here);
  ASSERT_TRUE(rig.cycle().arms[0].following);
  rig.bridge().request_release(rig.t());
  EXPECT_EQ(rig.bridge().statistics().release_refused, 1U);
  EXPECT_EQ(rig.cycle().phase, BridgePhase::active);
  // The console stops sending: the arm holds, the release is accepted.
  for (int k = 0; k < 50; ++k) rig.cycle();
  ASSERT_EQ(rig.bridge().output().arms[0].cause, HoldCause::stale_command);
  const ArmVector held = test::commanded(rig.commands().back(), Arm::left);
  rig.bridge().request_release(rig.t());
  const double started = rig.t();
  double weight = 1.0;
  int sent = 0;
  while (rig.cycle().phase != BridgePhase::released && sent < 5000) {
    const g1::LowCmd& command = rig.commands().back();
    EXPECT_LE(command.motor_cmd[g1::kWeightMotor].q, weight);
    weight = command.motor_cmd[g1::kWeightMotor].q;
    EXPECT_EQ(test::commanded(command, Arm::left), held) << "the held q while the weight goes down";
    EXPECT_EQ(rig.bridge().output().operating.state, RobotOperatingState::disabled);
    ++sent;
  }
  EXPECT_GE(rig.t() - started, 2.0 - 1e-9) << "never faster than 2 s";
  EXPECT_EQ(rig.commands().back().motor_cmd[g1::kWeightMotor].q, 0.0F) << "the last command says weight 0";
  const std::size_t count = rig.commands().size();
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(rig.cycle().command);
  EXPECT_EQ(rig.commands().size(), count) << "nothing after the release";
}

TEST(G1BridgeRelease, AShutdownReleasesEvenWhileFollowing) {
  BridgeRig rig;
  rig.take_over();
  rig.send(Arm::right, test::ee_target(rig.bridge(), Arm::right, rig.robot().arm(Arm::right)));
  ASSERT_TRUE(rig.cycle().arms[1].following);
  rig.bridge().request_release(rig.t(), /*force=*/true);
  EXPECT_EQ(rig.cycle().phase, BridgePhase::releasing);
}

TEST(G1BridgeRelease, TakesOverAgainOnRequest) {
  BridgeRig rig;
  rig.take_over();
  rig.bridge().request_release(rig.t(), true);
  while (rig.cycle().phase != BridgePhase::released) {
  }
  rig.bridge().request_takeover(rig.t());
  EXPECT_GT(rig.take_over(), 900);
}

}  // namespace
}  // namespace lapsurgie::robot
