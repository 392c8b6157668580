#pragma once
// Between lapsurgie_msgs/BridgeState and BridgeStateView (messages.hpp).

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie_msgs/msg/BridgeState.h"

namespace lapsurgie::devices::dds {

lapsurgie_msgs::msg::BridgeState to_bridge_state(const BridgeStateView& view);
/// Arms matched by name ("left"/"right"); refused when an arm is unknown or
/// its joint sequences differ in length or hold a non-finite number.
Expected<BridgeStateView> to_bridge_state_view(const lapsurgie_msgs::msg::BridgeState& msg);

}  // namespace lapsurgie::devices::dds
