#pragma once
// `lapsurgie-console --headless`: the teleoperation session without a
// window — the DDS robot link, a master (dVRK over DDS or a script), the
// loop for a fixed time — and a JSON report. Plain C++ (no Qt).

#include <optional>
#include <string>

namespace lapsurgie::app {

struct HeadlessOptions {
  /// The embedded demo: lapsurgie-sim as a child on a private domain of this
  /// machine, the shipped configuration and (by default) the demo master.
  bool demo = false;
  std::optional<std::string> master;      ///< "dvrk", "script:FILE" or "demo"; default dvrk (demo with --demo)
  std::optional<std::string> config_file; ///< default: the shipped configuration
  std::optional<int> domain_id;           ///< overrides the configuration's dds.domain_id
  std::optional<double> loop_rate_hz;     ///< overrides loop_rate_hz
  std::optional<double> run_for_s;        ///< default: until SIGINT/SIGTERM
  std::optional<std::string> report_file;
  bool auto_engage = true;
  bool align_to_master = true;
  bool quiet = false;
};

/// Runs and returns the exit code (0 ran, 1 could not start, 2 usage).
int run_headless(const HeadlessOptions& options);

}  // namespace lapsurgie::app
