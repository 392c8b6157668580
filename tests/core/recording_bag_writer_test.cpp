// The bag writer (docs/recording.md "The bag and the journal (files)"):
// rosbag2 Humble's schema character for character, metadata.yaml line by
// line, splitting, topics in every file, the refusals and the disk rule.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "lapsurgie/recording/bag_reader.hpp"
#include "lapsurgie/recording/bag_writer.hpp"
#include "recording_fixtures.hpp"

namespace lapsurgie::recording {
namespace {

using namespace lapsurgie::recording::testing;

std::vector<std::uint8_t> bytes(std::size_t size, std::uint8_t fill) { return std::vector<std::uint8_t>(size, fill); }

BagTopic pose_topic(const std::string& name) {
  return BagTopic{name, "geometry_msgs/msg/PoseStamped", "cdr", offered_qos_yaml(true, 1)};
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

TEST(BagWriter, TablesAreRosbag2HumblesCreateStatements) {
  const auto directory = fresh_directory("lapsurgie-bag") / "schema_bag";
  auto writer = BagWriter::open({directory});
  ASSERT_TRUE(writer) << writer.error().message;
  ASSERT_TRUE(writer.value()->add_topic(pose_topic("/a")));
  ASSERT_TRUE(writer.value()->close());
  const auto file = directory / "schema_bag_0.db3";
  // rosbag2 Humble's sqlite_storage.cpp initialize(), as sqlite_master keeps them.
  const std::vector<std::string> expected = {
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL)",
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL)",
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
      "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL)",
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, "
      "data BLOB NOT NULL)",
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC)",
  };
  EXPECT_EQ(query_texts(file, "SELECT sql FROM sqlite_master ORDER BY rowid"), expected);
  EXPECT_EQ(query_texts(file, "SELECT schema_version || ',' || ros_distro FROM schema"),
            std::vector<std::string>{"3,humble"});
  EXPECT_EQ(query_texts(file, "PRAGMA journal_mode"), std::vector<std::string>{"wal"});
  // The metadata row: version 5, metadata.yaml's text without the top-level key.
  EXPECT_EQ(query_texts(file, "SELECT metadata_version FROM metadata"), std::vector<std::string>{"5"});
  std::string unindented;
  for (const auto& line : lines_of(read_text(directory / "metadata.yaml"))) {
    if (line == "rosbag2_bagfile_information:") continue;
    ASSERT_EQ(line.substr(0, 2), "  ") << line;
    unindented += line.substr(2) + "\n";
  }
  EXPECT_EQ(query_texts(file, "SELECT metadata FROM metadata"), std::vector<std::string>{unindented});
}

TEST(BagWriter, MetadataYamlIsRosbag2sLineByLine) {
  const auto directory = fresh_directory("lapsurgie-bag") / "trial_7";
  auto writer = BagWriter::open({directory});
  ASSERT_TRUE(writer) << writer.error().message;
  auto& bag = *writer.value();
  const auto id = bag.add_topic(pose_topic("/lapsurgie/left/servo_cp"));
  ASSERT_TRUE(id);
  const auto payload = bytes(12, 7);
  ASSERT_TRUE(bag.write(*id, 1'700'000'000'000'000'500, payload));
  ASSERT_TRUE(bag.write(*id, 1'700'000'000'000'000'000, payload));
  ASSERT_TRUE(bag.write(*id, 1'700'000'001'000'000'000, payload));
  ASSERT_TRUE(bag.close());
  const std::vector<std::string> expected = {
      "rosbag2_bagfile_information:",
      "  version: 5",
      "  storage_identifier: sqlite3",
      "  relative_file_paths:",
      "    - trial_7_0.db3",
      "  duration:",
      "    nanoseconds: 1000000000",
      "  starting_time:",
      "    nanoseconds_since_epoch: 1700000000000000000",
      "  message_count: 3",
      "  topics_with_message_count:",
      "    - topic_metadata:",
      "        name: /lapsurgie/left/servo_cp",
      "        type: geometry_msgs/msg/PoseStamped",
      "        serialization_format: cdr",
      "        offered_qos_profiles: \"- history: 1\\n  depth: 1\\n  reliability: 1\\n  durability: 2\\n  "
      "deadline:\\n    sec: 9223372036\\n    nsec: 854775807\\n  lifespan:\\n    sec: 9223372036\\n    "
      "nsec: 854775807\\n  liveliness: 1\\n  liveliness_lease_duration:\\n    sec: 9223372036\\n    "
      "nsec: 854775807\\n  avoid_ros_namespace_conventions: false\"",
      "      message_count: 3",
      "  compression_format: \"\"",
      "  compression_mode: \"\"",
      "  files:",
      "    - path: trial_7_0.db3",
      "      starting_time:",
      "        nanoseconds_since_epoch: 1700000000000000000",
      "      duration:",
      "        nanoseconds: 1000000000",
      "      message_count: 3",
  };
  const auto lines = lines_of(read_text(directory / "metadata.yaml"));
  ASSERT_EQ(lines.size(), expected.size());
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i], expected[i]) << "line " << i + 1;
}

