#pragma once
// The console configuration (teleop.md, interfaces.md): every value of the
// teleoperation core, SI inside. The JSON file form (degrees and ms where a
// person edits it) and its validation are in config_file.hpp.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <string_view>

#include "lapsurgie/calibration/calibration_config.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/teleop/types.hpp"
#include "lapsurgie/video/video_config.hpp"

namespace lapsurgie::teleop {

struct ArmConfig {
  std::string profile_source;                  ///< file the profile came from, or "shipped"
  kinematics::InstrumentProfile profile;
  Eigen::Vector3d base_p_rcm = Eigen::Vector3d::Zero();       ///< port, m
  Eigen::Isometry3d base_T_tt_neutral = Eigen::Isometry3d::Identity();  ///< start tip pose
};

struct GrasperConfig {
  double g_zero = 0.0;                        ///< master gripper angle for a closed jaw, rad
  double g_max = 60.0 * 3.14159265358979323846 / 180.0;  ///< master angle for a fully open jaw, rad
  double jaw_rate = 720.0 * 3.14159265358979323846 / 180.0;       ///< rad/s
  double jaw_rate_slow = 36.0 * 3.14159265358979323846 / 180.0;   ///< rad/s, after engage/release
  double slow_period = 1.0;                   ///< s
};

struct LimitsConfig {
  double master_staleness = 0.040;            ///< s: 4 periods of the stock dVRK (100 Hz; docs/dvrk.md)
  double master_jump = 0.020;                 ///< m between consecutive samples
  double tip_speed = 0.15;                    ///< m/s
  double tip_angular_speed = 3.0;             ///< rad/s
  double robot_link_deadline = 0.050;         ///< s
  double absolute_orientation_gate = 5.0 * 3.14159265358979323846 / 180.0;  ///< rad
  double gripper_min = -0.5;                  ///< rad: valid master gripper range
  double gripper_max = 1.6;                   ///< rad
  /// A master header stamp this far ahead of its receive time is refused
  /// (clocks of two machines disagree, or the stamp is forged), s.
  double master_stamp_future = 0.050;
  /// Tracking: measured vs commanded wrist beyond these for longer than the
  /// window latches tracking_error (defaults: docs/teleop.md "Tracking").
  double tracking_error_position = 0.015;     ///< m
  double tracking_error_orientation = 0.26;   ///< rad (15°)
  double tracking_error_window = 0.250;       ///< s
  /// Engage: the measured wrist must agree with the last command this well.
  double engage_agreement_position = 0.005;   ///< m
  double engage_agreement_orientation = 0.087;  ///< rad (5°)
  /// The last stage before publishing: consecutive published wrist poses
  /// never differ by more than these speeds × the cycle's time step.
  double wrist_step_speed = 1.0;              ///< m/s
  double wrist_step_angular_speed = 10.0;     ///< rad/s
  /// A pending engage request expires after this long, s.
  double engage_request_timeout = 2.0;
};

/// Which pedals count: the dVRK's, the keyboard stand-ins, or both (OR-ed).
/// With a dVRK master the keyboard is off unless the configuration says so.
enum class PedalSource { dvrk, keyboard, both };
constexpr std::string_view to_string(PedalSource source) {
  switch (source) {
    case PedalSource::dvrk: return "dvrk";
    case PedalSource::keyboard: return "keyboard";
    case PedalSource::both: return "both";
  }
  return "dvrk";
}

/// Where the console meets the robot and the masters (interfaces.md): DDS
/// domain and ROS names. Plain data: the devices layer maps it to DDS.
struct LinkConfig {
  int domain_id = 0;                                        ///< 0–232
  std::string topic_prefix = "/lapsurgie";                  ///< humanoid side
  std::array<std::string, 2> arm_names{"left", "right"};    ///< by index_of(arm)
  std::array<std::string, 2> master_names{"MTML", "MTMR"};  ///< dVRK arms, by arm
  std::string console_namespace = "/console";               ///< dVRK pedals
  std::string base_frame = "base";                          ///< frame_id of the robot's poses ("pelvis" for a G1)
};

/// DDS-Security and SRTP ("security", optional; docs/security.md). An empty
/// keystore is plain DDS, refused with a dVRK master unless --insecure.
struct SecurityConfig {
  std::string keystore;              ///< SROS2 keystore directory (lapsurgie-pki init)
  std::string enclave = "console";   ///< the console's enclave in it
};

/// The motion scale's range (teleop.md); the file and the live control use it.
inline constexpr double kMinScale = 0.05;
inline constexpr double kMaxScale = 1.0;

struct TeleopConfig {
  double loop_rate = 500.0;                   ///< Hz
  std::array<ArmConfig, 2> arms;              ///< indexed by index_of(Arm)
  Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d view_R_master = Eigen::Matrix3d::Identity();
  double scale = 0.2;
  bool absolute_orientation = false;
  GrasperConfig grasper;
  LimitsConfig limits;
  PedalSource pedals = PedalSource::dvrk;     ///< "pedals" (used with a dVRK master)
  LinkConfig link;
  SecurityConfig security;                    ///< "security" (optional)
  video::VideoConfig video;                   ///< the stereo endoscope source ("video", optional)
  /// Where the calibration files are and what the wizards use ("calibration",
  /// optional: without it the defaults, present = false). The arms' RCMs
  /// above are the nominal ports; the console engages an arm only with a
  /// valid RCM calibration from the directory.
  calibration::CalibrationConfig calibration;

  [[nodiscard]] const ArmConfig& arm(Arm a) const { return arms[index_of(a)]; }
};

}  // namespace lapsurgie::teleop
