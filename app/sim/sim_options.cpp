#include "sim_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "lapsurgie/io/atomic_file.hpp"

namespace lapsurgie::app {
namespace {

constexpr std::string_view kUsage =
    "usage: lapsurgie-sim [options]\n"
    "The patient side without a robot: two arms that follow /lapsurgie/<arm>/servo_cp with a\n"
    "first-order lag and speed limits, hold on command timeout, carry the instruments through\n"
    "the trainer box's ports (tip pose from the instrument's forward map) and publish their\n"
    "measured state over DDS exactly as the humanoid bridge does (interfaces.md).\n"
    "\n"
    "  --domain N               DDS domain id, 0-232 (default 0)\n"
    "  --robot arms|g1          arms (default): two wrists following servo_cp as above; g1: a Unitree G1 at\n"
    "                           the joint level (docs/g1.md): reads rt/arm_sdk (CRC checked, bad ones counted\n"
    "                           and ignored), blends it with its own hold posture by the weight, moves the 14\n"
    "                           arm joints with a lag within the URDF's limits and publishes rt/lowstate at\n"
    "                           --rate (valid CRC, mode_machine 5) on --robot-domain; the instruments are\n"
    "                           rigid with the wrists through the mounts. servo_cp, measured_cp, measured_js\n"
    "                           and operating_state are then lapsurgie-g1-bridge's; the simulator keeps the\n"
    "                           jaws (jaw/servo_jp in, jaw/measured_js and tool/measured_cp out on --domain)\n"
    "  --robot-domain N         with --robot g1: the robot's DDS domain (default: --domain)\n"
    "  --g1-config FILE         with --robot g1: the bridge configuration whose base_T_pelvis, mounts and\n"
    "                           joint_limit_margin_deg place the G1 (default: the shipped one)\n"
    "  --urdf FILE              with --robot g1: the G1's URDF (default: the configuration's, else shipped)\n"
    "  --joint-tau S            with --robot g1: each joint's lag toward its command, (0, 1] s (default 0.020)\n"
    "  --trainer FILE           trainer box (default: the shipped trainer-box.json, compiled in)\n"
    "  --profile FILE           instrument profile of both arms (default: the shipped ArtiSential)\n"
    "  --rate HZ                measured-state rate, 10-2000 Hz (default 500)\n"
    "  --tau S                  first-order lag time constant, 0-1 s (default 0.030)\n"
    "  --command-timeout S      hold when no servo_cp for this long, (0, 1] s (default 0.050)\n"
    "  --max-speed M_S          wrist linear speed limit, (0, 2] m/s (default 0.25)\n"
    "  --max-angular-speed RAD_S  wrist angular speed limit, (0, 20] rad/s (default 4)\n"
    "  --start-disabled         report operating_state DISABLED and follow nothing\n"
    "  --loopback-only          DDS on this machine only (UDP 127.0.0.1, shared memory)\n"
    "  --security KEYSTORE      DDS-Security on the console's domain with this SROS2 keystore\n"
    "                           (lapsurgie-pki init; docs/security.md)\n"
    "  --enclave NAME           with --security: the keystore's enclave to be (default robot)\n"
    "  --base-frame NAME        frame_id of servo_cp (others refused) and measured_cp, the console's\n"
    "                           dds.base_frame (default \"base\"; with --robot g1 the bridge configuration's)\n"
    "  --run-for SECONDS        stop after this long (default: until SIGINT/SIGTERM)\n"
    "  --report FILE            write a JSON report at exit: commands received/refused per arm\n"
    "                           (first refusal messages), hold episodes, measured samples\n"
    "                           published, servo_cp latency p50/p99/max (reception wall time -\n"
    "                           header stamp), wrist tracking error vs the last command, final\n"
    "                           tip poses, theta1/theta2 ranges, loop timing; with video:\n"
    "                           frames rendered/pushed/dropped by the sender, render time\n"
    "                           p50/p99 (\"video\"; null without video), the same for the\n"
    "                           calibration camera (\"calibration_camera_video\")\n"
    "                           Written atomically (whole or not at all); a FILE that is a\n"
    "                           link, a device or in /dev is refused at start; a failed write\n"
    "                           exits 1\n"    "  --quiet                  no event lines on stderr (errors are still printed)\n"
    "  --video-port N           stream the rendered stereo endoscope (both eyes side by side,\n"
    "                           each frame's render time stamped in its top rows) as RTP/H.264\n"
    "                           over UDP to this port, 0-65535 (default 0: no video)\n"
    "  --video-host HOST        destination of the stream (default 127.0.0.1)\n"
    "  --camera FILE            stereo camera: eye size, fps, intrinsics, baseline (default\n"
    "                           1280x720 per eye, 60 fps, ~70 deg horizontal FOV, 5 mm)\n"
    "  --video-fps HZ           frame rate, (0, 240] Hz (default: the camera's)\n"
    "  --srtp-key FILE          send the endoscope stream as SRTP (AES-128-ICM, HMAC-SHA1-80) keyed by\n"
    "                           FILE: one line of 60 hex digits, mode 0600 or stricter (docs/security.md)\n"
    "  --calibration-targets    draw the ChArUco target rigid with the right instrument's tip\n"
    "                           (DICT_4X4_50, 5x4 squares of 6 mm) in the endoscope stream\n"
    "  --calib-camera-port N    also stream the calibration camera (the trainer box's head\n"
    "                           stereo camera looking at the lid's ArUco markers, both eyes side\n"
    "                           by side) as RTP/H.264 to --video-host:N, 1-65535\n"
    "  --calib-camera-fps HZ    its frame rate, (0, 240] Hz (default: the trainer box's, 10)\n"
    "  --write-calibration-views DIR  offline, no DDS: write left-eye PNG images and the files\n"
    "                           lapsurgie-calib reads into DIR/rcm (12 calibration-camera views,\n"
    "                           camera-pose.json, camera.json, truth.json), DIR/registration\n"
    "                           (endoscope views of the tip target through 14 right-arm poses,\n"
    "                           poses.jsonl, camera.json, truth.json) and DIR/intrinsics (27\n"
    "                           views across the image, camera.json), then exit; sensor noise\n"
    "                           sigma 2 grey levels, fixed seeds (in truth.json)\n"
    "  --version                print versions and exit\n"
    "  --help                   this text\n"
    "\n"
    "Publishes per arm measured_cp (wrist), tool/measured_cp (simulated tip), measured_js\n"
    "(joints theta1, theta2 [rad], insertion [m], jaw [rad]: the instrument chain's coordinates)\n"
    "and jaw/measured_js at --rate; /lapsurgie/robot/operating_state at 10 Hz and on change.\n"
    "One line per event on stderr (start, hold, resume, refused command, impossible pose, stop).\n"
    "SIGINT/SIGTERM: stop, publish operating_state DISABLED once, write the report, exit 0\n"
    "(1 when a requested video stream could not start or failed).\n";

// The value of a numeric option within [low, high] (open ends where asked).
Expected<double> number(std::string_view option, const char* text, double low, double high,
                        bool low_open, bool high_open) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  const bool parsed = end != text && *end == '\0' && errno == 0 && std::isfinite(value);
  const bool inside = parsed && (low_open ? value > low : value >= low) &&
                      (high_open ? value < high : value <= high);
  if (inside) return value;
  std::ostringstream message;
  message << option << ": must be a number in " << (low_open ? "(" : "[") << low << ", " << high
          << (high_open ? ")" : "]") << " (got '" << text << "')";
  return Error{message.str()};
}

}  // namespace

