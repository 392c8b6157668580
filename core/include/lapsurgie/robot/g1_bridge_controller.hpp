#pragma once
// The decisions of lapsurgie-g1-bridge, one cycle at a time (docs/g1.md
// "The bridge"): no DDS, no threads, no clock — the caller feeds what
// arrived (rt/lowstate, servo_cp, operator requests) with its receive time
// and calls step() at the bridge's rate; tests drive it the same way.
//
//   waiting_for_robot ─(fresh valid rt/lowstate)→ taking_over: the weight
//   ramps 0 → 1 while every upper-body motor is commanded to the q measured
//   when the takeover began (so nothing moves) → active: per arm, servo_cp
//   → pelvis_T_wrist* = pelvis_T_base · base_T_ee* · wrist_T_ee⁻¹ → IK →
//   rt/arm_sdk, or a hold (weight 1, the last safe q) with its cause.
//   Holds end by themselves when the cause is gone and the target is near
//   the commanded wrist (resuming from where the arm is, never a jump).
//   The weight goes down only on an explicit release (request_release, and
//   the bridge's shutdown), ramped over release_ramp ≥ 2 s: the robot's
//   controller then moves the arms, unsafe with instruments in trocars.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/robot/g1_arm_ik.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/robot/g1_bridge_types.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::robot {

/// One servo_cp as received, not yet validated.
struct ServoTarget {
  double t = 0.0;  ///< s, reception on the caller's clock
  std::string frame_id;
  Eigen::Vector3d base_p_ee = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector4d q_xyzw{0.0, 0.0, 0.0, 1.0};           ///< as sent, not normalised
};

class G1BridgeController {
 public:
  /// Refused when the URDF's variant has no known mode_machine or an option is out of range.
  static Expected<G1BridgeController> create(const G1BridgeConfig& config, const G1Model& model);

  /// An rt/lowstate sample received at `t` (checked here: CRC, values, mode_machine).
  void on_lowstate(const g1::LowState& msg, double t);
  /// A servo_cp received at `t` (validated in step()).
  void on_servo_cp(teleop::Arm arm, const ServoTarget& target);
  /// The operator's explicit release (instruments out): refused, with an
  /// event, while an arm follows servo_cp. `force` (the bridge's shutdown) releases anyway.
  void request_release(double t, bool force = false);
  /// Take the arms over again after a release (once rt/lowstate is fresh).
  void request_takeover(double t);

  /// One cycle at `t`: the command to write, the measured state, the statuses.
  const BridgeOutput& step(double t);

  /// Events since the last call, in order.
  std::vector<teleop::Event> take_events();
  [[nodiscard]] const BridgeStatistics& statistics() const { return statistics_; }
  [[nodiscard]] const BridgeOutput& output() const { return output_; }
  [[nodiscard]] const G1BridgeConfig& config() const { return config_; }
  [[nodiscard]] const G1ArmIk& ik(teleop::Arm arm) const { return ik_[teleop::index_of(arm)]; }
  /// pelvis_T_wrist of a console ee target: pelvis_T_base · base_T_ee · wrist_T_ee⁻¹.
  [[nodiscard]] Eigen::Isometry3d pelvis_T_wrist(teleop::Arm arm, const Eigen::Isometry3d& base_T_ee) const;
  /// base_T_ee of a wrist pose: base_T_pelvis · pelvis_T_wrist · wrist_T_ee.
  [[nodiscard]] Eigen::Isometry3d base_T_ee(teleop::Arm arm, const Eigen::Isometry3d& pelvis_T_wrist) const;

 private:
  G1BridgeController(const G1BridgeConfig& config, const G1Model& model, std::uint8_t mode_machine);

  struct ArmState {
    std::optional<ServoTarget> target;
    ArmVector q_command = ArmVector::Zero();
    HoldCause cause = HoldCause::not_active;
    std::string message;
  };

  [[nodiscard]] bool lowstate_usable(double t) const;
  void update_phase(double t);
  void step_arm(teleop::Arm arm, double t);
  /// Counts a hold cycle; true when the cause changed (a new hold episode).
  bool hold(teleop::Arm arm, HoldCause cause);
  /// The same, and on a new episode the message (describe() is called only then) and an event.
  template <typename Describe>
  void hold(teleop::Arm arm, HoldCause cause, const Describe& describe, double t);
  void follow(teleop::Arm arm, const ArmVector& q, double t);
  void write_command(double t);
  void write_measured();
  void write_operating_state();
  [[nodiscard]] ArmVector measured_arm(teleop::Arm arm) const;
  [[nodiscard]] WaistVector measured_waist() const;
  void event(double t, std::optional<teleop::Arm> arm, std::string name, std::string message);
  void set_phase(BridgePhase phase, double t, const std::string& why);

  G1BridgeConfig config_;
  G1Model model_;
  std::array<G1ArmIk, 2> ik_;
  std::uint8_t mode_machine_;
  Eigen::Isometry3d pelvis_T_base_;

  BridgePhase phase_ = BridgePhase::waiting_for_robot;
  double weight_ = 0.0;
  double phase_t_ = 0.0;   ///< when the ramp of the current phase began (shifted while paused)
  double last_step_ = 0.0;
  bool stepped_ = false;
  /// The newest valid sample and its time; the newest sample's verdict.
  std::optional<g1::LowState> lowstate_;
  double lowstate_t_ = 0.0;
  std::optional<std::string> newest_problem_;
  bool problem_reported_ = false;
  bool stale_reported_ = false;
  /// Upper-body motors 12 … 28 commanded during takeover and release, and the held waist.
  std::array<float, 17> upper_body_takeover_{};
  WaistVector waist_hold_ = WaistVector::Zero();
  std::array<ArmState, 2> arms_;
  BridgeOutput output_;
  BridgeStatistics statistics_;
  std::vector<teleop::Event> events_;
};

}  // namespace lapsurgie::robot
