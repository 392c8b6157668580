#include "recording_control.hpp"

#include <sstream>
#include <stdexcept>

namespace lapsurgie::gui_test {

RecordingControl::RecordingControl(teleop::TeleopConfig config)
    : config_(std::move(config)), ring_(std::make_unique<teleop::TeleopLoopThread::Telemetry>()) {}

void RecordingControl::request_engage(teleop::Arm arm, bool engage) {
  if (throw_on_engage) throw std::runtime_error("the session refused to take the request");
  actions.push_back(std::string(engage ? "engage " : "disengage ") + std::string(teleop::to_string(arm)));
}

void RecordingControl::acknowledge() { actions.emplace_back("acknowledge"); }

Expected<bool> RecordingControl::set_scale(double scale) {
  if (!(scale >= 0.05 && scale <= 1.0)) return Error{"scale: must be 0.05–1"};
  std::ostringstream text;
  text << "scale " << scale;
  actions.push_back(text.str());
  return true;
}

void RecordingControl::set_absolute_orientation(bool requested) {
  actions.emplace_back(requested ? "absolute on" : "absolute off");
}

void RecordingControl::set_keyboard_pedals(const teleop::Pedals& pedals) {
  ++keyboard_posts;
  std::ostringstream text;
  text << "pedals clutch=" << pedals.clutch << " operator=" << pedals.operator_present
       << " camera=" << pedals.camera;
  // The heartbeat re-sends the same state every 50 ms: recorded once per change.
  if (text.str() == last_pedals_) return;
  last_pedals_ = text.str();
  actions.push_back(text.str());
}

void RecordingControl::set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) {
  actions.push_back("rcm " + std::string(teleop::to_string(arm)) +
                    (calibration.valid ? std::string(" valid") : " invalid: " + calibration.reason));
}

void RecordingControl::set_base_T_cam(const Eigen::Isometry3d&) { actions.emplace_back("base_T_cam"); }

void RecordingControl::poll(const std::function<void(const teleop::Event&)>& on_event) {
  std::vector<teleop::Event> events;
  events.swap(pending_);
  for (const teleop::Event& event : events) {
    if (on_event) on_event(event);
  }
}

}  // namespace lapsurgie::gui_test
