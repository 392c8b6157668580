#include "lapsurgie/teleop/config_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../io/json_rules.hpp"
#include "lapsurgie/io/json_document.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"
#include "lapsurgie/video/video_config.hpp"

namespace lapsurgie::teleop {
namespace {

using nlohmann::json;

using io::rules::check_object;
using io::rules::describe;
using io::rules::join;
using io::rules::quaternion;
using io::rules::refuse;
using io::rules::Refusal;

double number(const json& object, const std::string& path, const char* key) {
  const json& value = object.at(key);
  if (!value.is_number()) {
    refuse(join(path, key), std::string("must be a number (got ") + value.type_name() + ")");
  }
  const double number_value = value.get<double>();
  if (!std::isfinite(number_value)) refuse(join(path, key), "must be a finite number");
  return number_value;
}

// An interval with open or closed ends, and the unit the file uses.
struct Range {
  double low;
  double high;
  bool low_closed;
  bool high_closed;
  const char* unit;

  [[nodiscard]] bool contains(double v) const {
    return (low_closed ? v >= low : v > low) && (high_closed ? v <= high : v < high);
  }
  [[nodiscard]] std::string text() const {
    std::string out = std::string(low_closed ? "[" : "(") + describe(low) + ", " + describe(high) +
                      (high_closed ? "]" : ")");
    if (*unit != '\0') out += std::string(" ") + unit;
    return out;
  }
};

double ranged(const json& object, const std::string& path, const char* key, const Range& range) {
  const double value = number(object, path, key);
  if (!range.contains(value)) {
    refuse(join(path, key), "must be in " + range.text() + " (got " + describe(value) + ")");
  }
  return value;
}

bool boolean(const json& object, const std::string& path, const char* key) {
  const json& value = object.at(key);
  if (!value.is_boolean()) {
    refuse(join(path, key), std::string("must be true or false (got ") + value.type_name() + ")");
  }
  return value.get<bool>();
}

ArmConfig read_arm(const json& arms, Arm arm, const std::filesystem::path& base_dir) {
  const std::string path = join("arms", to_string(arm));
  const json& object = arms.at(std::string(to_string(arm)));
  check_object(object, path, {"profile", "rcm", "neutral_tip"});
  ArmConfig out;

  const json& profile = object.at("profile");
  if (!profile.is_string() || profile.get<std::string>().empty()) {
    refuse(join(path, "profile"),
           "must be the word \"shipped\" or the path of an instrument profile, relative to the "
           "configuration file's directory");
  }
  const std::string name = profile.get<std::string>();
  if (name == "shipped") {
    out.profile_source = "shipped";
    out.profile = kinematics::shipped_profile();
  } else {
    const std::filesystem::path file = base_dir / std::filesystem::path(name);
    auto loaded = kinematics::load_profile(file);
    if (!loaded) refuse(join(path, "profile"), "must name a valid instrument profile: " +
                                                   loaded.error().message);
    out.profile_source = file.string();
    out.profile = std::move(loaded).value();
  }

  // Plausible bounds: a port 20 m from the robot is a typo, not a patient.
  out.base_p_rcm = io::rules::bounded_point(object, path, "rcm", io::rules::kBaseFrameBound, "the robot base");
  out.base_T_tt_neutral =
      io::rules::bounded_pose(object, path, "neutral_tip", io::rules::kBaseFrameBound, "the robot base");
  const kinematics::InverseResult solved =
      kinematics::InverseMap(out.profile).solve(out.base_T_tt_neutral, out.base_p_rcm);
  if (solved.status != kinematics::Status::ok) {
    refuse(join(path, "neutral_tip"),
           "must be reachable through this arm's rcm by the inverse map with status ok (got " +
               std::string(kinematics::to_string(solved.status)) +
               (solved.error.empty() ? std::string() : ": " + solved.error) + ")");
  }
  return out;
}

GrasperConfig read_grasper(const json& object, const LimitsConfig& limits) {
  const std::string path = "grasper";
  check_object(object, path,
               {"g_zero_deg", "g_max_deg", "jaw_rate_deg_s", "jaw_rate_slow_deg_s", "slow_period_s"});
  const double gripper_min = math::rad_to_deg(limits.gripper_min);
  const double gripper_max = math::rad_to_deg(limits.gripper_max);
  GrasperConfig out;
  const double g_zero = ranged(object, path, "g_zero_deg",
                               {gripper_min, gripper_max, true, false,
                                "deg (limits.gripper_min_deg to below limits.gripper_max_deg)"});
  const double g_max = ranged(object, path, "g_max_deg",
                              {g_zero, gripper_max, false, true,
                               "deg (above g_zero_deg, at most limits.gripper_max_deg)"});
  const double rate = ranged(object, path, "jaw_rate_deg_s", {0.0, 3600.0, false, true, "deg/s"});
  const double slow = ranged(object, path, "jaw_rate_slow_deg_s",
                             {0.0, rate, false, true, "deg/s (at most jaw_rate_deg_s)"});
  out.g_zero = math::deg_to_rad(g_zero);
  out.g_max = math::deg_to_rad(g_max);
  out.jaw_rate = math::deg_to_rad(rate);
  out.jaw_rate_slow = math::deg_to_rad(slow);
  out.slow_period = ranged(object, path, "slow_period_s", {0.0, 5.0, true, true, "s"});
  return out;
}

LimitsConfig read_limits(const json& object) {
  const std::string path = "limits";
  check_object(object, path,
               {"master_staleness_ms", "master_jump_mm", "tip_speed_m_s", "tip_angular_speed_deg_s",
                "robot_link_deadline_ms", "absolute_orientation_gate_deg", "gripper_min_deg",
                "gripper_max_deg"},
               {"master_stamp_future_ms", "tracking_error_mm", "tracking_error_deg", "tracking_error_window_ms",
                "engage_agreement_mm", "engage_agreement_deg", "wrist_step_speed_m_s",
                "wrist_step_angular_speed_deg_s", "engage_request_timeout_s"});
  LimitsConfig out;
  out.master_staleness = 1e-3 * ranged(object, path, "master_staleness_ms",
                                       {0.0, 200.0, false, true, "ms"});
  out.master_jump = 1e-3 * ranged(object, path, "master_jump_mm", {0.0, 100.0, false, true, "mm"});
  out.tip_speed = ranged(object, path, "tip_speed_m_s", {0.0, 0.5, false, true, "m/s"});
  out.tip_angular_speed = math::deg_to_rad(
      ranged(object, path, "tip_angular_speed_deg_s", {0.0, 720.0, false, true, "deg/s"}));
  out.robot_link_deadline = 1e-3 * ranged(object, path, "robot_link_deadline_ms",
                                          {0.0, 500.0, false, true, "ms"});
  out.absolute_orientation_gate = math::deg_to_rad(
      ranged(object, path, "absolute_orientation_gate_deg", {0.0, 30.0, false, true, "deg"}));
  const double gripper_min =
      ranged(object, path, "gripper_min_deg", {-180.0, 180.0, true, false, "deg"});
  const double gripper_max = ranged(object, path, "gripper_max_deg",
                                    {gripper_min, 180.0, false, true,
                                     "deg (above gripper_min_deg)"});
  out.gripper_min = math::deg_to_rad(gripper_min);
  out.gripper_max = math::deg_to_rad(gripper_max);
  // The safety limits below have defaults (docs/teleop.md); a file may tighten
  // or, within these ranges, loosen them.
  const auto optional_ranged = [&](const char* key, Range range, double factor, double& value) {
    if (object.contains(key)) value = factor * ranged(object, path, key, range);
  };
  optional_ranged("master_stamp_future_ms", {0.0, 1000.0, false, true, "ms"}, 1e-3, out.master_stamp_future);
  optional_ranged("tracking_error_mm", {0.0, 100.0, false, true, "mm"}, 1e-3, out.tracking_error_position);
  optional_ranged("tracking_error_deg", {0.0, 90.0, false, true, "deg"}, math::deg_to_rad(1.0),
                  out.tracking_error_orientation);
  optional_ranged("tracking_error_window_ms", {0.0, 2000.0, false, true, "ms"}, 1e-3, out.tracking_error_window);
  optional_ranged("engage_agreement_mm", {0.0, 50.0, false, true, "mm"}, 1e-3, out.engage_agreement_position);
  optional_ranged("engage_agreement_deg", {0.0, 45.0, false, true, "deg"}, math::deg_to_rad(1.0),
                  out.engage_agreement_orientation);
  optional_ranged("wrist_step_speed_m_s", {0.0, 5.0, false, true, "m/s"}, 1.0, out.wrist_step_speed);
  optional_ranged("wrist_step_angular_speed_deg_s", {0.0, 3600.0, false, true, "deg/s"}, math::deg_to_rad(1.0),
                  out.wrist_step_angular_speed);
  optional_ranged("engage_request_timeout_s", {0.0, 60.0, false, true, "s"}, 1.0, out.engage_request_timeout);
  return out;
}

// A ROS name: '/'-separated tokens of letters, digits and '_', not starting
// with a digit (ROS 2 topic name rules, without substitutions).
bool is_ros_token(std::string_view token) {
  if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front()))) return false;
  for (char c : token) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

