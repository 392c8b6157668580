// RobotLink at the edge: what fails validation is reported and never passed
// on; a silent patient side trips the deadline; destruction stops callbacks.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <optional>

#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"

namespace lapsurgie::devices::dds {
namespace {

using testing::Locked;
using testing::RawPeer;
using testing::settings_for;
using testing::take_latest;
using testing::wait_until;
using teleop::Arm;

geometry_msgs::msg::PoseStamped raw_pose(const std::string& frame, double qx, double qw, int sec) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().frame_id(frame);
  msg.header().stamp().sec(sec);
  msg.pose().position().x(0.3);
  msg.pose().position().z(0.9);
  msg.pose().orientation().x(qx);
  msg.pose().orientation().w(qw);
  return msg;
}

TEST(RobotLinkValidation, NonUnitQuaternionAndWrongFrameAreRejectedNotDelivered) {
  const DdsSettings settings = settings_for(4);
  Locked<std::vector<double>> delivered_stamps;
  Locked<std::vector<std::pair<std::string, std::string>>> rejected;
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm arm, const MeasuredArm& m) {
    EXPECT_EQ(arm, Arm::left);
    delivered_stamps.with([&](auto& all) { all.push_back(m.stamp); });
  };
  callbacks.on_rejected = [&](const std::string& topic, const std::string& problem) {
    rejected.with([&](auto& all) { all.emplace_back(topic, problem); });
  };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  // A foreign robot bridge (that offers a Deadline; one that offers none
  // matches as well, below).
  RawPeer bridge(settings.domain_id);
  auto* writer = bridge.writer<geometry_msgs::msg::PoseStampedPubSubType>(
      topic_names(settings).measured_cp[0], 0.010);
  ASSERT_NE(writer, nullptr);
  // It listens to the console too: without a servo_cp reader its link is not up.
  ASSERT_NE(bridge.reader<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).servo_cp[0]), nullptr);

  const auto rejected_containing = [&](const std::string& text) {
    for (const auto& [topic, problem] : rejected.get()) {
      if (problem.find(text) != std::string::npos) return true;
    }
    return false;
  };
  auto non_unit = raw_pose("base", 0.5, 1.0, 1);  // |q| = 1.118
  ASSERT_TRUE(wait_until([&] {
    writer->write(&non_unit);
    return rejected_containing("not unit");
  }));
  auto wrong_frame = raw_pose("world", 0.0, 1.0, 2);
  ASSERT_TRUE(wait_until([&] {
    writer->write(&wrong_frame);
    return rejected_containing("frame_id");
  }));
  EXPECT_TRUE(delivered_stamps.get().empty());
  // A valid sample from the same writer now arrives (and only it): the
  // rejected ones were dropped, not delayed.
  auto valid = raw_pose("base", 0.0, 1.0, 3);
  ASSERT_TRUE(wait_until([&] {
    writer->write(&valid);
    return !delivered_stamps.get().empty();
  }));
  for (const double stamp : delivered_stamps.get()) EXPECT_DOUBLE_EQ(stamp, 3.0);
  for (const auto& [topic, problem] : rejected.get()) EXPECT_EQ(topic, "/lapsurgie/left/measured_cp");
  const RobotLinkStatistics stats = (*link)->statistics();
  EXPECT_EQ(stats.measured_rejected, rejected.get().size());
  EXPECT_EQ(stats.measured_received, delivered_stamps.get().size());
}

