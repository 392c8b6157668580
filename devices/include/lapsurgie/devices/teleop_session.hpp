#pragma once
// The console's teleoperation session: the loop thread (core) wired to the
// DDS robot link and a master input. The headless console runs it as is and
// the GUI reuses it unchanged: the GUI reads telemetry and events and
// forwards operator actions; it never runs the loop or decides what goes
// out (the supervisor does).
//
// Threads: the loop thread hands each cycle's commands to the session's
// publisher thread (lock-free, never waiting), which alone writes them and
// the console state to DDS; DDS and master threads post inputs; the owner's
// thread calls poll() periodically (≥ 20 Hz) for events and the engage
// policy.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/devices/master_input.hpp"
#include "lapsurgie/devices/session_report.hpp"
#include "lapsurgie/teleop/loop_clock.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"

namespace lapsurgie::devices {

/// A measured wrist pose and when (loop clock, s) it arrived.
struct MeasuredWrist {
  double t = 0.0;
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();
};

/// Who asks the supervisor to engage besides the operator's own requests
/// (GUI buttons, /console/teleop/enable, a script's engage lines). The
/// supervisor still decides; a pending request expires after 2 s.
enum class EngagePolicy {
  /// Only explicit requests: a dVRK console without --auto-engage, the GUI.
  on_request,
  /// --auto-engage with a dVRK master: one request per arm, the first time
  /// it could engage (ready, operator present, master fresh); never again
  /// by itself — not after a fault, a stale master or a disengage.
  once,
  /// A scripted or demo master plays the operator: a request each time an
  /// arm could engage again (after a stale master, an acknowledged fault).
  whenever_ready,
};

/// Whether the keyboard stand-ins of the pedals count: with a dVRK master
/// only when the configuration's `pedals` is keyboard or both (a surgeon at
/// a dVRK console uses its pedals); with other masters always.
[[nodiscard]] bool keyboard_pedals_count_for(bool dvrk_master, teleop::PedalSource pedals);

struct SessionOptions {
  teleop::TeleopConfig config;
  dds::DdsSettings dds;
  EngagePolicy engage_policy = EngagePolicy::on_request;
  /// See keyboard_pedals_count_for; set before start().
  bool keyboard_pedals_count = true;
  /// False only with a dVRK master and "pedals": "keyboard": the keys alone.
  bool master_pedals_count = true;
  double console_state_rate_hz = 50.0;
  /// Keep the loop's cycles just behind the master stream (PhaseAligner).
  bool align_to_master = true;
  double spin_margin = 0.0;  ///< s, see teleop::MonotonicClock
  /// Each arm's RCM calibration, applied before the first cycle. The default
  /// is none: an arm engages only once the owner says which port is valid
  /// (the console judges its calibration files; a test rig may pass the
  /// configuration's ports).
  std::array<teleop::RcmCalibration, 2> rcm_calibration{
      teleop::RcmCalibration{false, {}, "no valid RCM calibration: none given to the session"},
      teleop::RcmCalibration{false, {}, "no valid RCM calibration: none given to the session"}};
  /// A registered endoscope pose replacing the configuration's base_T_cam.
  std::optional<Eigen::Isometry3d> registered_base_T_cam;
};

class CommandPublisher;  // devices/src/session/command_publisher.hpp

class TeleopSession final : public ConsoleControl {
 public:
  /// Creates the robot link; the master input is owned from now on.
  static Expected<std::unique_ptr<TeleopSession>> create(SessionOptions options,
                                                         std::unique_ptr<MasterInput> master);
  ~TeleopSession() override;
  TeleopSession(const TeleopSession&) = delete;
  TeleopSession& operator=(const TeleopSession&) = delete;

  /// Starts the loop and the master; from now on exceptions caught at the
  /// devices' boundaries (a DDS listener, a GStreamer callback) latch
  /// internal_error in this session's loop (the process-wide handler of
  /// lapsurgie/devices/internal_error.hpp: one running session per process).
  Expected<bool> start();
  /// Stops the master, the loop and the link; the report is final afterwards.
  void stop();
  /// Hears every master sample the loop is given, numbered per arm, in the
  /// loop's order (TeleopLoopThread::set_master_sample_observer): the
  /// recorder's feed. Before start(); it must not block.
  void set_master_sample_observer(teleop::TeleopLoopThread::MasterSampleObserver observer);
  /// The loop clock now (s), to map its times to the system clock.
  [[nodiscard]] double loop_now() const { return loop_->now(); }

