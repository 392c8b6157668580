// metadata.yaml in rosbag2 Humble's keys and nesting (docs/recording.md
// "The bag and the journal (files)").

#include "recording/bag_metadata.hpp"

#include <charconv>

#include "recording/yaml_subset.hpp"

namespace lapsurgie::recording::detail {
namespace {

class Emitter {
 public:
  explicit Emitter(int base) : base_(base) {}
  void line(int depth, const std::string& text) {
    out_.append(static_cast<std::size_t>(2 * (base_ + depth)), ' ');
    out_ += text;
    out_ += '\n';
  }
  [[nodiscard]] std::string text() && { return std::move(out_); }

 private:
  int base_;
  std::string out_;
};

std::string number(std::int64_t value) { return std::to_string(value); }
std::string number(std::uint64_t value) { return std::to_string(value); }

}  // namespace

std::string metadata_yaml(const BagMetadata& metadata, bool file_key) {
  const BagInfo& info = metadata.info;
  Emitter out(file_key ? 1 : 0);
  if (file_key) out.line(-1, "rosbag2_bagfile_information:");
  out.line(0, "version: " + std::to_string(info.metadata_version));
  out.line(0, "storage_identifier: " + yaml_scalar(info.storage_identifier));
  out.line(0, "relative_file_paths:");
  for (const auto& path : info.relative_file_paths) out.line(1, "- " + yaml_scalar(path));
  out.line(0, "duration:");
  out.line(1, "nanoseconds: " + number(info.duration_ns));
  out.line(0, "starting_time:");
  out.line(1, "nanoseconds_since_epoch: " + number(info.starting_time_ns));
  out.line(0, "message_count: " + number(info.message_count));
  if (info.topics.empty()) {
    out.line(0, "topics_with_message_count: []");
  } else {
    out.line(0, "topics_with_message_count:");
    for (const auto& topic : info.topics) {
      out.line(1, "- topic_metadata:");
      out.line(3, "name: " + yaml_scalar(topic.topic.name));
      out.line(3, "type: " + yaml_scalar(topic.topic.type));
      out.line(3, "serialization_format: " + yaml_scalar(topic.topic.serialization_format));
      out.line(3, "offered_qos_profiles: " + yaml_scalar(topic.topic.offered_qos_profiles));
      out.line(2, "message_count: " + number(topic.message_count));
    }
  }
  out.line(0, "compression_format: \"\"");
  out.line(0, "compression_mode: \"\"");
  out.line(0, "files:");
  for (const auto& file : metadata.files) {
    out.line(1, "- path: " + yaml_scalar(file.path));
    out.line(2, "starting_time:");
    out.line(3, "nanoseconds_since_epoch: " + number(file.starting_time_ns));
    out.line(2, "duration:");
    out.line(3, "nanoseconds: " + number(file.duration_ns));
    out.line(2, "message_count: " + number(file.message_count));
  }
  return std::move(out).text();
}

namespace {

class Reader {
 public:
  explicit Reader(std::string where) : where_(std::move(where)) {}

  Expected<const YamlNode*> get(const YamlNode& map, const std::string& key, const std::string& path) const {
    const YamlNode* value = map.find(key);
    if (value == nullptr) return Error{where_ + ": " + path + key + " is missing"};
    return value;
  }
  Expected<std::string> text(const YamlNode& map, const std::string& key, const std::string& path) const {
    auto value = get(map, key, path);
    if (!value) return value.error();
    if ((*value)->kind != YamlNode::Kind::scalar) return Error{where_ + ": " + path + key + " is not a text"};
    return (*value)->scalar;
  }
  template <typename T>
  Expected<T> integer(const YamlNode& map, const std::string& key, const std::string& path) const {
    auto value = text(map, key, path);
    if (!value) return value.error();
    T result{};
    const auto& s = *value;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), result);
    if (ec != std::errc() || end != s.data() + s.size())
      return Error{where_ + ": " + path + key + " is not an integer ('" + s + "')"};
    return result;
  }
  Expected<std::int64_t> nested(const YamlNode& map, const std::string& key, const std::string& inner,
                                const std::string& path) const {
    auto value = get(map, key, path);
    if (!value) return value.error();
    return integer<std::int64_t>(**value, inner, path + key + ".");
  }
  // A sequence, or [] (what yaml-cpp writes for an empty one).
  Expected<std::vector<YamlNode>> list(const YamlNode& map, const std::string& key, const std::string& path) const {
    auto value = get(map, key, path);
    if (!value) return value.error();
    if ((*value)->kind == YamlNode::Kind::sequence) return (*value)->sequence;
    if ((*value)->kind == YamlNode::Kind::scalar && (*value)->scalar == "[]") return std::vector<YamlNode>{};
    if ((*value)->kind == YamlNode::Kind::null) return std::vector<YamlNode>{};
    return Error{where_ + ": " + path + key + " is not a list"};
  }

