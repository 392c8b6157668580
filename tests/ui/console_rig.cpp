#include "console_rig.hpp"

#include <chrono>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/config_file.hpp"

namespace lapsurgie::gui_test {
namespace {

using teleop::Arm;

}  // namespace

ConsoleRig::ConsoleRig(int domain_id, const std::function<void(devices::SessionOptions&)>& adjust) {
  const teleop::TeleopConfig& config = teleop::default_config();
  for (Arm arm : teleop::kArms) {
    // Until the first command the robot stands at the neutral wrist.
    kinematics::InverseMap inverse(config.arm(arm).profile);
    const auto neutral = inverse.solve(config.arm(arm).base_T_tt_neutral, config.arm(arm).base_p_rcm);
    last_command_[teleop::index_of(arm)] = neutral.base_T_ee.value_or(Eigen::Isometry3d::Identity());
  }
  hands_ = std::make_shared<devices::InteractiveHands>(
      std::array<Eigen::Isometry3d, 2>{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()});
  devices::SessionOptions options;
  options.config = config;
  options.config.link.domain_id = domain_id;
  options.dds = devices::dds::settings_from(options.config);
  options.dds.loopback_only = true;
  for (Arm arm : teleop::kArms) {  // the rig's robot is where the configuration says
    options.rcm_calibration[teleop::index_of(arm)] = {true, config.arm(arm).base_p_rcm, {}};
  }
  options.config.video.enabled = false;  // no endoscope here: nothing to wait for
  if (adjust) adjust(options);
  auto master = devices::make_interactive_master(hands_);
  if (!master) {
    problem_ = master.error().message;
    return;
  }
  devices::dds::PatientSideCallbacks callbacks;
  callbacks.on_servo_cp = [this](Arm arm, const devices::dds::ServoCommand& command) {
    const std::lock_guard lock(commands_mutex_);
    last_command_[teleop::index_of(arm)] = command.pose.raw_transform();
  };
  auto patient = devices::dds::PatientSideLink::create(options.dds, std::move(callbacks));
  if (!patient) {
    problem_ = patient.error().message;
    return;
  }
  patient_ = std::move(patient).value();
  auto session = devices::TeleopSession::create(std::move(options), std::move(master).value());
  if (!session) {
    problem_ = session.error().message;
    return;
  }
  if (auto started = (*session)->start(); !started) {
    problem_ = started.error().message;
    return;
  }
  session_ = std::move(session).value();
  patient_thread_ = std::thread([this] { run_patient_side(); });
}

ConsoleRig::~ConsoleRig() {
  stop_ = true;
  if (patient_thread_.joinable()) patient_thread_.join();
  if (session_) session_->stop();
  session_.reset();
  patient_.reset();
}

void ConsoleRig::run_patient_side() {
  // 200 Hz: the patient side offers a 10 ms deadline, so ≥ 100 Hz.
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    if (publishing_) {
      devices::dds::RobotOperatingReport report;
      report.state = teleop::RobotOperatingState::enabled;
      report.state_text = "ENABLED";
      report.is_homed = true;
      patient_->publish_operating_state(report);
      for (Arm arm : teleop::kArms) {
        devices::dds::MeasuredArmOutput measured;
        {
          const std::lock_guard lock(commands_mutex_);
          measured.base_T_ee = last_command_[teleop::index_of(arm)];
        }
        measured.base_T_tt = measured.base_T_ee;
        patient_->publish_measured(arm, measured);
      }
    }
    next += std::chrono::milliseconds(5);
    std::this_thread::sleep_until(next);
  }
}

}  // namespace lapsurgie::gui_test
