// The rosbag2 sqlite3 reader (docs/recording.md "The bag and the journal
// (files)"): metadata.yaml when there is one, the .db3 files read-only
// (a WAL file of a killed writer included), messages merged by time.

#include "lapsurgie/recording/bag_reader.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <queue>
#include <sstream>
#include <system_error>

#include "recording/bag_metadata.hpp"
#include "recording/sqlite_file.hpp"

namespace lapsurgie::recording {
namespace {

namespace fs = std::filesystem;
using detail::SqliteFile;
using detail::SqliteStatement;

struct OpenFile {
  SqliteFile db;
  std::map<std::int64_t, std::size_t> topic_index;  // file's topic id → index in topics_
};

// "<name>_12.db3" → 12 (files sort by their number, not as text).
long file_number(const std::string& name) {
  const auto underscore = name.rfind('_');
  const auto dot = name.rfind('.');
  if (underscore == std::string::npos || dot == std::string::npos || dot <= underscore + 1) return -1;
  try {
    return std::stol(name.substr(underscore + 1, dot - underscore - 1));
  } catch (...) {
    return -1;
  }
}

class SqliteBagReader final : public BagReader {
 public:
  Expected<void> load(const fs::path& directory) {
    directory_ = directory;
    std::error_code ec;
    if (!fs::is_directory(directory, ec)) return Error{"bag " + directory.string() + ": not a directory"};
    std::vector<std::string> names;
    const fs::path yaml = directory / "metadata.yaml";
    if (fs::exists(yaml, ec)) {
      std::ifstream in(yaml, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      if (!in && !in.eof()) return Error{yaml.string() + ": cannot read"};
      auto metadata = detail::parse_metadata_yaml(text.str(), yaml.string());
      if (!metadata) return metadata.error();
      if (metadata->info.storage_identifier != "sqlite3")
        return Error{yaml.string() + ": storage_identifier is '" + metadata->info.storage_identifier +
                     "' (this reader takes sqlite3)"};
      info_ = metadata->info;
      names = info_.relative_file_paths;
    }
    // Files the metadata does not list yet (a writer killed right after a split), or all without one.
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(directory, ec))
      if (entry.path().extension() == ".db3") found.push_back(entry.path().filename().string());
    std::sort(found.begin(), found.end(), [](const std::string& a, const std::string& b) {
      return std::make_pair(file_number(a), a) < std::make_pair(file_number(b), b);
    });
    for (const auto& name : found)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    if (names.empty()) return Error{"bag " + directory.string() + ": no metadata.yaml and no .db3 file"};
    for (const auto& name : names) {
      // rosbag2 before Humble wrote paths with the directory in front.
      fs::path file = directory / name;
      if (!fs::exists(file, ec)) file = directory / fs::path(name).filename();
      auto opened = open_file(file);
      if (!opened) return opened.error();
    }
    if (info_.metadata_version == 0) return count_from_files();
    return {};
  }

  [[nodiscard]] const BagInfo& info() const override { return info_; }
  [[nodiscard]] const std::vector<BagTopic>& topics() const override { return topics_; }

  Expected<void> for_each(const std::vector<std::string>& topic_names,
                          const std::function<bool(const BagMessage&)>& on_message) const override {
    std::vector<bool> wanted(topics_.size(), topic_names.empty());
    for (const auto& name : topic_names)
      for (std::size_t i = 0; i < topics_.size(); ++i)
        if (topics_[i].name == name) wanted[i] = true;

    struct Cursor {
      const OpenFile* file;
      SqliteStatement statement;
    };
    std::vector<Cursor> cursors;
    for (const auto& file : files_) {
      std::string ids;
      for (const auto& [id, index] : file.topic_index)
        if (wanted[index]) ids += (ids.empty() ? "" : ",") + std::to_string(id);
      if (ids.empty()) continue;
      auto statement = file.db.prepare("SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids +
                                       ") ORDER BY timestamp, id;");
      if (!statement) return statement.error();
      cursors.push_back(Cursor{&file, std::move(statement).value()});
    }
    // Heads of every file, earliest first (ties: the earlier file).
    using Head = std::pair<std::int64_t, std::size_t>;
    std::priority_queue<Head, std::vector<Head>, std::greater<>> heads;
    auto advance = [&](std::size_t c) -> Expected<void> {
      auto row = cursors[c].statement.step();
      if (!row) return Error{cursors[c].file->db.file().string() + ": " + row.error().message};
      if (*row) heads.emplace(cursors[c].statement.column_int64(1), c);
      return {};
    };
    for (std::size_t c = 0; c < cursors.size(); ++c)
      if (auto ok = advance(c); !ok) return ok;
    BagMessage message;
    while (!heads.empty()) {
      const std::size_t c = heads.top().second;
      heads.pop();
      const SqliteStatement& row = cursors[c].statement;
      const auto found = cursors[c].file->topic_index.find(row.column_int64(0));
      if (found != cursors[c].file->topic_index.end()) {  // the query took only known ids
        message.topic = &topics_[found->second];
        message.timestamp_ns = row.column_int64(1);
        message.data = row.column_blob(2);
        if (!on_message(message)) return {};
      }
      if (auto ok = advance(c); !ok) return ok;
    }
    return {};
  }

