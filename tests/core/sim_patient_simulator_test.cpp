// PatientSimulator: start at the neutral tips, follow a reachable target,
// refuse bad commands (NaN, non-unit quaternion, wrong frame) leaving the arm
// unchanged and saying why, the operating state, latency, joints and the
// scene snapshot.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "servo_command.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "teleop_pose_fixtures.hpp"

namespace lapsurgie::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using kinematics::shipped_profile;
using teleop::Arm;
using teleop::RobotOperatingState;

PatientSimulator make_simulator(SimulatorOptions options = {}) {
  auto created = PatientSimulator::create(shipped_trainer_box(), shipped_profile(), options, 0.0);
  EXPECT_TRUE(created) << created.error().message;
  return std::move(created).value();
}

using lapsurgie::test::servo_command;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SimPatientSimulator, StartsEnabledAtRestWithTheTipsAtTheNeutralTips) {
  PatientSimulator sim = make_simulator();
  EXPECT_EQ(sim.operating_state(), RobotOperatingState::enabled);
  for (Arm arm : teleop::kArms) {
    const ArmOutput& out = sim.output(arm);
    EXPECT_TRUE(test::same_pose(out.instrument.base_T_tt, shipped_trainer_box().neutral_tip(arm), 1e-9));
    EXPECT_NEAR(out.instrument.theta1, 0.0, 1e-9);
    EXPECT_NEAR(out.instrument.theta2, 0.0, 1e-9);
    EXPECT_EQ(out.jaw, 0.0);
    EXPECT_TRUE(out.holding);
    EXPECT_FALSE(out.blocked);
  }
  const Isometry3d before = sim.output(Arm::left).instrument.base_T_ee;
  for (int k = 1; k <= 100; ++k) sim.step(k * 0.002);
  EXPECT_TRUE(sim.output(Arm::left).instrument.base_T_ee.isApprox(before, 0.0));
  EXPECT_TRUE(sim.take_events().empty()) << "no timeout before the first command";
  SimulatorOptions bad;
  bad.arm.follower.tau = -1.0;
  const auto refused = PatientSimulator::create(shipped_trainer_box(), shipped_profile(), bad, 0.0);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "left arm: tau: must be a finite number >= 0 s (got -1)");
}

TEST(SimPatientSimulator, FollowsAReachableTargetSoTheTipArrives) {
  PatientSimulator sim = make_simulator();
  const TrainerBox& box = shipped_trainer_box();
  Isometry3d tip_target = box.neutral_tip(Arm::right);
  tip_target.translation() += Vector3d(0.01, -0.005, -0.02);
  tip_target.linear() = test::rotation(Vector3d::UnitX(), 0.2) * tip_target.linear();
  const auto solved = kinematics::InverseMap(shipped_profile()).solve(tip_target, box.port(Arm::right));
  ASSERT_EQ(solved.status, kinematics::Status::ok) << solved.error;
  for (int k = 1; k <= 500; ++k) {
    const double t = k * 0.002;
    ASSERT_FALSE(sim.submit_servo_cp(Arm::right, servo_command(*solved.base_T_ee, t)));
    sim.step(t);
  }
  const ArmOutput& out = sim.output(Arm::right);
  EXPECT_TRUE(test::same_pose(out.instrument.base_T_tt, tip_target, 1e-9));
  EXPECT_NEAR(out.instrument.theta1, solved.theta1, 1e-9);
  EXPECT_NEAR(out.instrument.theta2, solved.theta2, 1e-9);
  EXPECT_FALSE(out.holding);
  const ArmStatistics& stats = sim.statistics(Arm::right);
  EXPECT_EQ(stats.commands_received, 500u);
  EXPECT_EQ(stats.commands_refused, 0u);
  EXPECT_EQ(stats.tracking_position.count, 500u);
  EXPECT_GT(stats.tracking_position.max, 0.001) << "the lag trails the command at first";
  EXPECT_LT(stats.theta1.min, stats.theta1.max);
  // The left arm saw nothing and did not move.
  EXPECT_TRUE(test::same_pose(sim.output(Arm::left).instrument.base_T_tt,
                              box.neutral_tip(Arm::left), 1e-9));
}

