#pragma once
// Inverse map G(P_tt*, x_rcm) → P_h1*, P_ee* of kinematics.md: closed form
// inside the limits, the paper's soft-limit least squares (Ceres) where they
// bind; every answer is verified with the forward map before it is returned.

#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/status.hpp"

namespace lapsurgie::kinematics {

struct InverseResult {
  Status status = Status::invalid;
  StatusText error;  ///< why, for unreachable and invalid; what bound, for limited
  /// Present only for ok and limited, and then verified with the forward map.
  std::optional<Eigen::Isometry3d> base_T_h1;
  std::optional<Eigen::Isometry3d> base_T_ee;
  double theta1 = std::numeric_limits<double>::quiet_NaN();     ///< rad, of the returned pose
  double theta2 = std::numeric_limits<double>::quiet_NaN();     ///< rad
  double insertion = std::numeric_limits<double>::quiet_NaN();  ///< |x_tt − x_rcm|, m
  double position_residual = std::numeric_limits<double>::quiet_NaN();     ///< m
  double orientation_residual = std::numeric_limits<double>::quiet_NaN();  ///< rad
  bool limit_active = false;
  int iterations = 0;  ///< 0 for the closed form

  [[nodiscard]] bool has_pose() const { return base_T_h1.has_value(); }
};

/// Tolerances of the verification every answer passes.
struct InverseTolerances {
  double exact_position = 1e-9;     ///< m, closed-form answers
  double exact_orientation = 1e-9;  ///< rad, closed-form answers
  double limit_overshoot = 1.0 * 3.14159265358979323846 / 180.0;  ///< rad past θmax a soft-limit answer may reach
  double at_port = 1e-9;            ///< m: a target this close to the port has no shaft direction
};

class InverseMap {
 public:
  explicit InverseMap(InstrumentProfile profile, InverseTolerances tolerances = {});

  /// Never throws; deterministic in its arguments. `base_T_h1_seed` (the
  /// caller's per-arm memory, e.g. the last cycle's answer) warm-starts the
  /// soft-limit solve, which then searches the other Euler basin only where
  /// the warm answer's cost or branch says that basin may be lower; without
  /// a seed both basins are searched. It also picks θ2 at the gimbal edge.
  [[nodiscard]] InverseResult solve(const Eigen::Isometry3d& base_T_tt_target,
                                    const Eigen::Vector3d& base_p_rcm,
                                    const std::optional<Eigen::Isometry3d>& base_T_h1_seed =
                                        std::nullopt) const noexcept;

  [[nodiscard]] const InstrumentProfile& profile() const { return profile_; }

 private:
  InverseResult solve_checked(const Eigen::Isometry3d& base_T_tt_target,
                              const Eigen::Vector3d& base_p_rcm,
                              const std::optional<Eigen::Isometry3d>& base_T_h1_seed) const;

  InstrumentProfile profile_;
  InverseTolerances tolerances_;
  std::optional<std::string> profile_violation_;
};

}  // namespace lapsurgie::kinematics
