#pragma once
// The Unitree G1's arms from its URDF (docs/g1.md "Kinematics"): per arm the
// serial chain pelvis → waist_yaw_link → waist_roll_link → torso_link →
// <side>_shoulder_pitch_link … → <side>_wrist_yaw_link, with the 3 waist
// joints (held at a measured q, not solved for) and the 7 arm joints, their
// URDF limits, forward kinematics and the geometric Jacobian of the arm
// joints. Parsed with urdfdom, evaluated with orocos-kdl (Debian packages;
// kdl_parser is not used: Debian's pulls in ROS 1's roscpp).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::robot {

using ArmVector = Eigen::Matrix<double, 7, 1>;    ///< rad, shoulder pitch … wrist yaw
using WaistVector = Eigen::Vector3d;              ///< rad, waist yaw, roll, pitch
using ArmJacobian = Eigen::Matrix<double, 6, 7>;  ///< rows: linear (m/rad), angular (rad/rad)

struct JointLimit {
  double lower = 0.0;     ///< rad
  double upper = 0.0;     ///< rad
  double velocity = 0.0;  ///< rad/s (URDF <limit velocity>)
};

/// One arm's chain. Cheap to copy (the KDL chain is shared, immutable).
/// The const evaluations are safe from any number of threads, on copies or
/// on one object: each thread evaluates its own copy of the KDL chain (KDL
/// caches joint poses inside a chain), made on its first call and then
/// reused, so a call allocates nothing. Throws std::logic_error on a
/// default-constructed chain (not read from a URDF).
class G1ArmChain {
 public:
  [[nodiscard]] teleop::Arm side() const { return side_; }
  /// URDF joint names, e.g. "left_shoulder_pitch_joint" … "left_wrist_yaw_joint".
  [[nodiscard]] const std::array<std::string, 7>& joint_names() const { return joint_names_; }
  [[nodiscard]] const std::array<std::string, 3>& waist_joint_names() const { return waist_names_; }
  [[nodiscard]] const std::array<JointLimit, 7>& limits() const { return limits_; }
  [[nodiscard]] const std::array<JointLimit, 3>& waist_limits() const { return waist_limits_; }

  /// Pose of <side>_wrist_yaw_link in the pelvis frame.
  [[nodiscard]] Eigen::Isometry3d pelvis_T_wrist(const WaistVector& waist, const ArmVector& q) const;
  /// The same and the Jacobian of the 7 arm joints: pelvis-frame linear and
  /// angular velocity of the wrist origin per joint velocity.
  Eigen::Isometry3d pelvis_T_wrist(const WaistVector& waist, const ArmVector& q,
                                   ArmJacobian& jacobian) const;

 private:
  friend class G1Model;
  struct Impl;
  teleop::Arm side_ = teleop::Arm::left;
  std::array<std::string, 7> joint_names_;
  std::array<std::string, 3> waist_names_;
  std::array<JointLimit, 7> limits_{};
  std::array<JointLimit, 3> waist_limits_{};
  std::shared_ptr<const Impl> impl_;
};

/// Both arms of one URDF.
class G1Model {
 public:
  /// Parses URDF text; `source` names it in messages. Refused (with the
  /// source and what is wrong) when it is not URDF, a link or joint of the
  /// chains is missing, an arm or waist joint is not revolute or has no
  /// finite limits with lower < upper and velocity > 0.
  static Expected<G1Model> parse(std::string_view urdf_xml, std::string_view source);
  static Expected<G1Model> load(const std::filesystem::path& urdf_file);
  /// The G1 URDF shipped with the console (resources/robots/unitree_g1), compiled in.
  static const G1Model& shipped();

  [[nodiscard]] const G1ArmChain& arm(teleop::Arm side) const { return arms_[teleop::index_of(side)]; }
  /// The URDF's <robot name>, e.g. "g1_29dof_rev_1_0".
  [[nodiscard]] const std::string& robot_name() const { return robot_name_; }
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  std::array<G1ArmChain, 2> arms_;
  std::string robot_name_;
  std::string source_;
};

/// The shipped URDF's text and file name (generated from resources/robots).
std::string_view shipped_g1_urdf() noexcept;
std::string_view shipped_g1_urdf_name() noexcept;

}  // namespace lapsurgie::robot
