#pragma once
// The patient side without a robot (architecture: lapsurgie-sim): two arms
// following servo_cp through their ports in a trainer box, with the robot's
// operating state. Time is injected (seconds on the caller's clock); nothing
// here touches threads, clocks or DDS, so tests drive it step by step.
//
// Each arm starts at rest with its tip at the trainer box's neutral tip (the
// wrist pose from the inverse map), jaw closed, holding until its first
// command. The robot is ENABLED unless started DISABLED; while DISABLED the
// arms hold and every command is refused (counted, with the reason).
//
// The peg-transfer task (PegTransferTask, docs/study.md "The simulated
// task") runs on every step with both tool tips: rings grasped, handed off,
// placed or dropped, straws pushed, and the paper's error rules; its events
// come out of take_task_events(), its rings and straws in scene().

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/commands.hpp"
#include "lapsurgie/sim/peg_transfer_task.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/simulated_arm.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim {

struct SimulatorOptions {
  ArmOptions arm;               ///< both arms
  bool start_disabled = false;  ///< start DISABLED instead of ENABLED
};

/// The event of an operating-state change (teleop::Event::name).
inline constexpr const char* kOperatingStateEvent = "operating_state";

class PatientSimulator {
 public:
  /// Both arms carry `profile` and start at time `t`; refused when a neutral
  /// tip is not reachable through its port with status ok, or an option is
  /// out of range (the message names the arm and the rule).
  static Expected<PatientSimulator> create(const TrainerBox& box,
                                           const kinematics::InstrumentProfile& profile,
                                           const SimulatorOptions& options, double t);

  /// A servo_cp as received; returns why it was refused, if it was.
  std::optional<std::string> submit_servo_cp(teleop::Arm arm, const ServoCpCommand& command);
  /// A jaw opening as received; returns why it was refused, if it was.
  std::optional<std::string> submit_jaw(teleop::Arm arm, const JawCommand& command);
  /// Changes the operating state at `t` (an event when it changes).
  void set_operating_state(teleop::RobotOperatingState state, double t);
  /// Advances both arms to `t`.
  void step(double t);
  /// Advances both arms to `t` with their wrists where a joint-level robot
  /// put them (lapsurgie-sim --robot g1) instead of following servo_cp; by
  /// arm, whether the instrument could take that wrist pose.
  std::array<bool, 2> step_wrists(double t, const std::array<Eigen::Isometry3d, 2>& base_T_ee);

  /// Events since the last call (follower, arm and operating-state events), in order.
  std::vector<teleop::Event> take_events();
  /// Task events since the last call (touch, grasp, …, errors), in order.
  std::vector<TaskEvent> take_task_events();
  /// Rings and straws back to where the box starts them, at `t`.
  void reset_task(double t);
  [[nodiscard]] const PegTransferTask& task() const { return task_; }

  [[nodiscard]] const SimulatedArm& arm(teleop::Arm a) const { return arms_[teleop::index_of(a)]; }
  [[nodiscard]] const ArmOutput& output(teleop::Arm a) const { return arm(a).output(); }
  [[nodiscard]] const ArmStatistics& statistics(teleop::Arm a) const { return arm(a).statistics(); }
  [[nodiscard]] teleop::RobotOperatingState operating_state() const { return operating_state_; }
  [[nodiscard]] const TrainerBox& trainer_box() const { return *box_; }
  [[nodiscard]] double time() const { return t_; }
  /// The scene as of the last step, for a renderer; allocates nothing.
  [[nodiscard]] SceneSnapshot scene() const;

 private:
  PatientSimulator(std::shared_ptr<const TrainerBox> box, std::array<SimulatedArm, 2> arms,
                   bool start_disabled, double t);
  SimulatedArm& mutable_arm(teleop::Arm a) { return arms_[teleop::index_of(a)]; }
  void step_task(double t);

  std::shared_ptr<const TrainerBox> box_;
  std::array<SimulatedArm, 2> arms_;
  teleop::RobotOperatingState operating_state_;
  double t_;
  std::vector<teleop::Event> events_;
  PegTransferTask task_;
};

}  // namespace lapsurgie::sim
