// One commanding console on the patient side (docs/robot-link.md): the gate
// itself, then over real Fast DDS on loopback a second servo_cp writer
// refused (reported once) until the first one leaves, and a second
// console's jaw/servo_jp refused while the first console commands.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "dds/single_writer.hpp"
#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

using testing::Locked;
using testing::RawPeer;
using testing::settings_for;
using testing::wait_until;
using teleop::Arm;
using Handle = SingleWriterGate::Handle;
using Verdict = SingleWriterGate::Verdict;

/// A writer handle of participant `participant`, entity `entity`.
Handle writer(unsigned char participant, unsigned char entity) {
  eprosima::fastrtps::rtps::GUID_t guid;
  guid.guidPrefix.value[0] = participant;
  guid.guidPrefix.value[11] = 1;
  guid.entityId.value[3] = entity;
  Handle handle;
  handle = guid;
  return handle;
}

TEST(SingleWriterGate, TheFirstMatchedOwnsOthersAreRefusedAndReportedOnce) {
  SingleWriterGate gate;
  const Handle a = writer(1, 3);
  const Handle b = writer(2, 3);
  gate.on_matched(a);
  gate.on_matched(b);
  EXPECT_EQ(gate.check(b), Verdict::refused_first);
  EXPECT_EQ(gate.check(b), Verdict::refused);
  EXPECT_TRUE(gate.admit(a));
  EXPECT_FALSE(gate.admit(b));
  EXPECT_EQ(gate.refused(), 3U);
  EXPECT_EQ(gate.writers_refused(), 1U);
  // The owner leaves: the next writer heard takes over.
  gate.on_unmatched(a);
  EXPECT_FALSE(gate.owner().has_value());
  EXPECT_TRUE(gate.admit(b));
  EXPECT_TRUE(gate.owner() == b);
  // The old owner's GUID is never reused; any other writer is now the foreign one.
  EXPECT_EQ(gate.check(a), Verdict::refused_first);
}

TEST(SingleWriterGate, WithoutAMatchTheFirstWriterHeardOwns) {
  SingleWriterGate gate;
  EXPECT_TRUE(gate.admit(writer(2, 3)));
  EXPECT_EQ(gate.check(writer(1, 3)), Verdict::refused_first);
}

TEST(SingleWriterGate, AFollowerAdmitsOnlyTheLeadersConsole) {
  SingleWriterGate servo;
  SingleWriterGate jaw(SingleWriterGate::Clock::duration::zero(), {&servo});
  // No leader owner yet: its own first writer.
  EXPECT_TRUE(jaw.admit(writer(2, 4)));
  servo.on_matched(writer(1, 3));
  EXPECT_TRUE(jaw.admit(writer(1, 4))) << "the servo_cp owner's participant";
  EXPECT_EQ(jaw.check(writer(2, 4)), Verdict::refused_first) << "another console, now that one commands";
  EXPECT_TRUE(jaw.effective_owner() == writer(1, 3));
  servo.on_unmatched(writer(1, 3));
  EXPECT_TRUE(jaw.admit(writer(2, 4))) << "no leader owner: its own rule again";
}

// A crashed console unmatches only when its lease runs out: with a silence,
// an owner of whose console nothing was admitted for that long lets the
// next writer take over; its console's samples on a follower keep it alive.
TEST(SingleWriterGate, AnOwnerSilentForTooLongLetsTheNextWriterTakeOver) {
  using Clock = SingleWriterGate::Clock;
  const Clock::time_point t0 = Clock::now();
  const auto ms = [&](int n) { return t0 + std::chrono::milliseconds(n); };
  SingleWriterGate servo(std::chrono::milliseconds(500));
  SingleWriterGate console_state(std::chrono::milliseconds(500), {&servo});
  servo.on_matched(writer(1, 3), ms(0));
  EXPECT_EQ(servo.check(writer(2, 3), ms(400)), Verdict::refused_first);
  EXPECT_EQ(console_state.check(writer(1, 5), ms(450)), Verdict::admitted) << "the owner's console state";
  EXPECT_EQ(servo.check(writer(2, 3), ms(800)), Verdict::refused) << "kept alive by its console state";
  EXPECT_EQ(servo.check(writer(2, 3), ms(951)), Verdict::admitted) << "silent for more than 500 ms: taken over";
  EXPECT_TRUE(servo.owner(ms(952)) == writer(2, 3));
  EXPECT_EQ(servo.check(writer(1, 3), ms(960)), Verdict::refused_first) << "the old owner is now the foreign one";
  EXPECT_EQ(console_state.check(writer(1, 5), ms(960)), Verdict::refused_first);
}

geometry_msgs::msg::PoseStamped pose_stamped(int sec) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().frame_id("base");
  msg.header().stamp().sec(sec);
  msg.pose().position().x(0.3);
  msg.pose().orientation().w(1.0);
  return msg;
}

using Reports = Locked<std::vector<std::pair<std::string, std::string>>>;

std::size_t second_writer_reports(Reports& reports, const std::string& topic) {
  std::size_t n = 0;
  for (const auto& [t, problem] : reports.get()) {
    if (t == topic && problem.find("a second writer was refused") != std::string::npos) ++n;
  }
  return n;
}

