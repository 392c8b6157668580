#pragma once
// lapsurgie-sim's command line: what the simulator runs with (SI units).

#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/sim/arm_follower.hpp"

namespace lapsurgie::app {

/// The rendered stereo endoscope stream (issue 6); port 0: none.
struct SimVideoOptions {
  int port = 0;                             ///< UDP port of the RTP/H.264 stream
  std::string host = "127.0.0.1";
  std::optional<std::string> camera_file;   ///< none: sim::kDefaultStereoCamera
  std::optional<double> fps;                ///< Hz; overrides the camera's fps
  /// --srtp-key FILE: the stream is SRTP keyed by FILE (docs/security.md "Video (SRTP)").
  std::optional<std::string> srtp_key_file;
  [[nodiscard]] bool enabled() const { return port != 0; }
};

/// The calibration camera's stream (issue 7): the trainer box's head stereo
/// camera looking at the lid; port 0: none.
struct SimCalibCameraOptions {
  int port = 0;               ///< UDP port of its RTP/H.264 stream (to --video-host)
  std::optional<double> fps;  ///< Hz; none: the trainer box's calibration camera fps (10)
  [[nodiscard]] bool enabled() const { return port != 0; }
};

/// What plays the robot: task-space arms following servo_cp, or a Unitree G1
/// at the joint level (rt/arm_sdk in, rt/lowstate out; the G1 bridge between).
enum class SimRobot { arms, g1 };

/// --robot g1: the simulated G1 (docs/g1.md "The simulated G1").
struct SimG1Options {
  std::optional<int> robot_domain;              ///< none: the --domain
  std::optional<std::string> bridge_config;     ///< mounts and base_T_pelvis; none: the shipped bridge configuration
  std::optional<std::string> urdf_file;         ///< none: the bridge configuration's, else the shipped G1
  double joint_tau = 0.020;                     ///< s, each joint's lag toward its command
};

struct SimOptions {
  int domain = 0;
  SimRobot robot = SimRobot::arms;
  SimG1Options g1;
  std::optional<std::string> trainer_file;  ///< none: the shipped trainer box
  std::optional<std::string> profile_file;  ///< none: the shipped ArtiSential profile
  double rate = 500.0;                      ///< Hz of the measured loop
  sim::FollowerLimits follower;             ///< τ, speeds, command timeout
  bool start_disabled = false;
  bool loopback_only = false;  ///< DDS stays on this machine (the console's demo)
  /// --security KEYSTORE: DDS-Security on the console's domain as enclave
  /// `enclave` (docs/security.md); the G1's own domain stays plain, as a real G1's.
  std::optional<std::string> security_keystore;
  std::string enclave = "robot";
  /// --base-frame: frame_id of servo_cp and measured_cp (the console's
  /// dds.base_frame); none: "base" (with --robot g1: the bridge configuration's).
  std::optional<std::string> base_frame;
  std::optional<double> run_for;            ///< s; none: until SIGINT/SIGTERM
  std::optional<std::string> report_file;
  bool quiet = false;
  SimVideoOptions video;
  bool calibration_targets = false;  ///< the ChArUco target on the right tip, in the endoscope view
  SimCalibCameraOptions calib_camera;
  /// Offline: write the calibration images and files here, then exit (no DDS).
  std::optional<std::string> write_calibration_views;
};

/// The --help text.
std::string_view sim_usage();

/// What the command line asks for.
struct SimCommand {
  enum class Action { run, help, version } action = Action::run;
  SimOptions options;
};

/// Parses argv; refuses unknown arguments, missing values and values out of
/// range with a message naming the option and the rule.
Expected<SimCommand> parse_sim_arguments(int argc, const char* const* argv);

}  // namespace lapsurgie::app
