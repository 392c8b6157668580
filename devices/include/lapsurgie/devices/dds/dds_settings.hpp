#pragma once
// Where the console and the patient side meet on DDS (interfaces.md): domain,
// ROS names and deadlines. Plain C++; every name is a ROS name ("/MTML"),
// the DDS topic is "rt" + name.

#include <array>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices::dds {

struct DdsSettings {
  int domain_id = 0;                       ///< 0 … 232 (RTPS port mapping)
  std::string topic_prefix = "/lapsurgie";  ///< humanoid side
  std::array<std::string, 2> arm_names{"left", "right"};      ///< by teleop::index_of(arm)
  std::array<std::string, 2> master_names{"MTML", "MTMR"};    ///< dVRK arm names, by arm
  std::string console_namespace = "/console";                 ///< dVRK pedals
  double measured_deadline = 0.050;  ///< s: Deadline QoS of the measured-state readers
  double command_deadline = 0.050;   ///< s: patient side's command timeout (hold)
  bool loopback_only = false;        ///< restrict to the loopback interface (tests)
};

/// Refuses a domain id outside 0–232, an empty or non-'/'-started prefix or
/// name, names that are not ROS names, and non-positive deadlines.
Expected<DdsSettings> validate(DdsSettings settings);

/// "rt" + ROS name: "/MTML/measured_cp" → "rt/MTML/measured_cp".
std::string dds_topic_name(const std::string& ros_name);

/// The ROS names of the topics, for the settings (one place builds them).
struct TopicNames {
  std::array<std::string, 2> master_measured_cp;   ///< /MTML/measured_cp
  std::array<std::string, 2> master_gripper;       ///< /MTML/gripper/measured_js
  std::string clutch, operator_present, camera;    ///< /console/clutch …
  std::array<std::string, 2> servo_cp;             ///< /lapsurgie/left/servo_cp
  std::array<std::string, 2> jaw_servo_jp;         ///< /lapsurgie/left/jaw/servo_jp
  std::array<std::string, 2> tool_setpoint_cp;     ///< /lapsurgie/left/tool/setpoint_cp
  std::string console_state;                       ///< /lapsurgie/console/state
  std::array<std::string, 2> measured_cp;          ///< /lapsurgie/left/measured_cp
  std::array<std::string, 2> measured_js;          ///< /lapsurgie/left/measured_js
  std::array<std::string, 2> jaw_measured_js;      ///< /lapsurgie/left/jaw/measured_js
  std::array<std::string, 2> tool_measured_cp;     ///< /lapsurgie/left/tool/measured_cp (simulated tip)
  std::string operating_state;                     ///< /lapsurgie/robot/operating_state
};
TopicNames topic_names(const DdsSettings& settings);

}  // namespace lapsurgie::devices::dds