TEST(BagWriter, SplitsIntoNumberedFilesWithTheCountsOfEachInMetadata) {
  const auto directory = fresh_directory("lapsurgie-bag") / "split";
  BagWriterOptions options{directory};
  options.max_file_bytes = 64 * 1024;
  auto writer = BagWriter::open(options);
  ASSERT_TRUE(writer) << writer.error().message;
  auto& bag = *writer.value();
  const auto first = bag.add_topic(pose_topic("/first"));
  ASSERT_TRUE(first);
  std::int64_t t = 1'000;
  int written = 0;
  std::optional<int> late;
  while (bag.files().size() < 3) {
    // The second topic appears once the first split happened: it must be in files 1 and 2, not 0.
    if (bag.files().size() == 2 && !late) {
      late = bag.add_topic(BagTopic{"/late", "std_msgs/msg/Bool", "cdr", offered_qos_yaml(false, 5)}).value();
    }
    for (int i = 0; i < 4; ++i, ++written) ASSERT_TRUE(bag.write(late ? *late : *first, t += 10, bytes(4000, 1)));
    ASSERT_TRUE(bag.commit());
    ASSERT_LT(written, 1000) << "no split happened";
  }
  ASSERT_TRUE(bag.close());
  const auto files = bag.files();
  ASSERT_EQ(files.size(), 3u);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(files[i].path, "split_" + std::to_string(i) + ".db3");
    const auto file = directory / files[i].path;
    EXPECT_EQ(static_cast<std::uint64_t>(query_int(file, "SELECT COUNT(*) FROM messages")), files[i].message_count);
    EXPECT_EQ(query_int(file, "SELECT MIN(timestamp) FROM messages"), files[i].starting_time_ns);
    EXPECT_EQ(query_int(file, "SELECT MAX(timestamp) - MIN(timestamp) FROM messages"), files[i].duration_ns);
    const auto topics = query_texts(file, "SELECT id || ' ' || name FROM topics ORDER BY id");
    if (i == 0)
      EXPECT_EQ(topics, std::vector<std::string>{"1 /first"});
    else
      EXPECT_EQ(topics, (std::vector<std::string>{"1 /first", "2 /late"})) << files[i].path;
    total += files[i].message_count;
  }
  EXPECT_EQ(total, static_cast<std::uint64_t>(written));
  EXPECT_EQ(bag.message_count(), total);
  // metadata.yaml lists the three files with those counts.
  auto reader = BagReader::open(directory);
  ASSERT_TRUE(reader) << reader.error().message;
  EXPECT_EQ(reader.value()->info().relative_file_paths,
            (std::vector<std::string>{"split_0.db3", "split_1.db3", "split_2.db3"}));
  const std::string yaml = read_text(directory / "metadata.yaml");
  for (const auto& file : files) {
    const std::string entry = "    - path: " + file.path + "\n      starting_time:\n        nanoseconds_since_epoch: " +
                              std::to_string(file.starting_time_ns) + "\n      duration:\n        nanoseconds: " +
                              std::to_string(file.duration_ns) + "\n      message_count: " +
                              std::to_string(file.message_count) + "\n";
    EXPECT_NE(yaml.find(entry), std::string::npos) << entry;
  }
  EXPECT_NE(yaml.find("  message_count: " + std::to_string(total) + "\n"), std::string::npos);
}

TEST(BagWriter, RefusesADirectoryThatIsNotEmpty) {
  const auto directory = fresh_directory("lapsurgie-bag");
  { std::ofstream(directory / "something.txt") << "x"; }
  auto writer = BagWriter::open({directory});
  ASSERT_FALSE(writer);
  EXPECT_NE(writer.error().message.find(directory.string()), std::string::npos) << writer.error().message;
  EXPECT_NE(writer.error().message.find("not empty"), std::string::npos) << writer.error().message;
  EXPECT_FALSE(fs::exists(directory / "metadata.yaml"));
}

