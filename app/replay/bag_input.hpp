#pragma once
// A recording (devices' read_recording) as the replay's input
// (docs/recording.md "Replay"): the journal's set-up, the cycles and the
// master samples by their running number.

#include <optional>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/tools/bag_replay.hpp"

namespace lapsurgie::app {

/// `config_override`: replay with this configuration instead of the journal's.
Expected<tools::BagReplayInput> bag_replay_input(const devices::recording::Recording& recording,
                                                 const std::optional<teleop::TeleopConfig>& config_override);

}  // namespace lapsurgie::app