// A robot whose state comes in but which cannot hear the console yet (its
// servo_cp reader not matched, as happens for a moment during discovery, or
// a bridge that only publishes): the link is not up, nothing is passed on.
TEST(RobotLinkValidation, MeasuredStateWaitsUntilTheRobotCanHearTheConsole) {
  const DdsSettings settings = settings_for(8);
  std::atomic<int> delivered{0};
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm, const MeasuredArm&) { delivered.fetch_add(1); };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  RawPeer bridge(settings.domain_id);
  auto* writer = bridge.writer<geometry_msgs::msg::PoseStampedPubSubType>(
      topic_names(settings).measured_cp[0], 0.010);
  ASSERT_NE(writer, nullptr);
  auto valid = raw_pose("base", 0.0, 1.0, 1);
  ASSERT_TRUE(wait_until([&] {
    writer->write(&valid);
    return (*link)->statistics().measured_while_unheard >= 3;
  }));
  EXPECT_EQ(delivered.load(), 0);
  EXPECT_EQ((*link)->statistics().measured_received, 0u);
  // The bridge subscribes the left arm's commands: now its state counts.
  ASSERT_NE(bridge.reader<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).servo_cp[0]), nullptr);
  ASSERT_TRUE(wait_until([&] {
    writer->write(&valid);
    return delivered.load() > 0;
  }));
  EXPECT_EQ((*link)->statistics().measured_received, static_cast<std::uint64_t>(delivered.load()));
}

TEST(RobotLinkValidation, DeadlineMissedAfterPatientSideStopsPublishing) {
  DdsSettings settings = settings_for(5);
  settings.measured_deadline = 0.050;
  Locked<std::array<int, 2>> missed;
  std::atomic<int> measured{0};
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm, const MeasuredArm&) { measured.fetch_add(1); };
  callbacks.on_deadline_missed = [&](Arm arm) { missed.with([&](auto& m) { ++m[teleop::index_of(arm)]; }); };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;

  MeasuredArmOutput out;
  out.jaw = 0.1;
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_measured(Arm::left, out);
    return measured.load() >= 3;
  }));
  // The patient side goes silent; the watchdog must say so.
  ASSERT_TRUE(wait_until([&] { return missed.get()[0] >= 1; }));
  EXPECT_GE((*link)->statistics().deadline_missed, 1u);
  // The watchdog starts with an arm's first sample, as a Deadline QoS
  // timer does: the right arm, never heard from, does not miss one (link-up
  // is the supervisor's business, not the deadline's).
  EXPECT_EQ(missed.get()[1], 0);
}

// A ROS 2 robot bridge publishing measured_cp with rclcpp's default
// publisher QoS (RELIABLE, VOLATILE, KEEP_LAST 10, no Deadline offered):
// the console matches it (a requested Deadline QoS would refuse it), and its
// own watchdog still reports the silence once the bridge stops.
TEST(RobotLinkValidation, AWriterOfferingNoDeadlineMatchesAndItsSilenceIsStillCaught) {
  DdsSettings settings = settings_for(9);
  settings.measured_deadline = 0.050;
  std::atomic<int> delivered{0};
  Locked<std::array<int, 2>> missed;
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm, const MeasuredArm&) { delivered.fetch_add(1); };
  callbacks.on_deadline_missed = [&](Arm arm) { missed.with([&](auto& m) { ++m[teleop::index_of(arm)]; }); };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  RawPeer bridge(settings.domain_id);
  auto* writer = bridge.writer<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).measured_cp[0]);
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(bridge.reader<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).servo_cp[0]), nullptr);
  auto valid = raw_pose("base", 0.0, 1.0, 1);
  ASSERT_TRUE(wait_until([&] {
    writer->write(&valid);
    return delivered.load() >= 3;
  })) << "a writer that offers no Deadline must match the console's measured_cp reader";
  EXPECT_GE((*link)->statistics().matched_measured_writers, 1u);
  EXPECT_EQ(missed.get()[0], 0) << "no silence yet";
  // The bridge goes silent: reported, for that arm only.
  ASSERT_TRUE(wait_until([&] { return missed.get()[0] >= 1; }));
  EXPECT_GE((*link)->statistics().deadline_missed, 1u);
  EXPECT_EQ(missed.get()[1], 0);
}

