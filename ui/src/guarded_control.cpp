#include "guarded_control.hpp"

#include "lapsurgie/ui/guarded_call.hpp"

namespace lapsurgie::ui::detail {

bool GuardedControl::run(const char* what, const std::function<void()>& action) const {
  const std::optional<QString> failure = guarded_call(inner_, what, action);
  if (failure && on_failure_) on_failure_(*failure);
  return !failure;
}

void GuardedControl::request_engage(teleop::Arm arm, bool engage) {
  run("engage request", [&] { inner_.request_engage(arm, engage); });
}

void GuardedControl::acknowledge() {
  run("acknowledge", [&] { inner_.acknowledge(); });
}

Expected<bool> GuardedControl::set_scale(double scale) {
  Expected<bool> out = Error{"scale: not applied (internal error)"};
  run("scale", [&] { out = inner_.set_scale(scale); });
  return out;
}

void GuardedControl::set_absolute_orientation(bool requested) {
  run("orientation mode", [&] { inner_.set_absolute_orientation(requested); });
}

void GuardedControl::set_keyboard_pedals(const teleop::Pedals& pedals) {
  run("keyboard pedals", [&] { inner_.set_keyboard_pedals(pedals); });
}

void GuardedControl::frame_presented() {
  run("video heartbeat", [&] { inner_.frame_presented(); });
}

void GuardedControl::set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) {
  run("RCM calibration", [&] { inner_.set_rcm_calibration(arm, calibration); });
}

void GuardedControl::set_base_T_cam(const Eigen::Isometry3d& base_T_cam) {
  run("endoscope registration", [&] { inner_.set_base_T_cam(base_T_cam); });
}

void GuardedControl::poll(const std::function<void(const teleop::Event&)>& on_event) {
  // The events' handlers (every panel's slots) run inside: caught here too.
  run("session poll", [&] { inner_.poll(on_event); });
}

devices::LinkStatus GuardedControl::link_status() const {
  devices::LinkStatus out;
  run("link status", [&] { out = inner_.link_status(); });
  return out;
}

std::optional<devices::TimedBridgeState> GuardedControl::bridge_state() const {
  std::optional<devices::TimedBridgeState> out;
  run("bridge state", [&] { out = inner_.bridge_state(); });
  return out;
}

void GuardedControl::request_bridge(const std::string& request) {
  run("bridge request", [&] { inner_.request_bridge(request); });
}

}  // namespace lapsurgie::ui::detail
