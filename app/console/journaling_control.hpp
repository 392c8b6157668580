#pragma once
// The session's ConsoleControl as the window sees it, with every operator
// action and every event written to the journal on the way
// (docs/recording.md "Journal"). It forwards everything unchanged: the
// supervisor still decides.

#include "lapsurgie/devices/console_control.hpp"
#include "session_recording.hpp"

namespace lapsurgie::app {

class JournalingControl final : public devices::ConsoleControl {
 public:
  JournalingControl(devices::ConsoleControl& session, SessionRecording& recording)
      : session_(session), recording_(recording) {}

  void request_engage(teleop::Arm arm, bool engage) override;
  void acknowledge() override;
  Expected<bool> set_scale(double scale) override;
  void set_absolute_orientation(bool requested) override;
  /// Journalled when the keys change, not at every heartbeat.
  void set_keyboard_pedals(const teleop::Pedals& pedals) override;
  void frame_presented() override { session_.frame_presented(); }
  void report_internal_error(const std::string& what) override;
  void set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) override;
  void set_base_T_cam(const Eigen::Isometry3d& base_T_cam) override;
  void poll(const std::function<void(const teleop::Event&)>& on_event) override;
  [[nodiscard]] const teleop::TeleopLoopThread::Telemetry& telemetry() const override { return session_.telemetry(); }
  [[nodiscard]] devices::LinkStatus link_status() const override { return session_.link_status(); }
  [[nodiscard]] const teleop::TeleopConfig& config() const override { return session_.config(); }
  [[nodiscard]] bool keyboard_pedals_count() const override { return session_.keyboard_pedals_count(); }
  [[nodiscard]] std::optional<devices::TimedBridgeState> bridge_state() const override {
    return session_.bridge_state();
  }
  void request_bridge(const std::string& request) override;

 private:
  devices::ConsoleControl& session_;
  SessionRecording& recording_;
  std::optional<teleop::Pedals> keys_;  ///< the last journalled keyboard pedals
};

}  // namespace lapsurgie::app
