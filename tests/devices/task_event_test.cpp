// The simulated task's events over real Fast DDS on loopback (docs/study.md
// "Task events on DDS"): the patient side's TaskEventPublisher to the
// console's TaskEventSource, malformed samples refused at the console's edge,
// one writer per topic, the bounded queue, and the DDS-Security permission
// (only the robot enclave publishes the topic). Domains 150 + 74 … 78.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds_test_support.hpp"
#include "lapsurgie/devices/dds/task_event_publisher.hpp"
#include "lapsurgie/devices/dds/task_event_reader.hpp"
#include "lapsurgie/devices/dds/task_event_topic.hpp"
#include "lapsurgie/devices/security/keystore.hpp"
#include "lapsurgie_msgs/msg/TaskEventPubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

using sim::TaskEvent;
using sim::TaskEventKind;
using teleop::Arm;
using testing::RawPeer;
using testing::settings_for;
using testing::wait_until;

constexpr auto kDiscovery = std::chrono::milliseconds(15000);

TaskEvent event(double t, TaskEventKind kind, std::optional<Arm> arm, int ring, int peg = -1,
                std::optional<study::ErrorType> error = std::nullopt, std::string detail = {}) {
  TaskEvent e;
  e.t = t;
  e.kind = kind;
  e.arm = arm;
  e.ring = ring;
  e.peg = peg;
  e.error = error;
  e.detail = std::move(detail);
  return e;
}

std::unique_ptr<TaskEventPublisher> publisher_for(const DdsSettings& settings) {
  auto made = TaskEventPublisher::create(settings);
  if (!made) throw std::runtime_error(made.error().message);
  return std::move(made).value();
}

std::unique_ptr<TaskEventReader> reader_for(const DdsSettings& settings,
                                            std::size_t capacity = TaskEventReader::kDefaultCapacity) {
  auto made = TaskEventReader::create(settings, capacity);
  if (!made) throw std::runtime_error(made.error().message);
  return std::move(made).value();
}

/// Readers matched by a raw writer: a volatile sample written before that is lost.
int writer_matched(eprosima::fastdds::dds::DataWriter* writer) {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.current_count;
}

/// Takes events from `source` until `n` have come (or the discovery timeout).
std::vector<TaskEvent> take_n(TaskEventSource& source, std::size_t n) {
  std::vector<TaskEvent> all;
  wait_until([&] {
    for (auto& e : source.take_task_events()) all.push_back(std::move(e));
    return all.size() >= n;
  }, kDiscovery);
  return all;
}

lapsurgie_msgs::msg::TaskEvent raw(double t, const std::string& kind, const std::string& error_type,
                                   const std::string& arm, int ring, int peg, const std::string& detail = "") {
  lapsurgie_msgs::msg::TaskEvent msg;
  msg.t(t);
  msg.kind(kind);
  msg.error_type(error_type);
  msg.arm(arm);
  msg.ring(ring);
  msg.peg(peg);
  msg.detail(detail);
  return msg;
}