 private:
  std::string where_;
};

}  // namespace

Expected<BagMetadata> parse_metadata_yaml(const std::string& text, const std::string& where) {
  auto document = parse_yaml(text, where);
  if (!document) return document.error();
  const YamlNode* root = document->find("rosbag2_bagfile_information");
  if (root == nullptr || root->kind != YamlNode::Kind::map)
    return Error{where + ": rosbag2_bagfile_information is missing (not a rosbag2 metadata.yaml)"};
  const Reader in(where);
  const std::string top = "rosbag2_bagfile_information.";
  BagMetadata out;
  BagInfo& info = out.info;

  auto version = in.integer<int>(*root, "version", top);
  if (!version) return version.error();
  // 4: Galactic; 5: Humble; 6 … 9 (Iron, Jazzy) only add keys this reader does not need.
  if (*version < 4 || *version > 9)
    return Error{where + ": version " + std::to_string(*version) + " (this reader takes 4 to 9)"};
  info.metadata_version = *version;
  auto storage = in.text(*root, "storage_identifier", top);
  if (!storage) return storage.error();
  info.storage_identifier = *storage;
  auto paths = in.list(*root, "relative_file_paths", top);
  if (!paths) return paths.error();
  for (const auto& path : *paths) {
    if (path.kind != YamlNode::Kind::scalar) return Error{where + ": " + top + "relative_file_paths holds a non-text"};
    info.relative_file_paths.push_back(path.scalar);
  }
  auto duration = in.nested(*root, "duration", "nanoseconds", top);
  if (!duration) return duration.error();
  info.duration_ns = *duration;
  auto start = in.nested(*root, "starting_time", "nanoseconds_since_epoch", top);
  if (!start) return start.error();
  info.starting_time_ns = *start;
  auto count = in.integer<std::uint64_t>(*root, "message_count", top);
  if (!count) return count.error();
  info.message_count = *count;

  auto topics = in.list(*root, "topics_with_message_count", top);
  if (!topics) return topics.error();
  for (std::size_t i = 0; i < topics->size(); ++i) {
    const std::string at = top + "topics_with_message_count[" + std::to_string(i) + "].";
    const YamlNode& entry = (*topics)[i];
    auto meta = in.get(entry, "topic_metadata", at);
    if (!meta) return meta.error();
    BagInfo::TopicCount topic;
    const std::string meta_at = at + "topic_metadata.";
    auto name = in.text(**meta, "name", meta_at);
    if (!name) return name.error();
    auto type = in.text(**meta, "type", meta_at);
    if (!type) return type.error();
    auto format = in.text(**meta, "serialization_format", meta_at);
    if (!format) return format.error();
    topic.topic.name = *name;
    topic.topic.type = *type;
    topic.topic.serialization_format = *format;
    if (const YamlNode* qos = (*meta)->find("offered_qos_profiles"); qos != nullptr) topic.topic.offered_qos_profiles = qos->scalar;
    auto topic_count = in.integer<std::uint64_t>(entry, "message_count", at);
    if (!topic_count) return topic_count.error();
    topic.message_count = *topic_count;
    info.topics.push_back(std::move(topic));
  }

  if (info.metadata_version >= 5) {
    auto files = in.list(*root, "files", top);
    if (!files) return files.error();
    for (std::size_t i = 0; i < files->size(); ++i) {
      const std::string at = top + "files[" + std::to_string(i) + "].";
      const YamlNode& entry = (*files)[i];
      BagFileSummary file;
      auto path = in.text(entry, "path", at);
      if (!path) return path.error();
      file.path = *path;
      auto file_start = in.nested(entry, "starting_time", "nanoseconds_since_epoch", at);
      if (!file_start) return file_start.error();
      file.starting_time_ns = *file_start;
      auto file_duration = in.nested(entry, "duration", "nanoseconds", at);
      if (!file_duration) return file_duration.error();
      file.duration_ns = *file_duration;
      auto file_count = in.integer<std::uint64_t>(entry, "message_count", at);
      if (!file_count) return file_count.error();
      file.message_count = *file_count;
      out.files.push_back(std::move(file));
    }
  }
  return out;
}

}  // namespace lapsurgie::recording::detail
