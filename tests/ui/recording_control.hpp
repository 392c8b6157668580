#pragma once
// A ConsoleControl for panel tests: the panels forward operator actions to
// it (recorded in order, for the test to check) and read the telemetry and
// events the test puts in. The ring is the loop's real TelemetryRing. For
// the whole console against a real session, see test_console_window.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/devices/console_control.hpp"

namespace lapsurgie::gui_test {

class RecordingControl final : public devices::ConsoleControl {
 public:
  explicit RecordingControl(teleop::TeleopConfig config = {});

  // What the panels forwarded, in order: "engage left", "disengage right",
  // "acknowledge", "scale 0.3", "absolute on", "pedals clutch=1 operator=0 camera=0",
  // "rcm left valid" / "rcm right invalid: <reason>", "base_T_cam".
  std::vector<std::string> actions;

  /// Test side: a record as the loop would write it; an event for the next poll.
  void push(const teleop::TelemetryRecord& record) { ring_->push(record); }
  void queue_event(const teleop::Event& event) { pending_.push_back(event); }
  devices::LinkStatus status;

  /// Test side: request_engage throws (an exception at the Qt boundary).
  bool throw_on_engage = false;
  void request_engage(teleop::Arm arm, bool engage) override;
  void acknowledge() override;
  Expected<bool> set_scale(double scale) override;
  void set_absolute_orientation(bool requested) override;
  /// Recorded when the state changes; every post (the heartbeat) is counted.
  void set_keyboard_pedals(const teleop::Pedals& pedals) override;
  std::uint64_t keyboard_posts = 0;
  /// Counted, and recorded as "internal error: <what>".
  void frame_presented() override { ++frames_presented; }
  std::uint64_t frames_presented = 0;
  void report_internal_error(const std::string& what) override { actions.push_back("internal error: " + what); }
  bool keyboard_counts = true;
  [[nodiscard]] bool keyboard_pedals_count() const override { return keyboard_counts; }
  void set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) override;
  void set_base_T_cam(const Eigen::Isometry3d& base_T_cam) override;
  void poll(const std::function<void(const teleop::Event&)>& on_event) override;
  [[nodiscard]] const teleop::TeleopLoopThread::Telemetry& telemetry() const override { return *ring_; }
  [[nodiscard]] devices::LinkStatus link_status() const override { return status; }
  [[nodiscard]] const teleop::TeleopConfig& config() const override { return config_; }
  /// Test side: what the robot bridge reports (none: no bridge).
  std::optional<devices::TimedBridgeState> bridge;
  [[nodiscard]] std::optional<devices::TimedBridgeState> bridge_state() const override { return bridge; }
  /// Recorded as "bridge release" / "bridge takeover".
  void request_bridge(const std::string& request) override { actions.push_back("bridge " + request); }

 private:
  teleop::TeleopConfig config_;
  std::unique_ptr<teleop::TeleopLoopThread::Telemetry> ring_;
  std::vector<teleop::Event> pending_;
  std::string last_pedals_ = "pedals clutch=0 operator=0 camera=0";
};

}  // namespace lapsurgie::gui_test
