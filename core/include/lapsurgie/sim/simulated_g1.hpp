#pragma once
// The Unitree G1 at the joint level, as lapsurgie-sim --robot g1 plays it
// (docs/g1.md "The simulated G1"): it takes rt/arm_sdk (CRC checked; a bad
// sample is counted and ignored, as the robot drops it), blends each
// upper-body motor's command with its own controller's hold posture by the
// weight (motor_cmd[29].q), and moves every joint toward that target with a
// first-order lag (the closed PD loop's time constant), never faster than
// its URDF velocity limit nor beyond its URDF position limits. It reports
// itself as rt/lowstate (mode_machine of its URDF, a valid CRC). Time is
// injected; nothing here touches threads, clocks or DDS.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"

namespace lapsurgie::sim {

using MotorPositions = std::array<double, robot::g1::kMotorCount>;  ///< rad, by motor index

struct SimulatedG1Options {
  double tau = 0.020;  ///< s, each joint's lag toward its target
};

struct SimulatedG1Statistics {
  std::uint64_t commands_received = 0;
  std::uint64_t commands_crc_failed = 0;
  std::uint64_t commands_refused = 0;  ///< other refusals (non-finite values, weight out of range)
  std::uint64_t commands_taken = 0;
  std::uint64_t lowstate_made = 0;
  std::uint64_t position_clamped = 0;  ///< joint steps stopped at a URDF position limit
  std::uint64_t speed_clamped = 0;     ///< joint steps limited to the URDF velocity
  std::array<std::uint64_t, 2> steps_refused{};  ///< by arm: the instrument could not follow
  double max_weight = 0.0;
  std::string last_refusal;
};

class SimulatedG1 {
 public:
  /// The robot with every motor at `hold` (its own controller's posture) at time `t`.
  /// Refused when a held joint is outside its URDF limits or the URDF's variant has no mode_machine.
  static Expected<SimulatedG1> create(const robot::G1Model& model, const MotorPositions& hold,
                                      SimulatedG1Options options, double t);

  /// One rt/arm_sdk sample: why it was ignored, or nothing when it was taken.
  std::optional<std::string> command(const robot::g1::LowCmd& command, double t);
  /// Moves every upper-body joint to time `t`.
  void step(double t);
  /// Takes back the last step of one arm's joints (its instrument could not follow).
  void refuse_step(teleop::Arm arm);

  /// rt/lowstate now: q and dq of every motor, tick in ms, sealed.
  [[nodiscard]] robot::g1::LowState lowstate() const;
  [[nodiscard]] robot::ArmVector arm(teleop::Arm arm) const;
  [[nodiscard]] robot::WaistVector waist() const;
  [[nodiscard]] Eigen::Isometry3d pelvis_T_wrist(teleop::Arm arm) const;
  [[nodiscard]] const MotorPositions& q() const { return q_; }
  [[nodiscard]] double weight() const { return weight_; }
  [[nodiscard]] const SimulatedG1Statistics& statistics() const { return statistics_; }
  [[nodiscard]] const robot::G1Model& model() const { return model_; }
  [[nodiscard]] std::uint8_t mode_machine() const { return mode_machine_; }

  /// Upper-body motors the arm_sdk drives: waist 12-14, arms 15-28.
  static constexpr std::size_t kFirstUpperBodyMotor = 12;
  static constexpr std::size_t kLastUpperBodyMotor = 28;

 private:
  SimulatedG1(const robot::G1Model& model, const MotorPositions& hold, SimulatedG1Options options,
              std::uint8_t mode_machine, double t);
  [[nodiscard]] const robot::JointLimit& limit(std::size_t motor) const;

  robot::G1Model model_;
  MotorPositions hold_;
  SimulatedG1Options options_;
  std::uint8_t mode_machine_;
  MotorPositions q_;
  MotorPositions dq_{};
  MotorPositions previous_q_;
  std::optional<robot::g1::LowCmd> command_;
  double weight_ = 0.0;
  double t_;
  double t0_;
  SimulatedG1Statistics statistics_;
};

}  // namespace lapsurgie::sim
