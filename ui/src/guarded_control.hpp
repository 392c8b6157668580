#pragma once
// The ConsoleControl the panels hold: the session's, with every call made
// through guarded_call. A panel's button, a key or the pump's tick that
// makes the session throw is caught here, at the Qt boundary: the loop
// latches internal_error and the window is told (on_failure).

#include <QString>
#include <functional>

#include "lapsurgie/devices/console_control.hpp"

namespace lapsurgie::ui::detail {

class GuardedControl final : public devices::ConsoleControl {
 public:
  GuardedControl(devices::ConsoleControl& inner, std::function<void(const QString&)> on_failure)
      : inner_(inner), on_failure_(std::move(on_failure)) {}

  void request_engage(teleop::Arm arm, bool engage) override;
  void acknowledge() override;
  Expected<bool> set_scale(double scale) override;
  void set_absolute_orientation(bool requested) override;
  void set_keyboard_pedals(const teleop::Pedals& pedals) override;
  void frame_presented() override;
  void report_internal_error(const std::string& what) override { inner_.report_internal_error(what); }
  void set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) override;
  void set_base_T_cam(const Eigen::Isometry3d& base_T_cam) override;
  void poll(const std::function<void(const teleop::Event&)>& on_event) override;
  [[nodiscard]] const teleop::TeleopLoopThread::Telemetry& telemetry() const override { return inner_.telemetry(); }
  [[nodiscard]] devices::LinkStatus link_status() const override;
  [[nodiscard]] const teleop::TeleopConfig& config() const override { return inner_.config(); }
  [[nodiscard]] bool keyboard_pedals_count() const override { return inner_.keyboard_pedals_count(); }
  [[nodiscard]] std::optional<devices::TimedBridgeState> bridge_state() const override;
  void request_bridge(const std::string& request) override;

 private:
  /// false when `action` threw (reported already).
  bool run(const char* what, const std::function<void()>& action) const;

  devices::ConsoleControl& inner_;
  std::function<void(const QString&)> on_failure_;
};

}  // namespace lapsurgie::ui::detail