TEST(PatientSideSingleWriter, ASecondServoCpWriterIsRefusedOnceUntilTheFirstLeaves) {
  const DdsSettings settings = settings_for(60);
  const std::string topic = topic_names(settings).servo_cp[0];
  Locked<std::vector<int>> accepted;  // header stamps (s) of the left servo_cp passed on
  Reports reports;
  PatientSideCallbacks callbacks;
  callbacks.on_servo_cp = [&](Arm arm, const ServoCommand& c) {
    if (arm == Arm::left) accepted.with([&](auto& all) { all.push_back(static_cast<int>(c.pose.stamp())); });
  };
  callbacks.on_rejected = [&](const std::string& t, const std::string& problem) {
    reports.with([&](auto& all) { all.emplace_back(t, problem); });
  };
  auto patient = PatientSideLink::create(settings, callbacks);
  ASSERT_TRUE(patient) << patient.error().message;
  const auto stats = [&] { return (*patient)->statistics(); };

  RawPeer first_console(settings.domain_id);
  auto* first = first_console.writer<geometry_msgs::msg::PoseStampedPubSubType>(topic);
  ASSERT_NE(first, nullptr);
  ASSERT_TRUE(wait_until([&] { return stats().matched_command_writers == 1; }));
  RawPeer second_console(settings.domain_id);
  auto* second = second_console.writer<geometry_msgs::msg::PoseStampedPubSubType>(topic);
  ASSERT_NE(second, nullptr);
  ASSERT_TRUE(wait_until([&] { return stats().matched_command_writers == 2; }));

  auto from_first = pose_stamped(1);
  auto from_second = pose_stamped(2);
  ASSERT_TRUE(wait_until([&] {
    first->write(&from_first);
    second->write(&from_second);
    return accepted.get().size() >= 20 && stats().second_writer_samples_dropped >= 20;
  }));
  for (const int stamp : accepted.get()) ASSERT_EQ(stamp, 1) << "only the first writer is followed";
  EXPECT_EQ(second_writer_reports(reports, topic), 1U) << "reported once per foreign writer";
  EXPECT_EQ(stats().second_writers_refused, 1U);
  EXPECT_EQ(stats().rejected, 0U) << "a second writer is not a malformed message";

  // The first console goes away: the second one may take over.
  ASSERT_TRUE(first_console.delete_writer(first));
  ASSERT_TRUE(wait_until([&] { return stats().matched_command_writers == 1; }));
  ASSERT_TRUE(wait_until([&] {
    second->write(&from_second);
    const auto all = accepted.get();
    return !all.empty() && all.back() == 2;
  }));
  EXPECT_EQ(second_writer_reports(reports, topic), 1U);
  EXPECT_EQ(stats().second_writers_refused, 1U);
}

// The jaws follow the console that owns servo_cp: another console's
// jaw/servo_jp is refused (and reported once) while the first one commands.
TEST(PatientSideSingleWriter, TheJawsAreTakenOnlyFromTheCommandingConsole) {
  const DdsSettings settings = settings_for(61);
  const std::string jaw_topic = topic_names(settings).jaw_servo_jp[0];
  Locked<std::vector<double>> jaws;
  Reports reports;
  PatientSideCallbacks callbacks;
  callbacks.on_jaw = [&](Arm arm, double, double jaw) {
    if (arm == Arm::left) jaws.with([&](auto& all) { all.push_back(jaw); });
  };
  callbacks.on_rejected = [&](const std::string& t, const std::string& problem) {
    reports.with([&](auto& all) { all.emplace_back(t, problem); });
  };
  auto patient = PatientSideLink::create(settings, callbacks);
  ASSERT_TRUE(patient) << patient.error().message;
  auto console = RobotLink::create(settings, {});
  ASSERT_TRUE(console) << console.error().message;
  ASSERT_TRUE(wait_until([&] { return (*patient)->statistics().matched_command_writers == 2; }));

  RawPeer other_console(settings.domain_id);
  auto* other_jaw = other_console.writer<sensor_msgs::msg::JointStatePubSubType>(jaw_topic);
  ASSERT_NE(other_jaw, nullptr);
  sensor_msgs::msg::JointState foreign;
  foreign.name({"jaw"});
  foreign.position({0.9});
  CommandFrame frame;
  frame.arms[0].published = true;
  frame.arms[0].jaw = 0.4;
  ASSERT_TRUE(wait_until([&] {
    (*console)->publish_commands(frame);
    other_jaw->write(&foreign);
    return jaws.get().size() >= 10 && second_writer_reports(reports, jaw_topic) >= 1 &&
           (*patient)->statistics().second_writer_samples_dropped >= 10;
  }));
  for (const double jaw : jaws.get()) ASSERT_EQ(jaw, 0.4) << "only the commanding console's jaw";
  EXPECT_EQ(second_writer_reports(reports, jaw_topic), 1U);
  EXPECT_EQ((*patient)->statistics().second_writers_refused, 1U);
}
}  // namespace
}  // namespace lapsurgie::devices::dds