TEST(SimPatientSimulator, RefusedCommandsLeaveTheArmUnchangedAndSayWhy) {
  PatientSimulator sim = make_simulator();
  const Isometry3d start = sim.output(Arm::left).instrument.base_T_ee;
  Isometry3d elsewhere = start;
  elsewhere.translation() += Vector3d(0.0, 0.0, -0.02);

  ServoCpCommand nan = servo_command(elsewhere, 0.001);
  nan.base_p_ee.y() = std::nan("");
  ServoCpCommand non_unit = servo_command(elsewhere, 0.002);
  non_unit.q_xyzw *= 1.01;
  ServoCpCommand wrong_frame = servo_command(elsewhere, 0.003);
  wrong_frame.frame_id = "world";
  ServoCpCommand nan_q = servo_command(elsewhere, 0.004);
  nan_q.q_xyzw.w() = std::nan("");

  EXPECT_EQ(sim.submit_servo_cp(Arm::left, nan), "position is not finite");
  EXPECT_TRUE(contains(*sim.submit_servo_cp(Arm::left, non_unit), "quaternion is not unit (|q| = 1.01"));
  EXPECT_EQ(sim.submit_servo_cp(Arm::left, wrong_frame), "servo_cp in frame \"world\", not \"base\"");
  EXPECT_EQ(sim.submit_servo_cp(Arm::left, nan_q), "quaternion is not finite");
  for (int k = 1; k <= 50; ++k) sim.step(k * 0.002);

  EXPECT_TRUE(sim.output(Arm::left).instrument.base_T_ee.isApprox(start, 0.0));
  EXPECT_TRUE(sim.output(Arm::left).holding);
  const ArmStatistics& stats = sim.statistics(Arm::left);
  EXPECT_EQ(stats.commands_received, 4u);
  EXPECT_EQ(stats.commands_refused, 4u);
  ASSERT_EQ(stats.first_refusals.size(), 4u);
  EXPECT_EQ(stats.first_refusals[0], "servo_cp refused: left arm: position is not finite");
  EXPECT_EQ(stats.first_refusals[2], "servo_cp refused: left arm: servo_cp in frame \"world\", not \"base\"");
  const auto events = sim.take_events();
  ASSERT_EQ(events.size(), 4u);
  for (const auto& event : events) {
    EXPECT_EQ(event.name, arm_events::command_refused);
    EXPECT_EQ(event.arm, Arm::left);
  }
  EXPECT_EQ(sim.statistics(Arm::right).commands_received, 0u);
}

// lapsurgie-sim --base-frame pelvis: servo_cp in "pelvis" is followed, one
// in "base" refused with both frames named.
TEST(SimPatientSimulator, TheBaseFrameIsTheConfiguredOne) {
  SimulatorOptions options;
  options.arm.base_frame = "pelvis";
  PatientSimulator sim = make_simulator(options);
  const Isometry3d start = sim.output(Arm::left).instrument.base_T_ee;
  Isometry3d elsewhere = start;
  elsewhere.translation() += Vector3d(0.0, 0.0, -0.005);
  ServoCpCommand in_base = servo_command(elsewhere, 0.001);  // frame "base"
  EXPECT_EQ(sim.submit_servo_cp(Arm::left, in_base), "servo_cp in frame \"base\", not \"pelvis\"");
  ServoCpCommand in_pelvis = servo_command(elsewhere, 0.002);
  in_pelvis.frame_id = "pelvis";
  EXPECT_EQ(sim.submit_servo_cp(Arm::left, in_pelvis), std::nullopt);
  for (int k = 2; k <= 20; ++k) sim.step(k * 0.002);
  EXPECT_FALSE(sim.output(Arm::left).holding);
  EXPECT_EQ(sim.statistics(Arm::left).commands_refused, 1u);
  options.arm.base_frame.clear();
  EXPECT_FALSE(PatientSimulator::create(shipped_trainer_box(), shipped_profile(), options, 0.0));
}

TEST(SimPatientSimulator, ManyRefusalsAreCountedButNotAllTold) {
  PatientSimulator sim = make_simulator();
  ServoCpCommand bad = servo_command(sim.output(Arm::right).instrument.base_T_ee, 0.0);
  bad.frame_id = "";
  for (int k = 0; k < 2500; ++k) sim.submit_servo_cp(Arm::right, bad);
  EXPECT_EQ(sim.statistics(Arm::right).commands_refused, 2500u);
  EXPECT_EQ(sim.statistics(Arm::right).first_refusals.size(), ArmStatistics::kKeptRefusals);
  EXPECT_EQ(sim.take_events().size(), ArmStatistics::kKeptRefusals + 2) << "then every 1000th";
}

