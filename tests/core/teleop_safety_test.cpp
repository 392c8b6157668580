// The supervisor's checks around the master and the inverse map (docs/teleop.md
// "Supervisor"): the surgeon blind (video_lost), the robot elsewhere (engage
// agreement, tracking_error), the master's stamps and gripper, a robot not
// homed or busy, an expired calibration mid-procedure, a request that waits
// too long, failures outside the cycle, and the last stage's wrist step limit.
// Each of these failed (or did not compile) before the checks existed.

#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lapsurgie/teleop/supervisor.hpp"
#include "teleop_supervisor_fixtures.hpp"

namespace {

using lapsurgie::kinematics::Status;
using namespace lapsurgie::teleop;
using lapsurgie::test::Bench;
using lapsurgie::test::has_event;
using lapsurgie::test::kDt;
using lapsurgie::test::kGood;
using lapsurgie::test::kNaN;
using lapsurgie::test::pose_at;
using lapsurgie::test::solved;

constexpr double kHold = 0.25;  // s, the shipped video.hold_after_ms

/// A bench whose video is supervised and presented every cycle until told.
struct VideoBench : Bench {
  bool presenting = true;
  VideoBench() { sup.set_video_supervision(kHold); }
  CycleEdges cycle() {
    if (presenting) sup.note_frame_presented(t + kDt);
    return step();
  }
};

bool has_message_containing(const std::vector<Event>& events, std::string_view name, std::string_view text) {
  for (const Event& e : events) {
    if (e.name == name && e.message.find(text) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(TeleopSafety, VideoLostWhileEngagedHoldsLatchesAndNeedsThePictureBackToAcknowledge) {
  VideoBench b;
  b.cycle();
  b.sup.request_engage(Arm::left, true);
  b.cycle();
  ASSERT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  EXPECT_TRUE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  b.presenting = false;  // the picture freezes
  int held_cycles = 0;
  while (b.sup.state(Arm::left) == ArmState::engaged && held_cycles < 1000) {
    b.cycle();
    b.decide(Arm::left, solved(Status::ok, kGood));
    ++held_cycles;
  }
  EXPECT_NEAR(held_cycles * kDt, kHold, 2 * kDt);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  EXPECT_TRUE(has_event(b.take(), "video_lost", Arm::left));
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  b.sup.acknowledge();
  b.cycle();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault) << "the picture is not back";
  EXPECT_TRUE(has_event(b.take(), transition_events::acknowledge_refused, Arm::left));
  b.presenting = true;
  b.cycle();
  b.sup.acknowledge();
  b.cycle();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
}

TEST(TeleopSafety, EngageWaitsForAPictureAndSaysSo) {
  VideoBench b;
  b.presenting = false;
  b.sup.request_engage(Arm::right, true);
  b.cycle();
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::ready);
  EXPECT_TRUE(has_message_containing(b.take(), transition_events::engage_waiting, "no picture"));
  b.presenting = true;
  b.cycle();
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::engaged);
}

TEST(TeleopSafety, WithoutVideoSupervisionNoPictureIsNeeded) {
  Bench b;  // video supervision off (the console says so: --video none)
  EXPECT_FALSE(b.sup.video_supervised());
  b.engage(Arm::left);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSafety, EngageRequiresTheMeasuredWristWhereItWasLastSent) {
  Bench b;
  b.engage(Arm::left);
  ASSERT_TRUE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  b.sup.request_engage(Arm::left, false);
  b.step();
  b.measured[0] = pose_at(kGood.translation() + Eigen::Vector3d(0.0, 0.02, 0.0));  // pushed 2 cm
  b.engage(Arm::left);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_TRUE(has_message_containing(b.take(), transition_events::engage_waiting, "from the last command"));
  b.measured[0] = kGood;  // back where it was sent
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSafety, ARobotThatFaultedIsJudgedAsOnAFirstEngage) {
  // A bridge that refused the last command (a target jump) reports FAULT:
  // where that command was is no evidence of where the robot should be.
  Bench b;
  b.engage(Arm::left);
  ASSERT_TRUE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  b.measured[0] = pose_at(kGood.translation() + Eigen::Vector3d(0.0, 0.014, 0.0));
  b.sup.set_robot_operating_state(RobotOperatingState::fault);
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::disabled);
  b.sup.set_robot_operating_state(RobotOperatingState::enabled);
  b.step();
  b.engage(Arm::left);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSafety, FirstEngageNeedsTheCallersGeometryVerdict) {
  Bench b;
  b.sup.set_engage_geometry_problem(Arm::left, "measured wrist puts the tip outside the port");
  b.engage(Arm::left);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_TRUE(has_message_containing(b.take(), transition_events::engage_waiting, "outside the port"));
  b.sup.set_engage_geometry_problem(Arm::left, {});
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);

}

