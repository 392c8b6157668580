#pragma once
// lapsurgie-g1-bridge's command line (docs/g1.md "The bridge's contract"):
// the configuration file, and flags that override it.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::app {

struct BridgeOptions {
  std::optional<std::filesystem::path> config_file;  ///< none: the shipped configuration
  std::optional<std::filesystem::path> urdf;         ///< overrides the configuration's "urdf"
  std::optional<int> console_domain;
  std::optional<int> robot_domain;
  std::optional<std::string> base_frame;  ///< overrides the configuration's "base_frame"
  std::optional<double> run_for;  ///< s; none: until SIGINT/SIGTERM (then a release ramp)
  std::optional<std::filesystem::path> report_file;
  bool loopback_only = false;  ///< both domains on this machine only (overrides to true)
  /// --security KEYSTORE: DDS-Security on the console's domain as enclave
  /// `enclave` (docs/security.md); the G1's domain stays plain (the G1 has none).
  std::optional<std::string> security_keystore;
  std::string enclave = "robot";
  bool quiet = false;
};

struct BridgeCommand {
  enum class Action { run, help, version } action = Action::run;
  BridgeOptions options;
};

std::string_view bridge_usage();
/// Refuses unknown arguments, missing values and values out of range, naming the option and the rule.
Expected<BridgeCommand> parse_bridge_arguments(int argc, const char* const* argv);

}  // namespace lapsurgie::app
