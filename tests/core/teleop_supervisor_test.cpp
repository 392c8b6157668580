// The safety supervisor of teleop.md: every fault row, latching and
// acknowledge, operator presence, bimanual independence and the robot's own
// state. The seeded property test of random cycles: teleop_supervisor_property_test.cpp.

#include "lapsurgie/teleop/supervisor.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "teleop_supervisor_fixtures.hpp"

namespace {

using lapsurgie::kinematics::InverseResult;
using lapsurgie::kinematics::Status;
using namespace lapsurgie::teleop;
using lapsurgie::test::Bench;
using lapsurgie::test::count_events;
using lapsurgie::test::failed;
using lapsurgie::test::has_event;
using lapsurgie::test::kDt;
using lapsurgie::test::kGood;
using lapsurgie::test::kNaN;
using lapsurgie::test::kOther;
using lapsurgie::test::solved;

}  // namespace

TEST(TeleopSupervisor, StartsDisabledAndBecomesReadyWhenLinkRobotAndCalibrationHold) {
  Supervisor sup;
  EXPECT_EQ(sup.state(Arm::left), ArmState::disabled);
  sup.note_measured_state(Arm::left, 0.0);
  sup.update(0.0);
  EXPECT_EQ(sup.state(Arm::left), ArmState::disabled);  // robot DISABLED, calibration invalid
  sup.set_robot_operating_state(RobotOperatingState::enabled);
  sup.set_calibration_valid(Arm::left, true);
  sup.update(0.001);
  EXPECT_EQ(sup.state(Arm::left), ArmState::ready);
  EXPECT_EQ(sup.state(Arm::right), ArmState::disabled);  // no link yet
  EXPECT_TRUE(has_event(sup.drain_events(), transition_events::arm_ready, Arm::left));
}

TEST(TeleopSupervisor, EngageNeedsOperatorFreshMasterAndRequestAndReanchors) {
  Bench b;
  b.pedals.operator_present = false;
  b.engage(Arm::left);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_TRUE(has_event(b.take(), transition_events::engage_waiting, Arm::left));
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  b.pedals.operator_present = true;
  const CycleEdges edges = b.step();  // the pending request is honoured
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  EXPECT_TRUE(edges.arm(Arm::left).entered_engaged);
  EXPECT_TRUE(edges.arm(Arm::left).needs_reanchor());
  EXPECT_FALSE(edges.arm(Arm::right).entered_engaged);
  EXPECT_TRUE(has_event(b.take(), transition_events::engaged, Arm::left));
  const PublishDecision d = b.decide(Arm::left, solved(Status::ok, kGood));
  EXPECT_TRUE(d.publish);
  EXPECT_TRUE(d.fresh);
  EXPECT_TRUE(d.base_T_ee.isApprox(kGood));
}

TEST(TeleopSupervisor, ClutchFreezesTheCommandAndReleaseReanchors) {
  Bench b;
  b.engage(Arm::left);
  b.decide(Arm::left, solved(Status::ok, kGood));
  b.pedals.clutch = true;
  CycleEdges edges = b.step();
  EXPECT_TRUE(edges.arm(Arm::left).clutch_pressed);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::clutched);
  const PublishDecision held = b.decide(Arm::left, solved(Status::ok, kOther));
  EXPECT_TRUE(held.publish);
  EXPECT_FALSE(held.fresh);
  EXPECT_TRUE(held.base_T_ee.isApprox(kGood));  // the target does not move while clutched
  b.pedals.clutch = false;
  edges = b.step();
  EXPECT_TRUE(edges.arm(Arm::left).clutch_released);
  EXPECT_TRUE(edges.arm(Arm::left).needs_reanchor());
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  const std::vector<Event> events = b.take();
  EXPECT_TRUE(has_event(events, transition_events::clutch_pressed, Arm::left));
  EXPECT_TRUE(has_event(events, transition_events::clutch_released, Arm::left));
}

