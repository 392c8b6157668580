#pragma once
// Bridge states for the Robot panel's tests, as lapsurgie-g1-bridge writes
// them: the G1's arm joints with their URDF limits (docs/g1.md).
#include <array>
#include <string>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::gui_test {

using devices::TimedBridgeState;
using devices::dds::BridgeArmView;
using math::deg_to_rad;

inline constexpr double kReceived = 10.0;  // loop clock of the state's arrival, s

// The G1's arm joints and URDF limits (rad), motor order.
struct JointSpec {
  const char* suffix;
  double lower, upper;
};
inline constexpr std::array<JointSpec, 7> kJoints{{{"shoulder_pitch", -3.0892, 2.6704},
                                            {"shoulder_roll", -1.5882, 2.2515},
                                            {"shoulder_yaw", -2.618, 2.618},
                                            {"elbow", -1.0472, 2.0944},
                                            {"wrist_roll", -1.972222054, 1.972222054},
                                            {"wrist_pitch", -1.614429558, 1.614429558},
                                            {"wrist_yaw", -1.614429558, 1.614429558}}};
inline constexpr std::size_t kElbow = 3;
inline constexpr std::size_t kWristPitch = 5;

inline BridgeArmView arm_view(const std::string& side, const std::string& mode, const std::string& cause) {
  BridgeArmView arm;
  arm.mode = mode;
  arm.hold_cause = cause;
  for (const JointSpec& joint : kJoints) {
    arm.joint_names.push_back(side + "_" + joint.suffix + "_joint");
    arm.lower.push_back(joint.lower);
    arm.upper.push_back(joint.upper);
    arm.q_measured.push_back(0.1);
    arm.q_commanded.push_back(0.12);
  }
  return arm;
}

/// Active; left follows with its elbow 5° and its wrist pitch 2° from a
/// limit; right holds on an unreachable target.
inline TimedBridgeState active_state(const std::string& phase = "active", double weight = 1.0) {
  TimedBridgeState timed;
  timed.received = kReceived;
  auto& s = timed.state;
  s.phase = phase;
  s.weight = weight;
  s.lowstate_age = 0.0024;
  s.lowstate_received = 12000;
  s.lowstate_rejected = 2;
  s.lowstate_crc_failures = 1;
  s.commands = 11000;
  s.robot_variant = "g1_29dof_rev_1_0";
  BridgeArmView left = arm_view("left", "following", "none");
  left.ik_status = "ok";
  left.position_error = 0.00001;
  left.rotation_error = deg_to_rad(0.01);
  left.q_measured[kElbow] = kJoints[kElbow].upper - deg_to_rad(5.0);
  left.q_commanded[kElbow] = kJoints[kElbow].upper - deg_to_rad(4.0);
  left.q_measured[kWristPitch] = kJoints[kWristPitch].lower + deg_to_rad(2.0);
  BridgeArmView right = arm_view("right", "holding", "ik_unreachable");
  right.message = "target 0.91 m from the shoulder, reach 0.55 m";
  right.ik_status = "unreachable";
  right.position_error = 0.0034;
  right.rotation_error = deg_to_rad(1.2);
  s.arms = {left, right};
  return timed;
}

}  // namespace lapsurgie::gui_test
