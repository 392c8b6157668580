#include "bridge_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "lapsurgie/io/atomic_file.hpp"

namespace lapsurgie::app {
namespace {

constexpr std::string_view kUsage =
    "usage: lapsurgie-g1-bridge [--config FILE] [--urdf FILE] [--console-domain N] [--robot-domain N]\n"
    "                           [--base-frame NAME] [--run-for SECONDS] [--report FILE] [--loopback-only]\n"
    "                           [--quiet]\n"
    "Drives a Unitree G1's arms from the console (docs/g1.md): on the console's DDS domain it reads\n"
    "/lapsurgie/<arm>/servo_cp and publishes measured_cp, measured_js, /lapsurgie/robot/operating_state\n"
    "and /lapsurgie/robot/bridge_state; on the robot's domain it reads rt/lowstate and writes rt/arm_sdk\n"
    "(unitree_hg LowCmd_, Unitree's CRC on every sample; never rt/lowcmd).\n"
    "It takes the arms over once rt/lowstate is fresh (the weight ramps up while it commands the measured\n"
    "q), follows servo_cp through the arm IK, and holds (weight 1, the last safe q) on every fault: stale\n"
    "servo_cp or rt/lowstate, a bad CRC, a target out of reach or too far, a joint at its limit.\n"
    "SIGINT/SIGTERM: the weight goes down over release_ramp_s (>= 2 s), the robot's own controller takes\n"
    "the arms (it moves them: take the instruments out of the trocars first), then the bridge exits.\n"
    "\n"
    "  --config FILE          configuration (JSON, every key optional; default: the shipped one)\n"
    "  --urdf FILE            the robot's URDF (default: the configuration's, else the shipped G1)\n"
    "  --console-domain N     the console's DDS domain, 0-232 (default: the configuration's, 0)\n"
    "  --robot-domain N       the robot's DDS domain, 0-232 (default: the configuration's, 0)\n"
    "  --base-frame NAME      frame_id of servo_cp and measured_cp, the console's dds.base_frame\n"
    "                         (default: the configuration's, \"base\")\n"
    "  --run-for SECONDS      release and stop after this long (default: until SIGINT/SIGTERM)\n"
    "  --report FILE          write a JSON report at exit: cycles, commands, IK statuses and solve\n"
    "                         times, holds with causes, rt/lowstate age and CRC failures, latency\n"
    "                         (written atomically; a link, a device or a file in /dev is\n"
    "                         refused at start; a failed write exits 1)\n"
    "  --loopback-only        DDS on this machine only (UDP 127.0.0.1, shared memory)\n"
    "  --security KEYSTORE    DDS-Security on the console's domain with this SROS2 keystore\n"
    "                         (lapsurgie-pki init; docs/security.md); rt/arm_sdk stays plain\n"
    "  --enclave NAME         with --security: the keystore's enclave to be (default robot)\n"
    "  --quiet                no event lines on stderr (errors are still printed)\n"
    "  --version              print versions and exit\n"
    "  --help                 this text\n";

Expected<double> number(std::string_view option, const char* text, double low, double high, bool low_open) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  const bool parsed = end != text && *end == '\0' && errno == 0 && std::isfinite(value);
  if (parsed && (low_open ? value > low : value >= low) && value <= high) return value;
  std::ostringstream message;
  message << option << ": must be a number in " << (low_open ? "(" : "[") << low << ", " << high << "] (got '"
          << text << "')";
  return Error{message.str()};
}

Expected<int> domain(std::string_view option, const char* text) {
  auto value = number(option, text, 0, 232, false);
  if (!value) return value.error();
  if (value.value() != std::floor(value.value())) {
    return Error{std::string(option) + ": must be an integer in [0, 232] (got '" + text + "')"};
  }
  return static_cast<int>(value.value());
}

}  // namespace

std::string_view bridge_usage() { return kUsage; }

Expected<BridgeCommand> parse_bridge_arguments(int argc, const char* const* argv) {
  BridgeCommand command;
  BridgeOptions& o = command.options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const auto value = [&]() -> Expected<const char*> {
      if (i + 1 >= argc) return Error{std::string(arg) + ": needs a value"};
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      command.action = BridgeCommand::Action::help;
    } else if (arg == "--version") {
      command.action = BridgeCommand::Action::version;
    } else if (arg == "--loopback-only") {
      o.loopback_only = true;
    } else if (arg == "--security" || arg == "--enclave") {
      auto text = value();
      if (!text) return text.error();
      if (**text == '\0') return Error{std::string(arg) + ": needs a value"};
      (arg == "--security" ? o.security_keystore.emplace() : o.enclave) = *text;
    } else if (arg == "--quiet") {
      o.quiet = true;
    } else if (arg == "--config" || arg == "--urdf" || arg == "--report") {
      auto text = value();
      if (!text) return text.error();
      if (**text == '\0') return Error{std::string(arg) + ": needs a file name"};
      (arg == "--config" ? o.config_file : arg == "--urdf" ? o.urdf : o.report_file) = std::filesystem::path(*text);
      if (arg == "--report") {
        // Refused now, not after the run: the report would be lost at the end.
        if (auto target = io::check_atomic_target(*o.report_file); !target) {
          return Error{"--report: " + target.error().message};
        }
      }
    } else if (arg == "--console-domain" || arg == "--robot-domain") {
      auto text = value();
      if (!text) return text.error();
      auto parsed = domain(arg, *text);
      if (!parsed) return parsed.error();
      (arg == "--console-domain" ? o.console_domain : o.robot_domain) = parsed.value();
    } else if (arg == "--base-frame") {
      auto text = value();
      if (!text) return text.error();
      // The whole rule is the DDS settings' (checked when the console link opens); here only presence.
      if (**text == '\0') return Error{"--base-frame: needs a frame name (e.g. \"pelvis\")"};
      o.base_frame = std::string(*text);
    } else if (arg == "--run-for") {
      auto text = value();
      if (!text) return text.error();
      auto parsed = number(arg, *text, 0.0, 1e7, true);
      if (!parsed) return parsed.error();
      o.run_for = parsed.value();
    } else {
      return Error{"unknown argument '" + std::string(arg) + "'"};
    }
  }
  return command;
}

}  // namespace lapsurgie::app