TEST(TaskEventLink, TheConsoleReadsThePatientSidesEventsInOrder) {
  const DdsSettings settings = settings_for(74);
  EXPECT_EQ(task_event_topic(settings), "/lapsurgie/task/event");
  auto reader = reader_for(settings);
  auto publisher = publisher_for(settings);
  ASSERT_TRUE(wait_until([&] { return publisher->statistics().matched_readers > 0; }, kDiscovery));
  const std::vector<TaskEvent> sent{
      event(10.0, TaskEventKind::touch, Arm::left, 0),
      event(10.5, TaskEventKind::grasp, Arm::left, 0),
      event(12.25, TaskEventKind::handoff, Arm::right, 0),
      event(13.0, TaskEventKind::error, Arm::right, 1, 2, study::ErrorType::stretch_pegs,
            "pulled 12 mm sideways\non its peg"),
      event(14.0, TaskEventKind::placed, std::nullopt, 0, 3),
      event(15.0, TaskEventKind::dropped, std::nullopt, 2),
      event(16.0, TaskEventKind::error, Arm::left, -1, -1, study::ErrorType::collision, "left tip hit the floor"),
  };
  for (const TaskEvent& e : sent) EXPECT_TRUE(publisher->publish(e));
  const std::vector<TaskEvent> got = take_n(*reader, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[i].t, sent[i].t);
    EXPECT_EQ(got[i].kind, sent[i].kind);
    EXPECT_EQ(got[i].error, sent[i].error);
    EXPECT_EQ(got[i].arm, sent[i].arm);
    EXPECT_EQ(got[i].ring, sent[i].ring);
    EXPECT_EQ(got[i].peg, sent[i].peg);
  }
  // Text is made safe on the way: the newline cannot forge a log line.
  EXPECT_EQ(got[3].detail, "pulled 12 mm sideways\xEF\xBF\xBDon its peg");
  EXPECT_EQ(got[6].detail, "left tip hit the floor");
  const auto stats = reader->statistics();
  EXPECT_EQ(stats.received, sent.size());
  EXPECT_EQ(stats.rejected, 0U);
  EXPECT_EQ(stats.dropped, 0U);
  EXPECT_EQ(publisher->statistics().published, sent.size());
  EXPECT_TRUE(reader->take_task_events().empty());
}

TEST(TaskEventLink, MalformedSamplesAreRefusedAndCountedAtTheConsole) {
  const DdsSettings settings = settings_for(75);
  auto reader = reader_for(settings);
  RawPeer peer(settings.domain_id);
  auto* writer = peer.writer<lapsurgie_msgs::msg::TaskEventPubSubType>(task_event_topic(settings));
  ASSERT_NE(writer, nullptr);
  ASSERT_TRUE(wait_until([&] { return writer_matched(writer) == 1; }, kDiscovery));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<lapsurgie_msgs::msg::TaskEvent, std::string>> bad{
      {raw(1.0, "poke", "", "left", 0, -1), "kind 'poke'"},
      {raw(1.0, "error", "sneeze", "left", 0, -1), "error_type 'sneeze'"},
      {raw(1.0, "error", "", "left", 0, -1), "error_type ''"},
      {raw(1.0, "grasp", "drop", "left", 0, -1), "must be empty unless kind is error"},
      {raw(1.0, "grasp", "", "middle", 0, -1), "arm 'middle'"},
      {raw(nan, "grasp", "", "left", 0, -1), "t must be a finite"},
      {raw(std::numeric_limits<double>::infinity(), "touch", "", "", 0, -1), "t must be a finite"},
      {raw(1.0, "placed", "", "", -2, 1), "ring -2"},
      {raw(1.0, "placed", "", "", 1, -7), "peg -7"},
  };
  for (auto& [msg, _] : bad) ASSERT_TRUE(writer->write(&msg));
  auto good = raw(2.0, "error", "straw", "", -1, -1, "straw 3 moved 8 mm");
  ASSERT_TRUE(writer->write(&good));
  const std::vector<TaskEvent> got = take_n(*reader, 1);
  ASSERT_TRUE(wait_until([&] { return reader->statistics().rejected >= bad.size(); }, kDiscovery));
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].kind, TaskEventKind::error);
  EXPECT_EQ(got[0].error, study::ErrorType::straw);
  EXPECT_FALSE(got[0].arm.has_value());
  EXPECT_EQ(got[0].detail, "straw 3 moved 8 mm");
  const auto stats = reader->statistics();
  EXPECT_EQ(stats.rejected, bad.size());
  EXPECT_EQ(stats.received, 1U);
  const std::vector<std::string> problems = reader->take_problems();
  ASSERT_EQ(problems.size(), bad.size());
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(problems[i].rfind("/lapsurgie/task/event: ", 0), 0U) << problems[i];
    EXPECT_NE(problems[i].find(bad[i].second), std::string::npos) << problems[i];
  }
  EXPECT_TRUE(reader->take_problems().empty());
}

