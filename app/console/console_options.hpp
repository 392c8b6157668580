#pragma once
// The options the headless and the window console share: which session to
// run (demo, master, configuration, overrides), which video to show, and
// where to write the report.

#include <optional>
#include <string>
#include <vector>

namespace lapsurgie::app {

struct SessionArguments {
  /// The embedded demo: lapsurgie-sim as a child on a private domain of this
  /// machine (with its rendered endoscope stream), the shipped configuration
  /// and the demo master.
  bool demo = false;
  std::optional<std::string> master;       ///< "dvrk", "script:FILE", "demo", "interactive"; default dvrk (demo with --demo)
  std::optional<std::string> config_file;  ///< default: the user's (window) / the shipped one (headless, demo)
  std::optional<int> domain_id;            ///< overrides the configuration's dds.domain_id
  std::optional<double> loop_rate_hz;      ///< overrides loop_rate_hz
  std::optional<std::string> video;        ///< --video SPEC (video_setup.hpp); default: the configuration's
  std::optional<std::string> report_file;
  std::optional<std::string> calibration_dir;  ///< --calibration-dir (calibration_setup.hpp)
  /// --robot g1 (with --demo): lapsurgie-g1-bridge and lapsurgie-sim --robot g1 instead of the task-space simulator.
  bool robot_g1 = false;
  /// --security KEYSTORE: DDS-Security (and SRTP video) with this SROS2
  /// keystore's console enclave; overrides the configuration's security.keystore.
  std::optional<std::string> security_keystore;
  /// --insecure: plain DDS knowingly (UNSECURED LINK in the window, HUD and
  /// report); without it a dVRK master needs a keystore (docs/security.md).
  bool insecure = false;
  /// --record DIR: record the session from its start into this rosbag2
  /// directory (docs/recording.md); it must not exist or be empty.
  std::optional<std::string> record_dir;
  /// --journal FILE: the session journal (default: SessionJournal::default_file()).
  std::optional<std::string> journal_file;
  /// The command line as given, for the journal's session_start.
  std::vector<std::string> command_line;
};

}  // namespace lapsurgie::app