// dds.base_frame "pelvis" on both sides: the console's servo_cp carries it on
// the wire and the patient side's measured_cp in it is accepted; a robot
// still in "base" is refused with both frames named.
TEST(RobotLinkValidation, AConfiguredBaseFrameIsUsedBothWaysAndAnyOtherRefused) {
  DdsSettings settings = settings_for(62);
  settings.base_frame = "pelvis";
  Locked<std::optional<ServoCommand>> servo;
  PatientSideCallbacks patient_callbacks;
  patient_callbacks.on_servo_cp = [&](Arm arm, const ServoCommand& c) {
    if (arm == Arm::left) servo.with([&](auto& s) { s = c; });
  };
  auto patient = PatientSideLink::create(settings, patient_callbacks);
  ASSERT_TRUE(patient) << patient.error().message;
  std::atomic<int> delivered{0};
  Locked<std::vector<std::string>> rejected;
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm, const MeasuredArm&) { delivered.fetch_add(1); };
  callbacks.on_rejected = [&](const std::string& topic, const std::string& problem) {
    rejected.with([&](auto& all) { all.push_back(topic + ": " + problem); });
  };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  RawPeer logger(settings.domain_id);  // sees measured_cp as it is on the wire
  auto* wire = logger.reader<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).measured_cp[0]);
  ASSERT_NE(wire, nullptr);

  CommandFrame frame;
  frame.arms[0].published = true;
  frame.arms[0].master_stamp_ns = 1'000'000'000;
  MeasuredArmOutput measured;
  geometry_msgs::msg::PoseStamped on_wire;
  bool seen_on_wire = false;
  ASSERT_TRUE(wait_until([&] {
    (*link)->publish_commands(frame);
    (*patient)->publish_measured(Arm::left, measured);
    seen_on_wire = take_latest(wire, on_wire) || seen_on_wire;
    return servo.get().has_value() && delivered.load() > 0 && seen_on_wire;
  }));
  EXPECT_EQ(servo.get()->pose.frame_id, "pelvis");
  EXPECT_FALSE(servo.get()->pose.problem("pelvis"));
  EXPECT_EQ(on_wire.header().frame_id(), "pelvis");
  EXPECT_TRUE(rejected.get().empty()) << rejected.get().front();

  // A robot that still names its base "base".
  RawPeer bridge(settings.domain_id);
  auto* writer = bridge.writer<geometry_msgs::msg::PoseStampedPubSubType>(topic_names(settings).measured_cp[0]);
  ASSERT_NE(writer, nullptr);
  auto in_base = raw_pose("base", 0.0, 1.0, 7);
  const std::string expected =
      "/lapsurgie/left/measured_cp: frame_id is \"base\", expected \"pelvis\"";
  ASSERT_TRUE(wait_until([&] {
    writer->write(&in_base);
    const auto all = rejected.get();
    return std::find(all.begin(), all.end(), expected) != all.end();
  })) << (rejected.get().empty() ? std::string("nothing rejected") : rejected.get().front());
}

TEST(RobotLinkValidation, NoCallbackAfterDestruction) {
  const DdsSettings settings = settings_for(6);
  std::atomic<bool> destroyed{false};
  std::atomic<int> late_calls{0};
  std::atomic<int> calls{0};
  RobotLinkCallbacks callbacks;
  callbacks.on_measured = [&](Arm, const MeasuredArm&) {
    if (destroyed.load()) late_calls.fetch_add(1);
    calls.fetch_add(1);
  };
  callbacks.on_deadline_missed = [&](Arm) {
    if (destroyed.load()) late_calls.fetch_add(1);
  };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;
  MeasuredArmOutput out;
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_measured(Arm::left, out);
    return calls.load() >= 10;
  }));
  // Destroy while samples are in flight, then keep publishing.
  std::unique_ptr<RobotLink> robot = std::move(link.value());
  robot.reset();
  destroyed.store(true);
  for (int i = 0; i < 200; ++i) (*patient)->publish_measured(Arm::left, out);
  EXPECT_EQ(late_calls.load(), 0);
  // Its readers are gone: the patient side's writers see them unmatched.
  EXPECT_TRUE(wait_until([&] { return (*patient)->statistics().matched_measured_readers == 0; }));
}

}  // namespace
}  // namespace lapsurgie::devices::dds
