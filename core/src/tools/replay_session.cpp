#include "lapsurgie/tools/replay_session.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lapsurgie/io/pose_json.hpp"

namespace lapsurgie::tools {
namespace {

using nlohmann::ordered_json;
using teleop::Arm;

// By member, not aggregate order: MasterSample grows fields that keep their defaults here.
teleop::MasterSample sample_at(double t, const Eigen::Isometry3d& master_T_m, double gripper) {
  teleop::MasterSample sample;
  sample.t = t;
  sample.master_T_m = master_T_m;
  sample.gripper = gripper;
  return sample;
}

}  // namespace

ReplaySession::ReplaySession(const teleop::TeleopConfig& config,
                             std::function<void(const std::string&)> write_line, double max_gap)
    : cycle_(config), write_line_(std::move(write_line)), period_(1.0 / config.loop_rate), max_gap_(max_gap) {
  cycle_.set_robot_operating_state(teleop::RobotOperatingState::enabled);
}

void ReplaySession::feed(std::string_view text) {
  ++lines_;
  auto parsed = teleop::parse_master_script_line(text);
  std::string error;
  if (!parsed) {
    error = parsed.error().message;
  } else {
    error = time_problem(parsed->t);
  }
  if (!error.empty()) {
    ordered_json output;
    output["status"] = "invalid";
    output["line"] = lines_;
    output["error"] = error;
    write_line_(output.dump());
    return;
  }
  const teleop::MasterScriptLine& line = parsed.value();
  last_line_t_ = line.t;
  if (!next_cycle_t_) next_cycle_t_ = line.t;
  run_cycles_before(line.t);
  apply(line);
}

std::string ReplaySession::time_problem(double t) const {
  if (!std::isfinite(t)) return "key 't': not a finite time in s";
  std::ostringstream why;
  why << "key 't': " << t << " s ";
  if (t < 0.0 || t > kMaxReplayTime) {
    why << "is outside [0, " << kMaxReplayTime << "] s (times are from the start of the recording)";
  } else if (last_line_t_ && t < *last_line_t_) {
    why << "is earlier than the previous line's " << *last_line_t_ << " s (lines must be in time order)";
  } else if (last_line_t_ && t - *last_line_t_ > max_gap_) {
    why << "is " << t - *last_line_t_ << " s after the previous line, more than the " << max_gap_
        << " s a replay steps through (split the recording)";
  } else {
    return {};
  }
  return why.str();
}

void ReplaySession::apply(const teleop::MasterScriptLine& line) {
  if (line.clutch) pedals_.clutch = *line.clutch;
  if (line.operator_present) pedals_.operator_present = *line.operator_present;
  if (line.camera) pedals_.camera = *line.camera;
  cycle_.set_pedals(pedals_);
  for (Arm a : teleop::kArms) {
    if (line.robot_link && (!line.arm || *line.arm == a)) {
      arms_[teleop::index_of(a)].robot_link = *line.robot_link;
    }
  }
  if (line.acknowledge && *line.acknowledge) cycle_.acknowledge();
  if (!line.arm) return;

  ArmInputs& inputs = arms_[teleop::index_of(*line.arm)];
  if (line.gripper) inputs.gripper = *line.gripper;
  if (line.pose) {
    // Keep the raw numbers (NaN when unusable) so the supervisor sees
    // exactly what came in; only a usable pose is kept for gripper lines.
    if (line.pose->matrix().allFinite()) inputs.master_T_m = *line.pose;
    cycle_.on_master_sample(*line.arm, sample_at(line.t, *line.pose, inputs.gripper));
  } else if (line.gripper && inputs.master_T_m) {
    cycle_.on_master_sample(*line.arm, sample_at(line.t, *inputs.master_T_m, inputs.gripper));
  }
  if (line.engage) cycle_.request_engage(*line.arm, *line.engage);
}

void ReplaySession::run_cycles_before(double t) {
  while (next_cycle_t_ && *next_cycle_t_ < t) run_cycle();
}

void ReplaySession::finish() {
  if (next_cycle_t_) run_cycle();
}

void ReplaySession::run_cycle() {
  const double t = *next_cycle_t_;
  // The robot side: measured = last command, reported every cycle while linked.
  for (Arm a : teleop::kArms) {
    if (arms_[teleop::index_of(a)].robot_link) cycle_.on_measured_state(a, t);
  }
  write_cycle(cycle_.step(t));
  ++cycles_;
  next_cycle_t_ = t + period_;
}

void ReplaySession::write_cycle(const teleop::CycleResult& result) {
  for (Arm a : teleop::kArms) {
    const teleop::ArmCycle& arm = result.arm(a);
    ordered_json output;
    output["t"] = result.t;
    output["arm"] = std::string(teleop::to_string(a));
    output["state"] = std::string(teleop::to_string(arm.state));
    output["published"] = arm.published;
    if (arm.published) {
      output["tip"] = io::pose_to_json(arm.base_T_tt);
      output["ee"] = io::pose_to_json(arm.base_T_ee);
      output["jaw"] = arm.jaw;
      output["theta1"] = arm.theta1;
      output["theta2"] = arm.theta2;
    }
    if (arm.inverse_status) output["ik_status"] = std::string(kinematics::to_string(*arm.inverse_status));
    ordered_json names = ordered_json::array();
    ordered_json messages = ordered_json::array();
    for (const teleop::Event& event : result.events) {
      // Console-wide events (no arm) appear on every arm's line.
      if (event.arm && *event.arm != a) continue;
      names.push_back(event.name);
      messages.push_back(event.message);
    }
    output["events"] = names;
    output["event_messages"] = messages;
    write_line_(output.dump());
  }
}

}  // namespace lapsurgie::tools
