#pragma once
// A rosbag2 directory with the sqlite3 storage, written as rosbag2 (Humble)
// writes it (docs/recording.md "The bag"): DIR/metadata.yaml (version 5) and
// DIR/<name>_0.db3, _1 … (schema version 3: the tables schema, metadata,
// topics and messages, the index timestamp_idx). Payloads are stored as
// given (CDR with its 4-byte encapsulation header, as on the wire).
//
// Not thread-safe: one thread (the recorder's writer thread, never the
// loop) owns it. Messages are written in transactions; commit() ends the
// current one and rewrites metadata.yaml atomically, so a process killed
// between two commits leaves a bag that opens with everything up to the
// last commit. The owner commits at least every 0.5 s.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::recording {

struct BagTopic {
  std::string name;  ///< ROS name: "/MTML/measured_cp"
  std::string type;  ///< ROS type: "geometry_msgs/msg/PoseStamped"
  std::string serialization_format = "cdr";
  /// rosbag2's YAML list of the writers' QoS ("- history: 1\n  depth: 1\n …");
  /// offered_qos_yaml() builds one.
  std::string offered_qos_profiles;
};

/// rosbag2's offered_qos_profiles text for one writer: reliable or best
/// effort, keep-last `depth`, volatile, default deadline/lifespan/liveliness.
[[nodiscard]] std::string offered_qos_yaml(bool reliable, int depth);

struct BagWriterOptions {
  /// The bag directory; created, and refused if it exists and is not empty.
  std::filesystem::path directory;
  /// A .db3 file that reaches this size is closed and the next one begun
  /// (rosbag2's max_bagfile_size); 0: never split.
  std::uint64_t max_file_bytes = 512ull * 1024 * 1024;
  /// Free space the file system must keep: below it, write() fails with
  /// a message saying so and the writer stops accepting messages
  /// (the recording stops; teleoperation never does).
  std::uint64_t min_free_bytes = 256ull * 1024 * 1024;
  std::string ros_distro = "humble";  ///< the schema table's ros_distro
};

struct BagFileSummary {
  std::string path;  ///< relative to the directory: "<name>_0.db3"
  std::int64_t starting_time_ns = 0;
  std::int64_t duration_ns = 0;
  std::uint64_t message_count = 0;
};

class BagWriter {
 public:
  /// Creates the directory, the first .db3 file and metadata.yaml.
  static Expected<std::unique_ptr<BagWriter>> open(BagWriterOptions options);
  virtual ~BagWriter() = default;
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Registers a topic (in every file from now on); returns its id. A name
  /// registered twice is refused.
  virtual Expected<int> add_topic(const BagTopic& topic) = 0;
  /// Appends one message: `timestamp_ns` is the receive time (system clock,
  /// ns since the epoch, as rosbag2's). Fails once the writer has stopped
  /// (disk space, an SQLite error): stopped() then says why.
  virtual Expected<void> write(int topic_id, std::int64_t timestamp_ns, std::span<const std::uint8_t> cdr) = 0;
  /// Ends the transaction, checks the free space and rewrites
  /// metadata.yaml. A file found over its limit here is closed at the next
  /// write, which begins the next file (so a bag never ends on an empty one).
  virtual Expected<void> commit() = 0;
  /// Commits and closes; metadata.yaml is final. Idempotent.
  virtual Expected<void> close() = 0;

  [[nodiscard]] virtual const std::filesystem::path& directory() const = 0;
  /// Why the writer stopped accepting messages; empty while it runs.
  [[nodiscard]] virtual const std::string& stopped() const = 0;
  [[nodiscard]] virtual std::uint64_t message_count() const = 0;
  [[nodiscard]] virtual std::vector<BagFileSummary> files() const = 0;

 protected:
  BagWriter() = default;
};

}  // namespace lapsurgie::recording
