#pragma once
// Reads a recording directory (docs/recording.md) into a Recording: the bag
// through core's BagReader, each message decoded from CDR with the message
// types the link uses. For the review window and lapsurgie-replay --bag.

#include <filesystem>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/recording/recording_types.hpp"

namespace lapsurgie::devices::recording {

/// An error names the directory and what is missing (no bag, no telemetry topic …).
Expected<Recording> read_recording(const std::filesystem::path& directory);

}  // namespace lapsurgie::devices::recording
