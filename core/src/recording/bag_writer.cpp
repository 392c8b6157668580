// The rosbag2 sqlite3 writer (docs/recording.md "The bag and the journal
// (files)"): Humble's tables and index in each .db3 file, a transaction
// per commit, splitting at the size limit, the free-space rule, and
// metadata.yaml rewritten atomically at every commit.

#include "lapsurgie/recording/bag_writer.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <optional>
#include <system_error>

#include "lapsurgie/io/atomic_file.hpp"
#include "recording/bag_metadata.hpp"
#include "recording/sqlite_file.hpp"

namespace lapsurgie::recording {

std::string offered_qos_yaml(bool reliable, int depth) {
  // rmw enums: history 1 keep_last; reliability 1 reliable, 2 best_effort;
  // durability 2 volatile; liveliness 1 automatic; "infinite" durations as rosbag2 writes them.
  const std::string infinite = "    sec: 9223372036\n    nsec: 854775807\n";
  return "- history: 1\n  depth: " + std::to_string(depth) + "\n  reliability: " + (reliable ? "1" : "2") +
         "\n  durability: 2\n  deadline:\n" + infinite + "  lifespan:\n" + infinite +
         "  liveliness: 1\n  liveliness_lease_duration:\n" + infinite +
         "  avoid_ros_namespace_conventions: false";
}

namespace {

namespace fs = std::filesystem;
using detail::SqliteFile;
using detail::SqliteStatement;

// Humble's CREATE statements, character for character (sqlite_master keeps
// them as written, and tools compare schema text).
constexpr const char* kCreateTables[] = {
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);",
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);",
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);",
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, "
    "data BLOB NOT NULL);",
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
};
constexpr int kSchemaVersion = 3;
constexpr int kMetadataVersion = 5;

std::string megabytes(std::uint64_t bytes) { return std::to_string(bytes / (1024 * 1024)) + " MB"; }

// The bag's name: the directory's last component ("runs/trial_3/" → "trial_3").
std::string bag_name(const fs::path& directory) {
  fs::path normal = directory.lexically_normal();
  if (normal.filename().empty()) normal = normal.parent_path();
  std::string name = normal.filename().string();
  return name.empty() || name == "." || name == ".." ? std::string("bag") : name;
}

struct FileState {
  BagFileSummary summary;
  std::int64_t last_ns = 0;
  std::vector<std::uint64_t> topic_counts;  // by topic id - 1
};

class SqliteBagWriter final : public BagWriter {
 public:
  explicit SqliteBagWriter(BagWriterOptions options)
      : options_(std::move(options)), name_(bag_name(options_.directory)) {}
  ~SqliteBagWriter() override { (void)close(); }

  Expected<void> start() {
    auto ok = check_space();
    if (ok) ok = begin_file();
    // Nothing to finish: no metadata.yaml for a bag that never began.
    if (!ok) closed_ = true;
    return ok;
  }

  Expected<int> add_topic(const BagTopic& topic) override {
    if (!stopped_.empty()) return Error{stopped_};
    if (closed_) return Error{where() + ": the bag is closed"};
    if (topic.name.empty() || topic.type.empty())
      return Error{where() + ": a topic needs a name and a type ('" + topic.name + "', '" + topic.type + "')"};
    for (const auto& known : topics_)
      if (known.topic.name == topic.name) return Error{where() + ": topic " + topic.name + " is registered already"};
    topics_.push_back(BagInfo::TopicCount{topic, 0});
    const int id = static_cast<int>(topics_.size());
    if (auto ok = insert_topic(id); !ok) return stop(ok.error().message);
    return id;
  }

