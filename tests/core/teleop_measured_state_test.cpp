// What the measured robot state does in the cycle: engaging anchors at the
// measured tip (a robot that is elsewhere is never jumped back), tracking
// error is measured against the last command, and the master stamp travels
// to the command it produces. Plus the master-script line parser.
#include <gtest/gtest.h>

#include <cmath>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/master_script.hpp"
#include "lapsurgie/teleop/sample_queue.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::teleop {
namespace {

// The wrist pose that puts the left tip `offset` away from its neutral pose.
Eigen::Isometry3d left_wrist_for_tip_offset(const TeleopConfig& config, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d base_T_tt = config.arm(Arm::left).base_T_tt_neutral;
  base_T_tt.translation() += offset;
  kinematics::InverseMap inverse(config.arm(Arm::left).profile);
  const auto solved = inverse.solve(base_T_tt, config.arm(Arm::left).base_p_rcm);
  EXPECT_EQ(solved.status, kinematics::Status::ok) << solved.error;
  return solved.base_T_ee.value_or(Eigen::Isometry3d::Identity());
}

struct Rig {
  TeleopConfig config = default_config();
  TeleopCycle cycle{config};
  double t = 0.0;
  Rig() {
    cycle.set_robot_operating_state(RobotOperatingState::enabled);
    cycle.set_pedals(Pedals{false, true, false});
  }
  ArmCycle run(const Eigen::Isometry3d& measured_base_T_ee, std::int64_t stamp_ns = 0) {
    MasterSample sample{t, Eigen::Isometry3d::Identity(), 0.0};
    sample.stamp_ns = stamp_ns;
    cycle.on_master_sample(Arm::left, sample);
    cycle.on_measured_state(Arm::left, t, measured_base_T_ee);
    cycle.on_measured_state(Arm::right, t);
    const CycleResult result = cycle.step(t);
    t += 1.0 / config.loop_rate;
    return result.arm(Arm::left);
  }
};

TEST(TeleopMeasuredState, EngageAnchorsAtTheMeasuredTipNotTheLastTarget) {
  Rig rig;
  const Eigen::Vector3d offset(0.010, -0.005, 0.008);  // the robot is 14 mm from neutral
  const Eigen::Isometry3d measured = left_wrist_for_tip_offset(rig.config, offset);
  rig.run(measured);
  rig.cycle.request_engage(Arm::left, true);
  ArmCycle first;
  for (int i = 0; i < 5 && !first.published; ++i) first = rig.run(measured);
  ASSERT_TRUE(first.published);
  const Eigen::Vector3d expected_tip = rig.config.arm(Arm::left).base_T_tt_neutral.translation() + offset;
  EXPECT_LT((first.base_T_tt.translation() - expected_tip).norm(), 1e-9);
  EXPECT_LT((first.base_T_ee.translation() - measured.translation()).norm(), 1e-6);
  EXPECT_LT(math::rotation_distance(first.base_T_ee.linear(), measured.linear()), 1e-6);
}

TEST(TeleopMeasuredState, TrackingErrorIsMeasuredAgainstTheLastCommand) {
  Rig rig;
  const Eigen::Isometry3d measured = left_wrist_for_tip_offset(rig.config, Eigen::Vector3d::Zero());
  EXPECT_FALSE(rig.run(measured).tracking_position_error) << "no command yet: no tracking error";
  rig.cycle.request_engage(Arm::left, true);
  ArmCycle out;
  for (int i = 0; i < 5 && !out.published; ++i) out = rig.run(measured);
  ASSERT_TRUE(out.published);
  Eigen::Isometry3d lagging = out.base_T_ee;
  lagging.translation().z() += 0.003;
  lagging.linear() = lagging.linear() * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const ArmCycle tracked = rig.run(lagging);
  ASSERT_TRUE(tracked.tracking_position_error && tracked.tracking_orientation_error);
  EXPECT_NEAR(*tracked.tracking_position_error, 0.003, 1e-9);
  EXPECT_NEAR(*tracked.tracking_orientation_error, 0.02, 1e-9);
}

TEST(TeleopMeasuredState, TheMasterStampTravelsToTheCommand) {
  Rig rig;
  const Eigen::Isometry3d measured = left_wrist_for_tip_offset(rig.config, Eigen::Vector3d::Zero());
  constexpr std::int64_t kEpochNs = 1'765'000'000'123'456'789;  // a 2025 stamp, odd nanoseconds
  rig.run(measured, kEpochNs);
  rig.cycle.request_engage(Arm::left, true);
  ArmCycle out;
  for (int i = 0; i < 5 && !out.published; ++i) out = rig.run(measured, kEpochNs + 1000 + i);
  ASSERT_TRUE(out.published && out.fresh);
  EXPECT_GE(out.master_stamp_ns, kEpochNs + 1000);
  const std::int64_t stamp = out.master_stamp_ns;
  EXPECT_EQ(rig.run(measured, stamp + 1).master_stamp_ns, stamp + 1) << "exact to the nanosecond";
}

TEST(TeleopMeasuredState, ALinkLossReportedByTheTransportFaultsAtOnce) {
  Rig rig;
  const Eigen::Isometry3d measured = left_wrist_for_tip_offset(rig.config, Eigen::Vector3d::Zero());
  rig.run(measured);
  rig.cycle.request_engage(Arm::left, true);
  ArmCycle out;
  for (int i = 0; i < 5 && out.state != ArmState::engaged; ++i) out = rig.run(measured);
  ASSERT_EQ(out.state, ArmState::engaged);
  // Reported now, with measured states still arriving at the same time stamp
  // (what the transport delivered before it noticed): the link is down.
  rig.cycle.on_robot_link_lost(Arm::left, rig.t);
  EXPECT_EQ(rig.run(measured).state, ArmState::fault);
  // Newer measured states bring the link back, but the fault stays latched.
  EXPECT_EQ(rig.run(measured).state, ArmState::fault);
  EXPECT_EQ(rig.cycle.supervisor().latched_faults(Arm::left).size(), 1u);
}

TEST(SampleQueue, KeepsArrivalOrderAndDropsTheOldestWhenFull) {
  SampleQueue queue;
  const auto total = SampleQueue::kCapacity + 3;
  for (std::size_t k = 0; k < total; ++k) queue.push(MasterSample{static_cast<double>(k), Eigen::Isometry3d::Identity(), 0.0});
  ASSERT_EQ(queue.size(), SampleQueue::kCapacity);
  for (std::size_t i = 0; i < queue.size(); ++i) EXPECT_EQ(queue[i].t, static_cast<double>(i + 3));
  queue.clear();
  EXPECT_TRUE(queue.empty());
  queue.push(MasterSample{42.0, Eigen::Isometry3d::Identity(), 0.0});
  EXPECT_EQ(queue[0].t, 42.0);
}

TEST(MasterScriptLine, ParsesEveryFieldAndKeepsABadPoseAsASample) {
  const auto line = parse_master_script_line(
      R"({"t":1.5,"arm":"right","pose":{"p":[0,0,0.1],"q":[0,0,0,1]},"gripper":0.3,)"
      R"("clutch":true,"operator_present":false,"camera":true,"robot_link":false,"engage":true,"acknowledge":true})");
  ASSERT_TRUE(line) << line.error().message;
  EXPECT_EQ(line->t, 1.5);
  EXPECT_EQ(line->arm, Arm::right);
  ASSERT_TRUE(line->pose);
  EXPECT_NEAR(line->pose->translation().z(), 0.1, 1e-15);
  EXPECT_EQ(line->gripper, 0.3);
  EXPECT_EQ(line->clutch, true);
  EXPECT_EQ(line->operator_present, false);
  EXPECT_EQ(line->camera, true);
  EXPECT_EQ(line->robot_link, false);
  EXPECT_EQ(line->engage, true);
  EXPECT_EQ(line->acknowledge, true);

  const auto non_unit = parse_master_script_line(R"({"t":0,"arm":"left","pose":{"p":[0,0,0],"q":[0,0,0,2]}})");
  ASSERT_TRUE(non_unit) << non_unit.error().message;
  ASSERT_TRUE(non_unit->pose);
  EXPECT_FALSE(non_unit->pose->matrix().allFinite()) << "kept as an unusable sample for the supervisor";
}

TEST(MasterScriptLine, RefusesBadLinesNamingTheKey) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c : {Case{"not json", "not a JSON object"}, Case{R"({"arm":"left"})", "key 't'"},
                        Case{R"({"t":0,"arm":"middle"})", "key 'arm'"},
                        Case{R"({"t":0,"pose":{"p":[0,0,0],"q":[0,0,0,1]}})", "key 'arm': required"},
                        Case{R"({"t":0,"clutch":1})", "key 'clutch'"},
                        Case{R"({"t":0,"arm":"left","gripper":"wide"})", "key 'gripper'"},
                        Case{R"({"t":0,"arm":"left","pose":{"p":[0,0]}})", "pose"}}) {
    const auto line = parse_master_script_line(c.text);
    ASSERT_FALSE(line) << c.text;
    EXPECT_NE(line.error().message.find(c.expected), std::string::npos)
        << c.text << " → " << line.error().message;
  }
}

}  // namespace
}  // namespace lapsurgie::teleop
