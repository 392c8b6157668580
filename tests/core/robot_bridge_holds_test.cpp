// G1BridgeController holds (weight 1, the last safe q) on every fault and
// resumes only from where the arm is: stale servo_cp, stale or bad
// rt/lowstate, a mode_machine of another variant, invalid and far targets,
// unreachable targets, a joint at its limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "lapsurgie/math/rotations.hpp"
#include "robot_bridge_fixtures.hpp"

namespace lapsurgie::robot {
namespace {

using teleop::Arm;
using teleop::RobotOperatingState;
using test::BridgeRig;

/// A rig whose left arm follows a target at its own pose.
BridgeRig following_rig(G1BridgeConfig config = default_bridge_config()) {
  BridgeRig rig(config);
  rig.take_over();
  rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)));
  EXPECT_TRUE(rig.cycle().arms[0].following);
  return rig;
}

/// Every command from `from` on carries the same left-arm q and weight 1.
void expect_held(BridgeRig& rig, std::size_t from) {
  ASSERT_LT(from, rig.commands().size());
  const ArmVector held = test::commanded(rig.commands()[from], Arm::left);
  for (std::size_t k = from; k < rig.commands().size(); ++k) {
    EXPECT_EQ(test::commanded(rig.commands()[k], Arm::left), held) << "command " << k;
    EXPECT_EQ(rig.commands()[k].motor_cmd[g1::kWeightMotor].q, 1.0F) << "holds never lower the weight";
  }
}

TEST(G1BridgeHolds, AStaleServoCpHoldsWithoutAFault) {
  BridgeRig rig = following_rig();
  const std::size_t from = rig.commands().size();
  for (int k = 0; k < 100; ++k) rig.cycle();
  EXPECT_EQ(rig.bridge().output().arms[0].cause, HoldCause::stale_command);
  EXPECT_EQ(rig.bridge().output().operating.state, RobotOperatingState::enabled);
  expect_held(rig, from);
}

TEST(G1BridgeHolds, AStaleLowStateHoldsBothArmsAndIsAFault) {
  BridgeRig rig = following_rig();
  const std::size_t from = rig.commands().size();
  for (int k = 0; k < 50; ++k) {
    rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)));
    rig.cycle(/*deliver_state=*/false);
  }
  const BridgeOutput& out = rig.bridge().output();
  EXPECT_EQ(out.arms[0].cause, HoldCause::lowstate_stale);
  EXPECT_EQ(out.arms[1].cause, HoldCause::lowstate_stale);
  EXPECT_EQ(out.operating.state, RobotOperatingState::fault);
  EXPECT_FALSE(out.measured_valid) << "no measured state from a robot we cannot see";
  EXPECT_TRUE(out.command) << "the hold command keeps going out";
  expect_held(rig, from);
  // The robot speaks again: the arm follows again, from where it is.
  rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)));
  EXPECT_TRUE(rig.cycle().arms[0].following);
  EXPECT_EQ(rig.bridge().output().operating.state, RobotOperatingState::enabled);
}

TEST(G1BridgeHolds, ABadCrcHoldsAtOnceAndIsCounted) {
  BridgeRig rig = following_rig();
  const std::size_t from = rig.commands().size();
  rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)));
  const BridgeOutput& out = rig.cycle(true, /*corrupt=*/true);
  EXPECT_EQ(out.arms[0].cause, HoldCause::lowstate_invalid);
  EXPECT_EQ(out.operating.state, RobotOperatingState::fault);
  EXPECT_EQ(rig.bridge().statistics().lowstate_crc_failures, 1U);
  EXPECT_NE(out.arms[0].message.find("CRC"), std::string::npos) << out.arms[0].message;
  expect_held(rig, from);
}

TEST(G1BridgeHolds, ARobotOfAnotherVariantIsNeverTakenOver) {
  BridgeRig rig;
  for (int k = 0; k < 100; ++k) {
    g1::LowState state = rig.robot().lowstate();
    state.mode_machine = 4;
    g1::seal(state);
    rig.bridge().on_lowstate(state, k * rig.period());
    EXPECT_FALSE(rig.bridge().step(k * rig.period()).command);
  }
  const std::string& problem = rig.bridge().statistics().last_lowstate_problem;
  EXPECT_NE(problem.find("mode_machine 4"), std::string::npos) << problem;
  EXPECT_NE(problem.find("g1_29dof_rev_1_0"), std::string::npos) << problem;
}

TEST(G1BridgeHolds, InvalidTargetsHold) {
  for (int variant = 0; variant < 3; ++variant) {
    BridgeRig rig = following_rig();
    const std::size_t from = rig.commands().size();
    ServoTarget target = test::servo(test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)), rig.t());
    if (variant == 0) target.base_p_ee.x() = std::numeric_limits<double>::quiet_NaN();
    if (variant == 1) target.q_xyzw *= 1.01;
    if (variant == 2) target.frame_id = "pelvis";
    rig.bridge().on_servo_cp(Arm::left, target);
    EXPECT_EQ(rig.cycle().arms[0].cause, HoldCause::invalid_command) << "variant " << variant;
    EXPECT_EQ(rig.bridge().output().operating.state, RobotOperatingState::fault);
    expect_held(rig, from);
  }
}

