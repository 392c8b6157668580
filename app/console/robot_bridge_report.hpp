#pragma once
// The robot bridge's state as the console last saw it (docs/g1.md), for the
// session report's "robot_bridge" block and the headless console's lines.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "lapsurgie/devices/console_control.hpp"

namespace lapsurgie::app {

/// {"phase", "weight", "lowstate_age_s", counters, "arms": {mode, hold_cause, message, ik_status, q_measured_rad}},
/// or null when no bridge ever reported.
nlohmann::json robot_bridge_json(const std::optional<devices::TimedBridgeState>& state);

/// "robot bridge: active, weight 1.00; left following; right holding (stale_command)" — changes only:
/// empty when the phase and the arms' modes and causes are what `previous` says.
std::string describe_bridge_change(const devices::dds::BridgeStateView& state, std::string& previous);

}  // namespace lapsurgie::app
