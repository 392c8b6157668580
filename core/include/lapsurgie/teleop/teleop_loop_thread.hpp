#pragma once
// The teleoperation loop in its own thread: FixedRateLoop running
// TeleopCycle at the configured rate. Other threads (DDS callbacks, the GUI)
// post inputs and read telemetry and events; none of them can block the
// loop: it takes inputs with try_lock (an input that misses a cycle is taken
// on the next; on a second miss in a row it waits for the poster, whose
// priority-inheritance mutex runs it at the loop's priority), writes
// telemetry to a lock-free ring, and hands events over with try_lock too
// (kept and retried, never dropped).

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "lapsurgie/teleop/phase_aligner.hpp"
#include "lapsurgie/teleop/priority_inheritance_mutex.hpp"
#include "lapsurgie/teleop/sample_queue.hpp"
#include "lapsurgie/teleop/telemetry.hpp"
#include "lapsurgie/teleop/telemetry_ring.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::teleop {

class TeleopLoopThread {
 public:
  using Telemetry = TelemetryRing<TelemetryRecord, 4096>;
  /// Called in the loop thread after every cycle: where commands are sent.
  using CommandSink = std::function<void(const CycleResult&)>;

  /// `align_to_master`: keep the cycles just behind the master stream
  /// (PhaseAligner), so a sample does not wait up to a period for its cycle.
  TeleopLoopThread(const TeleopConfig& config, LoopClock& clock, CommandSink sink,
                   bool align_to_master = true);
  ~TeleopLoopThread();
  TeleopLoopThread(const TeleopLoopThread&) = delete;
  TeleopLoopThread& operator=(const TeleopLoopThread&) = delete;

  void start();
  /// Stops and joins; the statistics are final afterwards.
  void stop();

  // ---- inputs, from any thread ------------------------------------------------
  void post_master_sample(Arm arm, const MasterSample& sample);
  void post_pedals(const Pedals& pedals);
  void post_engage(Arm arm, bool engage);
  void post_acknowledge();
  /// Motion scale (re-anchors, no jump); a value outside 0.05–1 is ignored
  /// by the cycle, so check it first (the telemetry shows the scale in use).
  void post_scale(double scale);
  void post_absolute_orientation(bool requested);
  void post_measured_state(Arm arm, double t,
                           const std::optional<Eigen::Isometry3d>& base_T_ee = std::nullopt);
  void post_robot_operating_state(RobotOperatingState state);
  /// The transport reports the arm's link lost now (a missed DDS deadline).
  void post_robot_link_lost(Arm arm);
  /// The arm's RCM calibration (TeleopCycle::set_rcm_calibration); posted
  /// before start() it applies before the first cycle.
  void post_rcm_calibration(Arm arm, const RcmCalibration& calibration);
  /// A new endoscope registration (TeleopCycle::set_base_T_cam).
  void post_base_T_cam(const Eigen::Isometry3d& base_T_cam);

  // ---- outputs, from any thread -------------------------------------------------
  [[nodiscard]] const Telemetry& telemetry() const { return *telemetry_; }
  /// Events the loop has handed over since the last call.
  std::vector<Event> take_events();
  /// Loop statistics; read after stop() (the loop thread writes them).
  [[nodiscard]] const LoopStatistics& statistics() const { return loop_.statistics(); }
  [[nodiscard]] double now() const { return clock_.now(); }
  /// Whether the loop thread got SCHED_FIFO (settled when start() returns).
  [[nodiscard]] bool realtime() const { return realtime_; }

 private:
  struct PendingInputs {
    std::array<SampleQueue, 2> samples;
    std::optional<Pedals> pedals;
    std::array<std::optional<bool>, 2> engage;
    bool acknowledge = false;
    std::optional<double> scale;
    std::optional<bool> absolute_orientation;
    std::array<std::optional<double>, 2> measured;
    std::array<std::optional<Eigen::Isometry3d>, 2> measured_base_T_ee;
    std::optional<RobotOperatingState> robot;
    std::array<std::optional<double>, 2> link_lost;
    std::array<std::optional<RcmCalibration>, 2> rcm_calibration;
    std::optional<Eigen::Isometry3d> base_T_cam;
  };

  void run_cycle(const CycleTiming& timing);
  void take_inputs();
  void hand_over_events(std::vector<Event>&& events);

  LoopClock& clock_;
  TeleopCycle cycle_;
  CommandSink sink_;
  FixedRateLoop loop_;
  std::optional<PhaseAligner> aligner_;
  std::optional<double> newest_arrival_;  ///< loop thread only: of the samples taken this cycle
  std::unique_ptr<Telemetry> telemetry_;
  static constexpr int kMissedTakesBeforeWaiting = 2;
  PriorityInheritanceMutex inputs_mutex_;
  int missed_takes_ = 0;  ///< loop thread only: cycles in a row the inputs were held
  PendingInputs inputs_;
  PriorityInheritanceMutex events_mutex_;
  std::deque<Event> events_;
  std::vector<Event> unsent_events_;  ///< loop thread only
  double last_compute_ = 0.0;         ///< loop thread only
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};
  std::thread thread_;
};

}  // namespace lapsurgie::teleop
