// The bag reader (docs/recording.md "The bag and the journal (files)"): a
// round trip of random payloads, time order across split files, a bag whose
// writer was killed (WAL file left behind), a bag without metadata.yaml.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "lapsurgie/recording/bag_reader.hpp"
#include "lapsurgie/recording/bag_writer.hpp"
#include "recording_fixtures.hpp"

namespace lapsurgie::recording {
namespace {

using namespace lapsurgie::recording::testing;

struct Sent {
  std::string topic;
  std::int64_t timestamp_ns;
  std::vector<std::uint8_t> data;
};

std::vector<Sent> read_all(const BagReader& reader, const std::vector<std::string>& topics = {}) {
  std::vector<Sent> out;
  auto ok = reader.for_each(topics, [&](const BagMessage& message) {
    out.push_back(Sent{message.topic->name, message.timestamp_ns, message.data});
    return true;
  });
  EXPECT_TRUE(ok) << (ok ? "" : ok.error().message);
  return out;
}

// Sorted as the reader must deliver them: by time, ties in writing order.
std::vector<Sent> time_ordered(std::vector<Sent> sent) {
  std::stable_sort(sent.begin(), sent.end(),
                   [](const Sent& a, const Sent& b) { return a.timestamp_ns < b.timestamp_ns; });
  return sent;
}

void expect_same(const std::vector<Sent>& got, const std::vector<Sent>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].topic, expected[i].topic) << i;
    EXPECT_EQ(got[i].timestamp_ns, expected[i].timestamp_ns) << i;
    EXPECT_EQ(got[i].data, expected[i].data) << i;
  }
}

TEST(BagReader, ReadsBackEveryMessageOfARandomRecordingInTimeOrder) {
  const unsigned seed = std::random_device{}();
  std::cout << "seed " << seed << "\n";
  std::mt19937 random(seed);
  const auto directory = fresh_directory("lapsurgie-bagr") / "round";
  BagWriterOptions options{directory};
  options.max_file_bytes = 32 * 1024;  // several files
  auto writer = BagWriter::open(options);
  ASSERT_TRUE(writer) << writer.error().message;
  const std::vector<BagTopic> topics = {
      {"/MTML/measured_cp", "geometry_msgs/msg/PoseStamped", "cdr", offered_qos_yaml(false, 1)},
      {"/console/teleop/enable", "std_msgs/msg/Bool", "cdr", offered_qos_yaml(true, 10)},
      {"/lapsurgie/console/journal", "lapsurgie_msgs/msg/JournalEntry", "cdr", offered_qos_yaml(true, 100)},
  };
  for (const auto& topic : topics) ASSERT_TRUE(writer.value()->add_topic(topic));
  std::vector<Sent> sent;
  std::int64_t t = 1'750'000'000'000'000'000;
  for (int i = 0; i < 600; ++i) {
    const auto topic = static_cast<int>(random() % topics.size());
    // Receive times go back now and then (threads hand messages over late).
    t += static_cast<std::int64_t>(random() % 2'000'000) - 300'000;
    std::vector<std::uint8_t> data(random() % 300);
    for (auto& byte : data) byte = static_cast<std::uint8_t>(random());
    ASSERT_TRUE(writer.value()->write(topic + 1, t, data));
    sent.push_back(Sent{topics[static_cast<std::size_t>(topic)].name, t, data});
    if (i % 25 == 24) ASSERT_TRUE(writer.value()->commit());
  }
  ASSERT_TRUE(writer.value()->close());
  ASSERT_GE(writer.value()->files().size(), 2u);

  auto reader = BagReader::open(directory);
  ASSERT_TRUE(reader) << reader.error().message;
  const BagInfo& info = reader.value()->info();
  EXPECT_EQ(info.metadata_version, 5);
  EXPECT_EQ(info.storage_identifier, "sqlite3");
  EXPECT_EQ(info.message_count, sent.size());
  const auto ordered = time_ordered(sent);
  EXPECT_EQ(info.starting_time_ns, ordered.front().timestamp_ns);
  EXPECT_EQ(info.duration_ns, ordered.back().timestamp_ns - ordered.front().timestamp_ns);
  ASSERT_EQ(reader.value()->topics().size(), topics.size());
  for (std::size_t i = 0; i < topics.size(); ++i) {
    EXPECT_EQ(reader.value()->topics()[i].name, topics[i].name);
    EXPECT_EQ(reader.value()->topics()[i].type, topics[i].type);
    EXPECT_EQ(reader.value()->topics()[i].offered_qos_profiles, topics[i].offered_qos_profiles);
    EXPECT_EQ(info.topics[i].topic.offered_qos_profiles, topics[i].offered_qos_profiles);
    const auto count = std::count_if(sent.begin(), sent.end(), [&](const Sent& s) { return s.topic == topics[i].name; });
    EXPECT_EQ(info.topics[i].message_count, static_cast<std::uint64_t>(count)) << topics[i].name;
  }
  // Messages of one file with equal times come in writing order; across files
  // the order of equal times is the files' order, as writing was.
  expect_same(read_all(*reader.value()), ordered);

  // A topic filter, and stopping early.
  std::vector<Sent> only_bool;
  for (const auto& s : ordered)
    if (s.topic == topics[1].name) only_bool.push_back(s);
  expect_same(read_all(*reader.value(), {topics[1].name}), only_bool);
  int seen = 0;
  ASSERT_TRUE(reader.value()->for_each({}, [&](const BagMessage&) { return ++seen < 7; }));
  EXPECT_EQ(seen, 7);
}

