// The simulated instrument (tip = the core forward map of the wrist, shaft
// through the port), the jaw servo, and an arm refusing a physically
// impossible pose.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/sim/jaw_servo.hpp"
#include "lapsurgie/sim/simulated_arm.hpp"
#include "lapsurgie/sim/simulated_instrument.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "teleop_pose_fixtures.hpp"

namespace lapsurgie::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using kinematics::shipped_profile;
using math::deg_to_rad;
using teleop::Arm;

Isometry3d neutral_wrist(Arm arm) {
  const TrainerBox& box = shipped_trainer_box();
  return *kinematics::InverseMap(shipped_profile())
              .solve(box.neutral_tip(arm), box.port(arm))
              .base_T_ee;
}

TEST(SimInstrument, TipIsTheForwardMapOfTheWrist) {
  auto engine = test::seeded_engine("SimInstrument.TipIsTheForwardMapOfTheWrist", 2024);
  const TrainerBox& box = shipped_trainer_box();
  const auto& profile = shipped_profile();
  for (Arm arm : teleop::kArms) {
    const SimulatedInstrument instrument(profile, box.port(arm));
    int valid = 0;
    for (int i = 0; i < 200; ++i) {
      Isometry3d wrist = neutral_wrist(arm);
      wrist.translation() += test::random_vector(engine, 0.04);
      wrist.linear() = test::rotation(test::random_unit(engine), 0.3) * wrist.linear();
      const auto simulated = instrument.at(wrist);
      const Isometry3d base_T_h1 = kinematics::handle_from_ee(profile, wrist);
      const kinematics::ForwardResult expected = kinematics::forward_map(profile, base_T_h1, box.port(arm));
      ASSERT_EQ(simulated.has_value(), expected.ok());
      if (!expected.ok()) continue;
      ++valid;
      const InstrumentPose& pose = simulated.value();
      EXPECT_TRUE(pose.base_T_tt.isApprox(expected.base_T_tt, 0.0));
      EXPECT_EQ(pose.theta1, expected.theta1);
      EXPECT_EQ(pose.theta2, expected.theta2);
      EXPECT_EQ(pose.insertion, expected.insertion);
      EXPECT_EQ(pose.within_limits, expected.within_limits);
      EXPECT_TRUE(pose.base_T_ee.isApprox(wrist, 0.0));
      EXPECT_TRUE(pose.base_T_h1.isApprox(base_T_h1, 0.0));
      // The shaft starts at handle 2 and runs through the port to the tip.
      const Vector3d s = pose.base_T_shaft.linear().col(0);
      EXPECT_TRUE(pose.base_T_shaft.translation().isApprox(expected.base_p_h2, 1e-15));
      EXPECT_NEAR(s.cross((box.port(arm) - expected.base_p_h2).normalized()).norm(), 0.0, 1e-12);
      EXPECT_TRUE((pose.base_T_shaft.translation() + profile.l1 * s)
                      .isApprox(pose.base_T_tt.translation(), 1e-12));
      EXPECT_NEAR((pose.base_T_tt.translation() - box.port(arm)).norm(), pose.insertion, 1e-12);
    }
    EXPECT_GT(valid, 150);
  }
}

TEST(SimInstrument, NeutralWristPutsTheTipAtTheNeutralTip) {
  const TrainerBox& box = shipped_trainer_box();
  for (Arm arm : teleop::kArms) {
    const SimulatedInstrument instrument(shipped_profile(), box.port(arm));
    const auto pose = instrument.at(neutral_wrist(arm));
    ASSERT_TRUE(pose) << pose.error().message;
    EXPECT_TRUE(test::same_pose(pose->base_T_tt, box.neutral_tip(arm), 1e-9));
    EXPECT_NEAR(pose->theta1, 0.0, 1e-9);
    EXPECT_NEAR(pose->theta2, 0.0, 1e-9);
    EXPECT_TRUE(pose->within_limits);
  }
}

TEST(SimInstrument, ImpossiblePosesSayWhy) {
  const TrainerBox& box = shipped_trainer_box();
  const SimulatedInstrument instrument(shipped_profile(), box.port(Arm::left));
  // Pulled back 0.3 m along the shaft: the tip would be outside the port.
  Isometry3d wrist = neutral_wrist(Arm::left);
  const auto pose = instrument.at(wrist);
  ASSERT_TRUE(pose);
  const Vector3d shaft = pose->base_T_shaft.linear().col(0);
  wrist.translation() -= 0.3 * shaft;
  const auto out = instrument.at(wrist);
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().message.rfind("unreachable: tip before the port", 0), 0u)
      << out.error().message;
  Isometry3d broken = neutral_wrist(Arm::left);
  broken.translation().x() = std::nan("");
  const auto nan = instrument.at(broken);
  ASSERT_FALSE(nan);
  EXPECT_EQ(nan.error().message.rfind("invalid: ", 0), 0u) << nan.error().message;
}

TEST(SimJawServo, MovesAtItsSpeedAndStopsAtTheTarget) {
  JawServo jaw(deg_to_rad(60.0), deg_to_rad(360.0));
  EXPECT_EQ(jaw.value(), 0.0);
  jaw.set_target(deg_to_rad(60.0));
  EXPECT_NEAR(jaw.step(0.1), deg_to_rad(36.0), 1e-12);
  EXPECT_NEAR(jaw.step(0.1), deg_to_rad(60.0), 1e-12);
  EXPECT_NEAR(jaw.step(0.1), deg_to_rad(60.0), 1e-12);
  jaw.set_target(deg_to_rad(90.0));  // clamped to jaw_max
  EXPECT_NEAR(jaw.step(1.0), deg_to_rad(60.0), 1e-12);
  jaw.set_target(0.0);
  EXPECT_NEAR(jaw.step(0.05), deg_to_rad(42.0), 1e-12);
  EXPECT_THROW(JawServo(1.0, 0.0), std::invalid_argument);
}

