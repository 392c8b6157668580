#include "lapsurgie/sim/patient_simulator.hpp"

namespace lapsurgie::sim {

Expected<PatientSimulator> PatientSimulator::create(const TrainerBox& box,
                                                    const kinematics::InstrumentProfile& profile,
                                                    const SimulatorOptions& options, double t) {
  using teleop::Arm;
  auto left = SimulatedArm::create(Arm::left, profile, box.port(Arm::left),
                                   box.neutral_tip(Arm::left), options.arm, t);
  if (!left) return left.error();
  auto right = SimulatedArm::create(Arm::right, profile, box.port(Arm::right),
                                    box.neutral_tip(Arm::right), options.arm, t);
  if (!right) return right.error();
  return PatientSimulator(std::make_shared<const TrainerBox>(box),
                          {std::move(left).value(), std::move(right).value()},
                          options.start_disabled, t);
}

PatientSimulator::PatientSimulator(std::shared_ptr<const TrainerBox> box,
                                   std::array<SimulatedArm, 2> arms, bool start_disabled, double t)
    : box_(std::move(box)),
      arms_(std::move(arms)),
      operating_state_(start_disabled ? teleop::RobotOperatingState::disabled
                                      : teleop::RobotOperatingState::enabled),
      t_(t),
      task_(*box_) {}

std::optional<std::string> PatientSimulator::submit_servo_cp(teleop::Arm arm,
                                                             const ServoCpCommand& command) {
  if (operating_state_ != teleop::RobotOperatingState::enabled) {
    const std::string why = "robot " + std::string(teleop::to_string(operating_state_)) +
                            ": servo_cp is not followed";
    mutable_arm(arm).refuse(command, why, events_);
    return why;
  }
  return mutable_arm(arm).command(command, events_);
}

std::optional<std::string> PatientSimulator::submit_jaw(teleop::Arm arm, const JawCommand& command) {
  if (operating_state_ != teleop::RobotOperatingState::enabled) {
    const std::string why = "robot " + std::string(teleop::to_string(operating_state_)) +
                            ": jaw/servo_jp is not followed";
    mutable_arm(arm).refuse_jaw(command, why, events_);
    return why;
  }
  return mutable_arm(arm).command_jaw(command, events_);
}

void PatientSimulator::set_operating_state(teleop::RobotOperatingState state, double t) {
  if (state == operating_state_) return;
  operating_state_ = state;
  if (state != teleop::RobotOperatingState::enabled) {
    for (SimulatedArm& arm : arms_) arm.hold(t);
  }
  teleop::Event event;
  event.t = t;
  event.name = kOperatingStateEvent;
  event.message = "robot " + std::string(teleop::to_string(state));
  events_.push_back(std::move(event));
}

void PatientSimulator::step(double t) {
  for (SimulatedArm& arm : arms_) arm.step(t, events_);
  if (t > t_) t_ = t;
  step_task(t);
}

void PatientSimulator::step_task(double t) {
  std::array<TaskTool, 2> tools;
  for (teleop::Arm a : teleop::kArms) {
    const ArmOutput& out = output(a);
    tools[teleop::index_of(a)] = TaskTool{out.instrument.base_T_tt, out.jaw};
  }
  task_.step(t, tools);
}

std::vector<TaskEvent> PatientSimulator::take_task_events() { return task_.take_events(); }

void PatientSimulator::reset_task(double t) { task_.reset(t); }

std::array<bool, 2> PatientSimulator::step_wrists(double t, const std::array<Eigen::Isometry3d, 2>& base_T_ee) {
  std::array<bool, 2> taken{true, true};
  for (teleop::Arm a : teleop::kArms) {
    const std::size_t i = teleop::index_of(a);
    taken[i] = arms_[i].drive(base_T_ee[i], t, events_);
  }
  if (t > t_) t_ = t;
  step_task(t);
  return taken;
}

std::vector<teleop::Event> PatientSimulator::take_events() {
  std::vector<teleop::Event> taken;
  taken.swap(events_);
  return taken;
}

SceneSnapshot PatientSimulator::scene() const {
  SceneSnapshot snapshot;
  snapshot.t = t_;
  snapshot.box = box_;
  snapshot.operating_state = operating_state_;
  for (teleop::Arm a : teleop::kArms) {
    const SimulatedArm& source = arm(a);
    const ArmOutput& out = source.output();
    ArmScene& scene = snapshot.arms[teleop::index_of(a)];
    scene.base_T_ee = out.instrument.base_T_ee;
    scene.base_T_shaft = out.instrument.base_T_shaft;
    scene.shaft_length = source.instrument().profile().l1;
    scene.base_T_tt = out.instrument.base_T_tt;
    scene.base_p_rcm = source.instrument().port();
    scene.jaw = out.jaw;
  }
  task_.fill(snapshot);
  return snapshot;
}

}  // namespace lapsurgie::sim
