#pragma once
// `lapsurgie-console --headless`: the teleoperation session without a
// window — the DDS robot link, a master (dVRK over DDS or a script), the
// loop for a fixed time — and a JSON report. Plain C++ (no Qt).

#include <optional>
#include <string>

#include "console_options.hpp"

namespace lapsurgie::app {

struct HeadlessOptions {
  SessionArguments session;  ///< master "dvrk", "script:FILE" or "demo"; config default: the shipped one
  std::optional<double> run_for_s;  ///< default: until SIGINT/SIGTERM
  /// --auto-engage (true) / --no-auto-engage (false); default: the master's
  /// (a script plays the operator; a dVRK console waits for its request).
  std::optional<bool> auto_engage;
  bool align_to_master = true;
  bool quiet = false;
  /// --stats-every SECONDS: a JSON statistics line on stdout per period (periodic_stats.hpp).
  std::optional<double> stats_every_s;
  /// --acknowledge-on-sigusr1: SIGUSR1 acknowledges the faults as the
  /// operator's button would (a soak's scripted operator, bench/soak.py).
  bool acknowledge_on_sigusr1 = false;
};

/// Runs and returns the exit code (0 ran, 1 could not start, 2 usage).
int run_headless(const HeadlessOptions& options);

}  // namespace lapsurgie::app