// base_frame "pelvis" (the console's dds.base_frame): servo_cp in "pelvis"
// is followed, one in "base" holds with both frames named.
TEST(G1BridgeHolds, TheBaseFrameIsTheConfiguredOne) {
  G1BridgeConfig config = default_bridge_config();
  config.base_frame = "pelvis";
  BridgeRig rig(config);
  rig.take_over();
  ServoTarget target = test::servo(test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)), rig.t());
  target.frame_id = "pelvis";
  rig.bridge().on_servo_cp(Arm::left, target);
  EXPECT_TRUE(rig.cycle().arms[0].following);
  const std::size_t from = rig.commands().size();
  target.frame_id = "base";
  target.t = rig.t();
  rig.bridge().on_servo_cp(Arm::left, target);
  EXPECT_EQ(rig.cycle().arms[0].cause, HoldCause::invalid_command);
  EXPECT_EQ(rig.bridge().output().arms[0].message, "servo_cp in frame \"base\", not \"pelvis\"");
  expect_held(rig, from - 1);
}

TEST(G1BridgeHolds, AFarTargetHoldsUntilTheConsoleReanchorsAtTheArm) {
  BridgeRig rig = following_rig();
  const std::size_t from = rig.commands().size();
  Eigen::Isometry3d far = test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left));
  far.translation().z() += 0.05;  // 50 mm: a restarted console, a jump
  for (int k = 0; k < 20; ++k) {
    rig.send(Arm::left, far);
    EXPECT_EQ(rig.cycle().arms[0].cause, HoldCause::target_jump);
  }
  expect_held(rig, from);
  rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)));
  EXPECT_TRUE(rig.cycle().arms[0].following);
}

TEST(G1BridgeHolds, AnUnreachableTargetHoldsWithTheIkStatus) {
  G1BridgeConfig config = default_bridge_config();
  config.max_target_offset = 2.0;  // let the target through to the IK
  config.max_target_rotation = 3.2;
  BridgeRig rig = following_rig(config);
  const std::size_t from = rig.commands().size();
  Eigen::Isometry3d beyond = test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left));
  beyond.translation().x() += 0.8;  // far beyond an arm of 0.4 m
  rig.send(Arm::left, beyond);
  const BridgeOutput& out = rig.cycle();
  EXPECT_TRUE(out.arms[0].cause == HoldCause::ik_unreachable || out.arms[0].cause == HoldCause::ik_limited)
      << to_string(out.arms[0].cause);
  EXPECT_EQ(out.operating.state, RobotOperatingState::fault);
  EXPECT_TRUE(out.arms[0].ik_solved);
  EXPECT_GT(out.arms[0].position_error, 0.1);
  expect_held(rig, from);
}

TEST(G1BridgeHolds, ReachingOutTheElbowStopsAtItsSoftLimitShortOfTheStraightArm) {
  BridgeRig rig = following_rig();
  const double soft = default_bridge_config().soft_upper[3];
  const Eigen::Isometry3d start = test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left));
  double highest = -10.0;
  // The target moves forward 0.3 m in 3 s (100 mm/s), far beyond the arm's reach.
  for (int k = 1; k <= 1500; ++k) {
    Eigen::Isometry3d target = start;
    target.translation().x() += 0.3 * k / 1500.0;
    rig.send(Arm::left, target);
    rig.cycle();
    highest = std::max(highest, test::commanded(rig.commands().back(), Arm::left)[3]);
  }
  EXPECT_LE(highest, soft + 1e-9) << "the elbow went past its soft limit towards straight";
  EXPECT_GT(highest, soft - math::deg_to_rad(10.0)) << "the arm reached out to the soft limit first";
  const HoldCause cause = rig.bridge().output().arms[0].cause;
  EXPECT_TRUE(cause == HoldCause::ik_limited || cause == HoldCause::ik_unreachable || cause == HoldCause::target_jump)
      << to_string(cause);
}

TEST(G1BridgeHolds, AMeasuredJointAtItsLimitHolds) {
  BridgeRig rig = following_rig();
  const std::size_t from = rig.commands().size();
  const JointLimit& elbow = G1Model::shipped().arm(Arm::left).limits()[3];
  g1::LowState state = rig.robot().lowstate();
  state.motor_state[g1::arm_motor(Arm::left, 3)].q = static_cast<float>(elbow.upper - 0.001);
  g1::seal(state);
  rig.send(Arm::left, test::ee_target(rig.bridge(), Arm::left, rig.robot().arm(Arm::left)));
  rig.bridge().on_lowstate(state, rig.t() + rig.period() / 2);
  rig.bridge().step(rig.t() + rig.period());
  const BridgeOutput& out = rig.bridge().output();
  EXPECT_EQ(out.arms[0].cause, HoldCause::joint_at_limit);
  EXPECT_NE(out.arms[0].message.find("left_elbow_joint"), std::string::npos) << out.arms[0].message;
  EXPECT_EQ(out.operating.state, RobotOperatingState::fault);
  ASSERT_TRUE(out.command);
  EXPECT_EQ(test::commanded(*out.command, Arm::left), test::commanded(rig.commands()[from - 1], Arm::left));
}

TEST(G1BridgeHolds, EachHoldIsAnEventAndCountedByCause) {
  BridgeRig rig = following_rig();
  for (int k = 0; k < 60; ++k) rig.cycle();
  bool said = false;
  for (const teleop::Event& event : rig.bridge().take_events()) {
    if (event.name == "hold_stale_command") said = event.message.find("left arm holds") != std::string::npos;
  }
  EXPECT_TRUE(said);
  const auto& stats = rig.bridge().statistics().arms[0];
  EXPECT_EQ(stats.hold_episodes[static_cast<std::size_t>(HoldCause::stale_command)], 1U);
  EXPECT_GT(stats.hold_cycles[static_cast<std::size_t>(HoldCause::stale_command)], 30U);
}

}  // namespace
}  // namespace lapsurgie::robot