  Expected<void> write(int topic_id, std::int64_t timestamp_ns, std::span<const std::uint8_t> cdr) override {
    if (!stopped_.empty()) return Error{stopped_};
    if (closed_) return Error{where() + ": the bag is closed"};
    if (topic_id < 1 || topic_id > static_cast<int>(topics_.size()))
      return Error{where() + ": no topic with id " + std::to_string(topic_id)};
    if (split_pending_) {
      split_pending_ = false;
      if (auto ok = close_file(); !ok) return stop(ok.error().message);
      if (auto ok = begin_file(); !ok) return stop(ok.error().message);
    }
    insert_message_.bind(1, timestamp_ns).bind(2, static_cast<std::int64_t>(topic_id)).bind_blob(3, cdr);
    if (auto ok = insert_message_.run(); !ok)
      return stop(db_->file().string() + ": cannot store a message: " + ok.error().message);
    auto& topic = topics_[static_cast<std::size_t>(topic_id - 1)];
    ++topic.message_count;
    ++message_count_;
    first_ns_ = std::min(first_ns_, timestamp_ns);
    last_ns_ = std::max(last_ns_, timestamp_ns);
    FileState& file = files_.back();
    if (file.summary.message_count == 0) {
      file.summary.starting_time_ns = timestamp_ns;
      file.last_ns = timestamp_ns;
    }
    file.summary.starting_time_ns = std::min(file.summary.starting_time_ns, timestamp_ns);
    file.last_ns = std::max(file.last_ns, timestamp_ns);
    file.summary.duration_ns = file.last_ns - file.summary.starting_time_ns;
    ++file.summary.message_count;
    if (file.topic_counts.size() < topics_.size()) file.topic_counts.resize(topics_.size(), 0);
    ++file.topic_counts[static_cast<std::size_t>(topic_id - 1)];
    return {};
  }

  Expected<void> commit() override {
    if (!stopped_.empty()) return Error{stopped_};
    if (closed_) return Error{where() + ": the bag is closed"};
    if (auto ok = end_transaction(); !ok) return stop(ok.error().message);
    if (options_.max_file_bytes > 0 && files_.back().summary.message_count > 0) {
      auto size = file_bytes();
      if (!size) return stop(size.error().message);
      // The next message begins the next file (no empty file at the end of a bag).
      split_pending_ = *size >= options_.max_file_bytes;
    }
    if (auto ok = write_metadata_file(); !ok) return stop(ok.error().message);
    if (auto space = check_space(); !space) {
      // What is committed stays readable: end the transaction begun above.
      (void)end_transaction(false);
      return stop(space.error().message);
    }
    return {};
  }

  Expected<void> close() override {
    if (closed_) return {};
    closed_ = true;
    Expected<void> result;
    if (db_.has_value()) {
      if (auto ok = end_transaction(false); !ok) {
        (void)db_->execute("ROLLBACK;");  // SQLite may have rolled back already
        in_transaction_ = false;
        if (stopped_.empty()) result = stop(ok.error().message);
      }
      // After a failure, what survived since the last commit is what the file holds.
      if (!stopped_.empty()) recount_current_file();
      if (auto ok = close_file(); !ok && result) result = ok;
    }
    if (auto ok = write_metadata_file(); !ok && result) result = ok;
    return result;
  }

  [[nodiscard]] const fs::path& directory() const override { return options_.directory; }
  [[nodiscard]] const std::string& stopped() const override { return stopped_; }
  [[nodiscard]] std::uint64_t message_count() const override { return message_count_; }
  [[nodiscard]] std::vector<BagFileSummary> files() const override {
    std::vector<BagFileSummary> out;
    for (const auto& file : files_) out.push_back(file.summary);
    return out;
  }

 private:
  [[nodiscard]] std::string where() const { return "bag " + options_.directory.string(); }

  Error stop(const std::string& why) {
    if (stopped_.empty()) stopped_ = why;
    return Error{stopped_};
  }

  Expected<void> check_space() const {
    struct statvfs fs_info {};
    if (::statvfs(options_.directory.c_str(), &fs_info) != 0)
      return Error{"recording stopped: cannot read the free space of " + options_.directory.string() + ": " +
                   std::strerror(errno)};
    const std::uint64_t free_bytes =
        static_cast<std::uint64_t>(fs_info.f_bavail) * static_cast<std::uint64_t>(fs_info.f_frsize);
    if (free_bytes < options_.min_free_bytes)
      return Error{"recording stopped: only " + megabytes(free_bytes) + " free on " + options_.directory.string() +
                   " (the recording keeps " + megabytes(options_.min_free_bytes) + " free)"};
    return {};
  }

