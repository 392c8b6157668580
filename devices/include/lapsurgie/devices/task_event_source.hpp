#pragma once
// Where the console's study view gets the simulated task's events from
// (docs/study.md): the patient side's task-event topic, behind a plain C++
// interface so the study view never sees DDS.

#include <vector>

#include "lapsurgie/sim/task_events.hpp"

namespace lapsurgie::devices {

class TaskEventSource {
 public:
  virtual ~TaskEventSource() = default;
  /// Events received since the last call, in arrival order; never blocks
  /// for long (any thread).
  [[nodiscard]] virtual std::vector<sim::TaskEvent> take_task_events() = 0;
};

}  // namespace lapsurgie::devices
