#include "lapsurgie/robot/g1_bridge_types.hpp"

namespace lapsurgie::robot {

const char* to_string(BridgePhase phase) {
  switch (phase) {
    case BridgePhase::waiting_for_robot: return "waiting_for_robot";
    case BridgePhase::taking_over: return "taking_over";
    case BridgePhase::active: return "active";
    case BridgePhase::releasing: return "releasing";
    case BridgePhase::released: return "released";
  }
  return "released";
}

const char* to_string(HoldCause cause) {
  switch (cause) {
    case HoldCause::none: return "none";
    case HoldCause::not_active: return "not_active";
    case HoldCause::no_command: return "no_command";
    case HoldCause::stale_command: return "stale_command";
    case HoldCause::invalid_command: return "invalid_command";
    case HoldCause::target_jump: return "target_jump";
    case HoldCause::ik_limited: return "ik_limited";
    case HoldCause::ik_unreachable: return "ik_unreachable";
    case HoldCause::joint_at_limit: return "joint_at_limit";
    case HoldCause::lowstate_stale: return "lowstate_stale";
    case HoldCause::lowstate_invalid: return "lowstate_invalid";
  }
  return "lowstate_invalid";
}

bool is_fault(HoldCause cause) {
  switch (cause) {
    case HoldCause::none:
    case HoldCause::not_active:
    case HoldCause::no_command:
    case HoldCause::stale_command:
      return false;
    default:
      return true;
  }
}

}  // namespace lapsurgie::robot