  // The counts of the open file as it holds them, replacing what write() counted.
  void recount_current_file() {
    auto statement = db_->prepare("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id;");
    if (!statement) return;  // unreadable: keep what was counted
    FileState& file = files_.back();
    std::vector<std::uint64_t> counts(topics_.size(), 0);
    FileState recounted{BagFileSummary{file.summary.path, 0, 0, 0}, 0, {}};
    for (;;) {
      auto row = statement.value().step();
      if (!row) return;
      if (!*row) break;
      const auto id = statement.value().column_int64(0);
      if (id < 1 || id > static_cast<std::int64_t>(topics_.size())) continue;
      const auto count = static_cast<std::uint64_t>(statement.value().column_int64(1));
      const std::int64_t lo = statement.value().column_int64(2);
      const std::int64_t hi = statement.value().column_int64(3);
      const bool first = recounted.summary.message_count == 0;
      recounted.summary.starting_time_ns = first ? lo : std::min(recounted.summary.starting_time_ns, lo);
      recounted.last_ns = first ? hi : std::max(recounted.last_ns, hi);
      recounted.summary.message_count += count;
      counts[static_cast<std::size_t>(id - 1)] = count;
    }
    recounted.summary.duration_ns = recounted.last_ns - recounted.summary.starting_time_ns;
    file.topic_counts.resize(topics_.size(), 0);
    for (std::size_t i = 0; i < topics_.size(); ++i) topics_[i].message_count += counts[i] - file.topic_counts[i];
    message_count_ += recounted.summary.message_count - file.summary.message_count;
    recounted.topic_counts = counts;
    file = recounted;
    first_ns_ = std::numeric_limits<std::int64_t>::max();
    last_ns_ = std::numeric_limits<std::int64_t>::min();
    for (const auto& each : files_) {
      if (each.summary.message_count == 0) continue;
      first_ns_ = std::min(first_ns_, each.summary.starting_time_ns);
      last_ns_ = std::max(last_ns_, each.last_ns);
    }
  }

  Expected<void> begin_file() {
    const std::string file_name = name_ + "_" + std::to_string(files_.size()) + ".db3";
    auto created = SqliteFile::create(options_.directory / file_name);
    if (!created) return created.error();
    db_.emplace(std::move(created).value());
    // WAL + NORMAL: a commit survives a killed process (docs/recording.md).
    if (auto ok = db_->execute("PRAGMA journal_mode=WAL;"); !ok) return ok;
    if (auto ok = db_->execute("PRAGMA synchronous=NORMAL;"); !ok) return ok;
    for (const char* sql : kCreateTables)
      if (auto ok = db_->execute(sql); !ok) return ok;
    auto schema = db_->prepare("INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)");
    if (!schema) return schema.error();
    schema.value().bind(1, std::int64_t{kSchemaVersion}).bind(2, options_.ros_distro);
    if (auto ok = schema.value().run(); !ok) return db_->error("cannot write the schema row");
    auto insert = db_->prepare("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);");
    if (!insert) return insert.error();
    insert_message_ = std::move(insert).value();
    files_.push_back(FileState{BagFileSummary{file_name, 0, 0, 0}, 0, {}});
    if (auto ok = db_->execute("BEGIN TRANSACTION;"); !ok) return ok;
    in_transaction_ = true;
    // Every topic again, with the same ids, as rosbag2 does after a split.
    for (std::size_t i = 0; i < topics_.size(); ++i)
      if (auto ok = insert_topic(static_cast<int>(i + 1)); !ok) return ok;
    return {};
  }

  Expected<void> insert_topic(int id) {
    const BagTopic& topic = topics_[static_cast<std::size_t>(id - 1)].topic;
    auto insert = db_->prepare(
        "INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) VALUES (?, ?, ?, ?, ?)");
    if (!insert) return insert.error();
    insert.value()
        .bind(1, static_cast<std::int64_t>(id))
        .bind(2, topic.name)
        .bind(3, topic.type)
        .bind(4, topic.serialization_format)
        .bind(5, topic.offered_qos_profiles);
    if (auto ok = insert.value().run(); !ok) return db_->error("cannot register topic " + topic.name);
    return {};
  }