  // ---- operator actions (any thread) ------------------------------------------
  void request_engage(teleop::Arm arm, bool engage) override;
  void acknowledge() override;
  Expected<bool> set_scale(double scale) override;
  void set_absolute_orientation(bool requested) override;
  void set_keyboard_pedals(const teleop::Pedals& pedals) override;
  void frame_presented() override;
  void report_internal_error(const std::string& what) override;
  /// /console/teleop/enable (dVRK's console): true requests engage of both
  /// arms, false disengages both. Any thread.
  void teleop_enable(bool enable);
  void set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) override;
  void set_base_T_cam(const Eigen::Isometry3d& base_T_cam) override;

  /// Owner's thread: hands over the loop's events (the newest kKeptEvents are
  /// also kept for the report) and applies the engage policy. `on_event`
  /// sees each event once.
  void poll(const std::function<void(const teleop::Event&)>& on_event) override;
  void poll() { poll({}); }

  [[nodiscard]] const teleop::TeleopLoopThread::Telemetry& telemetry() const override;
  [[nodiscard]] LinkStatus link_status() const override;
  [[nodiscard]] const teleop::TeleopConfig& config() const override { return options_.config; }
  [[nodiscard]] bool keyboard_pedals_count() const override { return options_.keyboard_pedals_count; }
  [[nodiscard]] std::optional<TimedBridgeState> bridge_state() const override;
  void request_bridge(const std::string& request) override;
  static constexpr std::size_t kKeptEvents = 20000;
  [[nodiscard]] const MasterInput& master() const { return *master_; }
  [[nodiscard]] dds::RobotLinkStatistics link_statistics() const;
  [[nodiscard]] const SessionOptions& options() const { return options_; }
  /// The newest measured wrist pose the robot reported for the arm, with
  /// the loop time it arrived (the registration wizard's robot poses).
  [[nodiscard]] std::optional<MeasuredWrist> measured_wrist(teleop::Arm arm) const;
  /// After stop(): everything the headless report says.
  [[nodiscard]] SessionReport report() const;

 private:
  TeleopSession(SessionOptions options, std::unique_ptr<MasterInput> master);
  void on_cycle(const teleop::CycleResult& result);  ///< loop thread
  void publish_frame(const dds::CommandFrame& frame);  ///< publisher thread
  void apply_engage_policy();
  void release_internal_error_handler();

  /// Where the devices' exception boundaries report (internal_error.hpp):
  /// the loop while this session runs; cleared under its mutex at stop, so
  /// that a late report from a library thread finds no session, not a gone one.
  struct InternalErrorTarget {
    std::mutex mutex;
    teleop::TeleopLoopThread* loop = nullptr;
  };

  SessionOptions options_;
  std::unique_ptr<MasterInput> master_;
  std::shared_ptr<InternalErrorTarget> internal_error_target_ = std::make_shared<InternalErrorTarget>();
  std::unique_ptr<dds::RobotLink> link_;  ///< its callbacks use loop_: reset before loop_ goes
  dds::RobotLinkStatistics final_link_statistics_;
  teleop::MonotonicClock clock_;
  std::unique_ptr<teleop::TeleopLoopThread> loop_;
  LoopObservations observations_;  ///< written by the loop thread only, read after stop
  /// Owns the publisher thread; stopped after the loop, before link_ goes.
  std::unique_ptr<CommandPublisher> publisher_;
  std::uint64_t cycles_ = 0;  ///< loop thread
  /// Master stamp → write(), per arm: the publisher thread's, read after stop.
  std::array<teleop::LatencyHistogram, 2> end_to_end_{};
  std::array<std::int64_t, 2> last_published_master_stamp_ns_{0, 0};
  std::vector<teleop::Event> events_;
  std::array<bool, 2> engage_requested_in_ready_{false, false};  ///< whenever_ready
  std::array<bool, 2> engage_once_pending_{true, true};          ///< once: not requested yet
  std::atomic<std::uint64_t> master_samples_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::array<std::atomic<double>, 2> measured_jaw_{};  ///< rad, latest from the robot
  mutable std::mutex measured_mutex_;
  std::array<std::optional<MeasuredWrist>, 2> measured_wrist_;
  mutable std::mutex bridge_mutex_;
  std::optional<TimedBridgeState> bridge_state_;
  mutable std::mutex rejected_mutex_;
  std::vector<std::string> rejected_;  ///< first few rejected messages, for the report
  std::atomic<std::uint64_t> rejected_total_{0};
  std::uint64_t cycles_per_console_state_;  ///< console state every this many cycles
  std::uint64_t cycles_since_state_ = 0;
  bool started_ = false;
  bool stopped_ = false;
};

}  // namespace lapsurgie::devices
