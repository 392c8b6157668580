#include "gui_calibration.hpp"

#include <QStatusBar>
#include <iostream>
#include <utility>

#include "calibration_cameras.hpp"
#include "gui_video.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/ui/calibration/intrinsics_wizard.hpp"
#include "lapsurgie/ui/calibration/rcm_wizard.hpp"
#include "lapsurgie/ui/calibration/registration_wizard.hpp"

namespace lapsurgie::app {

Expected<std::unique_ptr<GuiCalibration>> GuiCalibration::prepare(const SessionArguments& arguments,
                                                                  const teleop::TeleopConfig& config) {
  std::unique_ptr<DemoCalibrationDirectory> demo_directory;
  Expected<std::filesystem::path> directory = Error{""};
  if (arguments.demo && !arguments.calibration_dir) {
    demo_directory = std::make_unique<DemoCalibrationDirectory>();
    directory = demo_directory->create();
  } else {
    directory = calibration_directory(arguments, config);
  }
  if (!directory) return directory.error();
  std::unique_ptr<GuiCalibration> calibration(
      new GuiCalibration(config, std::move(directory).value(), std::move(demo_directory)));
  if (arguments.demo) {
    auto camera = plan_demo_calibration_camera();
    if (!camera) return camera.error();
    calibration->demo_camera_ = camera.value();
    calibration->simulator_arguments_ = camera->simulator_arguments;
  }
  return calibration;
}

GuiCalibration::GuiCalibration(const teleop::TeleopConfig& config, std::filesystem::path directory,
                               std::unique_ptr<DemoCalibrationDirectory> demo_directory)
    : config_(config),
      demo_directory_(std::move(demo_directory)),
      watcher_(directory, config.calibration.max_age,
               judge_calibration(directory, config.calibration.max_age, calibration::unix_millis_now()),
               config.base_T_cam, [this](const std::string& line) { say(line); }) {
  print_calibration(watcher_.directory(), watcher_.outcome());
}

GuiCalibration::~GuiCalibration() = default;

void GuiCalibration::attach(ui::MainWindow& window, devices::TeleopSession& session, GuiVideo& video,
                            devices::ConsoleControl* control) {
  window_ = &window;
  session_ = &session;
  control_ = control;
  video_ = &video;
  if (demo_camera_) {
    auto started = DemoRcmCalibration::start(config_.calibration, demo_camera_->port, watcher_.directory());
    if (started) {
      demo_rcm_ = std::move(started).value();
      say("demo: calibrating the RCMs from the simulator's calibration camera");
    } else {
      say("demo RCM calibration: " + started.error().message);
    }
  }
  cameras_ = new CalibrationCameras(config_, demo_camera_ ? demo_camera_->port
                                                        : config_.calibration.calibration_camera_port,
                                    video.endoscope_feed(), this);
  tip_ = std::make_unique<TipTracker>(session, config_.arm(teleop::Arm::right));
  cameras_->set_tip_provider([this] {
    const teleop::RcmCalibration& rcm = watcher_.outcome().rcm[teleop::index_of(teleop::Arm::right)];
    return tip_->sample(rcm.valid ? std::optional<Eigen::Vector3d>(rcm.base_p_rcm) : std::nullopt);
  });
  QObject::connect(&window, &ui::MainWindow::intrinsicsCalibrationRequested, this,
                   [this] { open_intrinsics_wizard(); });
  QObject::connect(&window, &ui::MainWindow::rcmCalibrationRequested, this, [this] { open_rcm_wizard(); });
  QObject::connect(&window, &ui::MainWindow::registrationRequested, this, [this] { open_registration_wizard(); });
  QObject::connect(&timer_, &QTimer::timeout, this, [this] { poll(); });
  timer_.start(250);
}

nlohmann::json GuiCalibration::report() const {
  nlohmann::json block = calibration_report(watcher_, demo_outcome_);
  if (!last_wizard_kind_.empty()) {
    block["wizard"] = {{"kind", last_wizard_kind_}, {"frames_received", last_wizard_frames_}};
  }
  return block;
}

void GuiCalibration::open_wizard(const std::string& kind) {
  if (demo_rcm_) {
    pending_wizard_ = kind;
    return;
  }
  if (kind == "intrinsics") open_intrinsics_wizard();
  if (kind == "rcm") open_rcm_wizard();
  if (kind == "registration") open_registration_wizard();
}

void GuiCalibration::poll() {
  if (!pending_wizard_.empty() && !demo_rcm_) open_wizard(std::exchange(pending_wizard_, {}));
  bool changed = false;
  if (demo_rcm_) {
    if (auto outcome = demo_rcm_->poll()) {
      demo_outcome_ = *outcome ? outcome->value() : "failed: " + outcome->error().message;
      say("demo: " + demo_outcome_);
      demo_rcm_.reset();
      changed = true;
    }
  }
  if (session_) watcher_.poll(control_ != nullptr ? *control_ : *session_, changed);
}

void GuiCalibration::say(const std::string& line) {
  std::cerr << "lapsurgie-console: calibration " << line << "\n";
  if (window_) window_->statusBar()->showMessage(QString::fromStdString(line), 15000);
}

calibration::CameraIntrinsics GuiCalibration::intrinsics_of(const std::string& camera, std::string& source) const {
  const std::filesystem::path file = calibration::intrinsics_file(directory(), camera);
  if (auto text = io::read_text_file(file)) {
    if (auto parsed = calibration::parse_intrinsics_file(*text, file.string())) {
      source = file.string();
      return parsed->intrinsics;
    }
  }
  source = "the configuration's calibration section (no valid " + file.filename().string() + ")";
  return camera == "endoscope" ? config_.calibration.endoscope_intrinsics
                               : config_.calibration.calibration_camera_intrinsics;
}

void GuiCalibration::show_wizard(ui::calibration::CalibrationWizard* wizard,
                                 ui::calibration::CalibrationFrameSource* relay, const std::string& camera) {
  relay->setParent(wizard);  // goes with the wizard, after it stopped its worker
  if (auto problem = cameras_->route(camera, *relay)) say(*problem);
  wizard->setAttribute(Qt::WA_DeleteOnClose);
  last_wizard_frames_ = 0;
  QObject::connect(relay, &ui::calibration::CalibrationFrameSource::frameArrived, this,
                   [this] { ++last_wizard_frames_; });
  QObject::connect(wizard, &ui::calibration::CalibrationWizard::saved, this, [this](const QString& path) {
    say("saved " + path.toStdString() + ": applying");
    if (session_) watcher_.poll(control_ != nullptr ? *control_ : *session_, true);
  });
  wizard->show();
}

void GuiCalibration::open_intrinsics_wizard() {
  last_wizard_kind_ = "intrinsics";
  ui::calibration::IntrinsicsWizardInputs inputs;
  inputs.calibration_directory = directory();
  auto* relay = new ui::calibration::CalibrationFrameSource();
  auto* wizard = new ui::calibration::IntrinsicsWizard(*relay, inputs, window_);
  QObject::connect(wizard, &ui::calibration::IntrinsicsWizard::cameraChosen, relay, [this, relay](const QString& camera) {
    if (auto problem = cameras_->route(camera.toStdString(), *relay)) say(*problem);
  });
  show_wizard(wizard, relay, "endoscope");
}

void GuiCalibration::open_rcm_wizard() {
  last_wizard_kind_ = "rcm";
  demo_rcm_.reset();  // the wizard listens to the same calibration camera
  ui::calibration::RcmWizardInputs inputs;
  std::string intrinsics_source;
  inputs.intrinsics = intrinsics_of("calibration_camera", intrinsics_source);
  inputs.base_T_camera = config_.calibration.base_T_calibration_camera;
  inputs.calibration_directory = directory();
  for (teleop::Arm arm : teleop::kArms) inputs.nominal_base_p_rcm[teleop::index_of(arm)] = config_.arm(arm).base_p_rcm;
  say("RCM wizard: calibration camera intrinsics from " + intrinsics_source);
  auto* relay = new ui::calibration::CalibrationFrameSource();
  show_wizard(new ui::calibration::RcmWizard(*relay, inputs, window_), relay, "calibration_camera");
}

void GuiCalibration::open_registration_wizard() {
  last_wizard_kind_ = "registration";
  ui::calibration::RegistrationWizardInputs inputs;
  std::string intrinsics_source;
  inputs.intrinsics = intrinsics_of("endoscope", intrinsics_source);
  inputs.current_base_T_cam = watcher_.outcome().base_T_cam.value_or(config_.base_T_cam);
  inputs.calibration_directory = directory();
  for (teleop::Arm arm : teleop::kArms) {
    const teleop::RcmCalibration& rcm = watcher_.outcome().rcm[teleop::index_of(arm)];
    if (rcm.valid) inputs.base_p_rcm[teleop::index_of(arm)] = rcm.base_p_rcm;
  }
  say("registration wizard: endoscope intrinsics from " + intrinsics_source +
      "; hold the clutch (F6) to keep the tool still for each capture");
  auto* relay = new ui::calibration::CalibrationFrameSource();
  show_wizard(new ui::calibration::RegistrationWizard(*relay, inputs, window_), relay, "endoscope");
}

}  // namespace lapsurgie::app