TEST(TeleopSafety, ARobotThatDoesNotFollowItsCommandLatchesTrackingError) {
  Bench b;
  b.engage(Arm::left);
  b.decide(Arm::left, solved(Status::ok, kGood));
  const LimitsConfig& limits = b.sup.limits();
  // Stuck: each cycle the command moves on, the robot reports where it was.
  Eigen::Isometry3d target = kGood;
  int cycles = 0;
  while (b.sup.state(Arm::left) == ArmState::engaged && cycles < 2000) {
    b.measured[0] = kGood;
    target.translation().x() += 0.0015;  // 0.75 m/s, under the step limit
    b.step();
    b.sup.decide(Arm::left, solved(Status::ok, target), false, b.t);
    b.collect();
    ++cycles;
  }
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  const std::vector<Event> events = b.take();
  EXPECT_TRUE(has_event(events, "tracking_error", Arm::left));
  // Latched no earlier than the threshold was crossed plus the window.
  EXPECT_GT(cycles * kDt, limits.tracking_error_position / 0.75 + limits.tracking_error_window);
  b.sup.acknowledge();  // nothing commanded now: the cause has cleared
  b.step();
  EXPECT_NE(b.sup.state(Arm::left), ArmState::fault);
}

TEST(TeleopSafety, TheLastStageClampsEveryPublishedWristStep) {
  Bench b;
  b.engage(Arm::left);
  b.decide(Arm::left, solved(Status::ok, kGood));
  b.step();
  const Eigen::Isometry3d leap = pose_at(kGood.translation() + Eigen::Vector3d(0.05, 0, 0));
  const PublishDecision d = b.decide(Arm::left, solved(Status::ok, leap));
  ASSERT_TRUE(d.publish);
  EXPECT_TRUE(d.step_clamped);
  const double step = (d.base_T_ee.translation() - kGood.translation()).norm();
  EXPECT_NEAR(step, b.sup.limits().wrist_step_speed * kDt, 1e-12);
  EXPECT_TRUE(has_event(b.take(), "command_step_clamped", Arm::left));
  Eigen::Isometry3d turned = d.base_T_ee;
  turned.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.step();
  const PublishDecision r = b.decide(Arm::left, solved(Status::ok, turned));
  EXPECT_TRUE(r.step_clamped);
  EXPECT_NEAR(Eigen::Quaterniond(r.base_T_ee.linear()).angularDistance(Eigen::Quaterniond(d.base_T_ee.linear())),
              b.sup.limits().wrist_step_angular_speed * kDt, 1e-9);
}

TEST(TeleopSafety, MasterStampsFromTheFutureFaultBackwardsAndRepeatedAreIgnored) {
  Bench b;
  b.engage(Arm::left);
  constexpr std::int64_t kWall = 1'765'000'000'000'000'000;
  MasterSample s = b.sample(Arm::left);
  s.t = b.t + 0.0005;
  s.receive_wall_ns = kWall;
  s.stamp_ns = kWall - 100'000;
  b.t += 0.0005;
  EXPECT_TRUE(b.send(Arm::left, s).accepted);
  s.t += 0.0005;
  b.t += 0.0005;
  EXPECT_EQ(b.send(Arm::left, s).reason, SampleRejection::repeated_stamp);
  s.t += 0.0005;
  b.t += 0.0005;
  s.stamp_ns -= 1'000'000;
  EXPECT_EQ(b.send(Arm::left, s).reason, SampleRejection::out_of_order);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  s.t += 0.0005;
  b.t += 0.0005;
  s.stamp_ns = kWall + 500'000'000;  // half a second ahead of its arrival
  const SampleCheck future = b.send(Arm::left, s);
  EXPECT_EQ(future.reason, SampleRejection::invalid);
  EXPECT_NE(future.message.find("ahead of its arrival"), std::string::npos) << future.message;
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
}

