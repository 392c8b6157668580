#include "lapsurgie/devices/dds/dds_settings.hpp"

#include <cmath>
#include <string_view>

#include "qos.hpp"

namespace lapsurgie::devices::dds {
namespace {

bool is_token_char(char c, bool first) {
  const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  return first ? alpha : alpha || (c >= '0' && c <= '9');
}

// A ROS name: tokens of [A-Za-z0-9_] not starting with a digit, separated by
// single '/'; absolute (leading '/') or relative, never a trailing '/'.
bool is_ros_name(std::string_view name, bool absolute) {
  if (name.empty()) return false;
  if (absolute != (name.front() == '/')) return false;
  if (absolute) name.remove_prefix(1);
  if (name.empty()) return false;  // "/" alone: the root is not a prefix here
  bool token_start = true;
  for (const char c : name) {
    if (c == '/') {
      if (token_start) return false;  // "//" or trailing handled below
      token_start = true;
      continue;
    }
    if (!is_token_char(c, token_start)) return false;
    token_start = false;
  }
  return !token_start;
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

Expected<DdsSettings> validate(DdsSettings settings) {
  // RTPS maps domain d to UDP port 7400 + 250 d + …: above 232 the ports leave 16 bits.
  if (settings.domain_id < 0 || settings.domain_id > 232) {
    return Error{"DDS domain id " + std::to_string(settings.domain_id) + " is outside 0-232"};
  }
  if (!is_ros_name(settings.topic_prefix, true)) {
    return Error{"topic prefix " + in_quotes(settings.topic_prefix) +
                 " is not an absolute ROS name (e.g. \"/lapsurgie\")"};
  }
  if (!is_ros_name(settings.console_namespace, true)) {
    return Error{"console namespace " + in_quotes(settings.console_namespace) +
                 " is not an absolute ROS name (e.g. \"/console\")"};
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (!is_ros_name(settings.arm_names[i], false)) {
      return Error{"arm name " + in_quotes(settings.arm_names[i]) +
                   " is not a relative ROS name (e.g. \"left\")"};
    }
    if (!is_ros_name(settings.master_names[i], false)) {
      return Error{"master name " + in_quotes(settings.master_names[i]) +
                   " is not a relative ROS name (e.g. \"MTML\")"};
    }
  }
  if (settings.arm_names[0] == settings.arm_names[1]) {
    return Error{"both arms are named " + in_quotes(settings.arm_names[0])};
  }
  if (settings.master_names[0] == settings.master_names[1]) {
    return Error{"both masters are named " + in_quotes(settings.master_names[0])};
  }
  if (!std::isfinite(settings.measured_deadline) || settings.measured_deadline <= 0.0) {
    return Error{"measured deadline must be a positive number of seconds"};
  }
  // The patient side promises a sample at least every kMeasuredOfferedDeadline
  // (its offered Deadline): a shorter watchdog period would report a link
  // loss between two samples that were on time.
  if (settings.measured_deadline < qos::kMeasuredOfferedDeadline) {
    return Error{"measured deadline " + std::to_string(settings.measured_deadline * 1e3) +
                 " ms is below the " + std::to_string(qos::kMeasuredOfferedDeadline * 1e3) +
                 " ms period the patient side offers: the watchdog would fire between samples on time"};
  }
  if (!std::isfinite(settings.command_deadline) || settings.command_deadline <= 0.0) {
    return Error{"command deadline must be a positive number of seconds"};
  }
  if (!is_ros_name(settings.base_frame, false) || settings.base_frame.find('/') != std::string::npos) {
    return Error{"base frame " + in_quotes(settings.base_frame) + " is not a frame name (e.g. \"base\", \"pelvis\")"};
  }
  if (settings.secured() && (settings.security_enclave.empty() ||
                             !is_ros_name(settings.security_enclave, false) ||
                             settings.security_enclave.find('/') != std::string::npos)) {
    return Error{"security enclave " + in_quotes(settings.security_enclave) +
                 " is not an enclave name of the keystore (e.g. \"console\")"};
  }
  return settings;
}

std::string dds_topic_name(const std::string& ros_name) { return "rt" + ros_name; }

TopicNames topic_names(const DdsSettings& settings) {
  TopicNames names;
  const std::string& prefix = settings.topic_prefix;
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string master = "/" + settings.master_names[i];
    names.master_measured_cp[i] = master + "/measured_cp";
    names.master_gripper[i] = master + "/gripper/measured_js";
    const std::string arm = prefix + "/" + settings.arm_names[i];
    names.servo_cp[i] = arm + "/servo_cp";
    names.jaw_servo_jp[i] = arm + "/jaw/servo_jp";
    names.tool_setpoint_cp[i] = arm + "/tool/setpoint_cp";
    names.measured_cp[i] = arm + "/measured_cp";
    names.measured_js[i] = arm + "/measured_js";
    names.jaw_measured_js[i] = arm + "/jaw/measured_js";
    names.tool_measured_cp[i] = arm + "/tool/measured_cp";
  }
  names.clutch = settings.console_namespace + "/clutch";
  names.operator_present = settings.console_namespace + "/operator_present";
  names.camera = settings.console_namespace + "/camera";
  names.teleop_enable = settings.console_namespace + "/teleop/enable";
  names.console_state = prefix + "/console/state";
  names.operating_state = prefix + "/robot/operating_state";
  names.bridge_state = prefix + "/robot/bridge_state";
  names.bridge_request = prefix + "/robot/request";
  return names;
}

DdsSettings settings_from(const teleop::TeleopConfig& config) {
  DdsSettings settings;
  settings.domain_id = config.link.domain_id;
  settings.topic_prefix = config.link.topic_prefix;
  settings.arm_names = config.link.arm_names;
  settings.master_names = config.link.master_names;
  settings.console_namespace = config.link.console_namespace;
  settings.measured_deadline = config.limits.robot_link_deadline;
  settings.base_frame = config.link.base_frame;
  settings.security_keystore = config.security.keystore;
  settings.security_enclave = config.security.enclave;
  return settings;
}

}  // namespace lapsurgie::devices::dds
