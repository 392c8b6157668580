#pragma once
// Inverse kinematics of one G1 arm (docs/g1.md "Kinematics"): the 7 arm
// joints that put <side>_wrist_yaw_link at a target pose in the pelvis frame,
// the waist held at a given q.
//
// Each solve is warm-started from the last commanded q and, because the arm
// is redundant (7 joints, 6 constraints), keeps the remaining freedom (the
// elbow's swivel) near a posture through a null-space term, so answers of
// consecutive cycles stay on one branch. The answer
//   - never leaves the URDF limits shrunk by `limit_margin` on each side (a
//     joint that starts inside that margin, e.g. taken over there, may stay
//     or move inwards, never further out: it is never jumped to the margin);
//   - never moves a joint further from `q_last` than its speed limit × dt
//     (the step is scaled as a whole, so the direction is kept);
//   - is always finite; where the target cannot be reached (beyond reach,
//     behind the back, at a singularity, limits binding) it is the closest
//     safe answer, with a status and the residual.

#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <optional>
#include <string>

#include "lapsurgie/robot/g1_arm_model.hpp"

namespace lapsurgie::robot {

enum class IkStatus {
  ok,          ///< the target is reached within the tolerances
  limited,     ///< not reached because a joint limit (position margin) binds
  unreachable  ///< not reached with no limit binding: beyond the workspace or singular
};
const char* to_string(IkStatus status);

struct IkOptions {
  double limit_margin = 0.05;        ///< rad kept free inside each URDF position limit
  /// Fraction of the URDF velocity limit a joint may move at (per cycle: × dt).
  double velocity_fraction = 1.0;
  /// Absolute cap on every joint's speed, rad/s (applied with velocity_fraction).
  double max_joint_speed = 6.0;
  double position_tolerance = 1e-5;  ///< m: residual below which the target counts as reached
  double rotation_tolerance = 1e-4;  ///< rad
  /// rad/m: how a position error weighs against a rotation error in the
  /// solver's 6-D error (w·Δp, Δrot), i.e. which compromise "closest" means
  /// when the target cannot be reached. √50: xr_teleoperate's cost
  /// 50·|Δp|² + |Δrot|² (docs/g1.md "Kinematics").
  double position_weight = 7.0710678118654755;
  int max_iterations = 30;  ///< solver steps per solve, at most
  /// Null-space pull towards `posture` (0: none): once per solve (per cycle),
  /// this fraction of the gap, projected onto the null space of the task (it
  /// moves the elbow's swivel, not the wrist), at most 0.1 rad and a quarter
  /// of each joint's speed limit × dt, so it never slows the wrist down.
  double posture_gain = 0.05;
  ArmVector posture = ArmVector::Zero();  ///< rad: the preferred arm configuration
  /// rad: tighter bounds than the URDF's (∓ margin) where they are inside
  /// them, e.g. to keep the elbow from its straight (singular) pose; ±inf: none.
  ArmVector soft_lower = ArmVector::Constant(-std::numeric_limits<double>::infinity());
  ArmVector soft_upper = ArmVector::Constant(std::numeric_limits<double>::infinity());
};

/// The first option out of range as "<name>: rule (got value)", or nothing.
std::optional<std::string> find_ik_option_violation(const IkOptions& options);

struct IkResult {
  ArmVector q = ArmVector::Zero();  ///< rad: the answer (always finite, inside the limits)
  IkStatus status = IkStatus::unreachable;
  /// m, |p(q) − p*| of the returned q (+inf when the target is not a finite rigid transform)
  double position_error = 0.0;
  double rotation_error = 0.0;  ///< rad, angle of R(q)ᵀ R* of the returned q (likewise)
  int iterations = 0;  ///< solver steps taken (0: q_last already reached the target)
  /// The step from q_last was scaled down to the speed limits (the target
  /// is then reached over the next cycles; status says whether it can be).
  bool speed_limited = false;
  /// The residual of the solution before the speed scaling (equal to the
  /// above unless speed_limited): how close the arm gets once it caught up.
  double solution_position_error = 0.0;  ///< m
  double solution_rotation_error = 0.0;  ///< rad
};

class G1ArmIk {
 public:
  /// Throws std::invalid_argument for options find_ik_option_violation refuses.
  G1ArmIk(G1ArmChain chain, IkOptions options);

  /// Joints for `pelvis_T_wrist_target`, the waist at `waist`, from `q_last`
  /// (the last command, which must be inside the limits: a q_last outside
  /// is clamped into them first, a step that is not speed-limited; a
  /// non-finite entry is replaced by the clamped posture's) over a cycle of
  /// `dt` seconds (> 0; +infinity: no speed limit). A target that is not a
  /// finite rigid transform (rotation orthonormal within 1e-6, det +1), a
  /// non-finite waist, dt ≤ 0 or NaN, or an internal failure answer the
  /// (clamped) q_last, unreachable. Never throws; allocates nothing (after
  /// the calling thread's first solve on this chain).
  [[nodiscard]] IkResult solve(const Eigen::Isometry3d& pelvis_T_wrist_target, const WaistVector& waist,
                               const ArmVector& q_last, double dt) const;

  /// The position limits the answers stay within (URDF ∓ margin).
  [[nodiscard]] const ArmVector& lower() const { return lower_; }
  [[nodiscard]] const ArmVector& upper() const { return upper_; }
  /// rad/s each joint may move at.
  [[nodiscard]] const ArmVector& speed_limit() const { return speed_; }
  [[nodiscard]] const G1ArmChain& chain() const { return chain_; }
  [[nodiscard]] const IkOptions& options() const { return options_; }

 private:
  G1ArmChain chain_;
  IkOptions options_;
  ArmVector lower_, upper_, speed_;
};

}  // namespace lapsurgie::robot
