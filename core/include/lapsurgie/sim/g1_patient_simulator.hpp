#pragma once
// The patient side with a simulated Unitree G1 (lapsurgie-sim --robot g1,
// docs/g1.md "The simulated G1"): the G1's joints (SimulatedG1) carry the
// instruments, rigid with the wrists through the mounts, into the trainer
// box's ports (PatientSimulator's arms, driven by wrist pose). A joint step
// the instrument cannot take through its port is taken back, as the trocar
// would stop the arm. The G1's own controller holds the posture that puts
// each instrument at its trainer-box neutral tip (found by the IK at start),
// so a takeover at the measured q moves nothing.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "lapsurgie/sim/simulated_g1.hpp"

namespace lapsurgie::sim {

class G1PatientSimulator {
 public:
  /// `placement` gives base_T_pelvis, the mounts and the joint-limit margin
  /// (the bridge's configuration, so both agree). Refused when a neutral tip
  /// cannot be reached by the G1 with status ok, with the arm and the residual.
  static Expected<G1PatientSimulator> create(const TrainerBox& box, const kinematics::InstrumentProfile& profile,
                                             const robot::G1Model& model, const robot::G1BridgeConfig& placement,
                                             const SimulatorOptions& options, SimulatedG1Options robot_options,
                                             double t);

  /// An rt/arm_sdk sample; why it was ignored, if it was.
  std::optional<std::string> command(const robot::g1::LowCmd& command, double t);
  /// A jaw opening for the servo finger (not part of the G1).
  std::optional<std::string> submit_jaw(teleop::Arm arm, const JawCommand& command);
  void step(double t);

  [[nodiscard]] robot::g1::LowState lowstate() const { return robot_.lowstate(); }
  [[nodiscard]] SceneSnapshot scene() const { return patient_.scene(); }
  std::vector<teleop::Event> take_events() { return patient_.take_events(); }
  std::vector<TaskEvent> take_task_events() { return patient_.take_task_events(); }
  void reset_task(double t) { patient_.reset_task(t); }
  [[nodiscard]] const PatientSimulator& patient() const { return patient_; }
  [[nodiscard]] const SimulatedG1& robot() const { return robot_; }
  [[nodiscard]] const MotorPositions& hold_posture() const { return hold_; }
  /// The wrist pose (base_T_ee) the G1's joints put an arm's instrument at.
  [[nodiscard]] Eigen::Isometry3d base_T_ee(teleop::Arm arm) const;

 private:
  G1PatientSimulator(PatientSimulator patient, SimulatedG1 robot, const robot::G1BridgeConfig& placement,
                     const MotorPositions& hold);

  PatientSimulator patient_;
  SimulatedG1 robot_;
  Eigen::Isometry3d base_T_pelvis_;
  std::array<Eigen::Isometry3d, 2> wrist_T_ee_;
  MotorPositions hold_;
};

/// The arm joints that put the wrist at `pelvis_T_wrist` from a nominal
/// start (elbow bent), solved to convergence; an error with the residual when
/// the IK cannot reach it with status ok inside limits shrunk by `limit_margin`.
Expected<robot::ArmVector> solve_posture(const robot::G1ArmChain& chain, const Eigen::Isometry3d& pelvis_T_wrist,
                                         double limit_margin);

}  // namespace lapsurgie::sim
