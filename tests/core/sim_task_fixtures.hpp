#pragma once
// Scripted tool motions for the simulated peg-transfer task (SimTask tests):
// each tool is moved in straight lines of small steps and its jaw ramped,
// the task stepped every 2 ms, and every event kept.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "lapsurgie/sim/peg_transfer_task.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::sim::test {

inline constexpr double kStep = 0.002;        // s per task step
inline constexpr double kStride = 0.0002;     // m a tip moves per step
inline constexpr double kDegree = 3.14159265358979323846 / 180.0;

class TaskScript {
 public:
  explicit TaskScript(const TrainerBox& box) : task_(box) {
    place(teleop::Arm::left, Eigen::Vector3d(0.35, 0.045, -0.25));
    place(teleop::Arm::right, Eigen::Vector3d(0.35, -0.045, -0.25));
    step();
  }

  /// Puts a tip somewhere without stepping (the next step sees it there).
  void place(teleop::Arm arm, const Eigen::Vector3d& p) {
    tools_[teleop::index_of(arm)].base_T_tt.translation() = p;
  }
  /// Moves a tip in a straight line, stepping the task all the way.
  void move(teleop::Arm arm, const Eigen::Vector3d& to) {
    const Eigen::Vector3d from = tip(arm);
    const int steps = std::max(1, static_cast<int>(std::ceil((to - from).norm() / kStride)));
    for (int k = 1; k <= steps; ++k) {
      place(arm, from + (to - from) * (double(k) / steps));
      step();
    }
  }
  /// Ramps a jaw to `degrees` at 360°/s (the simulated servo's speed).
  void jaw(teleop::Arm arm, double degrees) {
    double& jaw = tools_[teleop::index_of(arm)].jaw;
    const double target = degrees * kDegree;
    const double per_step = 360.0 * kDegree * kStep;
    while (std::abs(jaw - target) > 1e-12) {
      jaw += std::clamp(target - jaw, -per_step, per_step);
      step();
    }
  }
  void step() {
    t_ += kStep;
    task_.step(t_, tools_);
    for (TaskEvent& event : task_.take_events()) events_.push_back(std::move(event));
  }
  void reset() { task_.reset(t_); }

  [[nodiscard]] Eigen::Vector3d tip(teleop::Arm arm) const {
    return tools_[teleop::index_of(arm)].base_T_tt.translation();
  }
  [[nodiscard]] const PegTransferTask& task() const { return task_; }
  [[nodiscard]] Eigen::Vector3d ring_center(int ring) const { return task_.base_T_ring(ring).translation(); }
  [[nodiscard]] const std::vector<TaskEvent>& events() const { return events_; }
  /// Events taken so far, then forgotten (each phase of a test checks its own).
  std::vector<TaskEvent> take() {
    std::vector<TaskEvent> out;
    out.swap(events_);
    return out;
  }
  [[nodiscard]] double t() const { return t_; }

 private:
  PegTransferTask task_;
  std::array<TaskTool, 2> tools_{};
  std::vector<TaskEvent> events_;
  double t_ = 0.0;
};

/// "grasp(left, ring 0)"-style lines, to compare event sequences readably.
inline std::string describe(const TaskEvent& event) {
  std::string text(key(event.kind));
  if (event.error) text += ":" + std::string(study::key(*event.error));
  text += "(";
  text += event.arm ? std::string(teleop::to_string(*event.arm)) : std::string("-");
  text += ", ring " + std::to_string(event.ring) + ", peg " + std::to_string(event.peg) + ")";
  return text;
}

inline std::vector<std::string> describe(const std::vector<TaskEvent>& events) {
  std::vector<std::string> out;
  for (const TaskEvent& event : events) out.push_back(describe(event));
  return out;
}

inline std::vector<TaskEvent> errors_in(const std::vector<TaskEvent>& events) {
  std::vector<TaskEvent> out;
  for (const TaskEvent& event : events) {
    if (event.kind == TaskEventKind::error) out.push_back(event);
  }
  return out;
}

}  // namespace lapsurgie::sim::test
