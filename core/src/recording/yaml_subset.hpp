#pragma once
// The block-style YAML subset rosbag2's metadata.yaml uses (yaml-cpp is not
// a core dependency): maps, "- " sequences, plain, single- and
// double-quoted scalars, comments. Flow style ({…}, […]), anchors, tags and
// multi-line scalars are refused with the line number.

#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::recording::detail {

struct YamlEntry;

struct YamlNode {
  enum class Kind { null, scalar, map, sequence };
  Kind kind = Kind::null;
  std::string scalar;
  /// A struct, not std::pair<std::string, YamlNode>: a pair of a type still
  /// incomplete here is undefined, and clang's libstdc++ build refuses it.
  std::vector<YamlEntry> map;
  std::vector<YamlNode> sequence;

  /// The value of `key` in a map, nullptr if absent (or not a map).
  [[nodiscard]] const YamlNode* find(const std::string& key) const;
};

struct YamlEntry {
  std::string key;
  YamlNode value;
};

/// `where` starts each message ("DIR/metadata.yaml").
Expected<YamlNode> parse_yaml(const std::string& text, const std::string& where);

/// A scalar as yaml-cpp emits it: plain when that reads back the same,
/// else double-quoted with escapes ("" for the empty string).
[[nodiscard]] std::string yaml_scalar(const std::string& value);

}  // namespace lapsurgie::recording::detail
