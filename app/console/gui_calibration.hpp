#pragma once
// The window console's calibration: the directory and its judged files
// before the session starts, then the watcher (files saved by a wizard or
// expiring), the demo's own RCM calibration, and the Calibration menu's
// wizards with the cameras and robot poses they need.

#include <QObject>
#include <QTimer>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration_setup.hpp"
#include "console_options.hpp"
#include "demo_calibration.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/ui/calibration/calibration_wizard.hpp"
#include "lapsurgie/ui/main_window.hpp"

namespace lapsurgie::app {

class GuiVideo;
class CalibrationCameras;
class TipTracker;

class GuiCalibration : public QObject {
 public:
  /// Chooses the directory (a new one for the demo) and judges it; an error
  /// when the directory cannot be made.
  static Expected<std::unique_ptr<GuiCalibration>> prepare(const SessionArguments& arguments,
                                                           const teleop::TeleopConfig& config);
  ~GuiCalibration() override;

  /// Before the session starts: each arm's RCM (or why none) and the registration.
  void apply_to(devices::SessionOptions& options) const { apply_to_options(watcher_.outcome(), options); }
  /// The demo's simulator arguments for the calibration camera and targets (empty otherwise).
  [[nodiscard]] const std::vector<std::string>& simulator_arguments() const { return simulator_arguments_; }

  /// Once the session runs: watches the files, runs the demo's RCM
  /// calibration, and opens the wizards from the window's Calibration menu.
  /// `control`: where judged calibrations go (the journaling control); the session when null.
  void attach(ui::MainWindow& window, devices::TeleopSession& session, GuiVideo& video,
              devices::ConsoleControl* control = nullptr);

  /// Opens the wizard ("intrinsics", "rcm", "registration") now, or for the
  /// demo once its own RCM calibration is done (it listens to the same camera).
  void open_wizard(const std::string& kind);

  /// The report's block, with the wizard opened last (its kind and the frames that reached it).
  [[nodiscard]] nlohmann::json report() const;
  [[nodiscard]] const std::filesystem::path& directory() const { return watcher_.directory(); }

 private:
  GuiCalibration(const teleop::TeleopConfig& config, std::filesystem::path directory,
                 std::unique_ptr<DemoCalibrationDirectory> demo_directory);
  void poll();
  void say(const std::string& line);
  void open_intrinsics_wizard();
  void open_rcm_wizard();
  void open_registration_wizard();
  /// Shows a wizard fed from `camera` through its own relay; applies its file when saved.
  void show_wizard(ui::calibration::CalibrationWizard* wizard, ui::calibration::CalibrationFrameSource* relay,
                   const std::string& camera);
  /// The camera's intrinsics: its intrinsics-<camera>.json when valid, else the configuration's.
  [[nodiscard]] calibration::CameraIntrinsics intrinsics_of(const std::string& camera, std::string& source) const;

  teleop::TeleopConfig config_;
  std::unique_ptr<DemoCalibrationDirectory> demo_directory_;  ///< a demo run's, removed at exit
  CalibrationWatcher watcher_;
  std::optional<DemoCalibrationCamera> demo_camera_;
  std::vector<std::string> simulator_arguments_;
  std::unique_ptr<DemoRcmCalibration> demo_rcm_;
  std::string demo_outcome_;
  ui::MainWindow* window_ = nullptr;
  devices::TeleopSession* session_ = nullptr;
  devices::ConsoleControl* control_ = nullptr;  ///< calibrations go here (null: session_)
  GuiVideo* video_ = nullptr;
  CalibrationCameras* cameras_ = nullptr;  ///< child
  std::unique_ptr<TipTracker> tip_;
  std::string pending_wizard_;
  std::string last_wizard_kind_;
  int last_wizard_frames_ = 0;  ///< frames that reached the last wizard opened
  QTimer timer_;
};

}  // namespace lapsurgie::app
