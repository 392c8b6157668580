#pragma once
// Where the console and the patient side meet on DDS (interfaces.md): domain,
// ROS names and deadlines. Plain C++; every name is a ROS name ("/MTML"),
// the DDS topic is "rt" + name.

#include <array>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/config.hpp"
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
  /// Stay on this machine (tests, single-machine demo): UDP on 127.0.0.1
  /// and shared memory only; discovery over shared memory. Off: Fast DDS's
  /// defaults (shared memory + UDPv4 on every interface, multicast
  /// discovery), as ROS 2 uses them.
  bool loopback_only = false;
  /// frame_id of every pose on the robot link (servo_cp, measured_cp …):
  /// the robot's base frame as its own software names it ("pelvis" on a
  /// Unitree G1 behind a ROS 2 bridge). docs/robot-link.md "Base frame".
  std::string base_frame = "base";
  /// DDS-Security (docs/security.md): empty keystore = plain DDS.
  std::string security_keystore;  ///< an SROS2 keystore (lapsurgie-pki init)
  std::string security_enclave;   ///< its enclave: "console", "robot", "dvrk" …
  [[nodiscard]] bool secured() const { return !security_keystore.empty(); }
};

/// Refuses a domain id outside 0–232, a prefix or console namespace that is
/// not an absolute ROS name ("/lapsurgie"), arm or master names that are not
/// relative ROS names ("left", "MTML") or are equal, non-positive deadlines,
/// and a measured_deadline below the 10 ms the patient side offers (the
/// Deadline QoS would then refuse the match).
Expected<DdsSettings> validate(DdsSettings settings);

/// The settings a console configuration names: its `dds` section (domain,
/// prefix, names) and the robot-link deadline of its limits.
DdsSettings settings_from(const teleop::TeleopConfig& config);

/// "rt" + ROS name: "/MTML/measured_cp" → "rt/MTML/measured_cp".
std::string dds_topic_name(const std::string& ros_name);

/// The ROS names of the topics, for the settings (one place builds them).
struct TopicNames {
  std::array<std::string, 2> master_measured_cp;   ///< /MTML/measured_cp
  std::array<std::string, 2> master_gripper;       ///< /MTML/gripper/measured_js
  std::string clutch, operator_present, camera;    ///< /console/clutch …
  std::string teleop_enable;                       ///< /console/teleop/enable (std_msgs/Bool)
  std::array<std::string, 2> servo_cp;             ///< /lapsurgie/left/servo_cp
  std::array<std::string, 2> jaw_servo_jp;         ///< /lapsurgie/left/jaw/servo_jp
  std::array<std::string, 2> tool_setpoint_cp;     ///< /lapsurgie/left/tool/setpoint_cp
  std::string console_state;                       ///< /lapsurgie/console/state
  std::array<std::string, 2> measured_cp;          ///< /lapsurgie/left/measured_cp
  std::array<std::string, 2> measured_js;          ///< /lapsurgie/left/measured_js
  std::array<std::string, 2> jaw_measured_js;      ///< /lapsurgie/left/jaw/measured_js
  std::array<std::string, 2> tool_measured_cp;     ///< /lapsurgie/left/tool/measured_cp (simulated tip)
  std::string operating_state;                     ///< /lapsurgie/robot/operating_state
  std::string bridge_state;                        ///< /lapsurgie/robot/bridge_state (G1 bridge)
  std::string bridge_request;                      ///< /lapsurgie/robot/request (release, takeover)
};
TopicNames topic_names(const DdsSettings& settings);

}  // namespace lapsurgie::devices::dds
