#include "journaling_control.hpp"

namespace lapsurgie::app {

void JournalingControl::request_engage(teleop::Arm arm, bool engage) {
  recording_.journal_operator(engage ? "engage" : "disengage", arm,
                              std::string(engage ? "engage" : "disengage") + " requested by the operator");
  session_.request_engage(arm, engage);
}

void JournalingControl::acknowledge() {
  recording_.journal_operator("acknowledge", std::nullopt, "faults acknowledged by the operator");
  session_.acknowledge();
}

Expected<bool> JournalingControl::set_scale(double scale) {
  auto result = session_.set_scale(scale);
  recording_.journal_operator("scale", std::nullopt,
                              result ? "motion scale " + std::to_string(scale)
                                     : "motion scale refused: " + result.error().message,
                              {{"scale", scale}, {"accepted", result.has_value()}});
  return result;
}

void JournalingControl::set_absolute_orientation(bool requested) {
  recording_.journal_operator("absolute_orientation", std::nullopt,
                              requested ? "absolute orientation requested" : "relative orientation",
                              {{"requested", requested}});
  session_.set_absolute_orientation(requested);
}

void JournalingControl::set_keyboard_pedals(const teleop::Pedals& pedals) {
  if (!keys_ || keys_->clutch != pedals.clutch || keys_->operator_present != pedals.operator_present ||
      keys_->camera != pedals.camera) {
    keys_ = pedals;
    recording_.journal_operator("keyboard_pedals", std::nullopt, "pedal keys changed",
                                {{"clutch", pedals.clutch},
                                 {"operator_present", pedals.operator_present},
                                 {"camera", pedals.camera}});
  }
  session_.set_keyboard_pedals(pedals);
}

void JournalingControl::report_internal_error(const std::string& what) {
  recording_.journal_line(recording::JournalKind::fault, "internal_error", what);
  session_.report_internal_error(what);
}

void JournalingControl::set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) {
  recording_.journal_rcm_calibration(arm, calibration, false);
  session_.set_rcm_calibration(arm, calibration);
}

void JournalingControl::set_base_T_cam(const Eigen::Isometry3d& base_T_cam) {
  recording_.journal_base_T_cam(base_T_cam, false);
  session_.set_base_T_cam(base_T_cam);
}

void JournalingControl::poll(const std::function<void(const teleop::Event&)>& on_event) {
  session_.poll([&](const teleop::Event& event) {
    recording_.journal_event(event);
    if (on_event) on_event(event);
  });
}

void JournalingControl::request_bridge(const std::string& request) {
  recording_.journal_operator("bridge_request", std::nullopt, "robot bridge: " + request, {{"request", request}});
  session_.request_bridge(request);
}

}  // namespace lapsurgie::app