bool is_ros_namespace(std::string_view name) {
  if (name.size() < 2 || name.front() != '/' || name.back() == '/') return false;
  std::size_t start = 1;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    if (!is_ros_token(name.substr(start, end - start))) return false;
    start = end + 1;
  }
  return true;
}

std::string ros_string(const json& object, const std::string& path, const char* key, bool is_namespace) {
  const json& value = object.at(key);
  const char* rule = is_namespace
                         ? "must be a ROS namespace such as \"/lapsurgie\" ('/'-separated letters, digits, '_')"
                         : "must be a ROS name token such as \"MTML\" (letters, digits, '_', not starting with a digit)";
  if (!value.is_string()) refuse(join(path, key), rule);
  const std::string text = value.get<std::string>();
  if (!(is_namespace ? is_ros_namespace(text) : is_ros_token(text))) refuse(join(path, key), rule);
  return text;
}

LinkConfig read_link(const json& object) {
  const std::string path = "dds";
  check_object(object, path, {},
               {"domain_id", "topic_prefix", "arm_names", "master_names", "console_namespace", "base_frame"});
  LinkConfig out;
  if (object.contains("domain_id")) {
    const double domain = ranged(object, path, "domain_id", {0.0, 232.0, true, true, ""});
    if (domain != std::floor(domain)) refuse(join(path, "domain_id"), "must be an integer in [0, 232]");
    out.domain_id = static_cast<int>(domain);
  }
  if (object.contains("topic_prefix")) out.topic_prefix = ros_string(object, path, "topic_prefix", true);
  if (object.contains("console_namespace")) {
    out.console_namespace = ros_string(object, path, "console_namespace", true);
  }
  if (object.contains("base_frame")) out.base_frame = ros_string(object, path, "base_frame", false);
  for (const char* key : {"arm_names", "master_names"}) {
    if (!object.contains(key)) continue;
    const std::string here = join(path, key);
    check_object(object.at(key), here, {"left", "right"});
    auto& names = std::string_view(key) == "arm_names" ? out.arm_names : out.master_names;
    for (Arm arm : kArms) {
      names[index_of(arm)] = ros_string(object.at(key), here, std::string(to_string(arm)).c_str(), false);
    }
    if (names[0] == names[1]) refuse(here, "left and right must differ");
  }
  return out;
}

