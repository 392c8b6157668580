#pragma once
// Which calibration the console runs with: the calibration directory (the
// command line's, the configuration's, the user's data directory, or a new
// one for a demo run), its files judged (calibration_files.hpp) and the
// outcome told to the loop — each arm's RCM or why there is none, and a
// registered base_T_cam. The watcher judges again when a file changes and
// as time passes (a calibration expires), and tells only what changed.

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "console_options.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::app {

/// The directory the arguments and the configuration name; a demo run gets
/// a new private one (removed by DemoCalibrationDirectory). Created when missing.
Expected<std::filesystem::path> calibration_directory(const SessionArguments& arguments,
                                                      const teleop::TeleopConfig& config);

/// A demo run's own calibration directory under the temporary directory, removed at exit.
class DemoCalibrationDirectory {
 public:
  DemoCalibrationDirectory() = default;
  ~DemoCalibrationDirectory();
  DemoCalibrationDirectory(const DemoCalibrationDirectory&) = delete;
  DemoCalibrationDirectory& operator=(const DemoCalibrationDirectory&) = delete;
  Expected<std::filesystem::path> create();
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// What the loop is told, from a judged directory: each arm's RCM (a present
/// but refused registration makes both arms not valid, with its reason: a
/// wrong view mapping is not a default to fall back on).
struct CalibrationOutcome {
  std::array<teleop::RcmCalibration, 2> rcm;
  std::optional<Eigen::Isometry3d> base_T_cam;  ///< registered, when valid
  calibration::CalibrationSet set;              ///< for people (GUI, report)
};
CalibrationOutcome judge_calibration(const std::filesystem::path& directory, double max_age_s,
                                     calibration::UnixMillis now);

/// Puts the outcome into the session's options before it starts.
void apply_to_options(const CalibrationOutcome& outcome, devices::SessionOptions& options);

/// Judges the directory again every `period_s` or when asked, and tells the
/// console only what changed; `on_change` hears a line for people each time.
class CalibrationWatcher {
 public:
  /// `configured_base_T_cam` is used again when a registration goes away.
  CalibrationWatcher(std::filesystem::path directory, double max_age_s, CalibrationOutcome initial,
                     const Eigen::Isometry3d& configured_base_T_cam,
                     std::function<void(const std::string&)> on_change = {});
  /// Owner's thread, often (≥ 1 Hz); re-judges when due or when forced.
  void poll(devices::ConsoleControl& console, bool force = false);
  [[nodiscard]] const CalibrationOutcome& outcome() const { return outcome_; }
  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  static constexpr double kPeriodS = 10.0;

 private:
  std::filesystem::path directory_;
  double max_age_s_;
  CalibrationOutcome outcome_;
  Eigen::Isometry3d configured_base_T_cam_;
  std::function<void(const std::string&)> on_change_;
  double last_judged_s_ = 0.0;
};

/// The report's "calibration" block: the directory, each arm's RCM in use
/// (or why none), whether a registration is used, the demo's own calibration.
nlohmann::json calibration_report(const CalibrationWatcher& watcher, const std::string& demo_rcm_outcome);

/// The directory and each arm's calibration, on stderr (at start).
void print_calibration(const std::filesystem::path& directory, const CalibrationOutcome& outcome);

/// A point in m as people read it: "(350.0, 60.0, -100.0) mm".
std::string millimetres(const Eigen::Vector3d& base_p);

/// "left: port (350.0, 60.0, -100.0) mm from rcm.json (2026-12-15T03:04:05Z)" or "left: <why not>".
std::string describe(const CalibrationOutcome& outcome, teleop::Arm arm);

}  // namespace lapsurgie::app
