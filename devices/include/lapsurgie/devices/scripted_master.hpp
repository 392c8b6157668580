#pragma once
// A scripted master: plays a JSON Lines master file (the `lapsurgie-replay`
// input format, interfaces.md) in real time, so that the console runs
// without MTMs. Like a real MTM it streams: between the script's lines it
// re-sends each arm's current pose at `stream_rate_hz` (the supervisor
// would otherwise see the master go stale), and after the last line it
// keeps the hands where they are — the surgeon resting — until stopped.
// `robot_link` fields are a replay-only input and are ignored here.

#include <memory>
#include <optional>
#include <string>

#include "lapsurgie/devices/master_input.hpp"
#include "lapsurgie/teleop/master_script.hpp"

namespace lapsurgie::devices {

struct ScriptedMasterOptions {
  double stream_rate_hz = 500.0;  ///< pose samples per second per arm
  /// Play the script again every this many seconds (none: once). At least
  /// the script's duration; the script should end where it starts (the
  /// demo's does), or the supervisor sees a master jump.
  std::optional<double> repeat_period;
};

/// Reads and validates the whole script first: a bad line refuses the file,
/// naming the file, the line and the rule; times must not decrease.
Expected<std::unique_ptr<MasterInput>> make_scripted_master(const std::string& path,
                                                             ScriptedMasterOptions options = {});

/// The same from lines already in memory (`name` appears in messages).
Expected<std::unique_ptr<MasterInput>> make_scripted_master_from_lines(
    const std::string& name, const std::vector<std::string>& lines, ScriptedMasterOptions options = {});

}  // namespace lapsurgie::devices