TEST(SimPatientSimulator, DisabledRobotHoldsAndRefusesCommands) {
  SimulatorOptions options;
  options.start_disabled = true;
  PatientSimulator sim = make_simulator(options);
  EXPECT_EQ(sim.operating_state(), RobotOperatingState::disabled);
  Isometry3d target = sim.output(Arm::left).instrument.base_T_ee;
  target.translation().z() -= 0.01;
  EXPECT_EQ(sim.submit_servo_cp(Arm::left, servo_command(target, 0.001)),
            "robot DISABLED: servo_cp is not followed");
  EXPECT_EQ(sim.submit_jaw(Arm::left, {0.001, 0.0, 0.5}), "robot DISABLED: jaw/servo_jp is not followed");
  sim.step(0.01);
  EXPECT_EQ(sim.statistics(Arm::left).commands_refused, 1u);
  EXPECT_EQ(sim.statistics(Arm::left).jaw_refused, 1u);

  sim.set_operating_state(RobotOperatingState::enabled, 0.02);
  sim.take_events();
  EXPECT_FALSE(sim.submit_servo_cp(Arm::left, servo_command(target, 0.02)));
  sim.step(0.03);
  EXPECT_LT(sim.output(Arm::left).instrument.base_T_ee.translation().z(),
            target.translation().z() + 0.01);
  sim.set_operating_state(RobotOperatingState::disabled, 0.03);
  const Isometry3d stopped = sim.output(Arm::left).instrument.base_T_ee;
  sim.step(0.04);
  EXPECT_TRUE(sim.output(Arm::left).instrument.base_T_ee.isApprox(stopped, 0.0)) << "held at once";
  const auto events = sim.take_events();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().name, kOperatingStateEvent);
  EXPECT_EQ(events.back().message, "robot DISABLED");
  EXPECT_FALSE(events.back().arm.has_value());
}

TEST(SimPatientSimulator, RecordsServoLatencyFromTheHeaderStamp) {
  PatientSimulator sim = make_simulator();
  const Isometry3d here = sim.output(Arm::left).instrument.base_T_ee;
  for (int k = 1; k <= 100; ++k) {
    ServoCpCommand command = servo_command(here, k * 0.002);
    command.stamp = 1000.0 + k * 0.002;
    command.received_wall = command.stamp + (k <= 90 ? 0.0005 : 0.003);
    sim.submit_servo_cp(Arm::left, command);
  }
  const auto& latency = sim.statistics(Arm::left).servo_latency;
  EXPECT_EQ(latency.count(), 100u);
  EXPECT_NEAR(latency.quantile(0.5), 0.0005, 2e-6);
  EXPECT_NEAR(latency.quantile(0.99), 0.003, 2e-6);
  EXPECT_NEAR(latency.max(), 0.003, 1e-9);
  ServoCpCommand unstamped = servo_command(here, 0.3);
  sim.submit_servo_cp(Arm::left, unstamped);
  EXPECT_EQ(latency.count(), 100u) << "no stamp, no latency";
  ServoCpCommand republished = servo_command(here, 0.32);
  republished.stamp = 1000.1;  // a held command re-sent with its old stamp
  republished.received_wall = 1000.5;
  sim.submit_servo_cp(Arm::left, republished);
  EXPECT_EQ(latency.count(), 100u) << "an old stamp is not a new command's latency";
}

