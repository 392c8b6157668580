#include "demo_patient_side.hpp"

#include "session_setup.hpp"

namespace lapsurgie::app {

// The bridge releases the arms over its release ramp (2 s shipped) when it stops.
DemoPatientSide::DemoPatientSide()
    : simulator_("lapsurgie-sim", "../sim"), bridge_("lapsurgie-g1-bridge", "../g1_bridge", 8.0) {}

int demo_robot_domain(int console_domain) { return console_domain + kDemoDomainCount; }

Expected<bool> DemoPatientSide::start(int console_domain, bool g1,
                                      const std::vector<std::string>& simulator_arguments,
                                      const std::vector<std::string>& bridge_arguments) {
  g1_ = g1;
  const std::string console = std::to_string(console_domain);
  const std::string robot = std::to_string(demo_robot_domain(console_domain));
  std::vector<std::string> words{"--domain", console, "--loopback-only", "--quiet"};
  if (g1) words.insert(words.end(), {"--robot", "g1", "--robot-domain", robot});
  words.insert(words.end(), simulator_arguments.begin(), simulator_arguments.end());
  if (auto started = simulator_.start(words); !started) return started;
  if (!g1) return true;
  std::vector<std::string> bridge_words{"--console-domain", console, "--robot-domain", robot, "--loopback-only",
                                        "--quiet"};
  bridge_words.insert(bridge_words.end(), bridge_arguments.begin(), bridge_arguments.end());
  return bridge_.start(bridge_words);
}

void DemoPatientSide::stop() {
  bridge_.stop();
  simulator_.stop();
}

std::optional<std::string> DemoPatientSide::ended() {
  if (auto ended = simulator_.ended()) return ended;
  if (g1_) return bridge_.ended();
  return std::nullopt;
}

std::string DemoPatientSide::describe() const {
  return g1_ ? simulator_.describe() + "; " + bridge_.describe() : simulator_.describe();
}

}  // namespace lapsurgie::app
