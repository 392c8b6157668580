// Master samples from raw CDR bytes, as the dVRK master's readers take them
// (devices/src/dds/dvrk_master.cpp): byte 0 picks the topic, 0 the master
// pose (geometry_msgs/PoseStamped measured_cp), 1 the gripper
// (sensor_msgs/JointState), 2 a pedal (sensor_msgs/Joy), 3 teleop enable
// (std_msgs/Bool, raw octet); the rest is the sample with its CDR
// encapsulation. Deserialise → the master's conversion and checks → the
// TeleopCycle of an engaged console, whose commands must stay finite and
// within the step limit.
#include "fuzz_dds.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "raw_bool_type.hpp"
#include "conversions.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

namespace {

namespace dds = lapsurgie::devices::dds;
namespace teleop = lapsurgie::teleop;
using lapsurgie::fuzz::deserialize;

// The master's side of a pose (DvrkMaster::on_pose): unvalidated on
// purpose, the supervisor refuses what is not a rigid finite pose.
void pose(const std::uint8_t* data, std::size_t size) {
  geometry_msgs::msg::PoseStamped msg;
  if (!deserialize<geometry_msgs::msg::PoseStampedPubSubType>(data, size, msg)) return;
  const dds::ReceivedPose received = dds::to_received_pose(msg);
  if (const auto problem = received.problem()) lapsurgie::fuzz::check_reportable(*problem);
  lapsurgie::fuzz::EngagedCycle engaged = lapsurgie::fuzz::EngagedCycle::prototype();
  teleop::MasterSample sample;
  sample.master_T_m = received.raw_transform();
  sample.stamp_ns = received.stamp_ns;
  sample.receive_wall_ns = lapsurgie::fuzz::kReceiveWallNs;
  sample.t = engaged.sample_t();
  engaged.cycle().on_master_sample(teleop::Arm::left, sample);
  engaged.cycle().on_master_sample(teleop::Arm::right, sample);
  engaged.step_and_check();
}

// DvrkMaster::on_gripper: the first position, finite, is the gripper angle.
void gripper(const std::uint8_t* data, std::size_t size) {
  sensor_msgs::msg::JointState msg;
  if (!deserialize<sensor_msgs::msg::JointStatePubSubType>(data, size, msg)) return;
  if (msg.position().empty() || !std::isfinite(msg.position()[0])) return;
  lapsurgie::fuzz::EngagedCycle engaged = lapsurgie::fuzz::EngagedCycle::prototype();
  teleop::MasterSample sample;
  sample.gripper = msg.position()[0];
  sample.gripper_valid = true;
  sample.receive_wall_ns = lapsurgie::fuzz::kReceiveWallNs;
  sample.t = engaged.sample_t();
  engaged.cycle().on_master_sample(teleop::Arm::left, sample);
  engaged.step_and_check();
}

// DvrkMaster::on_pedal: buttons[0] a dVRK button event, else refused.
void pedal(const std::uint8_t* data, std::size_t size) {
  sensor_msgs::msg::Joy msg;
  if (!deserialize<sensor_msgs::msg::JoyPubSubType>(data, size, msg)) return;
  if (msg.buttons().empty()) return;
  const auto button = dds::parse_dvrk_button(msg.buttons()[0]);
  if (!button) return;
  lapsurgie::fuzz::EngagedCycle engaged = lapsurgie::fuzz::EngagedCycle::prototype();
  teleop::Pedals pedals;
  pedals.operator_present = true;
  pedals.clutch = *button == dds::DvrkButton::pressed;
  if (*button == dds::DvrkButton::quick_tap) pedals.clutch_taps = 1;
  engaged.cycle().set_pedals(pedals);
  engaged.step_and_check();
}

// DvrkMaster::on_teleop_enable: the raw octet, 0 or 1, else refused.
void teleop_enable(const std::uint8_t* data, std::size_t size) {
  dds::RawBool msg;
  if (!deserialize<dds::RawBoolPubSubType>(data, size, msg)) return;
  const auto enable = msg.value();
  lapsurgie::fuzz::check(enable.has_value() == (msg.data <= 1), "RawBool accepts a non-boolean octet");
  if (!enable) return;
  lapsurgie::fuzz::EngagedCycle engaged = lapsurgie::fuzz::EngagedCycle::prototype();
  for (const teleop::Arm arm : teleop::kArms) engaged.cycle().request_engage(arm, *enable);
  engaged.step_and_check();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 4, in)) return 0;
  switch (in.kind) {
    case 0: pose(in.data, in.size); break;
    case 1: gripper(in.data, in.size); break;
    case 2: pedal(in.data, in.size); break;
    default: teleop_enable(in.data, in.size); break;
  }
  return 0;
}
