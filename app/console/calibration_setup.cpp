#include "calibration_setup.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <system_error>
#include <unistd.h>

#include "lapsurgie/calibration/calibration_config.hpp"

namespace lapsurgie::app {
namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::filesystem::path user_data_directory() {
  if (const char* data_home = std::getenv("XDG_DATA_HOME"); data_home != nullptr && *data_home != '\0') {
    return std::filesystem::path(data_home) / "lapsurgie-console" / "calibration";
  }
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home != nullptr ? home : ".") / ".local" / "share" / "lapsurgie-console" /
         "calibration";
}

bool same(const teleop::RcmCalibration& a, const teleop::RcmCalibration& b) {
  const bool has_port = a.valid || a.expired;
  return a.valid == b.valid && a.expired == b.expired && a.reason == b.reason &&
         (!has_port || a.base_p_rcm == b.base_p_rcm);
}

// Age alone never takes the port away from a procedure under way: the arm
// stays engaged (the supervisor warns) and the next engage is refused.
teleop::RcmCalibration expire(const teleop::RcmCalibration& rcm, const std::string& reason) {
  if (!rcm.valid) return rcm;  // expired already, or not valid for another reason: that one stands
  return teleop::RcmCalibration{false, rcm.base_p_rcm, reason, true};
}

bool same_pose(const std::optional<Eigen::Isometry3d>& a, const std::optional<Eigen::Isometry3d>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || a->matrix() == b->matrix();
}

}  // namespace

Expected<std::filesystem::path> calibration_directory(const SessionArguments& arguments,
                                                      const teleop::TeleopConfig& config) {
  std::filesystem::path directory = arguments.calibration_dir ? std::filesystem::path(*arguments.calibration_dir)
                                    : !config.calibration.directory.empty() ? config.calibration.directory
                                                                            : user_data_directory();
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    return Error{"calibration directory " + directory.string() + ": cannot be created (" + error.message() + ")"};
  }
  return std::filesystem::absolute(directory);
}

DemoCalibrationDirectory::~DemoCalibrationDirectory() {
  if (path_.empty()) return;
  std::error_code ignored;  // a demo's calibrations are for its run only
  std::filesystem::remove_all(path_, ignored);
}

Expected<std::filesystem::path> DemoCalibrationDirectory::create() {
  std::string pattern = (std::filesystem::temp_directory_path() / "lapsurgie-demo-calibration-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    return Error{"demo calibration directory: cannot create " + pattern};
  }
  path_ = pattern;
  return path_;
}

CalibrationOutcome judge_calibration(const std::filesystem::path& directory, double max_age_s,
                                     calibration::UnixMillis now) {
  CalibrationOutcome out;
  out.set = calibration::load_calibration_set(directory, now, max_age_s);
  for (teleop::Arm arm : teleop::kArms) {
    out.rcm[teleop::index_of(arm)] = calibration::expired_rcm_calibration(out.set, arm)
                                         .value_or(calibration::rcm_calibration_for(out.set, arm));
  }
  if (out.set.registration_present && out.set.registration_status.expired && out.set.expired_registration) {
    // The view mapping in use stays (a new one would disengage the arms).
    for (teleop::RcmCalibration& rcm : out.rcm) {
      rcm = expire(rcm, "endoscope registration expired: " + out.set.registration_status.reason);
    }
    out.base_T_cam = out.set.expired_registration->base_T_cam;
  } else if (out.set.registration_present && !out.set.registration_status.valid) {
    for (teleop::RcmCalibration& rcm : out.rcm) {
      rcm.valid = false;
      rcm.reason = "endoscope registration refused: " + out.set.registration_status.reason +
                   " (register again, or remove " + calibration::registration_file(directory).string() + ")";
    }
  } else if (out.set.registration) {
    out.base_T_cam = out.set.registration->base_T_cam;
  }
  return out;
}

void apply_to_options(const CalibrationOutcome& outcome, devices::SessionOptions& options) {
  options.rcm_calibration = outcome.rcm;
  options.registered_base_T_cam = outcome.base_T_cam;
}

CalibrationWatcher::CalibrationWatcher(std::filesystem::path directory, double max_age_s, CalibrationOutcome initial,
                                       const Eigen::Isometry3d& configured_base_T_cam,
                                       std::function<void(const std::string&)> on_change)
    : directory_(std::move(directory)),
      max_age_s_(max_age_s),
      outcome_(std::move(initial)),
      configured_base_T_cam_(configured_base_T_cam),
      on_change_(std::move(on_change)),
      last_judged_s_(steady_seconds()) {}

void CalibrationWatcher::poll(devices::ConsoleControl& console, bool force) {
  const double now_s = steady_seconds();
  if (!force && now_s - last_judged_s_ < kPeriodS) return;
  last_judged_s_ = now_s;
  CalibrationOutcome next = judge_calibration(directory_, max_age_s_, calibration::unix_millis_now());
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    if (same(next.rcm[i], outcome_.rcm[i])) continue;
    console.set_rcm_calibration(arm, next.rcm[i]);
    if (on_change_) on_change_(describe(next, arm));
  }
  if (!same_pose(next.base_T_cam, outcome_.base_T_cam)) {
    console.set_base_T_cam(next.base_T_cam.value_or(configured_base_T_cam_));
    if (on_change_) {
      on_change_(next.base_T_cam ? "endoscope registration applied from " + next.set.registration_status.source
                                 : "no endoscope registration: base_T_cam from the configuration");
    }
  }
  outcome_ = std::move(next);
}

nlohmann::json calibration_report(const CalibrationWatcher& watcher, const std::string& demo_rcm_outcome) {
  nlohmann::json block;
  block["directory"] = watcher.directory().string();
  for (teleop::Arm arm : teleop::kArms) {
    const teleop::RcmCalibration& rcm = watcher.outcome().rcm[teleop::index_of(arm)];
    nlohmann::json& entry = block[std::string(teleop::to_string(arm))];
    entry["valid"] = rcm.valid;
    if (rcm.valid || rcm.expired) {
      entry["rcm_m"] = {rcm.base_p_rcm.x(), rcm.base_p_rcm.y(), rcm.base_p_rcm.z()};
    }
    if (!rcm.valid) entry["reason"] = rcm.reason;
    if (rcm.expired) entry["expired"] = true;
  }
  block["registered"] = watcher.outcome().base_T_cam.has_value();
  if (!demo_rcm_outcome.empty()) block["demo_rcm"] = demo_rcm_outcome;
  return block;
}

void print_calibration(const std::filesystem::path& directory, const CalibrationOutcome& outcome) {
  std::cerr << "lapsurgie-console: calibration directory " << directory.string() << "\n";
  for (teleop::Arm arm : teleop::kArms) {
    std::cerr << "lapsurgie-console: calibration " << describe(outcome, arm) << "\n";
  }
}

std::string millimetres(const Eigen::Vector3d& base_p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f) mm", base_p.x() * 1e3, base_p.y() * 1e3, base_p.z() * 1e3);
  return text;
}

std::string describe(const CalibrationOutcome& outcome, teleop::Arm arm) {
  const teleop::RcmCalibration& rcm = outcome.rcm[teleop::index_of(arm)];
  const std::string name(teleop::to_string(arm));
  if (rcm.expired) return name + ": " + rcm.reason + " (an engaged arm stays engaged; the next engage is refused)";
  if (!rcm.valid) return name + ": " + rcm.reason;
  return name + ": RCM " + millimetres(rcm.base_p_rcm) + " from " + outcome.set.rcm_status.source + " (" +
         calibration::format_utc(outcome.set.rcm_status.time) + ")";
}

}  // namespace lapsurgie::app