TEST(TeleopSupervisor, AClutchTapReanchorsAnEngagedArmAndNeverLeavesItClutched) {
  Bench b;
  b.engage(Arm::left);
  b.take();
  // dVRK's quick tap (CLICKED) arrives as a new tap count, the clutch level released.
  b.pedals.clutch_taps = 1;
  CycleEdges edges = b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  EXPECT_TRUE(edges.arm(Arm::left).needs_reanchor());
  EXPECT_FALSE(edges.arm(Arm::left).clutch_pressed);
  EXPECT_FALSE(edges.arm(Arm::right).needs_reanchor()) << "the right arm is not engaged";
  std::vector<Event> events = b.take();
  EXPECT_TRUE(has_event(events, transition_events::clutch_tapped, Arm::left));
  EXPECT_FALSE(has_event(events, transition_events::clutch_tapped, Arm::right));
  // The same count again is no new tap.
  edges = b.step();
  EXPECT_FALSE(edges.arm(Arm::left).needs_reanchor());
  EXPECT_TRUE(b.take().empty());
  // While the clutch is held a tap changes nothing: the arm stays clutched.
  b.pedals.clutch = true;
  b.step();
  ASSERT_EQ(b.sup.state(Arm::left), ArmState::clutched);
  b.take();
  b.pedals.clutch_taps = 2;
  edges = b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::clutched);
  EXPECT_FALSE(edges.arm(Arm::left).needs_reanchor());
  EXPECT_FALSE(has_event(b.take(), transition_events::clutch_tapped, Arm::left));
}

TEST(TeleopSupervisor, StaleMasterHoldsAndDisengagesWithoutLatching) {
  Bench b;
  b.engage(Arm::left);
  b.take();
  b.streaming[index_of(Arm::left)] = false;
  for (int i = 0; i < 21; ++i) b.step();  // 42 ms without a sample (the limit: 40 ms)
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::ready);
  const std::vector<Event> events = b.take();
  ASSERT_TRUE(has_event(events, "master_stale", Arm::left));
  EXPECT_EQ(count_events(events, "master_stale"), 1);
  EXPECT_NE(events.front().message.find("limit 40.0 ms"), std::string::npos) << events.front().message;
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  EXPECT_TRUE(b.sup.latched_faults(Arm::left).empty());
  b.streaming[index_of(Arm::left)] = true;
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);  // the request was consumed
  b.engage(Arm::left);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSupervisor, StaleSampleIsRejected) {
  Bench b;
  b.engage(Arm::left);
  b.streaming[index_of(Arm::left)] = false;
  b.t += 0.015;
  MasterSample late = b.sample(Arm::left);
  late.t = b.t + 0.001;
  b.t += 0.045;  // the sample is 44 ms old (the limit: 40 ms)
  const SampleCheck check = b.send(Arm::left, late);
  EXPECT_FALSE(check.accepted);
  EXPECT_EQ(check.reason, SampleRejection::stale);
  EXPECT_NE(b.sup.state(Arm::left), ArmState::engaged);
  EXPECT_TRUE(has_event(b.take(), "master_stale", Arm::left));
}

namespace {
/// Engages the left arm, then injects the sample `corrupt` makes of the next
/// good one; checks reject, fault, its event and message, and that nothing is published.
template <typename Corrupt>
void expect_rejected_fault(Corrupt corrupt, SampleRejection reason, std::string_view event,
                           std::string_view message_part) {
  Bench b;
  b.engage(Arm::left);
  b.decide(Arm::left, solved(Status::ok, kGood));
  b.take();
  b.t += kDt;
  MasterSample bad = b.sample(Arm::left);
  corrupt(bad);
  const SampleCheck check = b.send(Arm::left, bad);
  EXPECT_FALSE(check.accepted);
  EXPECT_EQ(check.reason, reason);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::ready);
  const std::vector<Event> events = b.take();
  ASSERT_TRUE(has_event(events, event, Arm::left)) << check.message;
  EXPECT_TRUE(events.back().latches);
  EXPECT_EQ(events.back().message, check.message);
  EXPECT_TRUE(events.back().message.starts_with("left ")) << events.back().message;
  EXPECT_NE(events.back().message.find(message_part), std::string::npos) << events.back().message;
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kOther)).publish);
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);  // latched
}
}  // namespace

