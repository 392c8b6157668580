#include "bridge_conversions.hpp"

#include <cmath>

#include "conversions.hpp"
#include "lapsurgie/common/sanitize_text.hpp"
#include "lapsurgie/robot/g1_bridge_types.hpp"

namespace lapsurgie::devices::dds {
namespace {

bool known_phase(const std::string& phase) {
  for (robot::BridgePhase p : {robot::BridgePhase::waiting_for_robot, robot::BridgePhase::taking_over,
                               robot::BridgePhase::active, robot::BridgePhase::releasing,
                               robot::BridgePhase::released}) {
    if (phase == robot::to_string(p)) return true;
  }
  return false;
}

bool known_cause(const std::string& cause) {
  for (std::size_t c = 0; c < robot::kHoldCauseCount; ++c) {
    if (cause == robot::to_string(static_cast<robot::HoldCause>(c))) return true;
  }
  return false;
}

// The arm's text fields made safe; the numbers are checked by the caller.
lapsurgie_msgs::msg::BridgeArmState sanitized(const lapsurgie_msgs::msg::BridgeArmState& received) {
  lapsurgie_msgs::msg::BridgeArmState state = received;
  state.arm(sanitize_peer_text(received.arm()));
  state.mode(sanitize_peer_text(received.mode()));
  state.hold_cause(sanitize_peer_text(received.hold_cause()));
  state.message(sanitize_peer_text(received.message()));
  state.ik_status(sanitize_peer_text(received.ik_status()));
  std::vector<std::string> names;
  names.reserve(received.joint_names().size());
  for (const std::string& name : received.joint_names()) names.push_back(sanitize_peer_text(name));
  state.joint_names(std::move(names));
  return state;
}

bool all_finite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

lapsurgie_msgs::msg::BridgeState to_bridge_state(const BridgeStateView& view) {
  lapsurgie_msgs::msg::BridgeState msg;
  msg.header().stamp(to_time(stamp_or_now(view.stamp)));
  msg.phase(view.phase);
  msg.weight(view.weight);
  msg.lowstate_age(view.lowstate_age);
  msg.lowstate_received(view.lowstate_received);
  msg.lowstate_rejected(view.lowstate_rejected);
  msg.lowstate_crc_failures(view.lowstate_crc_failures);
  msg.commands(view.commands);
  msg.robot_variant(view.robot_variant);
  for (const teleop::Arm arm : teleop::kArms) {
    const BridgeArmView& a = view.arms[teleop::index_of(arm)];
    lapsurgie_msgs::msg::BridgeArmState state;
    state.arm(std::string(teleop::to_string(arm)));
    state.mode(a.mode);
    state.hold_cause(a.hold_cause);
    state.message(a.message);
    state.ik_status(a.ik_status);
    state.position_error(a.position_error);
    state.rotation_error(a.rotation_error);
    state.speed_limited(a.speed_limited);
    state.joint_names(a.joint_names);
    state.q_commanded(a.q_commanded);
    state.q_measured(a.q_measured);
    state.lower(a.lower);
    state.upper(a.upper);
    msg.arms().push_back(std::move(state));
  }
  return msg;
}

Expected<BridgeStateView> to_bridge_state_view(const lapsurgie_msgs::msg::BridgeState& msg) {
  BridgeStateView view;
  view.stamp = to_seconds(msg.header().stamp());
  // Peer text: sanitised before it is compared, quoted in an error or kept.
  view.phase = sanitize_peer_text(msg.phase());
  view.weight = msg.weight();
  view.lowstate_age = msg.lowstate_age();
  view.lowstate_received = msg.lowstate_received();
  view.lowstate_rejected = msg.lowstate_rejected();
  view.lowstate_crc_failures = msg.lowstate_crc_failures();
  view.commands = msg.commands();
  view.robot_variant = sanitize_peer_text(msg.robot_variant());
  if (!std::isfinite(view.weight) || !std::isfinite(view.lowstate_age)) return Error{"weight or lowstate_age not finite"};
  if (!known_phase(view.phase)) return Error{"unknown phase \"" + view.phase + "\""};
  for (const auto& received : msg.arms()) {
    const lapsurgie_msgs::msg::BridgeArmState state = sanitized(received);
    const auto arm = teleop::arm_from_string(state.arm());
    if (!arm) return Error{"unknown arm \"" + state.arm() + "\""};
    const std::size_t n = state.joint_names().size();
    if (state.q_commanded().size() != n || state.q_measured().size() != n || state.lower().size() != n ||
        state.upper().size() != n) {
      return Error{state.arm() + " arm: joint names and values differ in length"};
    }
    if (!all_finite(state.q_commanded()) || !all_finite(state.q_measured()) || !all_finite(state.lower()) ||
        !all_finite(state.upper())) {
      return Error{state.arm() + " arm: a joint value is not finite"};
    }
    if (state.mode() != "following" && state.mode() != "holding") {
      return Error{state.arm() + " arm: unknown mode \"" + state.mode() + "\""};
    }
    if (!known_cause(state.hold_cause())) {
      return Error{state.arm() + " arm: unknown hold cause \"" + state.hold_cause() + "\""};
    }
    const std::string& ik = state.ik_status();
    if (!ik.empty() && ik != "ok" && ik != "limited" && ik != "unreachable") {
      return Error{state.arm() + " arm: unknown IK status \"" + ik + "\""};
    }
    if (!std::isfinite(state.position_error()) || !std::isfinite(state.rotation_error())) {
      return Error{state.arm() + " arm: a residual is not finite"};
    }
    BridgeArmView& a = view.arms[teleop::index_of(*arm)];
    a.mode = state.mode();
    a.hold_cause = state.hold_cause();
    a.message = state.message();
    a.ik_status = state.ik_status();
    a.position_error = state.position_error();
    a.rotation_error = state.rotation_error();
    a.speed_limited = state.speed_limited();
    a.joint_names = state.joint_names();
    a.q_commanded = state.q_commanded();
    a.q_measured = state.q_measured();
    a.lower = state.lower();
    a.upper = state.upper();
  }
  return view;
}

}  // namespace lapsurgie::devices::dds
