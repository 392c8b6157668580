// The Unitree G1's own samples from raw CDR bytes (docs/g1.md "Wire
// format"): byte 0 picks the topic, 0 rt/lowstate (unitree_hg LowState_,
// as the G1 bridge takes it: from_dds → G1BridgeController::on_lowstate,
// which checks CRC, values and mode_machine, then a cycle), 1 rt/arm_sdk
// (LowCmd_, as the simulated G1 takes it: from_dds → SimulatedG1::command);
// the rest is the sample with its CDR encapsulation. Half the inputs are
// sealed (byte 0 bit 1) so that the checks past the CRC are reached too.
#include "fuzz_dds.hpp"
#include "g1_conversions.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"
#include "lapsurgie/sim/g1_patient_simulator.hpp"
#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "lapsurgie/sim/simulated_g1.hpp"
#include "unitree_hg/msg/LowCmd_PubSubTypes.h"
#include "unitree_hg/msg/LowState_PubSubTypes.h"

namespace {

namespace dds = lapsurgie::devices::dds;
namespace g1 = lapsurgie::robot::g1;
namespace robot = lapsurgie::robot;
namespace sim = lapsurgie::sim;
using lapsurgie::fuzz::check;
using lapsurgie::fuzz::check_reportable;
using lapsurgie::fuzz::deserialize;

const sim::MotorPositions& hold_posture() {
  static const sim::MotorPositions posture = [] {
    auto created = sim::G1PatientSimulator::create(sim::shipped_trainer_box(), lapsurgie::kinematics::shipped_profile(),
                                                   robot::G1Model::shipped(), robot::default_bridge_config(), {}, {},
                                                   0.0);
    check(static_cast<bool>(created), "the shipped G1 simulator is refused");
    return created.value().hold_posture();
  }();
  return posture;
}

void lowstate(const std::uint8_t* data, std::size_t size, bool sealed) {
  unitree_hg::msg::dds_::LowState_ msg;
  if (!deserialize<unitree_hg::msg::dds_::LowState_PubSubType>(data, size, msg)) return;
  g1::LowState state = dds::from_dds(msg);
  if (sealed) g1::seal(state);
  static const auto bridge = robot::G1BridgeController::create(robot::default_bridge_config(), robot::G1Model::shipped());
  check(static_cast<bool>(bridge), "the shipped bridge configuration is refused");
  robot::G1BridgeController controller = *bridge;
  controller.on_lowstate(state, 0.0);
  const double period = 1.0 / controller.config().rate_hz;
  for (int i = 0; i < 3; ++i) {
    const robot::BridgeOutput& out = controller.step(i * period);
    (void)out;
  }
  for (const auto& event : controller.take_events()) check_reportable(event.message);
}

void arm_sdk(const std::uint8_t* data, std::size_t size, bool sealed) {
  unitree_hg::msg::dds_::LowCmd_ msg;
  if (!deserialize<unitree_hg::msg::dds_::LowCmd_PubSubType>(data, size, msg)) return;
  g1::LowCmd command = dds::from_dds(msg);
  if (sealed) g1::seal(command);
  static const auto simulated = sim::SimulatedG1::create(robot::G1Model::shipped(), hold_posture(), {}, 0.0);
  check(static_cast<bool>(simulated), "the simulated G1 is refused its hold posture");
  sim::SimulatedG1 robot_g1 = *simulated;  // a copy: every input starts from the hold
  if (const auto refused = robot_g1.command(command, 0.0)) check_reportable(*refused);
  robot_g1.step(0.002);
  for (const double q : robot_g1.q()) check(std::isfinite(q), "a simulated G1 joint is not finite");
  const g1::LowState state = robot_g1.lowstate();
  check(g1::compute_crc(state) == state.crc, "the simulated G1's rt/lowstate is not sealed");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool sealed = (data[0] & 2) != 0;
  if ((data[0] & 1) == 0) {
    lowstate(data + 1, size - 1, sealed);
  } else {
    arm_sdk(data + 1, size - 1, sealed);
  }
  return 0;
}
