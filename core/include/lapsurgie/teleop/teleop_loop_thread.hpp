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
#include <cstdint>
#include <string>
#include <utility>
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
  /// Hears every master sample as it is posted, with its running number
  /// per arm (1, 2, …: CycleInputs::master_posted counts the same), on the
  /// poster's thread under the inputs lock, so in exactly the loop's order.
  /// It must not block (the recorder queues without waiting). Before start().
  using MasterSampleObserver = std::function<void(Arm, std::uint64_t index, const MasterSample&)>;
  void set_master_sample_observer(MasterSampleObserver observer);
  /// The master's pedals (the dVRK's, or a script's).
  void post_pedals(const Pedals& pedals);
  /// The keyboard stand-ins' state, re-posted by the GUI as a heartbeat at
  /// least every 100 ms. Counted per the configuration's `pedals` (with
  /// `keyboard_counts`) and only while the last post is < 200 ms old: a GUI
  /// thread that stalls with a key held does not keep it pressed.
  void post_keyboard_pedals(const Pedals& pedals);
  /// Whether keyboard pedals count at all (OR-ed with the master's); set
  /// before start() by the owner from `pedals` and the master kind.
  void set_keyboard_pedals_count(bool counts);
  /// Whether the master's pedals count (false: "pedals": "keyboard" with a
  /// dVRK master, the keys alone). Before start().
  void set_master_pedals_count(bool counts);
  /// Something failed where it should not (an exception in a DDS listener or
  /// a GStreamer callback): both arms latch internal_error and nothing new
  /// is published until the operator acknowledges. Any thread.
  void post_internal_error(const std::string& what);
  /// A master input saw a second writer on a topic of `arm` (nullopt: both
  /// arms): master_second_writer at the next cycle (the first report kept).
  void post_master_second_writer(std::optional<Arm> arm, const std::string& what);
  void post_engage(Arm arm, bool engage);
  void post_acknowledge();
  /// Motion scale (re-anchors, no jump); a value outside 0.05–1 is ignored
  /// by the cycle, so check it first (the telemetry shows the scale in use).
  void post_scale(double scale);
  void post_absolute_orientation(bool requested);
  void post_measured_state(Arm arm, double t,
                           const std::optional<Eigen::Isometry3d>& base_T_ee = std::nullopt);
  void post_robot_operating_state(RobotOperatingState state);
  /// The robot's CRTK is_homed / is_busy: not homed or busy is not READY.
  void post_robot_readiness(bool is_homed, bool is_busy);
  /// A new endoscope frame reached the surgeon's eyes now (the GUI's
  /// presenter; headless, a decoded frame). Lock-free, never blocks: the
  /// loop holds the instruments when these stop (video_lost).
  void post_frame_presented();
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
  /// Whether the process's memory is locked (mlockall at start()).
  [[nodiscard]] bool memory_locked() const { return memory_locked_; }
  /// Events dropped because nobody took them (the queue holds kMaxQueuedEvents).
  [[nodiscard]] std::uint64_t dropped_events() const { return dropped_events_; }
  /// Exceptions caught in the loop (each latched internal_error).
  [[nodiscard]] std::uint64_t internal_errors() const { return internal_errors_; }
  static constexpr std::size_t kMaxQueuedEvents = 4096;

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
    std::optional<std::pair<bool, bool>> readiness;  ///< is_homed, is_busy
    std::optional<Pedals> keyboard_pedals;
    std::optional<double> keyboard_posted;  ///< loop clock
    std::optional<std::string> internal_error;  ///< the first since the last take
    /// Per arm, the first second-writer report since the last take.
    std::array<std::optional<std::string>, 2> second_writer;
    std::array<std::optional<double>, 2> second_writer_t;
  };

  void run_cycle(const CycleTiming& timing);
  void run_cycle_unguarded(const CycleTiming& timing);
  /// Takes and applies the pending inputs; says what it took in `taken`.
  void take_inputs(CycleInputs& taken);
  void hand_over_events(const std::vector<Event>& events);
  void apply_pedals(double t);
  void latch_internal_error(const std::string& what, double t);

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
  std::array<std::uint64_t, 2> master_posted_{0, 0};  ///< under inputs_mutex_
  MasterSampleObserver master_observer_;               ///< set before start()
  PriorityInheritanceMutex events_mutex_;
  std::deque<Event> events_;
  std::vector<Event> unsent_events_;  ///< loop thread only
  CycleResult result_ = TeleopCycle::prepared_result();  ///< loop thread only: reused every cycle
  double last_compute_ = 0.0;         ///< loop thread only
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};
  std::atomic<bool> memory_locked_{false};
  std::atomic<std::uint64_t> dropped_events_{0};
  std::atomic<std::uint64_t> internal_errors_{0};
  /// Loop clock of the newest presented frame (NaN: none yet); written by
  /// the presenter without a lock, read by the loop each cycle.
  std::atomic<double> frame_presented_at_;
  double frame_presented_seen_ = 0.0;  ///< loop thread only
  // Pedals, loop thread only: the master's, the keyboard's and when they were posted.
  bool keyboard_pedals_count_ = false;
  bool master_pedals_count_ = true;
  Pedals master_pedals_;
  Pedals keyboard_pedals_;
  std::optional<double> keyboard_posted_;
  std::optional<Pedals> applied_pedals_;
  std::optional<double> last_internal_error_event_;  ///< loop thread only
  std::thread thread_;
};

}  // namespace lapsurgie::teleop
