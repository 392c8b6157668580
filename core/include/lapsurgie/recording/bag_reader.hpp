#pragma once
// Reads a rosbag2 sqlite3 directory (docs/recording.md "The bag"): the
// topics and every message of every .db3 file in time order. It reads
// what rosbag2 writes (schema 3 and 4) and what BagWriter writes, also a
// bag whose writer was killed (metadata.yaml as of its last commit, or
// missing: the .db3 files in the directory are read then).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/recording/bag_writer.hpp"

namespace lapsurgie::recording {

struct BagMessage {
  const BagTopic* topic = nullptr;  ///< valid while the reader lives
  std::int64_t timestamp_ns = 0;
  std::vector<std::uint8_t> data;  ///< CDR as stored
};

struct BagInfo {
  int metadata_version = 0;  ///< metadata.yaml's version (0: no metadata.yaml)
  std::string storage_identifier;
  std::vector<std::string> relative_file_paths;
  std::int64_t starting_time_ns = 0;
  std::int64_t duration_ns = 0;
  std::uint64_t message_count = 0;
  struct TopicCount {
    BagTopic topic;
    std::uint64_t message_count = 0;
  };
  std::vector<TopicCount> topics;
};

class BagReader {
 public:
  /// Opens read-only; an error names the directory or file and what is wrong.
  static Expected<std::unique_ptr<BagReader>> open(const std::filesystem::path& directory);
  virtual ~BagReader() = default;
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  /// From metadata.yaml when there is one, else counted from the files.
  [[nodiscard]] virtual const BagInfo& info() const = 0;
  [[nodiscard]] virtual const std::vector<BagTopic>& topics() const = 0;
  /// Every message of the named topics (all when empty) in timestamp order
  /// across the files; `on_message` returns false to stop early.
  virtual Expected<void> for_each(const std::vector<std::string>& topic_names,
                                  const std::function<bool(const BagMessage&)>& on_message) const = 0;

 protected:
  BagReader() = default;
};

}  // namespace lapsurgie::recording