TEST(TeleopSupervisor, NonFiniteMasterPoseIsRejectedAndFaults) {
  expect_rejected_fault([](MasterSample& s) { s.master_T_m.translation().x() = kNaN; },
                        SampleRejection::invalid, "master_invalid_sample", "non-finite");
}

TEST(TeleopSupervisor, NonUnitMasterRotationIsRejectedAndFaults) {
  expect_rejected_fault([](MasterSample& s) { s.master_T_m.linear() *= 1.01; },
                        SampleRejection::invalid, "master_invalid_sample", "not unit");
}

TEST(TeleopSupervisor, GripperOutOfRangeIsRejectedAndFaults) {
  expect_rejected_fault([](MasterSample& s) { s.gripper = 2.0; },
                        SampleRejection::gripper_out_of_range, "master_gripper_out_of_range",
                        "gripper 2.000 rad outside [-0.500, 1.600] rad");
}

TEST(TeleopSupervisor, MasterJumpIsRejectedAndFaults) {
  expect_rejected_fault([](MasterSample& s) { s.master_T_m.translation().x() += 0.025; },
                        SampleRejection::jump, "master_jump", "moved 25.0 mm in 2.0 ms (limit 20.0 mm)");
}

TEST(TeleopSupervisor, OutOfOrderSampleIsIgnoredWithoutFault) {
  Bench b;
  b.engage(Arm::left);
  b.take();
  MasterSample old = b.sample(Arm::left);
  old.t -= kDt;
  const SampleCheck check = b.send(Arm::left, old);
  EXPECT_FALSE(check.accepted);
  EXPECT_EQ(check.reason, SampleRejection::out_of_order);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
  EXPECT_TRUE(b.take().empty());
}

TEST(TeleopSupervisor, FaultLatchesAndAcknowledgeClearsOnlyAfterTheCause) {
  Bench b;
  b.engage(Arm::left);
  b.streaming[index_of(Arm::left)] = false;
  b.t += kDt;
  MasterSample bad = b.sample(Arm::left);
  bad.gripper = kNaN;
  b.send(Arm::left, bad);
  ASSERT_EQ(b.sup.state(Arm::left), ArmState::fault);
  b.sup.acknowledge();  // the cause persists: no valid sample since
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  std::vector<Event> events = b.take();
  EXPECT_TRUE(has_event(events, transition_events::acknowledge_refused, Arm::left));
  EXPECT_EQ(b.sup.active_latched_faults(Arm::left).size(), 1U);
  b.streaming[index_of(Arm::left)] = true;
  b.step();  // a valid sample clears the cause; the fault stays latched
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  EXPECT_TRUE(b.sup.active_latched_faults(Arm::left).empty());
  EXPECT_TRUE(has_event(b.take(), transition_events::fault_cause_cleared, Arm::left));
  b.sup.request_engage(Arm::left, true);  // refused while in fault
  b.step();
  EXPECT_TRUE(has_event(b.take(), transition_events::engage_refused, Arm::left));
  b.sup.acknowledge();
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_TRUE(has_event(b.take(), transition_events::fault_acknowledged, Arm::left));
  EXPECT_TRUE(b.sup.latched_faults(Arm::left).empty());
}