  // Rewrites the metadata row and commits; begins the next transaction unless told not to.
  Expected<void> end_transaction(bool begin_next = true) {
    if (!db_.has_value() || !in_transaction_) return {};
    const std::string text = detail::metadata_yaml(metadata(), false);
    if (auto ok = db_->execute("DELETE FROM metadata;"); !ok) return ok;
    auto insert = db_->prepare("INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)");
    if (!insert) return insert.error();
    insert.value().bind(1, std::int64_t{kMetadataVersion}).bind(2, text);
    if (auto ok = insert.value().run(); !ok) return db_->error("cannot write the metadata row");
    if (auto ok = db_->execute("COMMIT;"); !ok) return ok;
    in_transaction_ = false;
    if (!begin_next) return {};
    if (auto ok = db_->execute("BEGIN TRANSACTION;"); !ok) return ok;
    in_transaction_ = true;
    return {};
  }

  Expected<std::uint64_t> file_bytes() const {
    // The database's size as SQLite sees it, WAL frames included (the
    // .db3 file itself grows only at checkpoints).
    auto pages = db_->prepare("PRAGMA page_count;");
    auto page_size = db_->prepare("PRAGMA page_size;");
    if (!pages) return pages.error();
    if (!page_size) return page_size.error();
    auto a = pages.value().step();
    auto b = page_size.value().step();
    if (!a || !b) return db_->error("cannot read the file's size");
    return static_cast<std::uint64_t>(pages.value().column_int64(0)) *
           static_cast<std::uint64_t>(page_size.value().column_int64(0));
  }

  Expected<void> close_file() {
    if (!db_.has_value()) return {};
    if (auto ok = end_transaction(false); !ok) return ok;
    insert_message_ = SqliteStatement();
    auto ok = db_->close();
    db_.reset();
    return ok;
  }

  [[nodiscard]] detail::BagMetadata metadata() const {
    detail::BagMetadata out;
    BagInfo& info = out.info;
    info.metadata_version = kMetadataVersion;
    info.storage_identifier = "sqlite3";
    for (const auto& file : files_) {
      info.relative_file_paths.push_back(file.summary.path);
      out.files.push_back(file.summary);
    }
    info.message_count = message_count_;
    info.starting_time_ns = message_count_ > 0 ? first_ns_ : 0;
    info.duration_ns = message_count_ > 0 ? last_ns_ - first_ns_ : 0;
    info.topics = topics_;
    return out;
  }

  Expected<void> write_metadata_file() const {
    auto written = io::write_file_atomically(options_.directory / "metadata.yaml", detail::metadata_yaml(metadata(), true));
    if (!written) return written.error();
    return {};
  }

  BagWriterOptions options_;
  std::string name_;
  std::optional<SqliteFile> db_;
  SqliteStatement insert_message_;
  bool in_transaction_ = false;
  bool split_pending_ = false;
  bool closed_ = false;
  std::string stopped_;
  std::vector<BagInfo::TopicCount> topics_;  // id = index + 1
  std::vector<FileState> files_;
  std::uint64_t message_count_ = 0;
  std::int64_t first_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t last_ns_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace

Expected<std::unique_ptr<BagWriter>> BagWriter::open(BagWriterOptions options) {
  if (options.directory.empty()) return Error{"bag: no directory given"};
  std::error_code ec;
  if (fs::exists(options.directory, ec)) {
    if (!fs::is_directory(options.directory, ec))
      return Error{"bag " + options.directory.string() + ": exists and is not a directory"};
    if (!fs::is_empty(options.directory, ec))
      return Error{"bag " + options.directory.string() +
                   ": the directory is not empty (a recording never writes into another one)"};
  } else if (!fs::create_directories(options.directory, ec) && ec) {
    return Error{"bag " + options.directory.string() + ": cannot create the directory: " + ec.message()};
  }
  auto writer = std::make_unique<SqliteBagWriter>(std::move(options));
  if (auto ok = writer->start(); !ok) return ok.error();
  if (auto ok = writer->commit(); !ok) return ok.error();
  return std::unique_ptr<BagWriter>(std::move(writer));
}

}  // namespace lapsurgie::recording