TEST(BagReader, ReadsABagWhoseWriterWasKilledUpToItsLastCommit) {
  const auto directory = fresh_directory("lapsurgie-bagr") / "killed";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child writes, commits and dies without close (as kill -9 would leave it).
    auto writer = BagWriter::open({directory});
    if (!writer) ::_exit(3);
    auto id = writer.value()->add_topic({"/a", "std_msgs/msg/Bool", "cdr", offered_qos_yaml(true, 1)});
    if (!id) ::_exit(4);
    const std::vector<std::uint8_t> data = {0, 1, 0, 0, 1};
    for (int i = 0; i < 10; ++i)
      if (!writer.value()->write(*id, 100 + i, data)) ::_exit(5);
    if (!writer.value()->commit()) ::_exit(6);
    for (int i = 0; i < 5; ++i) (void)writer.value()->write(*id, 200 + i, data);  // never committed
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  ASSERT_TRUE(fs::exists(directory / "killed_0.db3-wal")) << "the test is meant to read through a WAL file";

  auto reader = BagReader::open(directory);
  ASSERT_TRUE(reader) << reader.error().message;
  EXPECT_EQ(reader.value()->info().message_count, 10u);  // metadata.yaml as of the commit
  const auto messages = read_all(*reader.value());
  ASSERT_EQ(messages.size(), 10u);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_EQ(messages[i].timestamp_ns, 100 + static_cast<std::int64_t>(i));
    EXPECT_EQ(messages[i].data, (std::vector<std::uint8_t>{0, 1, 0, 0, 1}));
  }
  // Without metadata.yaml too (killed before its first rewrite): counted from the file.
  fs::remove(directory / "metadata.yaml");
  auto counted = BagReader::open(directory);
  ASSERT_TRUE(counted) << counted.error().message;
  EXPECT_EQ(counted.value()->info().metadata_version, 0);
  EXPECT_EQ(counted.value()->info().message_count, 10u);
  EXPECT_EQ(counted.value()->info().starting_time_ns, 100);
  EXPECT_EQ(counted.value()->info().duration_ns, 9);
  EXPECT_EQ(counted.value()->info().relative_file_paths, std::vector<std::string>{"killed_0.db3"});
  ASSERT_EQ(counted.value()->info().topics.size(), 1u);
  EXPECT_EQ(counted.value()->info().topics[0].message_count, 10u);
  EXPECT_EQ(read_all(*counted.value()).size(), 10u);
}

TEST(BagReader, MergesFilesWhoseTimesOverlap) {
  const auto directory = fresh_directory("lapsurgie-bagr") / "overlap";
  BagWriterOptions options{directory};
  options.max_file_bytes = 1;  // every commit begins a new file
  auto writer = BagWriter::open(options);
  ASSERT_TRUE(writer) << writer.error().message;
  ASSERT_TRUE(writer.value()->add_topic({"/a", "std_msgs/msg/Bool", "cdr", ""}));
  // File 0 holds 10, 30, 50; file 1 holds 20, 40 (a late message after the split).
  for (const std::int64_t t : {10, 30, 50}) ASSERT_TRUE(writer.value()->write(1, t, std::vector<std::uint8_t>{1}));
  ASSERT_TRUE(writer.value()->commit());
  for (const std::int64_t t : {40, 20}) ASSERT_TRUE(writer.value()->write(1, t, std::vector<std::uint8_t>{2}));
  ASSERT_TRUE(writer.value()->close());
  ASSERT_EQ(writer.value()->files().size(), 2u);
  auto reader = BagReader::open(directory);
  ASSERT_TRUE(reader) << reader.error().message;
  std::vector<std::int64_t> times;
  for (const auto& message : read_all(*reader.value())) times.push_back(message.timestamp_ns);
  EXPECT_EQ(times, (std::vector<std::int64_t>{10, 20, 30, 40, 50}));
}

TEST(BagReader, RefusesWhatIsNotABag) {
  const auto directory = fresh_directory("lapsurgie-bagr");
  auto missing = BagReader::open(directory / "nothing");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("nothing"), std::string::npos);
  auto empty = BagReader::open(directory);
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("no metadata.yaml"), std::string::npos) << empty.error().message;
  { std::ofstream(directory / "metadata.yaml") << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n"; }
  auto wrong = BagReader::open(directory);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("metadata.yaml"), std::string::npos) << wrong.error().message;
  { std::ofstream(directory / "metadata.yaml") << "rosbag2_bagfile_information:\n  version: [5]\n"; }
  auto flow = BagReader::open(directory);
  ASSERT_FALSE(flow);
  EXPECT_NE(flow.error().message.find("line 2"), std::string::npos) << flow.error().message;
}

}  // namespace
}  // namespace lapsurgie::recording