TEST(TeleopSupervisor, SpeedClampPublishesAndReportsRateLimited) {
  Bench b;
  b.engage(Arm::left);
  b.take();
  long reports = 0;
  for (int i = 0; i < 600; ++i) {  // 1.2 s of sustained clamping
    const PublishDecision d = b.decide(Arm::left, solved(Status::ok, kGood), true);
    EXPECT_TRUE(d.publish);
    EXPECT_TRUE(d.fresh);
    reports += count_events(b.take(), "tip_speed_clamped");
    b.step();
    b.take();
  }
  EXPECT_EQ(reports, 2);  // the onset and one repeat after 1 s
  b.decide(Arm::left, solved(Status::ok, kGood), false);
  b.decide(Arm::left, solved(Status::ok, kGood), true);  // a new episode reports at once
  const std::vector<Event> events = b.take();
  ASSERT_EQ(count_events(events, "tip_speed_clamped"), 1);
  EXPECT_NE(events.back().message.find("0.150 m/s, 3.00 rad/s"), std::string::npos);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSupervisor, InverseLimitedPublishesTheLimitedSolution) {
  Bench b;
  b.engage(Arm::left);
  const PublishDecision d = b.decide(Arm::left, solved(Status::limited, kOther));
  EXPECT_TRUE(d.publish);
  EXPECT_TRUE(d.fresh);
  EXPECT_TRUE(d.base_T_ee.isApprox(kOther));
  EXPECT_EQ(d.inverse_status, Status::limited);
  EXPECT_TRUE(has_event(b.take(), "inverse_limited", Arm::left));
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSupervisor, InverseUnreachableAndInvalidHoldTheLastGoodCommand) {
  Bench b;
  b.engage(Arm::left);
  EXPECT_FALSE(b.decide(Arm::left, failed(Status::unreachable)).publish);  // nothing good yet
  b.decide(Arm::left, solved(Status::ok, kGood));
  b.take();
  for (Status status : {Status::unreachable, Status::invalid}) {
    const PublishDecision d = b.decide(Arm::left, failed(status));
    EXPECT_TRUE(d.publish);
    EXPECT_FALSE(d.fresh);
    EXPECT_TRUE(d.base_T_ee.isApprox(kGood));
    EXPECT_TRUE(has_event(b.take(), status == Status::unreachable ? "inverse_unreachable"
                                                                  : "inverse_invalid",
                          Arm::left));
  }
  InverseResult lying = solved(Status::ok, kOther);  // "ok" with a pose that is not a pose
  lying.base_T_ee->linear() *= 2.0;
  const PublishDecision d = b.decide(Arm::left, lying);
  EXPECT_FALSE(d.fresh);
  EXPECT_TRUE(d.base_T_ee.isApprox(kGood));
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::engaged);
}

TEST(TeleopSupervisor, RobotLinkLossFaultsAndNeedsTheLinkBackBeforeAcknowledge) {
  Bench b;
  b.engage(Arm::left);
  b.engage(Arm::right);
  b.take();
  b.link_up[index_of(Arm::left)] = false;
  for (int i = 0; i < 26; ++i) b.step();  // 52 ms without a measured state
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::engaged);  // arms are independent
  EXPECT_TRUE(b.decide(Arm::right, solved(Status::ok, kGood)).publish);
  EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
  std::vector<Event> events = b.take();
  ASSERT_TRUE(has_event(events, "robot_link_lost", Arm::left));
  EXPECT_EQ(count_events(events, "robot_link_lost"), 1);
  b.sup.acknowledge();
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  b.link_up[index_of(Arm::left)] = true;
  b.step();
  b.sup.acknowledge();
  b.step();
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_EQ(b.sup.console_state().worst, ArmState::ready);
}

