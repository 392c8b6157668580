// RobotLink ↔ PatientSideLink over real Fast DDS on loopback: commands out,
// measured state and operating state back, validation and the deadline.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

using testing::Locked;
using testing::RawPeer;
using testing::settings_for;
using testing::take_latest;
using testing::wait_until;
using teleop::Arm;

constexpr double kMasterStamp = 1'700'000'000.25;  // s since the epoch, exact in ns

Eigen::Isometry3d pose(double x, double y, double z, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d a_T_b = Eigen::Isometry3d::Identity();
  a_T_b.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  a_T_b.translation() = Eigen::Vector3d(x, y, z);
  return a_T_b;
}

CommandFrame command_frame() {
  CommandFrame frame;
  ArmCommand& left = frame.arms[0];
  left.published = true;
  left.base_T_ee = FramePose::from(pose(0.30, 0.10, 0.90, 0.4, {0.0, 1.0, 0.2}));
  left.base_T_tt = FramePose::from(pose(0.45, 0.12, 0.70, 0.5, {1.0, 0.0, 0.0}));
  left.jaw = 0.4;
  left.master_stamp_ns = 1'700'000'000'250'000'000;  // kMasterStamp, in ns
  ArmCommand& right = frame.arms[1];
  right.published = true;  // no master stamp: the link stamps it with the wall clock
  right.base_T_ee = FramePose::from(pose(0.30, -0.10, 0.90, -0.3, {0.0, 0.0, 1.0}));
  right.base_T_tt = FramePose::from(pose(0.45, -0.12, 0.70, 0.0, {0.0, 0.0, 1.0}));
  right.jaw = 0.1;
  return frame;
}

template <typename T>
using PerArm = std::array<std::optional<T>, 2>;

struct Jaw {
  double stamp = 0.0;
  double value = 0.0;
};

TEST(RobotLink, CommandsReachPatientSideWithStampFrameAndJaw) {
  const DdsSettings settings = settings_for(0);
  Locked<PerArm<ServoCommand>> servo;
  Locked<PerArm<Jaw>> jaw;
  Locked<std::vector<std::thread::id>> servo_threads;
  PatientSideCallbacks callbacks;
  callbacks.on_servo_cp = [&](Arm arm, const ServoCommand& c) {
    servo.with([&](auto& s) { s[teleop::index_of(arm)] = c; });
    servo_threads.with([](auto& all) { all.push_back(std::this_thread::get_id()); });
  };
  callbacks.on_jaw = [&](Arm arm, double stamp, double value) {
    jaw.with([&](auto& j) { j[teleop::index_of(arm)] = Jaw{stamp, value}; });
  };
  auto patient = PatientSideLink::create(settings, callbacks);
  ASSERT_TRUE(patient) << patient.error().message;
  auto link = RobotLink::create(settings, {});
  ASSERT_TRUE(link) << link.error().message;
  RawPeer peer(settings.domain_id);  // stands in for a logger of tool/setpoint_cp
  auto* setpoint_reader =
      peer.reader<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).tool_setpoint_cp[0]);
  ASSERT_NE(setpoint_reader, nullptr);

  const CommandFrame cycle = command_frame();
  const double before = wall_clock_now();
  geometry_msgs::msg::PoseStamped setpoint;
  bool got_setpoint = false;
  ASSERT_TRUE(wait_until([&] {
    (*link)->publish_commands(cycle);  // best effort: repeat until everything arrived
    got_setpoint = take_latest(setpoint_reader, setpoint) || got_setpoint;
    const auto s = servo.get();
    const auto j = jaw.get();
    return s[0] && s[1] && j[0] && j[1] && got_setpoint;
  }));
  const double after = wall_clock_now();

  const ServoCommand left = *servo.get()[0];
  EXPECT_DOUBLE_EQ(left.pose.stamp(), kMasterStamp);
  EXPECT_EQ(left.pose.frame_id, "base");
  EXPECT_FALSE(left.pose.problem("base")) << *left.pose.problem("base");
  EXPECT_TRUE(left.pose.position.isApprox(cycle.arms[0].base_T_ee.isometry().translation(), 1e-12));
  EXPECT_TRUE(left.pose.raw_transform().linear().isApprox(cycle.arms[0].base_T_ee.isometry().linear(), 1e-12));
  EXPECT_GE(left.received, before);

  const ServoCommand right = *servo.get()[1];
  EXPECT_GE(right.pose.stamp(), before - 1e-6);  // stamped at publication (ns rounding)
  EXPECT_LE(right.pose.stamp(), after + 1e-6);
  EXPECT_TRUE(right.pose.position.isApprox(cycle.arms[1].base_T_ee.isometry().translation(), 1e-12));

  const Jaw left_jaw = *jaw.get()[0];
  EXPECT_DOUBLE_EQ(left_jaw.value, 0.4);
  EXPECT_DOUBLE_EQ(left_jaw.stamp, kMasterStamp);
  EXPECT_DOUBLE_EQ(jaw.get()[1]->value, 0.1);

  EXPECT_EQ(setpoint.header().frame_id(), "base");
  EXPECT_EQ(setpoint.header().stamp().sec(), 1'700'000'000);
  EXPECT_EQ(setpoint.header().stamp().nanosec(), 250'000'000u);
  EXPECT_DOUBLE_EQ(setpoint.pose().position().x(), 0.45);
  EXPECT_DOUBLE_EQ(setpoint.pose().position().z(), 0.70);

  // Intraprocess delivery is off: the in-process patient side is called on
  // Fast DDS's receive thread, never inside publish_commands.
  for (const std::thread::id id : servo_threads.get()) EXPECT_NE(id, std::this_thread::get_id());

  EXPECT_TRUE(wait_until([&] { return (*link)->statistics().matched_command_readers == 2; }));
  EXPECT_GT((*link)->statistics().servo_published, 0u);
  EXPECT_GT((*patient)->statistics().servo_received, 0u);
  EXPECT_EQ((*patient)->statistics().matched_command_writers, 2);
}

