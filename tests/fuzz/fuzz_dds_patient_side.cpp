// Console commands from raw CDR bytes, as the patient side (the simulator,
// the G1 bridge) takes them (devices/src/dds/patient_side_link.cpp): byte 0
// picks the topic, 0 servo_cp (geometry_msgs/PoseStamped), 1 the jaw's
// servo_jp (sensor_msgs/JointState), 2 console_state
// (lapsurgie_msgs/ConsoleState); the rest is the sample with its CDR
// encapsulation. Deserialise → the link's conversion → the simulator's and
// the bridge's validation (core sim commands, robot G1BridgeController).
#include "conversions.hpp"
#include "fuzz_dds.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"
#include "lapsurgie/sim/commands.hpp"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

namespace dds = lapsurgie::devices::dds;
namespace robot = lapsurgie::robot;
namespace sim = lapsurgie::sim;
namespace teleop = lapsurgie::teleop;
using lapsurgie::fuzz::check;
using lapsurgie::fuzz::check_reportable;
using lapsurgie::fuzz::deserialize;

const std::string kBaseFrame = "base";  // DdsSettings' default base frame

// PatientSideLinkImpl::on_servo → the simulator's ServoCpCommand
// (app/sim/main.cpp) → validate_servo_cp; and the bridge's ServoTarget.
void servo_cp(const std::uint8_t* data, std::size_t size) {
  geometry_msgs::msg::PoseStamped msg;
  if (!deserialize<geometry_msgs::msg::PoseStampedPubSubType>(data, size, msg)) return;
  const dds::ReceivedPose received = dds::to_received_pose(msg);
  sim::ServoCpCommand command;
  command.t = 1.0;
  command.stamp = received.stamp();
  command.frame_id = received.frame_id;
  command.base_p_ee = received.position;
  command.q_xyzw = received.quaternion_xyzw;
  const auto valid = sim::validate_servo_cp(command, kBaseFrame);
  if (valid) {
    check(valid->matrix().allFinite(), "a validated servo_cp is not finite");
  } else {
    check_reportable(valid.error().message);
  }
  static const auto bridge = robot::G1BridgeController::create(robot::default_bridge_config(), robot::G1Model::shipped());
  check(static_cast<bool>(bridge), "the shipped bridge configuration is refused");
  robot::G1BridgeController controller = *bridge;
  robot::ServoTarget target;
  target.t = 0.0;
  target.frame_id = received.frame_id;
  target.base_p_ee = received.position;
  target.q_xyzw = received.quaternion_xyzw;
  controller.on_servo_cp(teleop::Arm::left, target);
  (void)controller.step(0.0);
  for (const auto& event : controller.take_events()) check_reportable(event.message);
}

// PatientSideLinkImpl::on_jaw → sim::jaw_problem.
void jaw(const std::uint8_t* data, std::size_t size) {
  sensor_msgs::msg::JointState msg;
  if (!deserialize<sensor_msgs::msg::JointStatePubSubType>(data, size, msg)) return;
  if (msg.position().empty()) return;
  const double jaw_max = lapsurgie::kinematics::shipped_profile().jaw_max;
  if (const auto problem = sim::jaw_problem(msg.position()[0], jaw_max)) {
    check_reportable(*problem);
  } else {
    check(std::isfinite(msg.position()[0]), "a non-finite jaw is taken");
  }
}

// PatientSideLinkImpl::on_console_state.
void console_state(const std::uint8_t* data, std::size_t size) {
  lapsurgie_msgs::msg::ConsoleState msg;
  if (!deserialize<lapsurgie_msgs::msg::ConsoleStatePubSubType>(data, size, msg)) return;
  const auto view = dds::to_console_state_view(msg);
  if (!view) check_reportable(view.error().message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 3, in)) return 0;
  switch (in.kind) {
    case 0: servo_cp(in.data, in.size); break;
    case 1: jaw(in.data, in.size); break;
    default: console_state(in.data, in.size); break;
  }
  return 0;
}
