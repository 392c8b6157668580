#pragma once
// The simulator's measured loop in its own thread: at the configured rate,
// with absolute deadlines (teleop::FixedRateLoop), each cycle takes the
// commands the DDS threads posted, advances the simulator, publishes both
// arms' measured state, publishes operating_state at 10 Hz and on change,
// and offers the scene to the renderer's mailbox. Events go to whoever
// calls take_events() (the main thread prints them): the loop hands them
// over with try_lock and never blocks on a reader. The task's events
// (docs/study.md) go the same way to take_task_events(): the main thread
// publishes them, off the real-time path.

#include <array>
#include <cstdint>
#include <vector>

#include "../common/loop_thread.hpp"
#include "command_mailbox.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "task_event_relay.hpp"

namespace lapsurgie::app {

class SimLoop {
 public:
  static constexpr double kOperatingStatePeriod = 0.1;  ///< s: 10 Hz

  /// All references must outlive the loop; the simulator belongs to the
  /// loop thread between start() and stop().
  SimLoop(sim::PatientSimulator& simulator, devices::dds::PatientSideLink& link,
          CommandMailbox& mailbox, teleop::LoopClock& clock, double rate_hz);
  ~SimLoop();
  SimLoop(const SimLoop&) = delete;
  SimLoop& operator=(const SimLoop&) = delete;

  void start();
  /// Stops and joins; statistics are final afterwards.
  void stop();

  /// Events the loop handed over since the last call (any thread).
  std::vector<teleop::Event> take_events();
  /// The task's events the loop handed over since the last call (any thread).
  std::vector<sim::TaskEvent> take_task_events() { return task_events_.take(); }
  /// The newest scene (the video stream renders it).
  [[nodiscard]] const sim::SceneMailbox& scene() const { return scene_; }

  // Final after stop().
  [[nodiscard]] const teleop::LoopStatistics& statistics() const { return thread_.statistics(); }
  [[nodiscard]] std::uint64_t measured_published() const { return measured_published_; }
  [[nodiscard]] std::uint64_t operating_state_published() const { return state_published_; }
  [[nodiscard]] bool realtime() const { return thread_.realtime(); }

 private:
  void run_cycle(const teleop::CycleTiming& timing);
  void take_commands();
  void publish(double t);

  sim::PatientSimulator& simulator_;
  devices::dds::PatientSideLink& link_;
  CommandMailbox& mailbox_;

  // Loop thread only: reused every cycle so the loop does not allocate.
  MailboxContents commands_;
  std::array<devices::dds::MeasuredArmOutput, 2> measured_;
  devices::dds::RobotOperatingReport state_report_;
  teleop::RobotOperatingState last_published_state_;
  double next_state_publication_ = 0.0;
  bool state_published_once_ = false;
  std::uint64_t measured_published_ = 0;
  std::uint64_t state_published_ = 0;

  EventHandover events_;
  TaskEventHandover task_events_;
  sim::SceneMailbox scene_;
  LoopThread thread_;
};

/// The operating-state message for a state ("ENABLED", homed, not busy).
devices::dds::RobotOperatingReport operating_report(teleop::RobotOperatingState state);

}  // namespace lapsurgie::app
