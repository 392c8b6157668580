// Robot samples from raw CDR bytes, as the console's robot link takes them
// (devices/src/dds/robot_link.cpp): byte 0 picks the topic, 0 measured_cp
// (geometry_msgs/PoseStamped), 1 measured_js (sensor_msgs/JointState),
// 2 the jaw's measured_js, 3 operating_state (crtk_msgs/OperatingState),
// 4 the G1 bridge's bridge_state; the rest is the sample with its CDR
// encapsulation. Deserialise → the link's conversion and checks (the
// JointState checks are RobotLinkImpl's, restated here: they are inline in
// its listener) → the TeleopCycle of an engaged console.
#include "bridge_conversions.hpp"
#include "conversions.hpp"
#include "crtk_msgs/msg/OperatingStatePubSubTypes.h"
#include "fuzz_dds.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/math/validation.hpp"
#include "lapsurgie_msgs/msg/BridgeStatePubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

namespace dds = lapsurgie::devices::dds;
namespace teleop = lapsurgie::teleop;
using lapsurgie::fuzz::check;
using lapsurgie::fuzz::deserialize;

const std::string kBaseFrame = "base";  // DdsSettings' default base frame

// RobotLinkImpl::on_measured: problem() empty, then make_pose.
void measured(const std::uint8_t* data, std::size_t size) {
  geometry_msgs::msg::PoseStamped msg;
  if (!deserialize<geometry_msgs::msg::PoseStampedPubSubType>(data, size, msg)) return;
  const dds::ReceivedPose received = dds::to_received_pose(msg);
  if (const auto problem = received.problem(kBaseFrame)) {
    lapsurgie::fuzz::check_reportable(*problem);
    return;
  }
  auto base_T_ee = lapsurgie::math::make_pose(received.position, received.quaternion_xyzw);
  check(static_cast<bool>(base_T_ee), "a pose without a problem() is refused by make_pose");
  check(base_T_ee->matrix().allFinite(), "a validated measured pose is not finite");
  lapsurgie::fuzz::EngagedCycle engaged = lapsurgie::fuzz::EngagedCycle::prototype();
  engaged.cycle().on_measured_state(teleop::Arm::left, engaged.sample_t(), *base_T_ee);
  engaged.step_and_check();
}

// RobotLinkImpl::on_joints / on_jaw.
void joints(const std::uint8_t* data, std::size_t size, bool jaw) {
  sensor_msgs::msg::JointState msg;
  if (!deserialize<sensor_msgs::msg::JointStatePubSubType>(data, size, msg)) return;
  (void)dds::to_seconds(msg.header().stamp());
  if (jaw) {
    if (msg.position().size() != 1 || !std::isfinite(msg.position()[0])) return;
    return;
  }
  if (msg.name().size() != msg.position().size()) return;
  for (const double position : msg.position()) {
    if (!std::isfinite(position)) return;
  }
  for (const std::string& name : msg.name()) (void)lapsurgie::fuzz::checked_peer_text(name);
}

// RobotLinkImpl::on_operating_state: sanitised text, then parsed.
void operating_state(const std::uint8_t* data, std::size_t size) {
  crtk_msgs::msg::OperatingState msg;
  if (!deserialize<crtk_msgs::msg::OperatingStatePubSubType>(data, size, msg)) return;
  const std::string text = lapsurgie::fuzz::checked_peer_text(msg.state());
  const auto state = dds::parse_operating_state(text);
  if (!state) return;
  (void)dds::to_seconds(msg.header().stamp());
  lapsurgie::fuzz::EngagedCycle engaged = lapsurgie::fuzz::EngagedCycle::prototype();
  engaged.cycle().set_robot_operating_state(*state);
  engaged.cycle().set_robot_readiness(msg.is_homed(), msg.is_busy());
  engaged.step_and_check();
}

// RobotLinkImpl::on_bridge_state.
void bridge_state(const std::uint8_t* data, std::size_t size) {
  lapsurgie_msgs::msg::BridgeState msg;
  if (!deserialize<lapsurgie_msgs::msg::BridgeStatePubSubType>(data, size, msg)) return;
  const auto view = dds::to_bridge_state_view(msg);
  if (!view) lapsurgie::fuzz::check_reportable(view.error().message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 5, in)) return 0;
  switch (in.kind) {
    case 0: measured(in.data, in.size); break;
    case 1: joints(in.data, in.size, false); break;
    case 2: joints(in.data, in.size, true); break;
    case 3: operating_state(in.data, in.size); break;
    default: bridge_state(in.data, in.size); break;
  }
  return 0;
}
