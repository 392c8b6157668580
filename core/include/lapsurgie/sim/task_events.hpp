#pragma once
// What the simulated peg-transfer task reports (docs/study.md): a tool
// touching, grasping, releasing a ring, a ring placed on a peg or dropped,
// and the paper's six error types when their rules fire. The simulator
// publishes each on its task-event topic; the console's study view starts
// and stops the trial timer on them and offers the errors to the observer.

#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/study/study_types.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim {

enum class TaskEventKind {
  touch,    ///< a tool first touches a ring (starts the trial timer)
  grasp,    ///< the jaws closed on a ring: it follows that tip
  release,  ///< the jaws opened: the ring is let go
  placed,   ///< a ring came to rest on a peg
  dropped,  ///< a ring came to rest on the floor
  handoff,  ///< a ring went from one tool to the other
  error,    ///< one of the paper's error types (TaskEvent::error)
};

/// "touch" | "grasp" | "release" | "placed" | "dropped" | "handoff" | "error".
[[nodiscard]] std::string_view key(TaskEventKind kind);
[[nodiscard]] std::optional<TaskEventKind> parse_task_event_kind(std::string_view text);

struct TaskEvent {
  double t = 0.0;  ///< s, simulator clock
  TaskEventKind kind = TaskEventKind::touch;
  std::optional<study::ErrorType> error;  ///< set exactly when kind == error
  std::optional<teleop::Arm> arm;         ///< the tool involved, if one is
  int ring = -1;                          ///< TrainerBox::rings index, -1: none
  int peg = -1;                           ///< TrainerBox::pegs index, -1: none
  std::string detail;                     ///< one line a person reads
};

/// An event of `kind` at `t` about a ring and a peg (-1: none), no arm.
[[nodiscard]] inline TaskEvent make_task_event(double t, TaskEventKind kind, int ring = -1, int peg = -1) {
  TaskEvent event;
  event.t = t;
  event.kind = kind;
  event.ring = ring;
  event.peg = peg;
  return event;
}

}  // namespace lapsurgie::sim
