#include "session_setup.hpp"

#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/teleop/demo_script.hpp"
#include "lapsurgie/teleop/realtime.hpp"

#include <unistd.h>

#include <sstream>

namespace lapsurgie::app {

int demo_domain() { return 100 + static_cast<int>(::getpid() % kDemoDomainCount); }

devices::SessionOptions session_options_for(const teleop::TeleopConfig& config, const SessionArguments& arguments) {
  devices::SessionOptions options;
  options.config = config;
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
