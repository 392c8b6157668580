#include "robot_bridge_report.hpp"

#include <iomanip>
#include <sstream>

namespace lapsurgie::app {

nlohmann::json robot_bridge_json(const std::optional<devices::TimedBridgeState>& timed) {
  if (!timed) return nullptr;
  const devices::dds::BridgeStateView& s = timed->state;
  nlohmann::json arms = nlohmann::json::object();
  for (teleop::Arm arm : teleop::kArms) {
    const devices::dds::BridgeArmView& a = s.arms[teleop::index_of(arm)];
    arms[std::string(teleop::to_string(arm))] = {{"mode", a.mode},
                                                 {"hold_cause", a.hold_cause},
                                                 {"message", a.message},
                                                 {"ik_status", a.ik_status},
                                                 {"joint_names", a.joint_names},
                                                 {"q_measured_rad", a.q_measured}};
  }
  return {{"phase", s.phase},
          {"weight", s.weight},
          {"robot_variant", s.robot_variant},
          {"lowstate_age_s", s.lowstate_age},
          {"lowstate_received", s.lowstate_received},
          {"lowstate_rejected", s.lowstate_rejected},
          {"lowstate_crc_failures", s.lowstate_crc_failures},
          {"commands", s.commands},
          {"arms", arms}};
}

std::string describe_bridge_change(const devices::dds::BridgeStateView& state, std::string& previous) {
  std::ostringstream now;
  now << state.phase;
  for (teleop::Arm arm : teleop::kArms) {
    const devices::dds::BridgeArmView& a = state.arms[teleop::index_of(arm)];
    now << "; " << teleop::to_string(arm) << " " << a.mode;
    if (a.hold_cause != "none") now << " (" << a.hold_cause << ")";
  }
  if (now.str() == previous) return {};
  previous = now.str();
  std::ostringstream line;
  line << "robot bridge: " << std::fixed << std::setprecision(2) << previous << ", weight " << state.weight;
  return line.str();
}

}  // namespace lapsurgie::app
