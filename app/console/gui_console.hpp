#pragma once
// `lapsurgie-console` with a window: the teleoperation session (as headless)
// plus the operator's panels. `--demo` starts lapsurgie-sim as a child on a
// private DDS domain of this machine and plays the embedded peg-transfer
// cycle; otherwise the console starts from the user's configuration (XDG
// config dir) or says what is missing.

#include <optional>
#include <string>

#include "console_options.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"

namespace lapsurgie::app {

struct GuiOptions {
  SessionArguments session;  ///< config default: the user's (or the shipped one with --demo); the report adds the GUI
  std::optional<double> quit_after_s;
  bool open_hmd = false;                   ///< open the HMD window at start (--hmd)
  std::optional<std::string> calibrate;    ///< open this calibration wizard at start (--calibrate)
  std::optional<std::string> screenshot_dir;  ///< --screenshot DIR (window_screenshot.hpp)
  std::optional<std::string> study_db;        ///< --study-db FILE (gui_study.hpp)
  std::optional<std::string> review_dir;      ///< --review DIR: a recording, no session (gui_recording.hpp)
  kinematics::InstrumentProfile profile;   ///< of the instrument panel
};

/// Needs a QApplication; returns the exit code.
int run_gui(const GuiOptions& options);

}  // namespace lapsurgie::app
