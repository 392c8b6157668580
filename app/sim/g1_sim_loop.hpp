#pragma once
// lapsurgie-sim --robot g1: the simulated G1's loop in its own thread at
// the configured rate (absolute deadlines): each cycle takes every rt/arm_sdk
// sample and jaw command the DDS threads posted, advances the G1 and the
// instruments, writes rt/lowstate (robot domain) and the jaws' state
// (console domain), offers the scene to the renderers and hands events over
// with try_lock, never blocking on a reader.

#include <vector>

#include "../common/bounded_queue.hpp"
#include "../common/loop_thread.hpp"
#include "command_mailbox.hpp"
#include "lapsurgie/devices/dds/g1_link.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/sim/g1_patient_simulator.hpp"
#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "task_event_relay.hpp"

namespace lapsurgie::app {

struct ReceivedArmSdk {
  robot::g1::LowCmd command;
  double t = 0.0;  ///< loop clock at reception
};
using ArmSdkQueue = BoundedQueue<ReceivedArmSdk, 64>;

class G1SimLoop {
 public:
  /// All references must outlive the loop; the simulator belongs to the loop thread.
  G1SimLoop(sim::G1PatientSimulator& simulator, devices::dds::G1RobotLink& robot,
            devices::dds::PatientSideLink& jaws, ArmSdkQueue& arm_sdk, CommandMailbox& jaw_commands,
            teleop::LoopClock& clock, double rate_hz);
  ~G1SimLoop();
  G1SimLoop(const G1SimLoop&) = delete;
  G1SimLoop& operator=(const G1SimLoop&) = delete;

  void start();
  void stop();
  std::vector<teleop::Event> take_events();
  /// The task's events (docs/study.md) handed over since the last call (any thread).
  std::vector<sim::TaskEvent> take_task_events() { return task_events_.take(); }
  [[nodiscard]] const sim::SceneMailbox& scene() const { return scene_; }
  [[nodiscard]] const teleop::LoopStatistics& statistics() const { return thread_.statistics(); }
  [[nodiscard]] std::uint64_t lowstate_published() const { return lowstate_published_; }
  [[nodiscard]] bool realtime() const { return thread_.realtime(); }

 private:
  void run_cycle(const teleop::CycleTiming& timing);
  void take_commands(double t);

  sim::G1PatientSimulator& simulator_;
  devices::dds::G1RobotLink& robot_;
  devices::dds::PatientSideLink& jaws_;
  ArmSdkQueue& arm_sdk_;
  CommandMailbox& jaw_commands_;

  // Loop thread only.
  std::vector<ReceivedArmSdk> arm_sdk_in_;
  MailboxContents commands_;
  std::array<devices::dds::MeasuredArmOutput, 2> jaw_out_;
  std::uint64_t refusals_reported_ = 0;
  double next_refusal_report_ = 0.0;
  std::vector<teleop::Event> refusal_events_;
  std::uint64_t lowstate_published_ = 0;

  EventHandover events_;
  TaskEventHandover task_events_;
  sim::SceneMailbox scene_;
  LoopThread thread_;
};

}  // namespace lapsurgie::app