struct ArmFixture {
  ArmFixture() {
    auto created = SimulatedArm::create(Arm::left, shipped_profile(), box().port(Arm::left),
                                        box().neutral_tip(Arm::left), ArmOptions{}, 0.0);
    EXPECT_TRUE(created) << created.error().message;
    arm.emplace(std::move(created).value());
  }
  static const TrainerBox& box() { return shipped_trainer_box(); }
  ServoCpCommand servo(const Isometry3d& base_T_ee, double t) const {
    ServoCpCommand command;
    command.t = t;
    command.frame_id = "base";
    command.base_p_ee = base_T_ee.translation();
    const Eigen::Quaterniond q(base_T_ee.linear());
    command.q_xyzw = q.coeffs();  // Eigen stores x, y, z, w
    return command;
  }
  std::optional<SimulatedArm> arm;
  std::vector<teleop::Event> events;
};

TEST(SimArm, RefusesToMoveIntoAnImpossiblePoseAndReportsItOnce) {
  ArmFixture f;
  SimulatedArm& arm = *f.arm;
  const Vector3d shaft = arm.output().instrument.base_T_shaft.linear().col(0);
  Isometry3d out_of_port = neutral_wrist(Arm::left);
  out_of_port.translation() -= 0.3 * shaft;
  double t = 0.0;
  for (int k = 1; k <= 500; ++k) {
    t = k * 0.002;
    ASSERT_FALSE(arm.command(f.servo(out_of_port, t), f.events));
    arm.step(t, f.events);
    ASSERT_TRUE(arm.instrument().at(arm.output().instrument.base_T_ee)) << "always a valid chain";
  }
  const ArmOutput& out = arm.output();
  EXPECT_TRUE(out.blocked);
  EXPECT_GT(out.instrument.insertion, 0.0);
  EXPECT_LT(out.instrument.insertion, 0.01) << "it got as far as the chain allows";
  EXPECT_EQ(arm.statistics().blocked_episodes, 1u);
  EXPECT_GT(arm.statistics().blocked_steps, 100u);
  int impossible = 0;
  for (const auto& event : f.events) {
    if (event.name != arm_events::pose_impossible) continue;
    ++impossible;
    EXPECT_NE(event.message.find("left arm stopped"), std::string::npos) << event.message;
    EXPECT_NE(event.message.find("unreachable: tip before the port"), std::string::npos)
        << event.message;
  }
  EXPECT_EQ(impossible, 1);
  // Back to a possible target: it moves again and says so.
  f.events.clear();
  const Isometry3d home = neutral_wrist(Arm::left);
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_FALSE(arm.command(f.servo(home, t + k * 0.002), f.events));
    arm.step(t + k * 0.002, f.events);
  }
  EXPECT_FALSE(arm.output().blocked);
  EXPECT_TRUE(test::same_pose(arm.output().instrument.base_T_tt, f.box().neutral_tip(Arm::left), 1e-6));
  ASSERT_FALSE(f.events.empty());
  EXPECT_EQ(f.events.front().name, arm_events::pose_possible);
}

TEST(SimArm, RefusesJawOutsideItsRangeAndFollowsAtServoSpeed) {
  ArmFixture f;
  SimulatedArm& arm = *f.arm;
  const double jaw_max = shipped_profile().jaw_max;
  EXPECT_EQ(arm.command_jaw({0.0, 0.0, jaw_max + 0.01}, f.events)->rfind("jaw opening 1.057", 0), 0u);
  EXPECT_TRUE(arm.command_jaw({0.0, 0.0, -0.1}, f.events).has_value());
  EXPECT_EQ(*arm.command_jaw({0.0, 0.0, std::nan("")}, f.events), "jaw opening is not finite");
  EXPECT_EQ(arm.statistics().jaw_refused, 3u);
  EXPECT_EQ(arm.statistics().first_refusals.size(), 3u);
  EXPECT_EQ(arm.statistics().first_refusals[2],
            "jaw/servo_jp refused: left arm: jaw opening is not finite");
  arm.step(0.1, f.events);
  EXPECT_EQ(arm.output().jaw, 0.0) << "refused commands leave the jaw where it was";
  EXPECT_FALSE(arm.command_jaw({0.1, 0.0, jaw_max}, f.events).has_value());
  arm.step(0.2, f.events);
  EXPECT_NEAR(arm.output().jaw, deg_to_rad(36.0), 1e-12) << "360 deg/s";
  arm.step(0.4, f.events);
  EXPECT_NEAR(arm.output().jaw, jaw_max, 1e-15);
  EXPECT_EQ(arm.output().joint_positions()[3], arm.output().jaw);
  EXPECT_EQ(arm.statistics().jaw_received, 4u);
}

TEST(SimArm, RefusesAStartTipItCannotReach) {
  Isometry3d above = shipped_trainer_box().neutral_tip(Arm::left);
  above.translation().z() += 0.2;  // above the port: outside the box
  const auto created = SimulatedArm::create(Arm::left, shipped_profile(),
                                            shipped_trainer_box().port(Arm::left), above,
                                            ArmOptions{}, 0.0);
  ASSERT_FALSE(created);
  EXPECT_EQ(created.error().message.rfind("left arm: the start tip pose is not reachable", 0), 0u)
      << created.error().message;
}

}  // namespace
}  // namespace lapsurgie::sim