std::string_view sim_usage() { return kUsage; }

Expected<SimCommand> parse_sim_arguments(int argc, const char* const* argv) {
  SimCommand command;
  SimOptions& o = command.options;
  bool video_host_given = false;
  const char* g1_only = nullptr;       // an option that means something only with --robot g1
  const char* arms_only = nullptr;     // one that means something only without it
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      command.action = SimCommand::Action::help;
      return command;
    }
    if (arg == "--version") {
      command.action = SimCommand::Action::version;
      return command;
    }
    if (arg == "--loopback-only") {
      o.loopback_only = true;
      continue;
    }
    if (arg == "--security" || arg == "--enclave") {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') return Error{std::string(arg) + ": needs a value"};
      (arg == "--security" ? o.security_keystore.emplace() : o.enclave) = argv[++i];
      continue;
    }
    if (arg == "--start-disabled") {
      o.start_disabled = true;
      arms_only = "--start-disabled";
      continue;
    }
    if (arg == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (arg == "--calibration-targets") {
      o.calibration_targets = true;
      continue;
    }
    if (arg == "--base-frame") {
      // The whole rule is the DDS settings' (checked before the link opens); here only presence.
      if (i + 1 >= argc || *argv[i + 1] == '\0') return Error{"--base-frame: needs a frame name (e.g. \"pelvis\")"};
      o.base_frame = argv[++i];
      continue;
    }
    const bool takes_value = arg == "--domain" || arg == "--trainer" || arg == "--profile" ||
                             arg == "--rate" || arg == "--tau" || arg == "--command-timeout" ||
                             arg == "--max-speed" || arg == "--max-angular-speed" ||
                             arg == "--run-for" || arg == "--report" || arg == "--video-port" ||
                             arg == "--video-host" || arg == "--camera" || arg == "--video-fps" ||
                             arg == "--calib-camera-port" || arg == "--calib-camera-fps" ||
                             arg == "--write-calibration-views" || arg == "--robot" ||
                             arg == "--robot-domain" || arg == "--g1-config" || arg == "--urdf" ||
                             arg == "--joint-tau" || arg == "--srtp-key";
    if (!takes_value) return Error{"unexpected argument '" + std::string(arg) + "'"};
    if (i + 1 >= argc) return Error{std::string(arg) + ": needs a value"};
    const char* value = argv[++i];
    Expected<double> parsed = 0.0;
    if (arg == "--trainer") {
      o.trainer_file = value;
    } else if (arg == "--profile") {
      o.profile_file = value;
    } else if (arg == "--report") {
      // Refused now, not after the run: the report would be lost at the end.
      if (auto target = io::check_atomic_target(value); !target) return Error{"--report: " + target.error().message};
      o.report_file = value;
    } else if (arg == "--domain") {
      parsed = number(arg, value, 0.0, 232.0, false, false);
      if (parsed && std::floor(*parsed) != *parsed) parsed = Error{"--domain: must be an integer"};
      if (parsed) o.domain = static_cast<int>(*parsed);
    } else if (arg == "--rate") {
      parsed = number(arg, value, 10.0, 2000.0, false, false);
      if (parsed) o.rate = *parsed;
    } else if (arg == "--tau") {
      parsed = number(arg, value, 0.0, 1.0, false, false);
      if (parsed) o.follower.tau = *parsed;
      arms_only = "--tau";
    } else if (arg == "--command-timeout") {
      parsed = number(arg, value, 0.0, 1.0, true, false);
      if (parsed) o.follower.command_timeout = *parsed;
      arms_only = "--command-timeout";
    } else if (arg == "--max-speed") {
      parsed = number(arg, value, 0.0, 2.0, true, false);
      if (parsed) o.follower.max_linear_speed = *parsed;
      arms_only = "--max-speed";
    } else if (arg == "--max-angular-speed") {
      parsed = number(arg, value, 0.0, 20.0, true, false);
      if (parsed) o.follower.max_angular_speed = *parsed;
      arms_only = "--max-angular-speed";
    } else if (arg == "--video-host") {
      if (std::string_view(value).empty()) return Error{"--video-host: must not be empty"};
      o.video.host = value;
      video_host_given = true;
    } else if (arg == "--srtp-key") {
      if (std::string_view(value).empty()) return Error{"--srtp-key: must name a key file"};
      o.video.srtp_key_file = value;
    } else if (arg == "--camera") {
      o.video.camera_file = value;
    } else if (arg == "--video-port") {
      parsed = number(arg, value, 0.0, 65535.0, false, false);
      if (parsed && std::floor(*parsed) != *parsed) {
        parsed = Error{"--video-port: must be an integer"};
      }
      if (parsed) o.video.port = static_cast<int>(*parsed);
    } else if (arg == "--calib-camera-port") {
      parsed = number(arg, value, 1.0, 65535.0, false, false);
      if (parsed && std::floor(*parsed) != *parsed) {
        parsed = Error{"--calib-camera-port: must be an integer"};
      }
      if (parsed) o.calib_camera.port = static_cast<int>(*parsed);
    } else if (arg == "--calib-camera-fps") {
      parsed = number(arg, value, 0.0, 240.0, true, false);
      if (parsed) o.calib_camera.fps = *parsed;
    } else if (arg == "--write-calibration-views") {
      if (std::string_view(value).empty()) {
        return Error{"--write-calibration-views: must name a directory"};
      }
      o.write_calibration_views = value;
    } else if (arg == "--video-fps") {
      parsed = number(arg, value, 0.0, 240.0, true, false);
      if (parsed) o.video.fps = *parsed;
    } else if (arg == "--robot") {
      if (std::string_view(value) == "arms") {
        o.robot = SimRobot::arms;
      } else if (std::string_view(value) == "g1") {
        o.robot = SimRobot::g1;
      } else {
        return Error{"--robot: must be 'arms' or 'g1' (got '" + std::string(value) + "')"};
      }
    } else if (arg == "--robot-domain") {
      parsed = number(arg, value, 0.0, 232.0, false, false);
      if (parsed && std::floor(*parsed) != *parsed) parsed = Error{"--robot-domain: must be an integer"};
      if (parsed) o.g1.robot_domain = static_cast<int>(*parsed);
      g1_only = "--robot-domain";
    } else if (arg == "--g1-config") {
      o.g1.bridge_config = value;
      g1_only = "--g1-config";
    } else if (arg == "--urdf") {
      o.g1.urdf_file = value;
      g1_only = "--urdf";
    } else if (arg == "--joint-tau") {
      parsed = number(arg, value, 0.0, 1.0, true, false);
      if (parsed) o.g1.joint_tau = *parsed;
      g1_only = "--joint-tau";
    } else if (arg == "--run-for") {
      parsed = number(arg, value, 0.0, 1e7, true, false);
      if (parsed) o.run_for = *parsed;
    }
    if (!parsed) return parsed.error();
  }
  if (o.robot == SimRobot::g1 && arms_only != nullptr) {
    return Error{std::string(arms_only) + ": not with --robot g1 (the G1's joints follow rt/arm_sdk; see --joint-tau)"};
  }
  if (o.robot != SimRobot::g1 && g1_only != nullptr) {
    return Error{std::string(g1_only) + ": only with --robot g1"};
  }
  if (o.write_calibration_views) {
    // Offline: nothing is streamed or published, so stream options would be ignored.
    const char* streaming = o.video.enabled()         ? "--video-port"
                            : o.calib_camera.enabled() ? "--calib-camera-port"
                            : o.calib_camera.fps       ? "--calib-camera-fps"
                            : video_host_given         ? "--video-host"
                            : o.video.fps              ? "--video-fps"
                            : o.video.srtp_key_file    ? "--srtp-key"
                                                       : nullptr;
    if (streaming != nullptr) {
      return Error{std::string(streaming) +
                   ": not with --write-calibration-views (it writes images and exits)"};
    }
    return command;
  }
  if (o.calib_camera.fps && !o.calib_camera.enabled()) {
    return Error{"--calib-camera-fps: only with --calib-camera-port N (there is no stream)"};
  }
  if (o.calibration_targets && !o.video.enabled()) {
    return Error{"--calibration-targets: only with --video-port N (the target is drawn in the "
                 "endoscope stream)"};
  }
  // A video option without a stream would be silently ignored: refuse it.
  if (video_host_given && !o.video.enabled() && !o.calib_camera.enabled()) {
    return Error{"--video-host: only with --video-port N or --calib-camera-port N (there is no "
                 "stream)"};
  }
  if (!o.video.enabled()) {
    const char* orphan = o.video.camera_file     ? "--camera"
                         : o.video.fps           ? "--video-fps"
                         : o.video.srtp_key_file ? "--srtp-key"
                                                 : nullptr;
    if (orphan != nullptr) {
      return Error{std::string(orphan) + ": only with --video-port N (N > 0: there is no stream)"};
    }
  }
  return command;
}

}  // namespace lapsurgie::app