 private:
  Expected<void> open_file(const fs::path& file) {
    auto opened = SqliteFile::open_read_only(file);
    if (!opened) return Error{"bag " + directory_.string() + ": " + opened.error().message};
    OpenFile entry{std::move(opened).value(), {}};
    // Schema 1 has no offered_qos_profiles; try with it first.
    auto statement = entry.db.prepare("SELECT id, name, type, serialization_format, offered_qos_profiles FROM topics ORDER BY id;");
    const bool with_qos = statement.has_value();
    if (!with_qos) statement = entry.db.prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id;");
    if (!statement) return Error{"bag " + directory_.string() + ": " + statement.error().message + " (not a rosbag2 file?)"};
    for (;;) {
      auto row = statement.value().step();
      if (!row) return Error{file.string() + ": reading the topics: " + row.error().message};
      if (!*row) break;
      BagTopic topic;
      const std::int64_t id = statement.value().column_int64(0);
      topic.name = statement.value().column_text(1);
      topic.type = statement.value().column_text(2);
      topic.serialization_format = statement.value().column_text(3);
      if (with_qos) topic.offered_qos_profiles = statement.value().column_text(4);
      entry.topic_index[id] = index_of(topic);
    }
    files_.push_back(std::move(entry));
    return {};
  }

  // The same name in several files is one topic (the first file's record of it).
  std::size_t index_of(const BagTopic& topic) {
    for (std::size_t i = 0; i < topics_.size(); ++i)
      if (topics_[i].name == topic.name) return i;
    topics_.push_back(topic);
    return topics_.size() - 1;
  }

  Expected<void> count_from_files() {
    info_.storage_identifier = "sqlite3";
    std::vector<std::uint64_t> counts(topics_.size(), 0);
    bool any = false;
    std::int64_t first = 0;
    std::int64_t last = 0;
    for (const auto& file : files_) {
      info_.relative_file_paths.push_back(file.db.file().filename().string());
      auto statement = file.db.prepare("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id;");
      if (!statement) return statement.error();
      for (;;) {
        auto row = statement.value().step();
        if (!row) return Error{file.db.file().string() + ": counting the messages: " + row.error().message};
        if (!*row) break;
        const auto found = file.topic_index.find(statement.value().column_int64(0));
        if (found == file.topic_index.end()) continue;  // a message of no registered topic
        const auto count = static_cast<std::uint64_t>(statement.value().column_int64(1));
        counts[found->second] += count;
        info_.message_count += count;
        const std::int64_t lo = statement.value().column_int64(2);
        const std::int64_t hi = statement.value().column_int64(3);
        first = any ? std::min(first, lo) : lo;
        last = any ? std::max(last, hi) : hi;
        any = true;
      }
    }
    info_.starting_time_ns = first;
    info_.duration_ns = last - first;
    for (std::size_t i = 0; i < topics_.size(); ++i) info_.topics.push_back(BagInfo::TopicCount{topics_[i], counts[i]});
    return {};
  }

  fs::path directory_;
  BagInfo info_;
  std::vector<BagTopic> topics_;
  std::vector<OpenFile> files_;
};

}  // namespace

Expected<std::unique_ptr<BagReader>> BagReader::open(const std::filesystem::path& directory) {
  auto reader = std::make_unique<SqliteBagReader>();
  if (auto ok = reader->load(directory); !ok) return ok.error();
  return std::unique_ptr<BagReader>(std::move(reader));
}

}  // namespace lapsurgie::recording
