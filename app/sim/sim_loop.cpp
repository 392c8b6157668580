#include "sim_loop.hpp"

#include <algorithm>


namespace lapsurgie::app {

devices::dds::RobotOperatingReport operating_report(teleop::RobotOperatingState state) {
  devices::dds::RobotOperatingReport report;
  report.stamp = devices::dds::wall_clock_now();
  report.state = state;
  report.state_text = std::string(teleop::to_string(state));
  report.is_homed = true;  // the simulated arms start at their neutral poses
  report.is_busy = false;
  return report;
}

SimLoop::SimLoop(sim::PatientSimulator& simulator, devices::dds::PatientSideLink& link,
                 CommandMailbox& mailbox, teleop::LoopClock& clock, double rate_hz)
    : simulator_(simulator),
      link_(link),
      mailbox_(mailbox),
      last_published_state_(simulator.operating_state()),
      thread_(clock, rate_hz) {
  commands_.servo.reserve(CommandMailbox::kCapacity);
  commands_.jaw.reserve(CommandMailbox::kCapacity);
  for (auto& measured : measured_) {
    measured.joint_names.assign(sim::kJointNames.begin(), sim::kJointNames.end());
    measured.joint_positions.assign(sim::kJointNames.size(), 0.0);
  }
  state_report_ = operating_report(simulator.operating_state());
}

SimLoop::~SimLoop() { stop(); }

void SimLoop::start() {
  thread_.start([this](const teleop::CycleTiming& timing) { run_cycle(timing); });
}

void SimLoop::stop() {
  thread_.stop();
  task_events_.flush();  // none of the task's events stays behind
}

std::vector<teleop::Event> SimLoop::take_events() { return events_.take(); }

void SimLoop::take_commands() {
  if (!mailbox_.take(commands_)) return;  // a poster holds it: next cycle
  for (const auto& [arm, command] : commands_.servo) simulator_.submit_servo_cp(arm, command);
  for (const auto& [arm, command] : commands_.jaw) simulator_.submit_jaw(arm, command);
  commands_.clear();
}

void SimLoop::publish(double t) {
  const double stamp = devices::dds::wall_clock_now();
  for (teleop::Arm arm : teleop::kArms) {
    const sim::ArmOutput& out = simulator_.output(arm);
    devices::dds::MeasuredArmOutput& measured = measured_[teleop::index_of(arm)];
    measured.stamp = stamp;
    measured.base_T_ee = out.instrument.base_T_ee;
    measured.base_T_tt = out.instrument.base_T_tt;
    const auto joints = out.joint_positions();
    std::copy(joints.begin(), joints.end(), measured.joint_positions.begin());
    measured.jaw = out.jaw;
    link_.publish_measured(arm, measured);
    ++measured_published_;
  }
  const teleop::RobotOperatingState state = simulator_.operating_state();
  if (!state_published_once_ || state != last_published_state_ || t >= next_state_publication_) {
    state_report_.stamp = stamp;
    state_report_.state = state;
    state_report_.state_text = teleop::to_string(state);
    link_.publish_operating_state(state_report_);
    ++state_published_;
    state_published_once_ = true;
    last_published_state_ = state;
    next_state_publication_ = t + kOperatingStatePeriod;
  }
}

void SimLoop::run_cycle(const teleop::CycleTiming& timing) {
  take_commands();
  simulator_.step(timing.started);
  publish(timing.started);
  scene_.offer(simulator_.scene());
  events_.offer(simulator_.take_events());
  task_events_.offer(simulator_.take_task_events());
}

}  // namespace lapsurgie::app
