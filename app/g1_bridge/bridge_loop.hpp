#pragma once
// lapsurgie-g1-bridge's cycle in its own thread at rate_hz, absolute
// deadlines (teleop::FixedRateLoop): take what the DDS threads posted, step
// the controller, write rt/arm_sdk, the measured state (every cycle while
// valid), operating_state (10 Hz and on change) and bridge_state
// (state_rate_hz and on change), hand events to the main thread with
// try_lock. Its phase follows the console's servo_cp stream (PhaseAligner).
// A shutdown request releases the arms (ramp) and ends the loop once they
// are released.

#include <atomic>
#include <vector>

#include "../common/loop_thread.hpp"
#include "bridge_mailbox.hpp"
#include "lapsurgie/common/duration_histogram.hpp"
#include "lapsurgie/devices/dds/g1_link.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"
#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "lapsurgie/teleop/phase_aligner.hpp"

namespace lapsurgie::app {

using BridgeLatencyHistogram = DurationHistogram<10'000, 100'000>;  // 10 µs bins up to 1 s

struct BridgeLoopStatistics {
  BridgeLatencyHistogram servo_to_arm_sdk;    ///< s: servo_cp reception → rt/arm_sdk written (loop clock)
  BridgeLatencyHistogram stamp_to_arm_sdk;    ///< s: servo_cp header stamp → rt/arm_sdk written (wall clock)
  std::uint64_t stamp_from_future = 0;        ///< header stamps after the wall clock (clocks disagree)
  std::uint64_t arm_sdk_published = 0;
  std::uint64_t measured_published = 0;
  std::uint64_t operating_state_published = 0;
  std::uint64_t bridge_state_published = 0;
  std::uint64_t requests = 0;
};

class BridgeLoop {
 public:
  static constexpr double kOperatingStatePeriod = 0.1;  ///< s

  /// All references must outlive the loop; the controller belongs to the loop thread.
  BridgeLoop(robot::G1BridgeController& controller, const robot::G1Model& model,
             devices::dds::PatientSideLink& console, devices::dds::G1CommandLink& robot, BridgeMailbox& mailbox,
             teleop::LoopClock& clock);
  ~BridgeLoop();
  BridgeLoop(const BridgeLoop&) = delete;
  BridgeLoop& operator=(const BridgeLoop&) = delete;

  void start();
  /// Release the arms (ramp), then end the loop. Any thread.
  void request_shutdown() { shutdown_ = true; }
  /// The loop ended by itself (released after a shutdown request).
  [[nodiscard]] bool finished() const { return finished_; }
  /// Stops and joins now (after finished(), or to abort); statistics are final afterwards.
  void stop();

  std::vector<teleop::Event> take_events();
  // Final after stop().
  [[nodiscard]] const teleop::LoopStatistics& loop_statistics() const { return thread_.statistics(); }
  [[nodiscard]] const BridgeLoopStatistics& statistics() const { return statistics_; }
  [[nodiscard]] bool realtime() const { return thread_.realtime(); }

 private:
  void run_cycle(const teleop::CycleTiming& timing);
  void take_inbox(double t);
  void publish(const robot::BridgeOutput& out, double t);
  void publish_bridge_state(const robot::BridgeOutput& out);

  robot::G1BridgeController& controller_;
  const robot::G1Model& model_;
  devices::dds::PatientSideLink& console_;
  devices::dds::G1CommandLink& robot_;
  BridgeMailbox& mailbox_;
  teleop::LoopClock& clock_;
  /// Keeps each cycle just behind the console's servo_cp stream (a command
  /// then waits ~0.3 ms for its cycle instead of up to a period).
  teleop::PhaseAligner aligner_;

  // Loop thread only.
  std::vector<ReceivedLowState> lowstate_in_;
  std::vector<ReceivedServo> servo_in_;
  std::vector<std::string> requests_in_;
  std::array<devices::dds::MeasuredArmOutput, 2> measured_;
  devices::dds::BridgeStateView state_view_;
  std::array<std::optional<ReceivedServo>, 2> fresh_servo_;  ///< fed this cycle, not yet written out
  std::optional<double> newest_servo_;                       ///< loop clock arrival of the newest servo_cp
  std::array<double, 2> last_stamp_{};                       ///< newest master stamp measured, per arm
  double next_operating_ = 0.0;
  double next_bridge_state_ = 0.0;
  std::optional<robot::BridgeOperatingState> last_operating_;
  robot::BridgePhase last_phase_ = robot::BridgePhase::waiting_for_robot;
  std::array<robot::HoldCause, 2> last_causes_{robot::HoldCause::not_active, robot::HoldCause::not_active};
  std::vector<teleop::Event> request_events_;  ///< refused requests, for the next hand-over
  BridgeLoopStatistics statistics_;

  EventHandover events_;
  std::atomic<bool> shutdown_{false};
  std::atomic<bool> shutdown_sent_{false};
  std::atomic<bool> finished_{false};
  LoopThread thread_;
};

}  // namespace lapsurgie::app
