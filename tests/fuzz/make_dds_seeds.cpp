// fuzz_make_dds_seeds <corpus dir>: writes the DDS targets' seeds, samples
// serialised with the generated PubSubTypes, as <corpus dir>/<target>/seed-<name>
// (README.md "Corpora").
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "bridge_conversions.hpp"
#include "conversions.hpp"
#include "crtk_msgs/msg/OperatingStatePubSubTypes.h"
#include "g1_conversions.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/sim/g1_patient_simulator.hpp"
#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "lapsurgie_msgs/msg/BridgeStatePubSubTypes.h"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "raw_bool_type.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"
#include "unitree_hg/msg/LowCmd_PubSubTypes.h"
#include "unitree_hg/msg/LowState_PubSubTypes.h"

namespace {

namespace dds = lapsurgie::devices::dds;
using Bytes = std::string;

std::filesystem::path g_root;

void seed(const std::string& target, const std::string& name, char kind, const Bytes& body) {
  const auto dir = g_root / target;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / ("seed-" + name), std::ios::binary | std::ios::trunc);
  out.put(kind);
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

template <typename PubSubType>
Bytes cdr(typename PubSubType::type msg) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) throw std::runtime_error("serialize failed");
  return Bytes(reinterpret_cast<const char*>(payload.data), payload.length);
}

const builtin_interfaces::msg::Time kStamp = dds::to_time_ns(1'790'000'000'000'000'000);

geometry_msgs::msg::PoseStamped pose(double x, double y, double z) {
  Eigen::Isometry3d a_T_b = Eigen::Isometry3d::Identity();
  a_T_b.translation() = Eigen::Vector3d(x, y, z);
  a_T_b.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.0, 1.0, 0.0).normalized()).toRotationMatrix();
  return dds::to_pose_stamped(a_T_b, kStamp, "base");
}

void dds_seeds() {
  using geometry_msgs::msg::PoseStampedPubSubType;
  using sensor_msgs::msg::JointStatePubSubType;
  seed("dds_master", "pose", 0, cdr<PoseStampedPubSubType>(pose(0.0, 0.0, 0.0)));
  seed("dds_master", "gripper", 1, cdr<JointStatePubSubType>(dds::to_joint_state(kStamp, {"gripper"}, {0.4})));
  sensor_msgs::msg::Joy joy;
  joy.header().stamp(kStamp);
  joy.buttons({1});
  seed("dds_master", "pedal-pressed", 2, cdr<sensor_msgs::msg::JoyPubSubType>(joy));
  joy.buttons({2});
  seed("dds_master", "pedal-tap", 2, cdr<sensor_msgs::msg::JoyPubSubType>(joy));
  seed("dds_master", "enable", 3, cdr<dds::RawBoolPubSubType>(dds::RawBool{1}));

  seed("dds_robot", "measured-cp", 0, cdr<PoseStampedPubSubType>(pose(0.05, -0.02, 0.12)));
  seed("dds_robot", "measured-js", 1,
       cdr<JointStatePubSubType>(dds::to_joint_state(kStamp, {"outer_yaw", "outer_pitch", "insertion"}, {0.1, -0.2, 0.05})));
  seed("dds_robot", "jaw-js", 2, cdr<JointStatePubSubType>(dds::to_joint_state(kStamp, {"jaw"}, {0.3})));
  crtk_msgs::msg::OperatingState state;
  state.header().stamp(kStamp);
  state.state("ENABLED");
  state.is_homed(true);
  seed("dds_robot", "operating-state", 3, cdr<crtk_msgs::msg::OperatingStatePubSubType>(state));
  dds::BridgeStateView bridge;
  bridge.phase = "active";
  bridge.weight = 1.0;
  seed("dds_robot", "bridge-state", 4, cdr<lapsurgie_msgs::msg::BridgeStatePubSubType>(dds::to_bridge_state(bridge)));

  seed("dds_patient_side", "servo-cp", 0, cdr<PoseStampedPubSubType>(pose(0.05, -0.02, 0.12)));
  seed("dds_patient_side", "jaw", 1, cdr<JointStatePubSubType>(dds::to_joint_state(kStamp, {"jaw"}, {0.3})));
  dds::ConsoleStateView console;
  console.robot_state = "ENABLED";
  console.status_text = "ready";
  seed("dds_patient_side", "console-state", 2,
       cdr<lapsurgie_msgs::msg::ConsoleStatePubSubType>(dds::to_console_state(console)));

  auto simulated = lapsurgie::sim::G1PatientSimulator::create(
      lapsurgie::sim::shipped_trainer_box(), lapsurgie::kinematics::shipped_profile(),
      lapsurgie::robot::G1Model::shipped(), lapsurgie::robot::default_bridge_config(), {}, {}, 0.0);
  if (!simulated) throw std::runtime_error(simulated.error().message);
  namespace g1 = lapsurgie::robot::g1;
  g1::LowState low;
  low.mode_machine = g1::kModeMachineG1_29DofRev10;
  for (std::size_t m = 0; m < g1::kMotorCount; ++m) low.motor_state[m].q = static_cast<float>(simulated->hold_posture()[m]);
  g1::seal(low);
  seed("dds_g1", "lowstate", 0, cdr<unitree_hg::msg::dds_::LowState_PubSubType>(dds::to_dds(low)));
  g1::LowCmd command;
  command.mode_machine = g1::kModeMachineG1_29DofRev10;
  for (std::size_t m = 0; m < g1::kMotorCount; ++m) {
    command.motor_cmd[m].mode = g1::kMotorEnabled;
    command.motor_cmd[m].q = static_cast<float>(simulated->hold_posture()[m]);
    command.motor_cmd[m].kp = 60.0F;
    command.motor_cmd[m].kd = 1.5F;
  }
  command.motor_cmd[g1::kWeightMotor].q = 0.5F;
  g1::seal(command);
  seed("dds_g1", "arm-sdk", 1, cdr<unitree_hg::msg::dds_::LowCmd_PubSubType>(dds::to_dds(command)));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_dds_seeds <corpus dir>\n";
    return 2;
  }
  g_root = argv[1];
  try {
    dds_seeds();
  } catch (const std::exception& e) {
    std::cerr << "fuzz_make_dds_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
