#pragma once
// Where the limits bind, the soft-limit cost has one basin per Euler branch
// (for k = 2: θ2 clipped, or θ1 clipped after ψ+π). This picks which basins to
// minimise: both from their clipped closed forms when cold, or, warm-started
// from the last cycle's answer, the other basin only where that answer's cost
// or branch says it may be the lower one.

#include <Eigen/Geometry>
#include <array>
#include <optional>

#include "closed_form.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "soft_limit_solver.hpp"

namespace lapsurgie::kinematics::detail {

struct SoftLimitProblem {
  const InstrumentProfile& profile;
  const ShaftGeometry& shaft;
  std::array<ExactAngles, 2> branches;  ///< principal first, then the other branch
  const Eigen::Isometry3d& base_T_tt_target;
  const Eigen::Vector3d& base_p_rcm;
};

/// The lowest valid minimum found (a valid chain: tip past the port, l0 cos θ1 > l12),
/// or nothing. `iterations` counts every minimisation run. Deterministic in its inputs.
std::optional<SoftLimitSolution> search_soft_limit(const SoftLimitProblem& problem,
                                                   const std::optional<ShaftState>& warm);

}  // namespace lapsurgie::kinematics::detail
