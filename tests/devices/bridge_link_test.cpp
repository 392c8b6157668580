// The G1 bridge's own topics over real Fast DDS on loopback: its state from
// the patient side's bridge topics to the console's RobotLink, field for
// field and validated; the console's requests the other way; and the topic
// sets a PatientSideLink serves (a bridge serves no jaws, a jaw device no arms).
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dds_test_support.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"

namespace lapsurgie::devices::dds {
namespace {

using testing::Locked;
using testing::settings_for;
using testing::wait_until;

BridgeStateView sample_state() {
  BridgeStateView view;
  view.stamp = 1'700'000'000.5;
  view.phase = "active";
  view.weight = 1.0;
  view.lowstate_age = 0.0021;
  view.lowstate_received = 1234;
  view.lowstate_rejected = 3;
  view.lowstate_crc_failures = 2;
  view.commands = 1200;
  view.robot_variant = "g1_29dof_rev_1_0";
  for (std::size_t i = 0; i < 2; ++i) {
    BridgeArmView& a = view.arms[i];
    a.mode = i == 0 ? "following" : "holding";
    a.hold_cause = i == 0 ? "none" : "ik_unreachable";
    a.message = i == 0 ? "" : "IK unreachable: residual 3.40 mm / 1.20°";
    a.ik_status = i == 0 ? "ok" : "unreachable";
    a.position_error = i == 0 ? 1e-6 : 0.0034;
    a.rotation_error = i == 0 ? 2e-6 : 0.021;
    a.speed_limited = i == 1;
    for (int j = 0; j < 7; ++j) {
      a.joint_names.push_back((i == 0 ? "left_joint_" : "right_joint_") + std::to_string(j));
      a.q_commanded.push_back(0.1 * j + static_cast<double>(i));
      a.q_measured.push_back(0.1 * j + static_cast<double>(i) - 0.001);
      a.lower.push_back(-1.5 - 0.01 * j);
      a.upper.push_back(1.5 + 0.01 * j);
    }
  }
  return view;
}

PatientSideTopics bridge_topics() {
  PatientSideTopics topics;
  topics.jaws = false;
  topics.bridge = true;
  return topics;
}

TEST(BridgeLink, TheBridgeStateReachesTheConsoleFieldForField) {
  const DdsSettings settings = settings_for(40);
  auto bridge = PatientSideLink::create(settings, {}, bridge_topics());
  ASSERT_TRUE(bridge) << bridge.error().message;
  Locked<std::optional<BridgeStateView>> received;
  RobotLinkCallbacks callbacks;
  callbacks.on_bridge_state = [&](const BridgeStateView& view) { received.with([&](auto& r) { r = view; }); };
  auto console = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(console) << console.error().message;
  const BridgeStateView sent = sample_state();
  ASSERT_TRUE(wait_until([&] {
    (*bridge)->publish_bridge_state(sent);
    return received.get().has_value();
  }));
  const BridgeStateView got = *received.get();
  EXPECT_DOUBLE_EQ(got.stamp, sent.stamp);
  EXPECT_EQ(got.phase, sent.phase);
  EXPECT_EQ(got.weight, sent.weight);
  EXPECT_EQ(got.lowstate_age, sent.lowstate_age);
  EXPECT_EQ(got.lowstate_crc_failures, 2U);
  EXPECT_EQ(got.commands, 1200U);
  EXPECT_EQ(got.robot_variant, sent.robot_variant);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(got.arms[i].mode, sent.arms[i].mode);
    EXPECT_EQ(got.arms[i].hold_cause, sent.arms[i].hold_cause);
    EXPECT_EQ(got.arms[i].message, sent.arms[i].message);
    EXPECT_EQ(got.arms[i].ik_status, sent.arms[i].ik_status);
    EXPECT_EQ(got.arms[i].speed_limited, sent.arms[i].speed_limited);
    EXPECT_EQ(got.arms[i].joint_names, sent.arms[i].joint_names);
    EXPECT_EQ(got.arms[i].q_commanded, sent.arms[i].q_commanded);
    EXPECT_EQ(got.arms[i].q_measured, sent.arms[i].q_measured);
    EXPECT_EQ(got.arms[i].lower, sent.arms[i].lower);
    EXPECT_EQ(got.arms[i].upper, sent.arms[i].upper);
  }
}

TEST(BridgeLink, AStateTheConsoleCannotReadIsRefusedAndCounted) {
  const DdsSettings settings = settings_for(41);
  auto bridge = PatientSideLink::create(settings, {}, bridge_topics());
  ASSERT_TRUE(bridge) << bridge.error().message;
  Locked<std::vector<std::string>> problems;
  Locked<int> accepted;
  RobotLinkCallbacks callbacks;
  callbacks.on_bridge_state = [&](const BridgeStateView&) { accepted.with([](int& n) { ++n; }); };
  callbacks.on_rejected = [&](const std::string& topic, const std::string& problem) {
    problems.with([&](auto& all) { all.push_back(topic + ": " + problem); });
  };
  auto console = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(console) << console.error().message;
  std::vector<BridgeStateView> bad(5, sample_state());
  bad[0].phase = "dancing";
  bad[1].arms[0].hold_cause = "tired";
  bad[2].arms[1].q_measured.pop_back();
  bad[3].arms[0].q_commanded[2] = std::numeric_limits<double>::quiet_NaN();
  bad[4].arms[1].mode = "resting";
  ASSERT_TRUE(wait_until([&] {
    for (const BridgeStateView& view : bad) (*bridge)->publish_bridge_state(view);
    return (*console)->statistics().bridge_state_rejected >= 5 && problems.get().size() >= 5;
  }));
  EXPECT_EQ(accepted.get(), 0);
  const std::string first = problems.get().front();
  EXPECT_NE(first.find("/lapsurgie/robot/bridge_state"), std::string::npos) << first;
}

TEST(BridgeLink, AConsoleRequestReachesTheBridge) {
  const DdsSettings settings = settings_for(42);
  Locked<std::vector<std::string>> requests;
  PatientSideCallbacks callbacks;
  callbacks.on_bridge_request = [&](const std::string& r) { requests.with([&](auto& all) { all.push_back(r); }); };
  auto bridge = PatientSideLink::create(settings, callbacks, bridge_topics());
  ASSERT_TRUE(bridge) << bridge.error().message;
  auto console = RobotLink::create(settings, {});
  ASSERT_TRUE(console) << console.error().message;
  ASSERT_TRUE(wait_until([&] {
    (*console)->publish_bridge_request("release");
    return !requests.get().empty();
  }));
  EXPECT_EQ(requests.get().front(), "release");
}

TEST(BridgeLink, ABridgeServesNoJawsAndAJawDeviceNoArms) {
  const DdsSettings settings = settings_for(43);
  auto bridge = PatientSideLink::create(settings, {}, bridge_topics());
  ASSERT_TRUE(bridge) << bridge.error().message;
  PatientSideTopics jaws_only;
  jaws_only.arms = false;
  auto jaws = PatientSideLink::create(settings, {}, jaws_only);
  ASSERT_TRUE(jaws) << jaws.error().message;
  Locked<int> joints;
  Locked<int> jaw_values;
  RobotLinkCallbacks callbacks;
  callbacks.on_measured_joints = [&](teleop::Arm, const MeasuredJoints&) { joints.with([](int& n) { ++n; }); };
  callbacks.on_measured_jaw = [&](teleop::Arm, double, double) { jaw_values.with([](int& n) { ++n; }); };
  auto console = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(console) << console.error().message;
  MeasuredArmOutput measured;
  measured.joint_names = {"a", "b"};
  measured.joint_positions = {0.1, 0.2};
  measured.jaw = 0.3;
  ASSERT_TRUE(wait_until([&] {
    (*bridge)->publish_measured(teleop::Arm::left, measured);
    (*jaws)->publish_measured(teleop::Arm::left, measured);
    return joints.get() > 0 && jaw_values.get() > 0;
  }));
  // Each value came from one link only: the bridge wrote no jaw, the jaw device no joints.
  EXPECT_EQ((*console)->statistics().matched_measured_writers, 2) << "measured_cp of both arms, of the bridge only";
}

}  // namespace
}  // namespace lapsurgie::devices::dds