TEST(SimPatientSimulator, ReportsHowFarACommandAfterAHoldIsFromTheWrist) {
  PatientSimulator sim = make_simulator();
  const Isometry3d here = sim.output(Arm::left).instrument.base_T_ee;
  Isometry3d near = here;
  near.translation().z() -= 0.0002;
  ASSERT_FALSE(sim.submit_servo_cp(Arm::left, servo_command(near, 0.0)));
  EXPECT_NEAR(sim.statistics(Arm::left).max_resume_offset, 0.0002, 1e-12);
  Isometry3d far = here;
  far.translation().z() -= 0.004;
  ASSERT_FALSE(sim.submit_servo_cp(Arm::left, servo_command(far, 0.002)));
  EXPECT_NEAR(sim.statistics(Arm::left).max_resume_offset, 0.0002, 1e-12) << "following: not a resume";
  EXPECT_NEAR(sim.statistics(Arm::left).max_command_offset, 0.004, 1e-12);
  sim.step(0.2);  // no command for 198 ms: the arm holds
  const Isometry3d held = sim.output(Arm::left).instrument.base_T_ee;
  Isometry3d jump = held;
  jump.translation().x() += 0.01;
  ASSERT_FALSE(sim.submit_servo_cp(Arm::left, servo_command(jump, 0.2)));
  EXPECT_NEAR(sim.statistics(Arm::left).max_resume_offset, 0.01, 1e-9) << "a jump after a hold";
  // Each resume is kept with its time: the start (t 0) and the one after the hold.
  const auto& resumes = sim.statistics(Arm::left).first_resumes;
  ASSERT_EQ(resumes.size(), 2u);
  EXPECT_DOUBLE_EQ(resumes[0].t, 0.0);
  EXPECT_NEAR(resumes[0].offset, 0.0002, 1e-12);
  EXPECT_DOUBLE_EQ(resumes[1].t, 0.2);
  EXPECT_NEAR(resumes[1].offset, 0.01, 1e-9);
}

TEST(SimPatientSimulator, JointsAreTheChainCoordinates) {
  PatientSimulator sim = make_simulator();
  ASSERT_FALSE(sim.submit_jaw(Arm::right, {0.0, 0.0, 0.4}));
  sim.step(1.0);
  const ArmOutput& out = sim.output(Arm::right);
  const auto joints = out.joint_positions();
  EXPECT_STREQ(kJointNames[0], "theta1");
  EXPECT_STREQ(kJointNames[1], "theta2");
  EXPECT_STREQ(kJointNames[2], "insertion");
  EXPECT_STREQ(kJointNames[3], "jaw");
  EXPECT_EQ(joints[0], out.instrument.theta1);
  EXPECT_EQ(joints[1], out.instrument.theta2);
  EXPECT_EQ(joints[2], out.instrument.insertion);
  EXPECT_NEAR(joints[3], 0.4, 1e-15);
}

TEST(SimPatientSimulator, SceneSnapshotShowsBothInstrumentsInTheBox) {
  PatientSimulator sim = make_simulator();
  sim.step(0.5);
  const SceneSnapshot scene = sim.scene();
  EXPECT_EQ(scene.t, 0.5);
  ASSERT_TRUE(scene.box);
  EXPECT_EQ(scene.box.get(), &sim.trainer_box()) << "shared, not copied";
  EXPECT_EQ(scene.box->pegs.size(), 4u);
  EXPECT_EQ(scene.operating_state, RobotOperatingState::enabled);
  for (Arm arm : teleop::kArms) {
    const ArmScene& a = scene.arm(arm);
    EXPECT_TRUE(a.base_T_tt.isApprox(sim.output(arm).instrument.base_T_tt, 0.0));
    EXPECT_EQ(a.base_p_rcm, shipped_trainer_box().port(arm));
    EXPECT_EQ(a.shaft_length, shipped_profile().l1);
    EXPECT_TRUE((a.base_T_shaft * Vector3d(a.shaft_length, 0.0, 0.0)).isApprox(a.base_T_tt.translation(), 1e-12));
    EXPECT_GT(a.base_T_tt.translation().z(), scene.box->floor_z()) << "tip above the floor";
  }
}

TEST(SimSceneMailbox, HandsTheNewestSnapshotToAnotherThread) {
  PatientSimulator sim = make_simulator();
  SceneMailbox mailbox;
  EXPECT_FALSE(mailbox.latest().has_value());
  std::thread writer([&] {
    for (int k = 1; k <= 200; ++k) {
      sim.step(k * 0.002);
      mailbox.offer(sim.scene());
    }
  });
  for (int i = 0; i < 50; ++i) {
    if (auto seen = mailbox.latest()) EXPECT_TRUE(seen->box);
  }
  writer.join();
  // Uncontended now, so this offer is stored.
  EXPECT_TRUE(mailbox.offer(sim.scene()));
  ASSERT_TRUE(mailbox.latest().has_value());
  EXPECT_DOUBLE_EQ(mailbox.latest()->t, 0.4);
}

}  // namespace
}  // namespace lapsurgie::sim