TEST(RobotLink, MeasuredStateReachesConsoleWithItsStamp) {
  const DdsSettings settings = settings_for(1);
  Locked<PerArm<MeasuredArm>> measured;
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm arm, const MeasuredArm& m) {
    measured.with([&](auto& all) { all[teleop::index_of(arm)] = m; });
  };
  Locked<PerArm<MeasuredJoints>> joints;
  Locked<PerArm<double>> jaws;
  callbacks.on_measured_joints = [&](Arm arm, const MeasuredJoints& j) {
    joints.with([&](auto& all) { all[teleop::index_of(arm)] = j; });
  };
  callbacks.on_measured_jaw = [&](Arm arm, double, double jaw) {
    jaws.with([&](auto& all) { all[teleop::index_of(arm)] = jaw; });
  };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;

  MeasuredArmOutput out;
  out.stamp = kMasterStamp + 1.0;
  out.base_T_ee = pose(0.31, -0.11, 0.88, 0.2, {1.0, 1.0, 0.0});
  out.base_T_tt = pose(0.46, -0.12, 0.69, 0.2, {1.0, 1.0, 0.0});
  out.joint_names = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
  out.joint_positions = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  out.jaw = 0.2;
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_measured(Arm::right, out);
    return measured.get()[1].has_value();
  }));
  const MeasuredArm got = *measured.get()[1];
  EXPECT_DOUBLE_EQ(got.stamp, kMasterStamp + 1.0);
  EXPECT_TRUE(got.base_T_ee.isApprox(out.base_T_ee, 1e-12));
  EXPECT_FALSE(measured.get()[0].has_value());
  // measured_js and jaw/measured_js come back too.
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_measured(Arm::right, out);
    return joints.get()[1].has_value() && jaws.get()[1].has_value();
  }));
  EXPECT_EQ(joints.get()[1]->names, out.joint_names);
  EXPECT_EQ(joints.get()[1]->positions, out.joint_positions);
  EXPECT_DOUBLE_EQ(*jaws.get()[1], 0.2);
  EXPECT_EQ((*link)->statistics().joints_rejected, 0u);
  MeasuredArmOutput mismatched = out;
  mismatched.joint_positions.pop_back();  // 7 names, 6 positions: refused
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_measured(Arm::left, mismatched);
    return (*link)->statistics().joints_rejected > 0;
  }));
  EXPECT_FALSE(joints.get()[0].has_value());
  EXPECT_GT((*link)->statistics().measured_received, 0u);
  EXPECT_EQ((*link)->statistics().measured_rejected, 0u);
  EXPECT_GT((*patient)->statistics().measured_published, 0u);
  EXPECT_TRUE(wait_until([&] { return (*link)->statistics().matched_measured_writers == 2; }));
  EXPECT_EQ((*patient)->statistics().matched_measured_readers, 2);
}

