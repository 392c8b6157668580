#pragma once
// `lapsurgie-console` with a window: the teleoperation session (as headless)
// plus the operator's panels. `--demo` starts lapsurgie-sim as a child on a
// private DDS domain of this machine and plays the embedded peg-transfer
// cycle; otherwise the console starts from the user's configuration (XDG
// config dir) or says what is missing.

#include <optional>
#include <string>

#include "lapsurgie/kinematics/instrument_profile.hpp"

namespace lapsurgie::app {

struct GuiOptions {
  bool demo = false;
  std::optional<std::string> master;       ///< default: "demo" with --demo, else "dvrk"
  std::optional<std::string> config_file;  ///< default: the user's (or the shipped one with --demo)
  std::optional<int> domain_id;
  std::optional<double> loop_rate_hz;
  std::optional<double> quit_after_s;
  std::optional<std::string> report_file;  ///< session report + the GUI thread's CPU share
  kinematics::InstrumentProfile profile;   ///< of the instrument panel
};

/// Needs a QApplication; returns the exit code.
int run_gui(const GuiOptions& options);

}  // namespace lapsurgie::app