TEST(TeleopSafety, AStaleOrMissingGripperHoldsTheJaw) {
  Bench b;
  b.engage(Arm::left);
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).hold_jaw);
  b.t += kDt;
  MasterSample s = b.sample(Arm::left);
  s.gripper_t = b.t - 0.05;  // its own topic stopped 50 ms ago
  b.send(Arm::left, s);
  b.sup.update(b.t);
  const PublishDecision stale = b.decide(Arm::left, solved(Status::ok, kGood));
  EXPECT_TRUE(stale.publish);
  EXPECT_TRUE(stale.hold_jaw);
  EXPECT_TRUE(has_event(b.take(), "master_gripper_stale", Arm::left));
  b.t += kDt;
  MasterSample missing = b.sample(Arm::left);
  missing.gripper_valid = false;
  missing.gripper = kNaN;  // meaningless: not a reading
  EXPECT_TRUE(b.send(Arm::left, missing).accepted);
  EXPECT_TRUE(b.decide(Arm::left, solved(Status::ok, kGood)).hold_jaw);
  b.step();
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).hold_jaw);
}

TEST(TeleopSafety, ARobotNotHomedOrBusyIsNotReady) {
  Bench b;
  b.engage(Arm::left);
  b.sup.set_robot_readiness(true, true);
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::disabled);
  EXPECT_TRUE(has_event(b.take(), "robot_not_ready", Arm::left));
  b.sup.set_robot_readiness(false, false);
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::disabled);
  b.sup.set_robot_readiness(true, false);
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
}

TEST(TeleopSafety, AnExpiredCalibrationKeepsTheProcedureAndRefusesTheNextEngage) {
  Bench b;
  b.engage(Arm::left);
  b.sup.set_calibration(Arm::left, false, "rcm.json is 8 days old", /*expired=*/true);
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  EXPECT_TRUE(has_event(b.take(), transition_events::calibration_expired, Arm::left));
  b.sup.request_engage(Arm::left, false);
  b.step();
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::disabled);
  b.engage(Arm::left);
  EXPECT_NE(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSafety, APendingEngageRequestExpires) {
  Bench b;
  b.pedals.operator_present = false;
  b.engage(Arm::left);
  std::vector<Event> events;
  for (int k = 0; k * kDt < b.sup.limits().engage_request_timeout + 0.01; ++k) {
    b.step();
    for (Event& e : b.take()) events.push_back(e);
  }
  EXPECT_TRUE(has_event(events, transition_events::engage_expired, Arm::left));
  b.pedals.operator_present = true;  // long after the request: nothing engages
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
}

TEST(TeleopSafety, AnInternalErrorFaultsBothArmsUntilAcknowledged) {
  Bench b;
  b.engage(Arm::left);
  b.engage(Arm::right);
  b.sup.report_internal_error("DDS listener threw: bad_alloc", b.t);
  b.collect();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::fault);
  EXPECT_TRUE(has_message_containing(b.take(), "internal_error", "bad_alloc"));
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  b.sup.acknowledge();
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
}

TEST(TeleopSafety, TheProjectsFaultTableDocumentsEveryCause) {
  std::ifstream file(LAPSURGIE_TELEOP_DOC);
  ASSERT_TRUE(file) << LAPSURGIE_TELEOP_DOC;
  std::stringstream text;
  text << file.rdbuf();
  for (const FaultRow& row : kFaultTable) {
    const std::string cell = "| `" + std::string(row.event_name) + "` |";
    EXPECT_NE(text.str().find(cell), std::string::npos) << row.event_name << " missing from docs/teleop.md";
  }
}