TEST(RobotLink, OperatingStateIsMappedAndUnknownTextRejected) {
  const DdsSettings settings = settings_for(2);
  Locked<std::vector<RobotOperatingReport>> reports;
  Locked<std::vector<std::pair<std::string, std::string>>> rejected;
  RobotLinkCallbacks callbacks;
  callbacks.on_operating_state = [&](const RobotOperatingReport& r) {
    reports.with([&](auto& all) { all.push_back(r); });
  };
  callbacks.on_rejected = [&](const std::string& topic, const std::string& problem) {
    rejected.with([&](auto& all) { all.emplace_back(topic, problem); });
  };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;

  using teleop::RobotOperatingState;
  struct Case {
    RobotOperatingState sent;
    std::string text;
    std::string expected_text;
    RobotOperatingState expected;
  };
  const std::vector<Case> cases{
      {RobotOperatingState::enabled, "", "ENABLED", RobotOperatingState::enabled},
      {RobotOperatingState::disabled, "PAUSED", "PAUSED", RobotOperatingState::disabled},
      {RobotOperatingState::fault, "", "FAULT", RobotOperatingState::fault},
      {RobotOperatingState::disabled, "", "DISABLED", RobotOperatingState::disabled},
  };
  for (const Case& c : cases) {
    RobotOperatingReport report;
    report.state = c.sent;
    report.state_text = c.text;
    report.is_homed = true;
    ASSERT_TRUE(wait_until([&] {
      (*patient)->publish_operating_state(report);
      const auto all = reports.get();
      return !all.empty() && all.back().state_text == c.expected_text;
    })) << c.expected_text;
    const RobotOperatingReport got = reports.get().back();
    EXPECT_EQ(got.state, c.expected) << c.expected_text;
    EXPECT_TRUE(got.is_homed);
    EXPECT_FALSE(got.is_busy);
    EXPECT_GT(got.stamp, 0.0);
  }

  RobotOperatingReport bogus;
  bogus.state_text = "HOMING";
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_operating_state(bogus);
    return !rejected.get().empty();
  }));
  const auto [topic, problem] = rejected.get().front();
  EXPECT_EQ(topic, "/lapsurgie/robot/operating_state");
  EXPECT_NE(problem.find("HOMING"), std::string::npos) << problem;
  for (const RobotOperatingReport& r : reports.get()) EXPECT_NE(r.state_text, "HOMING");
  EXPECT_GT((*link)->statistics().operating_state_rejected, 0u);
  EXPECT_GE((*link)->statistics().operating_state_received, cases.size());
}

TEST(RobotLink, ConsoleStateReachesPatientSide) {
  const DdsSettings settings = settings_for(3);
  Locked<std::optional<ConsoleStateView>> seen;
  PatientSideCallbacks callbacks;
  callbacks.on_console_state = [&](const ConsoleStateView& v) { seen.with([&](auto& s) { s = v; }); };
  auto patient = PatientSideLink::create(settings, callbacks);
  ASSERT_TRUE(patient) << patient.error().message;
  auto link = RobotLink::create(settings, {});
  ASSERT_TRUE(link) << link.error().message;
  RawPeer peer(settings.domain_id);  // reads the wire form (booleans)
  auto* raw = peer.reader<lapsurgie_msgs::msg::ConsoleStatePubSubType>(topic_names(settings).console_state);

  ConsoleStateView view;
  view.stamp = kMasterStamp;
  view.arms[0].state = teleop::ArmState::engaged;
  view.arms[0].theta1 = 0.3;
  view.arms[0].theta2 = -0.2;
  view.arms[0].insertion = 0.12;
  view.arms[0].ik_status = "ok";
  view.arms[1].state = teleop::ArmState::fault;
  view.operator_present = true;
  view.robot_state = "ENABLED";
  view.status_text = "right: master sample not unit";
  lapsurgie_msgs::msg::ConsoleState wire;
  bool got_wire = false;
  ASSERT_TRUE(wait_until([&] {
    (*link)->publish_console_state(view);
    got_wire = take_latest(raw, wire) || got_wire;
    return seen.get().has_value() && got_wire;
  }));
  const ConsoleStateView got = *seen.get();
  EXPECT_DOUBLE_EQ(got.stamp, kMasterStamp);
  EXPECT_EQ(got.arms[0].state, teleop::ArmState::engaged);
  EXPECT_DOUBLE_EQ(got.arms[0].theta1, 0.3);
  EXPECT_DOUBLE_EQ(got.arms[0].insertion, 0.12);
  EXPECT_EQ(got.arms[0].ik_status, "ok");
  EXPECT_EQ(got.arms[1].state, teleop::ArmState::fault);
  EXPECT_TRUE(got.operator_present);
  EXPECT_FALSE(got.clutch);
  EXPECT_EQ(got.robot_state, "ENABLED");
  EXPECT_EQ(got.status_text, view.status_text);

  ASSERT_EQ(wire.arms().size(), 2u);
  EXPECT_EQ(wire.arms()[0].arm(), "left");
  EXPECT_EQ(wire.arms()[0].state(), "engaged");
  EXPECT_TRUE(wire.arms()[0].engaged());
  EXPECT_FALSE(wire.arms()[0].clutched());
  EXPECT_EQ(wire.arms()[1].arm(), "right");
  EXPECT_TRUE(wire.arms()[1].fault());
  EXPECT_FALSE(wire.arms()[1].engaged());
}

}  // namespace
}  // namespace lapsurgie::devices::dds
