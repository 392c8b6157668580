#include "lapsurgie/tools/replay_session.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "lapsurgie/io/pose_json.hpp"

namespace lapsurgie::tools {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using teleop::Arm;

struct InvalidInput {
  std::string message;
};

std::optional<bool> read_flag(const json& input, const char* key) {
  if (!input.contains(key)) return std::nullopt;
  if (!input.at(key).is_boolean()) throw InvalidInput{std::string("key '") + key + "': must be true or false"};
  return input.at(key).get<bool>();
}

std::optional<double> read_number(const json& input, const char* key) {
  if (!input.contains(key)) return std::nullopt;
  const json& value = input.at(key);
  // JSON has no NaN: a non-number is refused here; a finite check follows.
  if (!value.is_number()) throw InvalidInput{std::string("key '") + key + "': must be a number"};
  return value.get<double>();
}

}  // namespace

ReplaySession::ReplaySession(const teleop::TeleopConfig& config,
                             std::function<void(const std::string&)> write_line)
    : cycle_(config), write_line_(std::move(write_line)), period_(1.0 / config.loop_rate) {
  cycle_.set_robot_operating_state(teleop::RobotOperatingState::enabled);
}

void ReplaySession::feed(std::string_view line) {
  ++lines_;
  try {
    const json input = json::parse(line, nullptr, false);
    if (input.is_discarded() || !input.is_object()) throw InvalidInput{"line is not a JSON object"};
    const auto t = read_number(input, "t");
    if (!t || !std::isfinite(*t)) throw InvalidInput{"key 't': missing or not a finite time in s"};
    if (next_cycle_t_ && *t < *next_cycle_t_ - period_) {
      throw InvalidInput{"key 't': earlier than the cycle already run (lines must be in time order)"};
    }
    std::optional<Arm> arm;
    if (input.contains("arm")) {
      if (!input.at("arm").is_string()) throw InvalidInput{"key 'arm': must be \"left\" or \"right\""};
      arm = teleop::arm_from_string(input.at("arm").get<std::string>());
      if (!arm) throw InvalidInput{"key 'arm': must be \"left\" or \"right\""};
    }
    if (!next_cycle_t_) next_cycle_t_ = *t;
    run_cycles_before(*t);
    apply(input, *t, arm);
  } catch (const InvalidInput& invalid) {
    ordered_json output;
    output["status"] = "invalid";
    output["line"] = lines_;
    output["error"] = invalid.message;
    write_line_(output.dump());
  }
}

void ReplaySession::apply(const json& input, double t, std::optional<Arm> arm) {
  // Validate every field before applying any, so a bad line changes nothing.
  std::optional<Eigen::Isometry3d> pose;
  if (input.contains("pose")) {
    auto read = io::read_pose(input, "pose");
    if (!read) {
      // A non-unit or non-finite pose is still a sample the supervisor must
      // see and reject (it faults the arm); only a malformed one is invalid.
      const json& p = input.at("pose");
      if (!(p.is_object() && p.contains("p") && p.contains("q"))) throw InvalidInput{read.error().message};
    } else {
      pose = read.value();
    }
  }
  const auto gripper = read_number(input, "gripper");
  const auto clutch = read_flag(input, "clutch");
  const auto present = read_flag(input, "operator_present");
  const auto camera = read_flag(input, "camera");
  const auto link = read_flag(input, "robot_link");
  const auto engage = read_flag(input, "engage");
  const auto acknowledge = read_flag(input, "acknowledge");
  if ((input.contains("pose") || gripper || engage) && !arm) {
    throw InvalidInput{"key 'arm': required with pose, gripper and engage"};
  }

  if (clutch) pedals_.clutch = *clutch;
  if (present) pedals_.operator_present = *present;
  if (camera) pedals_.camera = *camera;
  cycle_.set_pedals(pedals_);
  for (Arm a : teleop::kArms) {
    if (link && (!arm || *arm == a)) arms_[teleop::index_of(a)].robot_link = *link;
  }
  if (acknowledge && *acknowledge) cycle_.acknowledge();
  if (!arm) return;

  ArmInputs& inputs = arms_[teleop::index_of(*arm)];
  if (gripper) inputs.gripper = *gripper;
  if (input.contains("pose")) {
    teleop::MasterSample sample;
    sample.t = t;
    sample.gripper = inputs.gripper;
    if (pose) {
      sample.master_T_m = *pose;
      inputs.master_T_m = *pose;
    } else {
      // Keep the raw numbers so the supervisor sees exactly what came in.
      sample.master_T_m.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    cycle_.on_master_sample(*arm, sample);
  } else if (gripper && inputs.master_T_m) {
    cycle_.on_master_sample(*arm, teleop::MasterSample{t, *inputs.master_T_m, inputs.gripper});
  }
  if (engage) cycle_.request_engage(*arm, *engage);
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
