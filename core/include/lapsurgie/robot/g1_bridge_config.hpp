#pragma once
// lapsurgie-g1-bridge's configuration (JSON, every key optional; schema and
// defaults in docs/g1.md "Bridge configuration" and the shipped file
// resources/robots/g1-bridge.json, compiled in). Human units in the file,
// each named in its key (ms, s, deg, deg/s, mm, Hz); SI here. A bad file is
// refused with the file, the dotted key and the rule; unknown keys are refused.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::robot {

/// Position and damping gains of one joint group (rt/arm_sdk kp, kd).
struct JointGains {
  double kp = 0.0;  ///< N·m/rad
  double kd = 0.0;  ///< N·m·s/rad
};

struct G1BridgeGains {
  JointGains shoulder{80.0, 3.0};  ///< shoulder pitch, roll, yaw
  JointGains elbow{80.0, 3.0};
  JointGains wrist{40.0, 1.5};     ///< wrist roll, pitch, yaw
  JointGains waist{300.0, 3.0};    ///< held at the q measured at takeover
};

/// ±infinity: no soft limit on that side.
constexpr double kNoLimit(int sign) { return sign * std::numeric_limits<double>::infinity(); }

/// Short names of the 7 arm joints, in order (the keys of "soft_limits_deg").
inline constexpr std::array<const char*, 7> kArmJointKeys{"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
                                                          "wrist_roll", "wrist_pitch", "wrist_yaw"};

struct G1BridgeConfig {
  std::string source;           ///< the file it came from, or "shipped"
  std::filesystem::path urdf;   ///< empty: the shipped G1 URDF
  int console_domain = 0;
  int robot_domain = 0;
  bool loopback_only = false;   ///< both domains on this machine only (tests, the demo)
  /// frame_id of servo_cp and measured_cp on the console's domain (the
  /// console's dds.base_frame): letters, digits, '_', not starting with a digit.
  std::string base_frame = "base";
  double rate_hz = 500.0;       ///< follow cycle, and rt/arm_sdk rate
  Eigen::Isometry3d base_T_pelvis = Eigen::Isometry3d::Identity();
  /// wrist_T_ee: pose of the console's ee frame in <side>_wrist_yaw_link, by teleop::index_of(arm).
  std::array<Eigen::Isometry3d, 2> wrist_T_ee{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  G1BridgeGains gains;
  double servo_timeout = 0.050;     ///< s without servo_cp before an arm holds
  double lowstate_timeout = 0.050;  ///< s without a valid rt/lowstate before both arms hold
  double takeover_ramp = 2.0;       ///< s for the weight 0 → 1
  double release_ramp = 2.0;        ///< s for the weight 1 → 0 (≥ 2 s)
  double joint_limit_margin = 0.05236;  ///< rad kept inside every URDF limit by the IK (3°)
  double joint_at_limit = 0.01745;      ///< rad: a measured joint this close to its URDF limit holds (1°)
  double max_joint_speed = 4.18879;     ///< rad/s cap on every arm joint (240°/s; URDF limits apply too)
  double max_target_offset = 0.010;           ///< m: servo_cp farther than this from the commanded wrist holds
  double max_target_rotation = 0.17453;       ///< rad (10°), likewise
  double posture_gain = 0.05;       ///< IK null-space pull to the takeover posture
  /// An IK answer that is not exact (near a singularity, a joint speed or
  /// position limit binding) is still followed while its residual stays
  /// within these; beyond them the arm holds (ik_limited / ik_unreachable).
  double max_ik_position_error = 0.001;   ///< m (1 mm)
  double max_ik_rotation_error = 0.008727;  ///< rad (0.5°)
  double state_rate_hz = 50.0;      ///< /lapsurgie/robot/bridge_state
  /// rad: bounds for the IK tighter than the URDF's, per arm joint (shoulder
  /// pitch … wrist yaw, both arms), that keep the arm from its singular
  /// poses: the straight elbow, wrist pitch ±90° (roll and yaw axes aligned),
  /// shoulder roll ±90° (pitch and yaw axes aligned). ±inf: none.
  std::array<double, 7> soft_lower{kNoLimit(-1), kNoLimit(-1), kNoLimit(-1), kNoLimit(-1),
                                   kNoLimit(-1), kNoLimit(-1), kNoLimit(-1)};
  std::array<double, 7> soft_upper{kNoLimit(1), kNoLimit(1), kNoLimit(1), kNoLimit(1),
                                   kNoLimit(1), kNoLimit(1), kNoLimit(1)};

  [[nodiscard]] const Eigen::Isometry3d& mount(teleop::Arm arm) const {
    return wrist_T_ee[teleop::index_of(arm)];
  }
};

/// Parses a configuration document over the shipped defaults: a key that is
/// absent keeps its default. `source` names the file in messages; a
/// relative "urdf" is resolved against `base_dir`.
Expected<G1BridgeConfig> parse_bridge_config(std::string_view json_text, std::string_view source,
                                             const std::filesystem::path& base_dir);
Expected<G1BridgeConfig> load_bridge_config(const std::filesystem::path& file);

/// The shipped configuration (resources/robots/g1-bridge.json): the mounts
/// that put the shipped trainer box's neutral tips in the G1's reach.
const G1BridgeConfig& default_bridge_config();

/// Its text and file name (generated at build time).
std::string_view shipped_bridge_config_json() noexcept;
std::string_view shipped_bridge_config_name() noexcept;

}  // namespace lapsurgie::robot