TEST(TeleopSupervisor, RobotFaultOrDisabledDisengagesUntilEnabledAgain) {
  for (RobotOperatingState reported : {RobotOperatingState::fault, RobotOperatingState::disabled}) {
    Bench b;
    b.engage(Arm::left);
    b.engage(Arm::right);
    b.take();
    b.sup.set_robot_operating_state(reported);
    const CycleEdges edges = b.step();
    EXPECT_TRUE(edges.arm(Arm::left).disengaged);
    for (Arm arm : kArms) EXPECT_EQ(b.sup.state(arm), ArmState::disabled);
    EXPECT_TRUE(has_event(b.take(), reported == RobotOperatingState::fault ? "robot_fault"
                                                                          : "robot_disabled",
                          Arm::right));
    EXPECT_FALSE(b.decide(Arm::left, solved(Status::ok, kGood)).publish);
    EXPECT_EQ(b.sup.console_state().robot, reported);
    b.sup.set_robot_operating_state(RobotOperatingState::enabled);
    b.step();  // no acknowledge needed, and no engage without a new request
    for (Arm arm : kArms) EXPECT_EQ(b.sup.state(arm), ArmState::ready);
  }
}

TEST(TeleopSupervisor, OperatorLeavingDisengagesBothArms) {
  Bench b;
  b.engage(Arm::left);
  b.engage(Arm::right);
  b.pedals.clutch = true;
  b.step();
  ASSERT_EQ(b.sup.state(Arm::left), ArmState::clutched);
  b.take();
  b.pedals.operator_present = false;
  b.step();
  for (Arm arm : kArms) EXPECT_EQ(b.sup.state(arm), ArmState::ready);
  const std::vector<Event> events = b.take();
  EXPECT_TRUE(has_event(events, transition_events::operator_left, Arm::left));
  EXPECT_TRUE(has_event(events, transition_events::operator_left, Arm::right));
  EXPECT_FALSE(b.sup.console_state().operator_present);
}

TEST(TeleopSupervisor, FaultOnOneArmLeavesTheOtherEngaged) {
  Bench b;
  b.engage(Arm::left);
  b.engage(Arm::right);
  b.take();
  b.t += kDt;
  MasterSample bad = b.sample(Arm::left);
  bad.master_T_m.translation().y() += 0.05;
  b.send(Arm::left, bad);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::fault);
  EXPECT_EQ(b.sup.state(Arm::right), ArmState::engaged);
  EXPECT_TRUE(b.decide(Arm::right, solved(Status::ok, kGood)).publish);
  const ConsoleState console = b.sup.console_state();
  EXPECT_EQ(console.worst, ArmState::fault);
  EXPECT_TRUE(console.any_fault_latched);
  for (const Event& e : b.take()) EXPECT_EQ(e.arm, Arm::left) << e.name;
}

TEST(TeleopSupervisor, OperatorDisengageRequestReturnsToReady) {
  Bench b;
  b.engage(Arm::left);
  b.sup.request_engage(Arm::left, false);
  const CycleEdges edges = b.step();
  EXPECT_TRUE(edges.arm(Arm::left).disengaged);
  EXPECT_EQ(b.sup.state(Arm::left), ArmState::ready);
  EXPECT_TRUE(has_event(b.take(), transition_events::disengaged, Arm::left));
}

TEST(TeleopSupervisor, FaultTableRowsAreCompleteAndFollowTeleopMd) {
  for (const FaultRow& row : kFaultTable) {
    EXPECT_FALSE(row.event_name.empty());
    EXPECT_FALSE(row.subject.empty());
    EXPECT_FALSE(row.consequence.empty());
  }
  EXPECT_FALSE(fault_row(FaultCause::master_stale).latches);
  EXPECT_TRUE(fault_row(FaultCause::master_invalid_sample).latches);
  EXPECT_TRUE(fault_row(FaultCause::master_gripper_out_of_range).latches);
  EXPECT_TRUE(fault_row(FaultCause::master_jump).latches);
  EXPECT_TRUE(fault_row(FaultCause::robot_link_lost).latches);
  EXPECT_FALSE(fault_row(FaultCause::robot_fault).latches);
  EXPECT_TRUE(fault_row(FaultCause::tip_speed_clamped).rate_limited);
  EXPECT_EQ(fault_message(FaultCause::master_jump, Arm::right, "moved 30.0 mm"),
            "right master jump between samples: moved 30.0 mm; sample rejected, holding, fault "
            "(acknowledge after consistent samples resume)");
}