TEST(BagWriter, RefusesATopicTwiceAndAnUnknownTopicId) {
  const auto directory = fresh_directory("lapsurgie-bag") / "topics";
  auto writer = BagWriter::open({directory});
  ASSERT_TRUE(writer) << writer.error().message;
  ASSERT_TRUE(writer.value()->add_topic(pose_topic("/a")));
  const auto twice = writer.value()->add_topic(pose_topic("/a"));
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("/a"), std::string::npos);
  const auto unknown = writer.value()->write(2, 1, bytes(4, 0));
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("id 2"), std::string::npos) << unknown.error().message;
  // Refusals are the caller's mistakes: the recording goes on.
  EXPECT_TRUE(writer.value()->stopped().empty());
  EXPECT_TRUE(writer.value()->write(1, 1, bytes(4, 0)));
}

TEST(BagWriter, StopsWithAMessageWhenTheDiskIsBelowTheFreeSpaceItKeeps) {
  const auto directory = fresh_directory("lapsurgie-bag") / "full";
  BagWriterOptions options{directory};
  options.min_free_bytes = std::numeric_limits<std::uint64_t>::max();  // no disk has that much free
  auto writer = BagWriter::open(options);
  ASSERT_FALSE(writer);
  const std::string& message = writer.error().message;
  EXPECT_EQ(message.rfind("recording stopped: only ", 0), 0u) << message;
  EXPECT_NE(message.find(" MB free on " + directory.string() + " (the recording keeps "), std::string::npos)
      << message;
  EXPECT_NE(message.find(" MB free)"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(directory / "metadata.yaml"));
}

TEST(BagWriter, KeepsWritingWhileTheDiskHasTheFreeSpaceItKeeps) {
  const auto directory = fresh_directory("lapsurgie-bag") / "room";
  BagWriterOptions options{directory};
  options.min_free_bytes = 1;  // the other side of the rule above
  auto writer = BagWriter::open(options);
  ASSERT_TRUE(writer) << writer.error().message;
  const auto id = writer.value()->add_topic(pose_topic("/a"));
  ASSERT_TRUE(id);
  ASSERT_TRUE(writer.value()->write(*id, 5, bytes(3, 2)));
  EXPECT_TRUE(writer.value()->commit());
  EXPECT_TRUE(writer.value()->stopped().empty());
}

TEST(BagWriter, AFailingWriteStopsTheRecordingAndKeepsWhatWasCommitted) {
  const auto directory = fresh_directory("lapsurgie-bag") / "efbig";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Files of this process may not grow past 256 KiB: SQLite's writes fail as on a full disk.
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{256 * 1024, 256 * 1024};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(2);
    auto writer = BagWriter::open({directory});
    if (!writer) ::_exit(3);
    auto& bag = *writer.value();
    const int id = bag.add_topic(pose_topic("/a")).value();
    bool failed = false;
    for (int commit = 0; commit < 100 && !failed; ++commit) {
      for (int i = 0; i < 10 && !failed; ++i) failed = !bag.write(id, commit * 10 + i, bytes(3000, 9));
      if (!failed) failed = !bag.commit();
    }
    if (!failed) ::_exit(10);
    if (bag.stopped().find("SQLite") == std::string::npos) ::_exit(11);
    if (bag.write(id, 5000, bytes(1, 1))) ::_exit(12);  // stopped: nothing more is taken
    (void)bag.close();
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "2/3: set-up, 10: no write failed, 11: no SQLite reason, 12: a write was taken";
  // What was committed is a bag whose metadata.yaml agrees with its file.
  auto reader = BagReader::open(directory);
  ASSERT_TRUE(reader) << reader.error().message;
  const auto rows = query_int(directory / "efbig_0.db3", "SELECT COUNT(*) FROM messages");
  EXPECT_GT(rows, 0);
  EXPECT_EQ(reader.value()->info().message_count, static_cast<std::uint64_t>(rows));
  EXPECT_EQ(reader.value()->info().topics.at(0).message_count, static_cast<std::uint64_t>(rows));
  EXPECT_EQ(reader.value()->info().duration_ns,
            query_int(directory / "efbig_0.db3", "SELECT MAX(timestamp) - MIN(timestamp) FROM messages"));
}

TEST(BagWriter, CloseIsIdempotentAndWritesAfterItAreRefused) {
  const auto directory = fresh_directory("lapsurgie-bag") / "closed";
  auto writer = BagWriter::open({directory});
  ASSERT_TRUE(writer) << writer.error().message;
  const auto id = writer.value()->add_topic(pose_topic("/a"));
  ASSERT_TRUE(id);
  ASSERT_TRUE(writer.value()->close());
  ASSERT_TRUE(writer.value()->close());
  EXPECT_FALSE(writer.value()->write(*id, 1, bytes(1, 1)));
  EXPECT_FALSE(fs::exists(directory / "closed_0.db3-wal")) << "a closed file keeps no WAL";
}

}  // namespace
}  // namespace lapsurgie::recording
