#include "lapsurgie/teleop/master_script.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/io/pose_json.hpp"

namespace lapsurgie::teleop {
namespace {

using nlohmann::json;

struct InvalidLine {
  std::string message;
};

std::optional<bool> read_flag(const json& input, const char* key) {
  if (!input.contains(key)) return std::nullopt;
  if (!input.at(key).is_boolean()) throw InvalidLine{std::string("key '") + key + "': must be true or false"};
  return input.at(key).get<bool>();
}

std::optional<double> read_number(const json& input, const char* key) {
  if (!input.contains(key)) return std::nullopt;
  const json& value = input.at(key);
  // JSON has no NaN: a non-number is refused here; a finite check follows.
  if (!value.is_number()) throw InvalidLine{std::string("key '") + key + "': must be a number"};
  return value.get<double>();
}

std::optional<Eigen::Isometry3d> read_sample_pose(const json& input) {
  if (!input.contains("pose")) return std::nullopt;
  auto read = io::read_pose(input, "pose");
  if (read) return read.value();
  // A non-unit or non-finite pose is still a sample the supervisor must
  // see and reject (it faults the arm); only a malformed one is invalid.
  const json& p = input.at("pose");
  if (!(p.is_object() && p.contains("p") && p.contains("q"))) throw InvalidLine{read.error().message};
  Eigen::Isometry3d unusable;
  unusable.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
  return unusable;
}

MasterScriptLine parse_object(const json& input) {
  MasterScriptLine line;
  const auto t = read_number(input, "t");
  if (!t || !std::isfinite(*t)) throw InvalidLine{"key 't': missing or not a finite time in s"};
  line.t = *t;
  if (input.contains("arm")) {
    if (!input.at("arm").is_string()) throw InvalidLine{"key 'arm': must be \"left\" or \"right\""};
    line.arm = arm_from_string(input.at("arm").get<std::string>());
    if (!line.arm) throw InvalidLine{"key 'arm': must be \"left\" or \"right\""};
  }
  line.pose = read_sample_pose(input);
  line.gripper = read_number(input, "gripper");
  line.clutch = read_flag(input, "clutch");
  line.operator_present = read_flag(input, "operator_present");
  line.camera = read_flag(input, "camera");
  line.robot_link = read_flag(input, "robot_link");
  line.engage = read_flag(input, "engage");
  line.acknowledge = read_flag(input, "acknowledge");
  if ((line.pose || line.gripper || line.engage) && !line.arm) {
    throw InvalidLine{"key 'arm': required with pose, gripper and engage"};
  }
  return line;
}

}  // namespace

Expected<MasterScriptLine> parse_master_script_line(std::string_view text) {
  const json input = json::parse(text, nullptr, false);
  if (input.is_discarded() || !input.is_object()) return Error{"line is not a JSON object"};
  try {
    return parse_object(input);
  } catch (const InvalidLine& invalid) {
    return Error{invalid.message};
  }
}

}  // namespace lapsurgie::teleop
