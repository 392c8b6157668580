#include "session_setup.hpp"

#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/teleop/demo_script.hpp"
#include "lapsurgie/teleop/realtime.hpp"

#include <unistd.h>

#include <sstream>

namespace lapsurgie::app {

int demo_domain() { return 100 + static_cast<int>(::getpid() % kDemoDomainCount); }

std::string master_spec(const SessionArguments& arguments) {
  return arguments.master.value_or(arguments.demo ? "demo" : "dvrk");
}

devices::SessionOptions session_options_for(const teleop::TeleopConfig& config, const SessionArguments& arguments) {
  devices::SessionOptions options;
  options.config = config;
  const bool dvrk_master = master_spec(arguments) == "dvrk";
  options.keyboard_pedals_count = devices::keyboard_pedals_count_for(dvrk_master, config.pedals);
  options.master_pedals_count = !(dvrk_master && config.pedals == teleop::PedalSource::keyboard);
  if (arguments.domain_id) options.config.link.domain_id = *arguments.domain_id;
  else if (arguments.demo) options.config.link.domain_id = demo_domain();
  if (arguments.loop_rate_hz) options.config.loop_rate = *arguments.loop_rate_hz;
  options.dds = devices::dds::settings_from(options.config);
  options.dds.loopback_only = arguments.demo;
  return options;
}

Expected<MasterChoice> make_master(const std::string& spec, const teleop::TeleopConfig& config,
                                   const devices::dds::DdsSettings& settings, bool interactive_allowed) {
  MasterChoice choice;
  Expected<std::unique_ptr<devices::MasterInput>> input = Error{""};
  const std::string script_prefix = "script:";
  if (spec == "dvrk") {
    input = devices::dds::make_dvrk_master(settings);
  } else if (spec.rfind(script_prefix, 0) == 0 && spec.size() > script_prefix.size()) {
    input = devices::make_scripted_master(spec.substr(script_prefix.size()));
  } else if (spec == "demo") {
    const teleop::DemoScript demo = teleop::make_demo_script(config);
    devices::ScriptedMasterOptions options;
    options.repeat_period = demo.period;
    input = devices::make_scripted_master_from_lines("demo peg transfer", demo.lines, options);
  } else if (spec == "interactive" && interactive_allowed) {
    choice.hands = std::make_shared<devices::InteractiveHands>(teleop::demo_hand_start(config));
    input = devices::make_interactive_master(choice.hands);
  } else {
    return Error{std::string("--master: must be 'dvrk', 'script:FILE', 'demo'") +
                 (interactive_allowed ? " or 'interactive'" : " (headless: no 'interactive')") + " (got '" + spec +
                 "')"};
  }
  if (!input) return input.error();
  choice.input = std::move(input).value();
  return choice;
}

devices::EngagePolicy engage_policy_for(const std::string& master, std::optional<bool> auto_engage) {
  if (master == "dvrk") {
    // A person at a dVRK console asks (its teleop enable, the GUI's
    // buttons); --auto-engage stands in for them once, knowingly.
    return auto_engage.value_or(false) ? devices::EngagePolicy::once : devices::EngagePolicy::on_request;
  }
  return auto_engage.value_or(true) ? devices::EngagePolicy::whenever_ready : devices::EngagePolicy::on_request;
}

std::string describe_operator_inputs(const devices::SessionOptions& options) {
  std::string out = "engage: ";
  switch (options.engage_policy) {
    case devices::EngagePolicy::on_request:
      out += "on request only (/console/teleop/enable, the window's buttons, a script's own lines)";
      break;
    case devices::EngagePolicy::once:
      out += "--auto-engage: requested once per arm, the first time it could engage, without a person asking";
      break;
    case devices::EngagePolicy::whenever_ready: out += "the script plays the operator (each time an arm could engage)"; break;
  }
  out += "; keyboard pedals ";
  out += options.keyboard_pedals_count ? "count" : "do not count";
  out += " (pedals: " + std::string(teleop::to_string(options.config.pedals)) + ")";
  return out;
}

VideoSupervision supervise_video(const VideoPlan& plan, devices::SessionOptions& options) {
  VideoSupervision out;
  video::VideoConfig& video = options.config.video;
  // The plan decides what is shown (--video overrides the configuration);
  // the loop supervises exactly that.
  video.enabled = plan.enabled;
  if (!plan.enabled) {
    out.why = "no video is shown (--video none, or the configuration's video.enabled is false)";
  } else if (!video.hold_when_lost) {
    out.why = "the configuration's video.hold_when_lost is false";
  } else {
    out.enabled = true;
    out.hold_after = video.hold_after;
  }
  return out;
}

nlohmann::json video_supervision_json(const VideoSupervision& supervision) {
  nlohmann::json out;
  out["enabled"] = supervision.enabled;
  if (supervision.enabled) {
    out["hold_after_ms"] = supervision.hold_after * 1000.0;
  } else {
    out["why"] = supervision.why;
  }
  return out;
}

std::string video_supervision_warning(const VideoSupervision& supervision) {
  if (supervision.enabled) return {};
  return "warning: video supervision is off: " + supervision.why +
         ". The instruments keep following the master whatever the surgeon sees (no video_lost hold).";
}

std::optional<std::string> realtime_warning(const devices::TeleopSession& session) {
  if (session.link_status().loop_realtime) return std::nullopt;
  std::ostringstream text;
  text << "warning: the " << session.options().config.loop_rate << " Hz teleoperation loop runs without "
       << "real-time scheduling (SCHED_FIFO priority " << teleop::kLoopPriority << " was refused), so its cycles "
       << "can miss their deadlines when the machine is busy. Allow this user real-time priority (an rtprio "
       << "limit in /etc/security/limits.d) or give lapsurgie-console CAP_SYS_NICE.";
  return text.str();
}

}  // namespace lapsurgie::app
