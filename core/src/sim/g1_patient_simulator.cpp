#include "lapsurgie/sim/g1_patient_simulator.hpp"

#include <sstream>

#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/robot/g1_arm_ik.hpp"

namespace lapsurgie::sim {
namespace {

namespace g1 = robot::g1;
using teleop::Arm;

}  // namespace

Expected<robot::ArmVector> solve_posture(const robot::G1ArmChain& chain, const Eigen::Isometry3d& pelvis_T_wrist,
                                         double limit_margin) {
  robot::IkOptions options;
  options.limit_margin = limit_margin;
  // A nominal start: upper arm down, elbow bent 90° (the URDF's zero), forearm forward.
  options.posture = robot::ArmVector::Zero();
  options.max_joint_speed = 100.0;
  const robot::G1ArmIk ik(chain, options);
  robot::ArmVector q = robot::ArmVector::Zero();
  robot::IkResult result;
  // Each solve is a few iterations; repeat from its own answer until it converges.
  for (int round = 0; round < 50; ++round) {
    result = ik.solve(pelvis_T_wrist, robot::WaistVector::Zero(), q, 1.0);
    q = result.q;
    if (result.status == robot::IkStatus::ok && !result.speed_limited) return q;
  }
  std::ostringstream why;
  why << "the G1's " << teleop::to_string(chain.side()) << " arm cannot reach the wrist pose with status ok (IK "
      << robot::to_string(result.status) << ", residual " << result.position_error * 1e3 << " mm / "
      << math::rad_to_deg(result.rotation_error) << "°)";
  return Error{why.str()};
}

Expected<G1PatientSimulator> G1PatientSimulator::create(const TrainerBox& box,
                                                        const kinematics::InstrumentProfile& profile,
                                                        const robot::G1Model& model,
                                                        const robot::G1BridgeConfig& placement,
                                                        const SimulatorOptions& options,
                                                        SimulatedG1Options robot_options, double t) {
  auto patient = PatientSimulator::create(box, profile, options, t);
  if (!patient) return patient.error();
  // The robot's own controller holds the arms where the instruments sit at
  // their neutral tips: every other motor at 0 (standing, waist straight).
  MotorPositions hold{};
  const Eigen::Isometry3d pelvis_T_base = placement.base_T_pelvis.inverse();
  for (Arm arm : teleop::kArms) {
    const Eigen::Isometry3d& base_T_ee = patient.value().output(arm).instrument.base_T_ee;
    const Eigen::Isometry3d pelvis_T_wrist = pelvis_T_base * base_T_ee * placement.mount(arm).inverse();
    auto q = solve_posture(model.arm(arm), pelvis_T_wrist, placement.joint_limit_margin);
    if (!q) {
      return Error{"trainer box " + box.source + ", neutral tip of the " + std::string(teleop::to_string(arm)) +
                   " arm with the mount of " + placement.source + ": " + q.error().message};
    }
    for (std::size_t j = 0; j < g1::kArmJointCount; ++j) hold[g1::arm_motor(arm, j)] = q.value()[static_cast<Eigen::Index>(j)];
  }
  auto robot = SimulatedG1::create(model, hold, robot_options, t);
  if (!robot) return robot.error();
  return G1PatientSimulator(std::move(patient).value(), std::move(robot).value(), placement, hold);
}

G1PatientSimulator::G1PatientSimulator(PatientSimulator patient, SimulatedG1 robot,
                                       const robot::G1BridgeConfig& placement, const MotorPositions& hold)
    : patient_(std::move(patient)),
      robot_(std::move(robot)),
      base_T_pelvis_(placement.base_T_pelvis),
      wrist_T_ee_(placement.wrist_T_ee),
      hold_(hold) {}

std::optional<std::string> G1PatientSimulator::command(const g1::LowCmd& command, double t) {
  return robot_.command(command, t);
}

std::optional<std::string> G1PatientSimulator::submit_jaw(Arm arm, const JawCommand& command) {
  return patient_.submit_jaw(arm, command);
}

Eigen::Isometry3d G1PatientSimulator::base_T_ee(Arm arm) const {
  return base_T_pelvis_ * robot_.pelvis_T_wrist(arm) * wrist_T_ee_[teleop::index_of(arm)];
}

void G1PatientSimulator::step(double t) {
  robot_.step(t);
  const std::array<Eigen::Isometry3d, 2> wrists{base_T_ee(Arm::left), base_T_ee(Arm::right)};
  const std::array<bool, 2> taken = patient_.step_wrists(t, wrists);
  for (Arm arm : teleop::kArms) {
    if (!taken[teleop::index_of(arm)]) robot_.refuse_step(arm);
  }
}

}  // namespace lapsurgie::sim
