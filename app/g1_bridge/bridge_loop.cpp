#include "bridge_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lapsurgie/devices/dds/messages.hpp"

namespace lapsurgie::app {
namespace {

using teleop::Arm;

bool same(const robot::BridgeOperatingState& a, const robot::BridgeOperatingState& b) {
  return a.state == b.state && a.is_homed == b.is_homed && a.is_busy == b.is_busy;
}

std::vector<double> to_vector(const robot::ArmVector& q) { return {q.data(), q.data() + q.size()}; }

}  // namespace

BridgeLoop::BridgeLoop(robot::G1BridgeController& controller, const robot::G1Model& model,
                       devices::dds::PatientSideLink& console, devices::dds::G1CommandLink& robot,
                       BridgeMailbox& mailbox, teleop::LoopClock& clock)
    : controller_(controller),
      model_(model),
      console_(console),
      robot_(robot),
      mailbox_(mailbox),
      clock_(clock),
      aligner_(1.0 / controller.config().rate_hz),
      thread_(clock, controller.config().rate_hz) {
  state_view_.robot_variant = model.robot_name();
  for (Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    const robot::G1ArmChain& chain = model.arm(arm);
    measured_[i].joint_names.assign(chain.joint_names().begin(), chain.joint_names().end());
    measured_[i].joint_positions.assign(7, 0.0);
    devices::dds::BridgeArmView& view = state_view_.arms[i];
    view.joint_names = measured_[i].joint_names;
    for (const robot::JointLimit& limit : chain.limits()) {
      view.lower.push_back(limit.lower);
      view.upper.push_back(limit.upper);
    }
  }
}

BridgeLoop::~BridgeLoop() { stop(); }

void BridgeLoop::start() {
  thread_.start([this](const teleop::CycleTiming& timing) { run_cycle(timing); });
}

void BridgeLoop::stop() { thread_.stop(); }

std::vector<teleop::Event> BridgeLoop::take_events() { return events_.take(); }

void BridgeLoop::take_inbox(double t) {
  // Whatever a poster holds right now is taken next cycle.
  if (mailbox_.lowstate.take(lowstate_in_)) {
    for (const ReceivedLowState& received : lowstate_in_) controller_.on_lowstate(received.state, received.t);
    lowstate_in_.clear();
  }
  if (mailbox_.servo.take(servo_in_)) {
    for (const ReceivedServo& received : servo_in_) {
      controller_.on_servo_cp(received.arm, received.target);
      fresh_servo_[teleop::index_of(received.arm)] = received;
      newest_servo_ = std::max(newest_servo_.value_or(received.target.t), received.target.t);
    }
    servo_in_.clear();
  }
  if (!mailbox_.requests.take(requests_in_)) return;
  for (const std::string& request : requests_in_) {
    ++statistics_.requests;
    if (request == "release") {
      controller_.request_release(t);
    } else if (request == "takeover") {
      controller_.request_takeover(t);
    } else {
      teleop::Event e;
      e.t = t;
      e.name = "request_refused";
      e.message = "unknown bridge request \"" + request + "\" (expected release or takeover)";
      request_events_.push_back(std::move(e));
    }
  }
  requests_in_.clear();
}

void BridgeLoop::publish(const robot::BridgeOutput& out, double t) {
  if (out.command) {
    robot_.publish_arm_sdk(*out.command);
    ++statistics_.arm_sdk_published;
    const double written = clock_.now();
    const double wall = devices::dds::wall_clock_now();
    for (Arm arm : teleop::kArms) {
      auto& fresh = fresh_servo_[teleop::index_of(arm)];
      if (!fresh) continue;
      if (out.arms[teleop::index_of(arm)].following) {
        statistics_.servo_to_arm_sdk.add(written - fresh->target.t);
        // A console that holds re-sends its last command with the same stamp:
        // only a new master sample measures the end-to-end latency.
        double& last = last_stamp_[teleop::index_of(arm)];
        if (fresh->stamp > last) {
          last = fresh->stamp;
          if (fresh->stamp > wall) ++statistics_.stamp_from_future;
          statistics_.stamp_to_arm_sdk.add(wall - fresh->stamp);
        }
      }
      fresh.reset();
    }
  }
  const double stamp = devices::dds::wall_clock_now();
  if (out.measured_valid) {
    for (Arm arm : teleop::kArms) {
      devices::dds::MeasuredArmOutput& measured = measured_[teleop::index_of(arm)];
      measured.stamp = stamp;
      measured.base_T_ee = out.base_T_ee_measured[teleop::index_of(arm)];
      const robot::ArmVector& q = out.arms[teleop::index_of(arm)].q_measured;
      for (int j = 0; j < 7; ++j) measured.joint_positions[static_cast<std::size_t>(j)] = q[j];
      console_.publish_measured(arm, measured);
      ++statistics_.measured_published;
    }
  }
  if (!last_operating_ || !same(*last_operating_, out.operating) || t >= next_operating_) {
    devices::dds::RobotOperatingReport report;
    report.stamp = stamp;
    report.state = out.operating.state;
    report.state_text = std::string(teleop::to_string(out.operating.state));
    report.is_homed = out.operating.is_homed;
    report.is_busy = out.operating.is_busy;
    console_.publish_operating_state(report);
    ++statistics_.operating_state_published;
    last_operating_ = out.operating;
    next_operating_ = t + kOperatingStatePeriod;
  }
  const bool changed = out.phase != last_phase_ || out.arms[0].cause != last_causes_[0] ||
                       out.arms[1].cause != last_causes_[1];
  if (changed || t >= next_bridge_state_) {
    publish_bridge_state(out);
    last_phase_ = out.phase;
    last_causes_ = {out.arms[0].cause, out.arms[1].cause};
    next_bridge_state_ = t + 1.0 / controller_.config().state_rate_hz;
  }
}

void BridgeLoop::publish_bridge_state(const robot::BridgeOutput& out) {
  const robot::BridgeStatistics& s = controller_.statistics();
  devices::dds::BridgeStateView& view = state_view_;
  view.stamp = devices::dds::wall_clock_now();
  view.phase = robot::to_string(out.phase);
  view.weight = out.weight;
  view.lowstate_age = out.lowstate_age == std::numeric_limits<double>::infinity() ? -1.0 : out.lowstate_age;
  view.lowstate_received = s.lowstate_received;
  view.lowstate_rejected = s.lowstate_rejected;
  view.lowstate_crc_failures = s.lowstate_crc_failures;
  view.commands = statistics_.arm_sdk_published;
  for (Arm arm : teleop::kArms) {
    const robot::BridgeArmStatus& status = out.arms[teleop::index_of(arm)];
    devices::dds::BridgeArmView& a = view.arms[teleop::index_of(arm)];
    a.mode = status.following ? "following" : "holding";
    a.hold_cause = robot::to_string(status.cause);
    a.message = status.message;
    a.ik_status = status.ik_solved ? robot::to_string(status.ik_status) : "";
    // -1: no residual to show (an IK that got no finite target)
    a.position_error = std::isfinite(status.position_error) ? status.position_error : -1.0;
    a.rotation_error = std::isfinite(status.rotation_error) ? status.rotation_error : -1.0;
    a.speed_limited = status.speed_limited;
    a.q_commanded = to_vector(status.q_command);
    a.q_measured = to_vector(status.q_measured);
  }
  console_.publish_bridge_state(view);
  ++statistics_.bridge_state_published;
}

void BridgeLoop::run_cycle(const teleop::CycleTiming& timing) {
  const double t = timing.started;
  take_inbox(t);
  if (newest_servo_) thread_.loop().shift_phase(aligner_.correction(t, *newest_servo_));
  if (shutdown_ && !shutdown_sent_) {
    controller_.request_release(t, true);
    shutdown_sent_ = true;
  }
  const robot::BridgeOutput& out = controller_.step(t);
  publish(out, t);
  std::vector<teleop::Event> events = controller_.take_events();
  for (teleop::Event& event : request_events_) events.push_back(std::move(event));
  request_events_.clear();
  events_.offer(std::move(events));
  if (shutdown_sent_ && out.phase == robot::BridgePhase::released) {
    finished_ = true;
    thread_.request_stop();
  }
}

}  // namespace lapsurgie::app
