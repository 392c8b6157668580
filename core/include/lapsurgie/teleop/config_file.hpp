#pragma once
// The console configuration file (JSON; schema in resources/config/README.md):
// human units in the file (Hz, degrees, ms, mm, m/s, deg/s, the unit in each
// key name), SI in TeleopConfig. Every key is required except "note"; unknown
// keys are refused; every value has a range. A bad file is refused with a
// message naming the file, the dotted key and the rule, e.g.
//   "console.json: key 'arms.left.rcm': must be an array of 3 finite numbers in m"
// never silently replaced by a default.

#include <filesystem>
#include <string_view>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::teleop {

/// Parses a configuration document. `source` names the file in messages;
/// relative instrument-profile paths ("arms.<arm>.profile") are resolved
/// against `base_dir` (the config file's directory). The word "shipped" picks
/// the compiled-in instrument profile. Each arm's neutral tip must be
/// reachable by the inverse map with status ok at that arm's RCM.
Expected<TeleopConfig> parse_config(std::string_view json_text, std::string_view source,
                                    const std::filesystem::path& base_dir);

/// Reads and parses a configuration file (profiles relative to its directory).
Expected<TeleopConfig> load_config(const std::filesystem::path& file);

/// The shipped default (resources/config/console-default.json, compiled in):
/// it matches the simulator trainer box (resources/trainer/trainer-box.json).
const TeleopConfig& default_config();

}  // namespace lapsurgie::teleop
