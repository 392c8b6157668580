#pragma once
// The simulated task's events on their way out of lapsurgie-sim (docs/study.md
// "Task events on DDS"): TaskEventHandover carries them from the real-time
// loop to the main thread without blocking or (below its reserve)
// allocating in the loop; TaskEventRelay, on the main thread, publishes each
// on the task-event topic, prints it as a log line and tallies the run for
// the report's "task" section.

#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lapsurgie/devices/dds/task_event_publisher.hpp"
#include "lapsurgie/sim/task_events.hpp"
#include "lapsurgie/sim/peg_transfer_task.hpp"

namespace lapsurgie::app {

class TaskEventHandover {
 public:
  /// Events waiting on either side before the loop would allocate.
  static constexpr std::size_t kReserve = 256;
  TaskEventHandover();

  /// Loop thread only: when the reader holds the lock they wait for the next cycle.
  void offer(std::vector<sim::TaskEvent>&& events);
  /// Once the loop thread has ended (it owned the unsent ones): hands over,
  /// waiting for the lock, what a busy lock held back in its last cycles.
  void flush();
  /// Any thread: everything handed over so far, in order.
  std::vector<sim::TaskEvent> take();

 private:
  std::vector<sim::TaskEvent> unsent_;  ///< loop thread only
  std::mutex mutex_;
  std::vector<sim::TaskEvent> events_;
};

/// "grasp left ring 0", "error stretch_pegs right ring 1 peg 2: <detail>".
std::string describe(const sim::TaskEvent& event);

/// The run's events counted by kind and by error type.
class TaskTally {
 public:
  void add(const sim::TaskEvent& event);
  /// {"events": {kind: n}, "errors": {type: n}, "rings": [{"peg": i | -1, "held_by": arm | null}]},
  /// the rings as `task` has them now (peg: the one it is on or around).
  [[nodiscard]] nlohmann::ordered_json to_json(const sim::PegTransferTask& task) const;

 private:
  std::map<std::string, std::uint64_t> kinds_;
  std::map<std::string, std::uint64_t> errors_;
};

class TaskEventRelay {
 public:
  /// `publisher` may be null (no DDS: only printed and tallied); `t0` is
  /// subtracted from event times in the log lines.
  TaskEventRelay(devices::dds::TaskEventPublisher* publisher, double t0, bool quiet);
  /// Main thread: publishes, prints and tallies each event, in order.
  void relay(const std::vector<sim::TaskEvent>& events);
  [[nodiscard]] const TaskTally& tally() const { return tally_; }
  [[nodiscard]] std::uint64_t relayed() const { return relayed_; }

 private:
  devices::dds::TaskEventPublisher* publisher_;
  TaskTally tally_;
  double t0_;
  bool quiet_;
  std::uint64_t relayed_ = 0;
};

}  // namespace lapsurgie::app
