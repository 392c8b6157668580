// read_recording on bags written directly with core's BagWriter
// (docs/recording.md "Topics and the recorder"): what is missing is an error
// naming the directory; unknown topics are skipped; messages that do not
// decode are counted and named; cycles come in cycle order. No DDS.
#include <gtest/gtest.h>

#include <random>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/recording/recording_reader.hpp"
#include "lapsurgie/recording/bag_writer.hpp"
#include "lapsurgie_msgs/msg/JournalEntryPubSubTypes.h"
#include "lapsurgie_msgs/msg/LoopTelemetryPubSubTypes.h"
#include "lapsurgie_msgs/msg/TaskEventPubSubTypes.h"
#include "dds/conversions.hpp"
#include "recording/message_codec.hpp"
#include "recording_test_support.hpp"

namespace lapsurgie::devices::recording {
namespace {

using lapsurgie::recording::BagTopic;
using lapsurgie::recording::BagWriter;
using lapsurgie::recording::offered_qos_yaml;
using testing::TempDir;

std::unique_ptr<BagWriter> open_bag(const std::filesystem::path& dir) {
  lapsurgie::recording::BagWriterOptions options;
  options.directory = dir;
  options.min_free_bytes = 1024 * 1024;
  auto bag = BagWriter::open(options);
  if (!bag) throw std::runtime_error(bag.error().message);
  return std::move(bag).value();
}

int topic(BagWriter& bag, const std::string& name, const std::string& type) {
  auto id = bag.add_topic(BagTopic{name, type, "cdr", offered_qos_yaml(true, 10)});
  if (!id) throw std::runtime_error(id.error().message);
  return *id;
}

void put(BagWriter& bag, int id, std::int64_t ns, const Bytes& cdr) {
  auto ok = bag.write(id, ns, cdr);
  if (!ok) throw std::runtime_error(ok.error().message);
}

TEST(RecordingReaderErrors, NoBagOrNoTelemetryTopicNamesTheDirectory) {
  TempDir tmp;
  const auto missing = tmp.path() / "nothing-here";
  auto none = read_recording(missing);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find(missing.string()), std::string::npos) << none.error().message;

  const auto dir = tmp.path() / "no-telemetry";
  {
    auto bag = open_bag(dir);
    const int id = topic(*bag, "/lapsurgie/left/measured_cp", "geometry_msgs/msg/PoseStamped");
    put(*bag, id, 1'000, to_cdr<geometry_msgs::msg::PoseStampedPubSubType>(geometry_msgs::msg::PoseStamped{}));
    ASSERT_TRUE(bag->close());
  }
  auto no_telemetry = read_recording(dir);
  ASSERT_FALSE(no_telemetry);
  EXPECT_NE(no_telemetry.error().message.find(dir.string()), std::string::npos);
  EXPECT_NE(no_telemetry.error().message.find("telemetry"), std::string::npos) << no_telemetry.error().message;
}

TEST(RecordingReaderForeign, UnknownTopicsSkippedUndecodableCountedCyclesInOrder) {
  const std::uint64_t seed = 7;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  TempDir tmp;
  const auto dir = tmp.path() / "bag";
  const auto r0 = testing::distinctive_record(10, rng);
  const auto r1 = testing::distinctive_record(11, rng);
  {
    auto bag = open_bag(dir);
    const int telemetry = topic(*bag, "/lapsurgie/console/telemetry", "lapsurgie_msgs/msg/LoopTelemetry");
    const int foreign = topic(*bag, "/camera/image_raw", "sensor_msgs/msg/Image");
    const int servo = topic(*bag, "/lapsurgie/right/servo_cp", "geometry_msgs/msg/PoseStamped");
    const int journal = topic(*bag, "/lapsurgie/console/journal", "lapsurgie_msgs/msg/JournalEntry");
    const int task = topic(*bag, "/lapsurgie/task/event", "lapsurgie_msgs/msg/TaskEvent");
    using lapsurgie_msgs::msg::LoopTelemetryPubSubType;
    // Cycle 11 stamped before cycle 10 (a clock step): still in cycle order.
    put(*bag, telemetry, 2'000, to_cdr<LoopTelemetryPubSubType>(to_message(r1, 2'000)));
    put(*bag, telemetry, 3'000, to_cdr<LoopTelemetryPubSubType>(to_message(r0, 3'000)));
    put(*bag, telemetry, 3'500, Bytes{0x00, 0x01, 0x00, 0x00, 0x42});  // torn: does not decode
    put(*bag, foreign, 2'500, Bytes{1, 2, 3});                         // not ours: never looked at
    geometry_msgs::msg::PoseStamped pose;
    pose.header().stamp(dds::to_time_ns(1'766'000'000'000'000'777));
    pose.pose().position().x(0.125);
    pose.pose().orientation().w(1.0);
    put(*bag, servo, 4'000, to_cdr<geometry_msgs::msg::PoseStampedPubSubType>(pose));
    lapsurgie_msgs::msg::JournalEntry bad;
    bad.kind("gossip");
    bad.name("rumour");
    put(*bag, journal, 5'000, to_cdr<lapsurgie_msgs::msg::JournalEntryPubSubType>(bad));
    lapsurgie_msgs::msg::TaskEvent event;
    event.kind("grasp");
    event.arm("left");
    event.ring(2);
    event.peg(-1);
    event.detail("ring 2 grasped");
    put(*bag, task, 6'000, to_cdr<lapsurgie_msgs::msg::TaskEventPubSubType>(event));
    ASSERT_TRUE(bag->close());
  }
  auto recording = read_recording(dir);
  ASSERT_TRUE(recording) << recording.error().message;
  ASSERT_EQ(recording->cycles.size(), 2u);
  EXPECT_EQ(recording->cycles[0].record.cycle, 10u);
  EXPECT_EQ(recording->cycles[0].wall_ns, 3'000);
  EXPECT_EQ(std::memcmp(&recording->cycles[0].record, &r0, sizeof r0), 0);
  EXPECT_EQ(std::memcmp(&recording->cycles[1].record, &r1, sizeof r1), 0);
  ASSERT_EQ(recording->commands.size(), 1u);
  EXPECT_EQ(recording->commands[0].arm, teleop::Arm::right);
  EXPECT_EQ(recording->commands[0].stamp_ns, 1'766'000'000'000'000'777);
  EXPECT_EQ(recording->commands[0].wall_ns, 4'000);
  EXPECT_EQ(recording->commands[0].position.x(), 0.125);
  ASSERT_EQ(recording->task_events.size(), 1u);
  EXPECT_EQ(recording->task_events[0].kind, "grasp");
  EXPECT_EQ(recording->task_events[0].ring, 2);
  EXPECT_EQ(recording->task_events[0].wall_ns, 6'000);
  EXPECT_TRUE(recording->journal.empty());
  EXPECT_EQ(recording->undecodable, 2u);  // the torn telemetry and the journal kind
  ASSERT_EQ(recording->problems.size(), 2u);
  EXPECT_NE(recording->problems[0].find("/lapsurgie/console/telemetry"), std::string::npos) << recording->problems[0];
  EXPECT_NE(recording->problems[1].find("gossip"), std::string::npos) << recording->problems[1];
  EXPECT_EQ(recording->info.message_count, 7u);
}

}  // namespace
}  // namespace lapsurgie::devices::recording
