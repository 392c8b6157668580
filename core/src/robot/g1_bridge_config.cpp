#include "lapsurgie/robot/g1_bridge_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "../io/json_rules.hpp"
#include "lapsurgie/io/json_document.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::robot {
namespace {

using nlohmann::json;
namespace rules = io::rules;

constexpr const char* kTopKeys[] = {
    "note", "urdf", "console_domain", "robot_domain", "loopback_only", "base_frame", "rate_hz", "base_T_pelvis",
    "mount", "gains", "servo_timeout_ms", "lowstate_timeout_ms", "takeover_ramp_s", "release_ramp_s",
    "joint_limit_margin_deg", "joint_at_limit_deg", "max_joint_speed_deg_s", "max_target_offset_mm",
    "max_target_offset_deg", "posture_gain", "state_rate_hz", "max_ik_residual_mm", "max_ik_residual_deg", "soft_limits_deg"};

// Every key optional; any other key is refused (a typo must not pass as a default).
template <typename Keys>
void check_known(const json& object, const std::string& path, const Keys& known) {
  if (!object.is_object()) rules::refuse(path.empty() ? "(document)" : path, "must be a JSON object");
  for (const auto& [key, value] : object.items()) {
    bool found = false;
    for (const char* k : known) found = found || key == k;
    if (!found) rules::refuse(rules::join(path, key), "is not a key of this object");
  }
}

void read_number(const json& object, const std::string& path, const char* key, double low, double high,
                 bool low_open, const char* unit, double scale, double& out) {
  if (object.contains(key)) out = rules::number_in(object, path, key, low, high, low_open, unit) * scale;
}

void read_gains(const json& object, const std::string& path, const char* key, JointGains& out) {
  if (!object.contains(key)) return;
  const std::string here = rules::join(path, key);
  check_known(object.at(key), here, std::array{"kp", "kd"});
  read_number(object.at(key), here, "kp", 0.0, 1000.0, false, "N·m/rad", 1.0, out.kp);
  read_number(object.at(key), here, "kd", 0.0, 100.0, false, "N·m·s/rad", 1.0, out.kd);
}

// {"elbow": [low, high], …} in degrees; each side may be null (no soft limit).
void read_soft_limits(const json& doc, G1BridgeConfig& config) {
  if (!doc.contains("soft_limits_deg")) return;
  const json& limits = doc.at("soft_limits_deg");
  check_known(limits, "soft_limits_deg", kArmJointKeys);
  for (std::size_t j = 0; j < kArmJointKeys.size(); ++j) {
    const char* key = kArmJointKeys[j];
    if (!limits.contains(key)) continue;
    const std::string path = rules::join("soft_limits_deg", key);
    const json& pair = limits.at(key);
    const std::string rule = "must be [low, high] in deg, each a finite number or null, low < high";
    if (!pair.is_array() || pair.size() != 2) rules::refuse(path, rule);
    double bounds[2] = {kNoLimit(-1), kNoLimit(1)};
    for (std::size_t k = 0; k < 2; ++k) {
      if (pair[k].is_null()) continue;
      if (!pair[k].is_number() || !std::isfinite(pair[k].get<double>())) rules::refuse(path, rule);
      bounds[k] = math::deg_to_rad(pair[k].get<double>());
    }
    if (!(bounds[0] < bounds[1])) rules::refuse(path, rule);
    config.soft_lower[j] = bounds[0];
    config.soft_upper[j] = bounds[1];
  }
}

// A frame name as the console's dds.base_frame takes it (one ROS name token).
bool is_frame_name(const std::string& name) {
  if (name.empty() || (name.front() >= '0' && name.front() <= '9')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

G1BridgeConfig parse_into(const json& doc, G1BridgeConfig config, const std::filesystem::path& base_dir) {
  check_known(doc, "", kTopKeys);
  rules::optional_string(doc, "", "note");
  if (doc.contains("urdf")) {
    const std::string urdf = rules::text(doc, "", "urdf", false, "a URDF file, or \"shipped\"");
    config.urdf = urdf == "shipped" ? std::filesystem::path() : base_dir / urdf;
    if (urdf != "shipped" && std::filesystem::path(urdf).is_absolute()) config.urdf = urdf;
  }
  if (doc.contains("console_domain")) config.console_domain = rules::integer(doc, "", "console_domain", 0, 232);
  if (doc.contains("robot_domain")) config.robot_domain = rules::integer(doc, "", "robot_domain", 0, 232);
  if (doc.contains("loopback_only")) {
    if (!doc.at("loopback_only").is_boolean()) rules::refuse("loopback_only", "must be true or false");
    config.loopback_only = doc.at("loopback_only").get<bool>();
  }
  if (doc.contains("base_frame")) {
    const char* rule = "must be a frame name such as \"base\" or \"pelvis\" (letters, digits, '_', not "
                       "starting with a digit)";
    if (!doc.at("base_frame").is_string()) rules::refuse("base_frame", rule);
    config.base_frame = doc.at("base_frame").get<std::string>();
    if (!is_frame_name(config.base_frame)) rules::refuse("base_frame", rule);
  }
  read_number(doc, "", "rate_hz", 50.0, 1000.0, false, "Hz", 1.0, config.rate_hz);
  if (doc.contains("base_T_pelvis")) config.base_T_pelvis = rules::pose(doc, "", "base_T_pelvis");
  if (doc.contains("mount")) {
    check_known(doc.at("mount"), "mount", std::array{"left", "right"});
    for (teleop::Arm arm : teleop::kArms) {
      const std::string side(teleop::to_string(arm));
      if (doc.at("mount").contains(side)) {
        config.wrist_T_ee[teleop::index_of(arm)] = rules::pose(doc.at("mount"), "mount", side.c_str());
      }
    }
  }
  if (doc.contains("gains")) {
    check_known(doc.at("gains"), "gains", std::array{"shoulder", "elbow", "wrist", "waist"});
    read_gains(doc.at("gains"), "gains", "shoulder", config.gains.shoulder);
    read_gains(doc.at("gains"), "gains", "elbow", config.gains.elbow);
    read_gains(doc.at("gains"), "gains", "wrist", config.gains.wrist);
    read_gains(doc.at("gains"), "gains", "waist", config.gains.waist);
  }
  constexpr double ms = 1e-3;
  const double deg = math::deg_to_rad(1.0);
  read_number(doc, "", "servo_timeout_ms", 5.0, 1000.0, false, "ms", ms, config.servo_timeout);
  read_number(doc, "", "lowstate_timeout_ms", 4.0, 1000.0, false, "ms", ms, config.lowstate_timeout);
  read_number(doc, "", "takeover_ramp_s", 0.5, 60.0, false, "s", 1.0, config.takeover_ramp);
  // Lowering the weight hands the arms to the robot's controller: never faster than 2 s.
  read_number(doc, "", "release_ramp_s", 2.0, 60.0, false, "s", 1.0, config.release_ramp);
  read_number(doc, "", "joint_limit_margin_deg", 0.0, 30.0, false, "deg", deg, config.joint_limit_margin);
  read_number(doc, "", "joint_at_limit_deg", 0.0, 10.0, false, "deg", deg, config.joint_at_limit);
  read_number(doc, "", "max_joint_speed_deg_s", 0.0, 2000.0, true, "deg/s", deg, config.max_joint_speed);
  read_number(doc, "", "max_target_offset_mm", 0.0, 200.0, true, "mm", 1e-3, config.max_target_offset);
  read_number(doc, "", "max_target_offset_deg", 0.0, 90.0, true, "deg", deg, config.max_target_rotation);
  read_number(doc, "", "posture_gain", 0.0, 1.0, false, "", 1.0, config.posture_gain);
  read_number(doc, "", "max_ik_residual_mm", 0.0, 10.0, true, "mm", 1e-3, config.max_ik_position_error);
  read_number(doc, "", "max_ik_residual_deg", 0.0, 5.0, true, "deg", deg, config.max_ik_rotation_error);
  read_number(doc, "", "state_rate_hz", 1.0, 200.0, false, "Hz", 1.0, config.state_rate_hz);
  read_soft_limits(doc, config);
  if (!(config.joint_at_limit < config.joint_limit_margin) && config.joint_limit_margin > 0.0) {
    rules::refuse("joint_at_limit_deg", "must be below joint_limit_margin_deg (the IK keeps its commands "
                                        "inside the margin; a measured joint closer than this to its limit holds)");
  }
  return config;
}

Expected<G1BridgeConfig> parse_over(std::string_view json_text, std::string_view source,
                                    const std::filesystem::path& base_dir, const G1BridgeConfig& defaults) {
  auto doc = io::parse_json_document(json_text, source);
  if (!doc) return doc.error();
  try {
    G1BridgeConfig config = parse_into(doc.value(), defaults, base_dir);
    config.source = std::string(source);
    return config;
  } catch (const rules::Refusal& refusal) {
    return Error{std::string(source) + ": " + refusal.what()};
  }
}

}  // namespace

Expected<G1BridgeConfig> parse_bridge_config(std::string_view json_text, std::string_view source,
                                             const std::filesystem::path& base_dir) {
  return parse_over(json_text, source, base_dir, default_bridge_config());
}

Expected<G1BridgeConfig> load_bridge_config(const std::filesystem::path& file) {
  auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_bridge_config(text.value(), file.string(), file.parent_path());
}

const G1BridgeConfig& default_bridge_config() {
  static const G1BridgeConfig shipped = [] {
    auto parsed = parse_over(shipped_bridge_config_json(), shipped_bridge_config_name(), {}, G1BridgeConfig{});
    // The shipped file is checked by the tests; a broken build must not start.
    if (!parsed) throw std::logic_error("shipped bridge configuration: " + parsed.error().message);
    G1BridgeConfig config = parsed.value();
    config.source = "shipped";
    return config;
  }();
  return shipped;
}

}  // namespace lapsurgie::robot