TEST(TaskEventLink, ASecondWritersEventsAreDroppedAndCounted) {
  const DdsSettings settings = settings_for(76);
  auto reader = reader_for(settings);
  auto publisher = publisher_for(settings);
  ASSERT_TRUE(wait_until([&] { return reader->statistics().matched_writers == 1; }, kDiscovery));
  RawPeer other(settings.domain_id);  // a second simulator on the domain
  auto* writer = other.writer<lapsurgie_msgs::msg::TaskEventPubSubType>(task_event_topic(settings));
  ASSERT_NE(writer, nullptr);
  ASSERT_TRUE(wait_until([&] { return reader->statistics().matched_writers == 2; }, kDiscovery));
  ASSERT_TRUE(wait_until([&] { return writer_matched(writer) == 1; }, kDiscovery));
  auto foreign = raw(1.0, "touch", "", "left", 4, -1);
  ASSERT_TRUE(writer->write(&foreign));
  ASSERT_TRUE(wait_until([&] { return reader->statistics().second_writer_samples_dropped >= 1; }, kDiscovery))
      << "received " << reader->statistics().received << ", rejected " << reader->statistics().rejected;
  ASSERT_TRUE(publisher->publish(event(2.0, TaskEventKind::touch, Arm::right, 1)));
  const std::vector<TaskEvent> got = take_n(*reader, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].arm, Arm::right);
  EXPECT_EQ(got[0].ring, 1);
  const auto stats = reader->statistics();
  EXPECT_EQ(stats.second_writers_refused, 1U);
  EXPECT_EQ(stats.second_writer_samples_dropped, 1U);
  EXPECT_EQ(stats.received, 1U);
  const auto problems = reader->take_problems();
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_NE(problems[0].find("a second writer was refused"), std::string::npos) << problems[0];
}

TEST(TaskEventLink, AFullQueueDropsTheNewestAndCountsThem) {
  const DdsSettings settings = settings_for(77);
  EXPECT_FALSE(TaskEventReader::create(settings, 0));
  auto reader = reader_for(settings, 2);
  auto publisher = publisher_for(settings);
  ASSERT_TRUE(wait_until([&] { return publisher->statistics().matched_readers > 0; }, kDiscovery));
  for (int ring = 0; ring < 5; ++ring) ASSERT_TRUE(publisher->publish(event(ring, TaskEventKind::touch, Arm::left, ring)));
  ASSERT_TRUE(wait_until([&] {
    const auto s = reader->statistics();
    return s.received + s.dropped >= 5;
  }, kDiscovery));
  const auto stats = reader->statistics();
  EXPECT_EQ(stats.received, 2U);
  EXPECT_EQ(stats.dropped, 3U);
  const auto got = reader->take_task_events();
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].ring, 0);
  EXPECT_EQ(got[1].ring, 1);
}

/// A keystore of this test binary's own (console, robot, dvrk enclaves).
struct Keystore {
  std::filesystem::path root;
  Keystore() {
    std::string pattern = (std::filesystem::temp_directory_path() / "lapsurgie-task-event-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp");
    root = pattern;
    if (auto made = security::init_keystore(root.string()); !made) throw std::runtime_error(made.error().message);
  }
  ~Keystore() {
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
};

TEST(TaskEventLink, OnlyTheRobotEnclaveMayPublishTheTaskTopic) {
  const Keystore keystore;
  DdsSettings robot = settings_for(78);
  robot.security_keystore = keystore.root.string();
  robot.security_enclave = "robot";
  DdsSettings console = robot;
  console.security_enclave = "console";
  auto reader = reader_for(console);
  // The console's own enclave may not publish it: Fast DDS refuses the writer.
  EXPECT_FALSE(TaskEventPublisher::create(console));
  auto publisher = publisher_for(robot);
  EXPECT_TRUE(wait_until([&] {
    publisher->publish(event(1.0, TaskEventKind::grasp, Arm::left, 0));
    return reader->statistics().received > 0;
  }, kDiscovery));
  const auto got = reader->take_task_events();
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got[0].kind, TaskEventKind::grasp);
}

}  // namespace
}  // namespace lapsurgie::devices::dds