SecurityConfig read_security(const json& object, const std::filesystem::path& base_dir) {
  const std::string path = "security";
  check_object(object, path, {}, {"keystore", "enclave"});
  SecurityConfig out;
  if (object.contains("keystore")) {
    const json& value = object.at("keystore");
    if (!value.is_string()) refuse(join(path, "keystore"), "must be a directory path (a string)");
    const std::string text = value.get<std::string>();
    // Relative to the configuration file, like the other paths in it.
    out.keystore = text.empty() ? text : (base_dir / text).lexically_normal().string();
  }
  if (object.contains("enclave")) out.enclave = ros_string(object, path, "enclave", false);
  return out;
}

TeleopConfig config_from_json(const json& document, const std::filesystem::path& base_dir) {
  check_object(document, "",
               {"loop_rate_hz", "scale", "absolute_orientation", "base_T_cam", "view_R_master",
                "arms", "grasper", "limits"},
               {"note", "dds", "video", "calibration", "pedals", "security"});
  if (document.contains("note") && !document.at("note").is_string()) {
    refuse("note", "must be a string");
  }
  TeleopConfig out;
  out.loop_rate = ranged(document, "", "loop_rate_hz", {100.0, 2000.0, true, true, "Hz"});
  out.scale = ranged(document, "", "scale", {kMinScale, kMaxScale, true, true, ""});
  out.absolute_orientation = boolean(document, "", "absolute_orientation");
  out.base_T_cam = io::rules::bounded_pose(document, "", "base_T_cam", io::rules::kBaseFrameBound, "the robot base");
  out.view_R_master = quaternion(document, "", "view_R_master").toRotationMatrix();
  check_object(document.at("arms"), "arms", {"left", "right"});
  for (Arm arm : kArms) out.arms[index_of(arm)] = read_arm(document.at("arms"), arm, base_dir);
  out.limits = read_limits(document.at("limits"));
  out.grasper = read_grasper(document.at("grasper"), out.limits);
  if (document.contains("dds")) out.link = read_link(document.at("dds"));
  if (document.contains("security")) out.security = read_security(document.at("security"), base_dir);
  if (document.contains("pedals")) {
    const json& value = document.at("pedals");
    const std::string text = value.is_string() ? value.get<std::string>() : std::string();
    if (text == "dvrk") {
      out.pedals = PedalSource::dvrk;
    } else if (text == "keyboard") {
      out.pedals = PedalSource::keyboard;
    } else if (text == "both") {
      out.pedals = PedalSource::both;
    } else {
      refuse("pedals", "must be \"dvrk\", \"keyboard\" or \"both\"");
    }
  }
  if (document.contains("video")) out.video = video::read_video_config(document.at("video"), "video");
  out.calibration = document.contains("calibration")
                        ? calibration::read_calibration_config(document.at("calibration"),
                                                               "calibration", base_dir)
                        : calibration::default_calibration_config();
  return out;
}

}  // namespace

Expected<TeleopConfig> parse_config(std::string_view json_text, std::string_view source,
                                    const std::filesystem::path& base_dir) {
  const std::string prefix = std::string(source) + ": ";
  const auto parsed = io::parse_json_document(json_text, source);
  if (!parsed) return parsed.error();
  const json& document = parsed.value();
  try {
    return config_from_json(document, base_dir);
  } catch (const std::exception& error) {
    return Error{prefix + error.what()};
  }
}

Expected<TeleopConfig> load_config(const std::filesystem::path& file) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_config(*text, file.string(), file.parent_path());
}

const TeleopConfig& default_config() {
  // The shipped file is checked by the tests; failing here is a build defect.
  static const TeleopConfig config = [] {
    auto parsed = parse_config(shipped_config_json(), shipped_config_name(), {});
    if (!parsed) throw std::logic_error(parsed.error().message);
    return parsed.value();
  }();
  return config;
}

}  // namespace lapsurgie::teleop
