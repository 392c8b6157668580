#pragma once
// Private to core: the G1's arm chains read from URDF text with urdfdom and
// turned into orocos-kdl chains (docs/g1.md "Kinematics"). Not kdl_parser:
// Debian's pulls in ROS 1's roscpp; the conversion is a few lines.

#include <array>
#include <kdl/chain.hpp>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"

namespace lapsurgie::robot::detail {

/// One arm as read: the 10-joint KDL chain pelvis → <side>_wrist_yaw_link
/// (waist yaw, roll, pitch, then the 7 arm joints), names and limits.
struct G1UrdfArm {
  KDL::Chain chain;
  std::array<std::string, 3> waist_names;
  std::array<JointLimit, 3> waist_limits{};
  std::array<std::string, 7> joint_names;
  std::array<JointLimit, 7> limits{};
};

struct G1Urdf {
  std::string robot_name;
  std::array<G1UrdfArm, 2> arms;  ///< by teleop::index_of(arm)
};

/// Refused as "<source>: what is wrong" (urdfdom's own message when it
/// cannot parse the text; else the missing link or joint, the joint that is
/// not revolute, the bad limit).
Expected<G1Urdf> read_g1_urdf(std::string_view urdf_xml, std::string_view source);

}  // namespace lapsurgie::robot::detail
