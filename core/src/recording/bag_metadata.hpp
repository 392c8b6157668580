#pragma once
// rosbag2's metadata (version 5) as text: metadata.yaml and the metadata
// table's row (docs/recording.md "The bag and the journal (files)").

#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/recording/bag_reader.hpp"
#include "lapsurgie/recording/bag_writer.hpp"

namespace lapsurgie::recording::detail {

struct BagMetadata {
  BagInfo info;  ///< version, storage, paths, times, counts, topics
  std::vector<BagFileSummary> files;
};

/// With `file_key`: metadata.yaml (under rosbag2_bagfile_information, 2-space
/// indentation as yaml-cpp emits); without: the metadata table's text.
[[nodiscard]] std::string metadata_yaml(const BagMetadata& metadata, bool file_key);

/// Reads metadata.yaml's text (versions 4 … 9; `where` names the file).
Expected<BagMetadata> parse_metadata_yaml(const std::string& text, const std::string& where);

}  // namespace lapsurgie::recording::detail
