#include "g1_sim_loop.hpp"


namespace lapsurgie::app {

G1SimLoop::G1SimLoop(sim::G1PatientSimulator& simulator, devices::dds::G1RobotLink& robot,
                     devices::dds::PatientSideLink& jaws, ArmSdkQueue& arm_sdk, CommandMailbox& jaw_commands,
                     teleop::LoopClock& clock, double rate_hz)
    : simulator_(simulator),
      robot_(robot),
      jaws_(jaws),
      arm_sdk_(arm_sdk),
      jaw_commands_(jaw_commands),
      thread_(clock, rate_hz) {
  arm_sdk_in_.reserve(ArmSdkQueue::kCapacity);
  commands_.servo.reserve(CommandMailbox::kCapacity);
  commands_.jaw.reserve(CommandMailbox::kCapacity);
}

G1SimLoop::~G1SimLoop() { stop(); }

void G1SimLoop::start() {
  thread_.start([this](const teleop::CycleTiming& timing) { run_cycle(timing); });
}

void G1SimLoop::stop() {
  thread_.stop();
  task_events_.flush();  // none of the task's events stays behind
}

std::vector<teleop::Event> G1SimLoop::take_events() { return events_.take(); }

void G1SimLoop::take_commands(double t) {
  if (arm_sdk_.take(arm_sdk_in_)) {
    for (const ReceivedArmSdk& received : arm_sdk_in_) simulator_.command(received.command, received.t);
    arm_sdk_in_.clear();
  }
  // Refused samples (a bad CRC, say) are counted; said at most once a second.
  const sim::SimulatedG1Statistics& s = simulator_.robot().statistics();
  const std::uint64_t refused = s.commands_crc_failed + s.commands_refused;
  if (refused > refusals_reported_ && t >= next_refusal_report_) {
    teleop::Event event;
    event.t = t;
    event.name = "arm_sdk_ignored";
    event.message = std::to_string(refused - refusals_reported_) + " rt/arm_sdk sample(s) ignored (" +
                    std::to_string(refused) + " in all), the last: " + s.last_refusal;
    refusal_events_.push_back(std::move(event));
    refusals_reported_ = refused;
    next_refusal_report_ = t + 1.0;
  }
  if (!jaw_commands_.take(commands_)) return;  // a poster holds it: next cycle
  for (const auto& [arm, command] : commands_.jaw) simulator_.submit_jaw(arm, command);
  commands_.clear();
}

void G1SimLoop::run_cycle(const teleop::CycleTiming& timing) {
  const double t = timing.started;
  take_commands(t);
  simulator_.step(t);
  robot_.publish_lowstate(simulator_.lowstate());
  ++lowstate_published_;
  const double stamp = devices::dds::wall_clock_now();
  for (teleop::Arm arm : teleop::kArms) {
    const sim::ArmOutput& out = simulator_.patient().output(arm);
    devices::dds::MeasuredArmOutput& jaw = jaw_out_[teleop::index_of(arm)];
    jaw.stamp = stamp;
    jaw.base_T_tt = out.instrument.base_T_tt;
    jaw.jaw = out.jaw;
    jaws_.publish_measured(arm, jaw);  // jaw/measured_js and tool/measured_cp only
  }
  scene_.offer(simulator_.scene());
  std::vector<teleop::Event> events = simulator_.take_events();
  for (teleop::Event& event : refusal_events_) events.push_back(std::move(event));
  refusal_events_.clear();
  events_.offer(std::move(events));
  task_events_.offer(simulator_.take_task_events());
}

}  // namespace lapsurgie::app
